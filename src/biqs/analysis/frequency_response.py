"""Periodic response to ``F = A cos(w t)`` by harmonic balance (paper Sections 3.2, 4.1-4.5).

:func:`frequency_response` solves the HB equations of any order for any
isolator, either at each given frequency (``method="sweep"``: each point
warm-started from the previous one, as a slow experimental sweep does — it
jumps at a fold) or along the solution curve (``method="continuation"``:
pseudo-arclength through folds).  It reports amplitudes (half peak-to-peak),
first-harmonic magnitudes, mean offsets, the displacement transmissibility
``T_d = A_y2 / A_y1`` (Section 4.4.4), the HB coefficients, the residual and
the Floquet stability of every point.

:func:`steady_state_amplitudes` is the paper's time-domain check (Fig. 8):
long RK4 integrations from rest, batched over frequencies.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_positive_array, as_real, check_positive, check_positive_integer
from ..errors import ConvergenceError, GeometryLimitError, ParameterError
from ..models.base import Isolator
from ..models.forcing import Harmonic
from ..solvers.continuation import Fold, continue_curve
from ..solvers.harmonic_balance import HarmonicBalance, half_peak_to_peak
from ..solvers.integrate import integrate
from ..solvers.nonlinear import SOLVERS, SolveResult
from ..solvers.stability import floquet_multipliers, is_stable

__all__ = ["FrequencyResponse", "frequency_response", "steady_state_amplitudes",
           "SteadyState", "peaks"]

METHODS = ("sweep", "continuation")
#: The largest workspace (Jacobians and AFT samples of a batched solve) allowed.
MAX_WORKSPACE_BYTES = 4e9


@dataclass(frozen=True)
class FrequencyResponse:
    """A frequency response (arrays of shape (P,), coefficients (P, 2 (2N+1))).

    Attributes
    ----------
    omega : forcing frequencies (for continuation: the path, turning back at folds)
    amplitude_y1, amplitude_y2 : half peak-to-peak amplitudes of ``y1``, ``y2``
    first_harmonic_y1, first_harmonic_y2 : magnitudes of the first harmonic
    mean_y1, mean_y2 : constant terms (mean offsets)
    transmissibility : ``T_d = A_y2 / A_y1``
    coefficients : HB coefficients ``[a_0..a_2N, b_0..b_2N]`` per point
    residual_norm : ``max |R| / A`` per point
    stable : Floquet stability per point (None when not computed)
    max_multiplier : largest Floquet multiplier modulus per point
    folds : turning points (continuation)
    iterations : solver iterations per point
    """

    omega: np.ndarray
    amplitude_y1: np.ndarray
    amplitude_y2: np.ndarray
    first_harmonic_y1: np.ndarray
    first_harmonic_y2: np.ndarray
    mean_y1: np.ndarray
    mean_y2: np.ndarray
    transmissibility: np.ndarray
    coefficients: np.ndarray
    residual_norm: np.ndarray
    stable: np.ndarray | None
    max_multiplier: np.ndarray | None
    folds: tuple[Fold, ...]
    iterations: np.ndarray
    harmonics: int
    samples: int
    force_amplitude: float
    method: str
    solver: str
    message: str
    model: Isolator = field(repr=False, compare=False)

    def as_columns(self) -> dict[str, np.ndarray]:
        """Per-point columns (for CSV)."""
        cols = {"omega": self.omega, "amplitude_y1": self.amplitude_y1,
                "amplitude_y2": self.amplitude_y2, "transmissibility": self.transmissibility,
                "first_harmonic_y1": self.first_harmonic_y1,
                "first_harmonic_y2": self.first_harmonic_y2, "mean_y1": self.mean_y1,
                "mean_y2": self.mean_y2, "residual_norm": self.residual_norm,
                "iterations": self.iterations}
        if self.stable is not None:
            cols["stable"] = self.stable.astype(int)
            cols["max_multiplier"] = self.max_multiplier
        n = self.coefficients.shape[1] // 2
        for j in range(n):
            cols[f"a{j}"] = self.coefficients[:, j]
        for j in range(n):
            cols[f"b{j}"] = self.coefficients[:, n + j]
        return cols


def _solve(hb: HarmonicBalance, omega: np.ndarray, x0: np.ndarray, solver: str, tol: float,
           raise_on_failure: bool = False, scales: tuple | None = None) -> SolveResult:
    xs, fs = hb.scales(omega) if scales is None else scales
    fun = lambda X, idx, jacobian=True: hb.evaluate(X, omega[idx], jacobian=jacobian)  # noqa: E731
    return SOLVERS[solver](fun, x0, tol=tol, x_scale=xs, f_scale=fs,
                           raise_on_failure=raise_on_failure)


def _failure(hb: HarmonicBalance, omega: float, x: np.ndarray, result: SolveResult,
             solver: str) -> Exception:
    """The error for a point that did not converge: geometric when the iterate left the range."""
    try:
        hb.check_orbit(x[None], np.array([omega]))
    except GeometryLimitError as exc:
        return GeometryLimitError(
            f"no periodic response found at omega = {omega:.6g}: the {solver} iteration was "
            f"driven to orbits outside the linkage's valid range ({exc}); the forcing is too "
            f"large for this design", u=exc.u, bound=exc.bound, where=exc.where)
    return ConvergenceError(f"the HB solver ({solver}) did not converge at omega = "
                            f"{omega:.6g}: {result.message}", result)


def _reached_from_predecessors(hb, omega, X, ok, idx, solver, tol, xs, fs):
    """Would a solve started at ``X[j-1]`` end at ``X[j]``, for every ``j`` in ``idx``?

    For Newton, one step from each predecessor decides most points: where it
    contracts the distance to ``X[j]`` at least four-fold, Newton from the
    predecessor is in the basin of ``X[j]`` (quadratic convergence) and lands
    there.  The other points are solved in full from their predecessors and
    compared.  Returns the agreement mask and the iterations spent.
    """
    start = X[idx - 1]
    R, J = hb.evaluate(start, omega[idx])
    with np.errstate(invalid="ignore", over="ignore"):
        try:
            one_step = start - np.linalg.solve(J, R[..., None])[..., 0]
        except np.linalg.LinAlgError:
            one_step = np.full_like(start, np.nan)
        before = np.max(np.abs(start - X[idx]) / xs[idx], axis=1)
        after = np.max(np.abs(one_step - X[idx]) / xs[idx], axis=1)
    agree = ok[idx] & np.isfinite(after) & ((after <= 0.25 * before) | (before < 1e-9))
    if solver != "newton":       # the shortcut speaks for Newton's basin only
        agree[:] = False
    iters = np.ones(idx.size, dtype=int)
    rest = np.flatnonzero(~agree)
    if rest.size:
        sub = idx[rest]
        warm = _solve(hb, omega[sub], X[sub - 1], solver, tol, scales=(xs[sub], fs[sub]))
        agree[rest] = warm.success & ok[sub] & _same(warm.x, X[sub], xs[sub])
        iters[rest] = warm.iterations
    return agree, iters


def _solve_by_force_homotopy(hb: HarmonicBalance, omega: np.ndarray, solver: str, tol: float
                             ) -> SolveResult:
    """One frequency, reached by raising the force from a quarter of ``A`` in steps.

    Used where Newton from the linear response fails (strong nonlinearity):
    each step starts from the solution of the previous, smaller force.
    """
    A = hb.force_amplitude
    x = hb.linear_guess(omega) * 0.25
    fraction, step, result = 0.0, 0.25, None
    while fraction < 1.0:
        trial = min(1.0, fraction + step)
        sub = HarmonicBalance(hb.model, hb.harmonics, trial * A, hb.basis.samples)
        result = _solve(sub, omega, x, solver, tol)
        if result.success[0]:
            fraction, x = trial, result.x
            step = min(2 * step, 0.5)
        else:
            step *= 0.5
            if step < 1.0 / 64:
                return result
    return result


def _same(x: np.ndarray, y: np.ndarray, scale: np.ndarray) -> np.ndarray:
    return np.max(np.abs(x - y) / scale, axis=-1) < 1e-6


def _sweep(hb: HarmonicBalance, omega: np.ndarray, solver: str, tol: float
           ) -> tuple[np.ndarray, np.ndarray]:
    """Solutions of a warm-started sweep, computed in batches.

    Semantics are those of a sequential sweep: the point ``j`` is the
    solution reached from the point ``j - 1``.  First all points are solved
    at once from the linear solution; then one batched pass solves every
    point from its predecessor.  Where both agree, the sequential sweep would
    have found the same solution; from the first disagreement (a jump at a
    fold) the sweep goes point by point until it rejoins the batch.
    """
    K = omega.size
    guess = hb.linear_guess(omega)
    xs, fs = hb.scales(omega, guess)
    first = _solve(hb, omega, guess, solver, tol, scales=(xs, fs))
    X, ok = first.x.copy(), first.success & hb.orbit_inside(first.x)
    iters = first.iterations.copy()
    if not ok[0]:
        again = _solve_by_force_homotopy(hb, omega[:1], solver, tol)
        if not again.success[0]:
            raise _failure(hb, float(omega[0]), again.x[0], again, solver)
        hb.check_orbit(again.x, omega[:1])
        X[0], ok[0] = again.x[0], True
    k = 1
    while k < K:
        idx = np.arange(k, K)
        agree, warm_iters = _reached_from_predecessors(hb, omega, X, ok, idx, solver, tol, xs, fs)
        bad = np.flatnonzero(~agree)
        if bad.size == 0:
            iters[idx] += warm_iters
            break
        m = int(bad[0])
        iters[idx[:m]] += warm_iters[:m]
        j = k + m
        # sequential from the jump until the sweep rejoins the batched solutions
        while j < K:
            one = _solve(hb, omega[j:j + 1], X[j - 1:j], solver, tol)
            if not one.success[0]:
                # past a fold the branch ends: like a real sweep, land on the solution
                # that exists here (the one reached from the linear response)
                if not ok[j]:
                    X[j], extra = _reach_backwards(hb, omega, X, ok, j, solver, tol, one)
                    ok[j] = True
                    iters[j] += extra
                iters[j] += one.iterations[0]
                j += 1
                break
            hb.check_orbit(one.x, omega[j:j + 1])        # a sweep cannot go past the limit
            rejoined = ok[j] and _same(one.x, X[j:j + 1], xs[j:j + 1])[0]
            X[j], ok[j], iters[j] = one.x[0], True, one.iterations[0]
            j += 1
            if rejoined:
                break
        k = j
    return X, iters


def _reach_backwards(hb, omega, X, ok, j, solver, tol, failure) -> tuple[np.ndarray, int]:
    """The solution at ``j`` reached by a short backward sweep from the next solved point."""
    later = np.flatnonzero(ok[j + 1:])
    if later.size == 0:
        raise _failure(hb, float(omega[j]), failure.x[0], failure, solver)
    q = j + 1 + int(later[0])
    x, total = X[q:q + 1], 0
    for i in range(q - 1, j - 1, -1):
        r = _solve(hb, omega[i:i + 1], x, solver, tol)
        total += int(r.iterations[0])
        if not r.success[0]:
            raise _failure(hb, float(omega[i]), r.x[0], r, solver)
        x = r.x
    hb.check_orbit(x, omega[j:j + 1])
    return x[0], total


def frequency_response(model: Isolator, omega: ArrayLike, force_amplitude: float = 2.0,
                       harmonics: int = 1, method: str = "sweep", solver: str = "newton", *,
                       samples: int | None = None, tol: float = 1e-10, stability: bool = True,
                       ds: float = 0.02, ds_max: float = 0.2, max_points: int = 20000
                       ) -> FrequencyResponse:
    """Periodic response of an isolator to ``F = A cos(w t)`` by harmonic balance.

    Parameters
    ----------
    model : Isolator
        One design (BIQS of any form, SMD, ...).
    omega : array_like
        Forcing frequencies (rad/s), finite and ``> 0``.  For
        ``"continuation"`` the curve is followed from ``omega[0]`` to ``omega[-1]``.
    force_amplitude : float
        ``A``.
    harmonics : int
        HB order ``N >= 1``.
    method : {"sweep", "continuation"}
    solver : {"newton", "oia"}
        Nonlinear solver of the sweep (continuation always uses Newton on the
        augmented system).
    samples : int, optional
        AFT samples per period.
    tol : float
        Residual tolerance, relative to ``A``.
    stability : bool
        Compute Floquet multipliers.

    Raises
    ------
    ParameterError, ConvergenceError, GeometryLimitError
    """
    omega = as_positive_array("omega", omega)
    A = as_real("force_amplitude", force_amplitude)
    if A == 0.0:
        raise ParameterError("force_amplitude must be non-zero")
    N = check_positive_integer("harmonics", harmonics)
    if method not in METHODS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    if solver not in SOLVERS:
        raise ParameterError(f"solver must be one of {', '.join(SOLVERS)}, got {solver!r}")
    check_positive("tol", tol)
    hb = HarmonicBalance(model, N, A, samples)
    batch = omega.size if method == "sweep" else 1
    need = batch * (8.0 * 4 * hb.size**2 + 8.0 * 8 * hb.basis.samples)
    if need > MAX_WORKSPACE_BYTES:
        raise ParameterError(
            f"harmonics = {N} with {omega.size} frequencies needs about {need / 1e9:.3g} GB of "
            f"Jacobians, more than the limit of {MAX_WORKSPACE_BYTES / 1e9:g} GB; use fewer "
            "frequencies per call or a lower order")
    folds: tuple[Fold, ...] = ()
    message = "ok"
    if method == "sweep":
        X, iters = _sweep(hb, omega, solver, tol)
        hb.check_orbit(X, omega)
        w = omega
    else:
        if omega.size < 2:
            raise ParameterError("continuation needs omega[0] and omega[-1] (two values at least)")
        start = _solve(hb, omega[:1], hb.linear_guess(omega[:1]), "newton", tol)
        if not start.success[0]:
            start = _solve_by_force_homotopy(hb, omega[:1], "newton", tol)
        if not start.success[0]:
            raise _failure(hb, float(omega[0]), start.x[0], start, "newton")
        hb.check_orbit(start.x, omega[:1])
        xs = np.max(hb.scales(np.array([hb.omega_ref]))[0], axis=0)
        path = continue_curve(lambda x, w_: tuple(a[0] for a in hb.evaluate(
            x[None], np.array([w_]), omega_derivative=True)), start.x[0], float(omega[0]),
            float(omega[-1]), x_scale=xs, f_scale=abs(A), tol=tol, ds=ds, ds_max=ds_max,
            max_points=max_points, check=lambda x, w_: hb.check_orbit(x[None], np.array([w_])))
        X, w, iters, folds, message = path.x, path.omega, path.iterations, path.folds, path.message
    R = hb.evaluate(X, w, jacobian=False)
    residual = np.max(np.abs(R), axis=1) / abs(A)
    a, b = hb.split(X)
    stable = mult = None
    if stability:
        mu = floquet_multipliers(hb, X, w)
        mult = np.max(np.abs(mu), axis=1)
        stable = is_stable(mu)
    amp1, amp2 = half_peak_to_peak(a, N), half_peak_to_peak(b, N)
    with np.errstate(divide="ignore", invalid="ignore"):
        td = amp2 / amp1
    return FrequencyResponse(
        omega=w, amplitude_y1=amp1, amplitude_y2=amp2,
        first_harmonic_y1=np.hypot(a[:, 1], a[:, 2]), first_harmonic_y2=np.hypot(b[:, 1], b[:, 2]),
        mean_y1=a[:, 0].copy(), mean_y2=b[:, 0].copy(), transmissibility=td, coefficients=X,
        residual_norm=residual, stable=stable, max_multiplier=mult, folds=folds,
        iterations=np.asarray(iters), harmonics=N, samples=hb.basis.samples, force_amplitude=A,
        method=method, solver=solver if method == "sweep" else "newton", message=message,
        model=model)


def peaks(omega: np.ndarray, values: np.ndarray, omega_min: float | None = None
          ) -> list[tuple[float, float]]:
    """Interior local maxima ``(omega, value)`` of a curve, refined by a parabola.

    ``omega_min`` skips the rise towards ``omega -> 0`` of a free-floating system.
    """
    out = []
    for i in range(1, len(values) - 1):
        if values[i] >= values[i - 1] and values[i] > values[i + 1]:
            if omega_min is not None and omega[i] < omega_min:
                continue
            x0, x1, x2 = omega[i - 1:i + 2]
            y0, y1, y2 = values[i - 1:i + 2]
            den = (x0 - x1) * (x0 - x2) * (x1 - x2)
            A_ = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
            B_ = (x2**2 * (y0 - y1) + x1**2 * (y2 - y0) + x0**2 * (y1 - y2)) / den
            if A_ < 0:
                xv = -B_ / (2 * A_)
                C_ = y1 - A_ * x1**2 - B_ * x1
                out.append((float(xv), float(A_ * xv**2 + B_ * xv + C_)))
            else:
                out.append((float(omega[i]), float(values[i])))
    return out


@dataclass(frozen=True)
class SteadyState:
    """Steady-state amplitudes from long time integration (the paper's Fig. 8 check)."""

    omega: np.ndarray
    amplitude_y1: np.ndarray
    amplitude_y2: np.ndarray
    periods: int
    steps_per_period: int


def steady_state_amplitudes(model: Isolator, omega: ArrayLike, force_amplitude: float = 2.0, *,
                            periods: int | None = None, settle_time: float = 20.0,
                            steps_per_period: int = 256) -> SteadyState:
    """Half peak-to-peak amplitudes over the last period of RK4 runs from rest.

    One batched integration covers every frequency (each with its own step
    ``T / steps_per_period``); the run lasts ``periods`` periods (default:
    enough periods to cover ``settle_time`` seconds for the slowest frequency).
    """
    omega = as_positive_array("omega", omega)
    A = as_real("force_amplitude", force_amplitude)
    spp = check_positive_integer("steps_per_period", steps_per_period)
    T = 2 * np.pi / omega
    # at low frequencies the step must also resolve the isolator's own (fastest) period
    from ..models.linear import fastest_linear_rate

    t_fast = 2 * np.pi / float(np.max(fastest_linear_rate(model)))
    spp_each = np.maximum(spp, np.ceil(40 * T / t_fast)).astype(int)
    if periods is None:
        periods_each = np.maximum(np.ceil(settle_time / T), 4).astype(int)
    else:
        periods_each = np.full(omega.size, check_positive_integer("periods", periods))
    dt = T / spp_each
    r = integrate(model, periods_each * T, dt, forcing=Harmonic(A, omega))
    amp1, amp2 = np.empty(omega.size), np.empty(omega.size)
    for b in range(omega.size):
        end = int(periods_each[b] * spp_each[b]) + 1
        last = slice(end - spp_each[b] - 1, end)
        amp1[b] = 0.5 * np.ptp(r.y1[last, b])
        amp2[b] = 0.5 * np.ptp(r.y2[last, b])
    return SteadyState(omega=omega, amplitude_y1=amp1, amplitude_y2=amp2,
                       periods=int(periods_each.max()), steps_per_period=int(spp_each.min()))
