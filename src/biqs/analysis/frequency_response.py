"""Periodic response to ``F = A cos(w t)`` by harmonic balance (paper Sections 3.2, 4.1-4.5).

:func:`frequency_response` solves the HB equations of any order for any
isolator, either at each given frequency (``method="sweep"``: each point
warm-started from the previous one, as a slow experimental sweep does — it
jumps at a fold) or along the solution curve (``method="continuation"``:
pseudo-arclength through folds).  It reports amplitudes (half peak-to-peak),
first-harmonic magnitudes, mean offsets, the displacement transmissibility
``T_d = A_y2 / A_y1`` (Section 4.4.4), the HB coefficients, the residual and
the Floquet stability of every point.

The sweep strategy lives in :mod:`.sweep`, the curve tools (peaks,
refinement) in :mod:`.curves`, the time-domain check of Fig. 8
(:func:`steady_state_amplitudes`) in :mod:`.steady_state`; their public names
are re-exported here.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_positive_array, as_real, check_positive, check_positive_integer
from ..errors import ParameterError
from ..models.base import Isolator
from ..solvers.continuation import Fold, continue_curve
from ..solvers.harmonic_balance import HarmonicBalance, half_peak_to_peak
from ..solvers.nonlinear import SOLVERS
from ..solvers.stability import floquet_multipliers, is_stable
from .curves import peaks
from .steady_state import SteadyState, steady_state_amplitudes
from .sweep import solve_by_force_homotopy, solve_failure, solve_points, sweep

__all__ = ["FrequencyResponse", "frequency_response", "steady_state_amplitudes",
           "SteadyState", "peaks"]   # the last three re-exported from .steady_state and .curves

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
        X, iters = sweep(hb, omega, solver, tol)
        hb.check_orbit(X, omega)
        w = omega
    else:
        if omega.size < 2:
            raise ParameterError("continuation needs omega[0] and omega[-1] (two values at least)")
        start = solve_points(hb, omega[:1], hb.linear_guess(omega[:1]), "newton", tol)
        if not start.success[0]:
            start = solve_by_force_homotopy(hb, omega[:1], "newton", tol)
        if not start.success[0]:
            raise solve_failure(hb, float(omega[0]), start.x[0], start, "newton")
        hb.check_orbit(start.x, omega[:1])
        xs = np.max(hb.scales(np.array([hb.omega_ref]))[0], axis=0)
        path = continue_curve(hb.curve_equations, start.x[0], float(omega[0]),
            float(omega[-1]), x_scale=xs, f_scale=abs(A), tol=tol, ds=ds, ds_max=ds_max,
            max_points=max_points, check=lambda x, w_: hb.check_orbit(x[None], np.array([w_])))
        X, w, iters, folds, message = path.x, path.omega, path.iterations, path.folds, path.message
    R = hb.evaluate(X, w, jacobian=False).residual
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
