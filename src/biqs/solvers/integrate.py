"""Time integration of the isolator equations (paper Section 3, Eq. 18).

The state is ``y = [y1, y2, y1', y2']`` with shape ``(4,) + batch``; designs
(or forcing frequencies) lie on the last axis, so one call integrates a whole
batch.  Two methods:

* ``"rk4"`` — the paper's classical fixed-step fourth-order Runge-Kutta, written
  as a Butcher tableau (:data:`RK4`) and batched over designs;
* ``"dop853"`` — scipy's adaptive 8th-order Dormand-Prince with tight
  tolerances, one design at a time: the reference.

Impulses (Eq. 17) enter as initial velocities ``y_i'(0+) = I_i / m_i``.
The linkage's valid range is checked at every step: leaving it raises
:class:`~biqs.errors.GeometryLimitError` with the time, ``u`` and the bound.
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike
from scipy.integrate import solve_ivp

from .._validation import check_nonnegative, check_positive
from ..errors import ConvergenceError, GeometryLimitError, ParameterError, StepSizeWarning
from ..models.base import Isolator
from ..models.equations import CentreOfMass, accelerations, state_derivative
from ..models.forcing import Constant, ForcingLike, as_forcing
from ..models.linear import fastest_linear_rate

__all__ = ["ButcherTableau", "RK4", "TimeResponse", "integrate", "state_derivative",
           "check_step_size", "METHODS"]

METHODS = ("rk4", "dop853")

#: Largest ``dt |lambda|`` accepted for RK4 (its stability limit is about 2.8).
RK4_STABILITY_LIMIT = 2.5
#: The largest time history an integration may store (all arrays together).
MAX_HISTORY_BYTES = 8e9
#: Fewer steps than this per fastest linear period gives a :class:`StepSizeWarning`.
MIN_STEPS_PER_PERIOD = 20


@dataclass(frozen=True)
class ButcherTableau:
    """An explicit Runge-Kutta method as data: ``a`` (lower triangular), ``b``, ``c``."""

    name: str
    a: tuple[tuple[float, ...], ...]
    b: tuple[float, ...]
    c: tuple[float, ...]
    order: int


RK4 = ButcherTableau(
    name="rk4",
    a=((), (0.5,), (0.0, 0.5), (0.0, 0.0, 1.0)),
    b=(1 / 6, 1 / 3, 1 / 3, 1 / 6),
    c=(0.0, 0.5, 0.5, 1.0),
    order=4,
)


@dataclass(frozen=True)
class TimeResponse:
    """A computed time history (every array has shape ``(nt,) + batch``).

    Attributes
    ----------
    t : ndarray
        Times; shape ``(nt,)``, or ``(nt, B)`` when each design has its own step.
    y1, y2, v1, v2, a1, a2 : ndarray
        Displacements, velocities and accelerations of ``m1`` and ``m2`` (raw,
        drift included).  Entries past a design's own end time are NaN.
    method : str
        ``"rk4"`` or ``"dop853"``.
    dt : float or ndarray
        The (output) time step.
    n_steps : int
        RK4 steps taken (the longest design), or adaptive steps summed.
    n_evaluations : int
        Evaluations of the right-hand side (each one covers the whole batch for RK4).
    """

    t: np.ndarray
    y1: np.ndarray
    y2: np.ndarray
    v1: np.ndarray
    v2: np.ndarray
    a1: np.ndarray
    a2: np.ndarray
    method: str
    dt: float | np.ndarray
    n_steps: int
    n_evaluations: int
    model: Isolator = field(repr=False, compare=False)

    @property
    def u(self) -> np.ndarray:
        """Relative displacement ``y1 - y2``."""
        return self.y1 - self.y2

    @property
    def du(self) -> np.ndarray:
        """Relative velocity ``y1' - y2'``."""
        return self.v1 - self.v2


def check_step_size(model: Isolator, dt: ArrayLike) -> None:
    """Refuse a fixed step that makes RK4 unstable; warn when it is coarse.

    The test uses the fastest rate ``|lambda|`` of the linearised isolator
    (:func:`~biqs.models.linear.fastest_linear_rate`): ``dt |lambda| > 2.5``
    raises :class:`~biqs.errors.ParameterError`, fewer than 20 steps per
    ``2 pi / |lambda|`` warns with :class:`~biqs.errors.StepSizeWarning`.
    """
    rate = np.broadcast_to(fastest_linear_rate(model), np.broadcast_shapes(
        model.batch_shape, np.shape(dt)))
    product = rate * dt
    worst = int(np.argmax(product)) if product.ndim else 0
    value = float(np.max(product))
    dt_worst = float(np.broadcast_to(dt, product.shape).reshape(-1)[worst]) if product.ndim else float(dt)
    rate_worst = float(rate.reshape(-1)[worst]) if product.ndim else float(rate)
    design = f" of design {worst}" if product.ndim else ""
    if value > RK4_STABILITY_LIMIT:
        raise ParameterError(
            f"dt = {dt_worst:.6g} is too large for the RK4 step{design}: dt * |lambda| = {value:.3g} "
            f"exceeds {RK4_STABILITY_LIMIT} (|lambda| = {rate_worst:.6g} 1/s); "
            f"use dt <= {RK4_STABILITY_LIMIT / rate_worst:.3g}")
    if value > 2 * math.pi / MIN_STEPS_PER_PERIOD:
        warnings.warn(
            f"dt = {dt_worst:.6g} gives only {2 * math.pi / value:.1f} RK4 steps per linear period"
            f"{design} (2 pi / |lambda| = {2 * math.pi / rate_worst:.4g} s); results may be "
            f"inaccurate, use dt <= {2 * math.pi / (MIN_STEPS_PER_PERIOD * rate_worst):.3g}",
            StepSizeWarning, stacklevel=3)


def _initial_state(model: Isolator, y0: ArrayLike | None, impulse: ArrayLike,
                   impulse_m2: ArrayLike) -> np.ndarray:
    if y0 is None:
        y = np.zeros(4)
    else:
        y = np.array(y0, dtype=float)
        if y.shape[:1] != (4,):
            raise ParameterError(f"y0 must have shape (4,) or (4, B), got {y.shape}")
        if not np.all(np.isfinite(y)):
            raise ParameterError("y0 must be finite")
    i1 = np.asarray(impulse, dtype=float)
    i2 = np.asarray(impulse_m2, dtype=float)
    if not (np.all(np.isfinite(i1)) and np.all(np.isfinite(i2))):
        raise ParameterError(f"impulses must be finite, got {impulse!r} and {impulse_m2!r}")
    v1 = y[2] + i1 / model.m1        # Eq. (17): m1 (y1'(0+) - y1'(0)) = I1
    v2 = y[3] + i2 / model.m2
    return np.stack(np.broadcast_arrays(y[0], y[1], v1, v2)).astype(float)


def crossing_time(u0: float, du0: float, u1: float, du1: float, t0: float, dt: float,
                  bound: float) -> float:
    """When, within the step ``[t0, t0 + dt]``, ``u`` reaches ``bound``.

    ``u`` is the cubic Hermite interpolant of the values ``u0, u1`` and slopes
    ``du0, du1`` at the step's ends (error ``O(dt**4)``, the order of RK4); its
    first root in the step is returned.  When the end values are not finite,
    the tangent at the start is extrapolated instead.
    """
    if math.isfinite(u1) and math.isfinite(du1):
        # p(s) = u0 H00 + dt du0 H10 + u1 H01 + dt du1 H11, s in [0, 1]
        cubic = [2 * u0 + dt * du0 - 2 * u1 + dt * du1,
                 -3 * u0 - 2 * dt * du0 + 3 * u1 - dt * du1,
                 dt * du0,
                 u0 - bound]
        roots = np.roots(cubic) if any(cubic[:3]) else np.array([])
        real = [r.real for r in roots if abs(r.imag) < 1e-9 and -1e-12 <= r.real <= 1 + 1e-12]
        if real:
            return t0 + dt * min(max(min(real), 0.0), 1.0)
        fraction = (bound - u0) / (u1 - u0) if u1 != u0 else 1.0
    else:
        fraction = (bound - u0) / (dt * du0) if du0 != 0 else 1.0
    return t0 + dt * min(max(fraction, 0.0), 1.0)


def _leave_error(model: Isolator, z0: np.ndarray, z1: np.ndarray, step: int, dt: np.ndarray,
                 u_of: Callable[[np.ndarray], np.ndarray],
                 du_of: Callable[[np.ndarray], np.ndarray]) -> GeometryLimitError:
    """The error for the first design whose step ``step`` (from ``z0`` to ``z1``) left the range.

    Its ``.t`` is the crossing time interpolated within the step (:func:`crossing_time`)
    and its ``.u`` the bound, the value of ``u`` at that time.
    """
    bad = ~model.inside(u_of(z1))
    idx = np.unravel_index(int(np.argmax(bad)), bad.shape) if bad.ndim else ()
    u0, du0 = float(u_of(z0)[idx]), float(du_of(z0)[idx])
    u1, du1 = float(u_of(z1)[idx]), float(du_of(z1)[idx])
    h = float(np.broadcast_to(dt, bad.shape)[idx])
    design = int(idx[-1]) if idx else None
    lo, hi = model.bounds(design)
    if math.isfinite(u1):
        upper = u1 >= hi
    else:
        upper = abs(u0 - hi) < abs(u0 - lo)
    bound = hi if upper else lo
    t = crossing_time(u0, du0, u1, du1, step * h, h, bound)
    end = f"u = {u1:.6g}" if math.isfinite(u1) else "a non-finite u"
    return model.limit_error(bound, design=design, t=t, upper=upper,
                             context=f" (interpolated within the RK step from t = {step * h:.6g}, "
                                     f"u = {u0:.6g}, to t = {(step + 1) * h:.6g}, {end}); "
                                     "integration stopped")


def _explicit_rk(deriv: Callable[[np.ndarray | None, np.ndarray, np.ndarray], None],
                 z: np.ndarray, dt: np.ndarray, n_steps: int,
                 u_of: Callable[[np.ndarray], np.ndarray], du_of: Callable[[np.ndarray], np.ndarray],
                 model: Isolator, tab: ButcherTableau = RK4, needs_time: bool = True) -> np.ndarray:
    """Fixed-step explicit Runge-Kutta on a state ``z`` (first axis: components).

    ``deriv(t, z, out)`` writes ``dz/dt`` into ``out`` (``t`` is None when
    ``needs_time`` is false: an autonomous system); ``u_of(z)`` gives the
    relative displacement, checked against the linkage's range after every step.
    Returns the history of ``z`` and of ``dz/dt`` (the first stage of each step,
    free for an explicit method), both of shape ``(n_steps + 1,) + z.shape``.
    """
    history = np.empty((n_steps + 1,) + z.shape)
    rates = np.empty_like(history)
    history[0] = z
    lo, hi = model.u_min, model.u_max
    if tab.c[0] != 0 or tab.a[0]:
        raise ParameterError(f"tableau {tab.name} is not explicit with c[0] = 0")
    stages = [rates[i] for i in range(min(1, n_steps))] + \
        [np.empty_like(z) for _ in tab.b[1:]] if n_steps else []
    a_dt = [[(i, aji * dt) for i, aji in enumerate(aj) if aji] for aj in tab.a]
    b_dt = [bj * dt for bj in tab.b]
    c_dt = [cj * dt for cj in tab.c]
    zj, work = np.empty_like(z), np.empty_like(z)
    t = np.zeros_like(dt)
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        for step in range(n_steps):
            z_new = history[step + 1]
            z_new[...] = z
            for j in range(len(tab.b)):
                if a_dt[j]:
                    (i0, a0), *rest = a_dt[j]
                    np.multiply(stages[i0], a0, out=zj)
                    zj += z
                    for i_stage, aji in rest:
                        np.multiply(stages[i_stage], aji, out=work)
                        zj += work
                    arg = zj
                else:
                    arg = z
                deriv(t + c_dt[j] if needs_time else None, arg, stages[j])
                np.multiply(stages[j], b_dt[j], out=work)
                z_new += work
            u_new = u_of(z_new)
            if not np.all((u_new > lo) & (u_new < hi)):
                raise _leave_error(model, z, z_new, step, dt, u_of, du_of)
            z = z_new
            if needs_time:
                t = (step + 1) * dt
            stages[0] = rates[step + 1]
        deriv(t if needs_time else None, z, rates[n_steps])
    return history, rates


def _rk4(model: Isolator, forcing: Callable, y: np.ndarray, dt: np.ndarray,
         n_steps: int, tab: ButcherTableau = RK4) -> tuple[list[np.ndarray], int]:
    """Batched RK4 of Eq. (18); returns ``[y1, y2, v1, v2, a1, a2]``, each ``(n_steps+1,) + batch``.

    With ``kb = 0`` the pair is integrated in relative and centre-of-mass
    coordinates (:class:`~biqs.models.equations.CentreOfMass`),
    ``u'' = F/m1 - Q/m_eq`` and ``y_c'' = F/M``:
    RK4 commutes with this linear change of variables, so the result is the
    same up to rounding, at half the cost (and the centre of mass is dropped
    from the state when there is no force).
    """
    zero_force = isinstance(forcing, Constant) and not np.any(forcing.value)
    n_eval = n_steps * len(tab.b) + 1
    if np.any(model.kb):
        def full(t: np.ndarray | None, yj: np.ndarray, out: np.ndarray) -> None:
            q = model.force(yj[0] - yj[1], yj[2] - yj[3])
            out[0] = yj[2]
            out[1] = yj[3]
            out[2], out[3] = accelerations(model, q, 0.0 if t is None else forcing(t), yj[1])

        hy, ry = _explicit_rk(full, y, dt, n_steps, lambda z: z[0] - z[1], lambda z: z[2] - z[3],
                              model, tab, needs_time=not zero_force)
        return [hy[:, 0], hy[:, 1], hy[:, 2], hy[:, 3], ry[:, 2], ry[:, 3]], n_eval

    split = CentreOfMass.of(model)
    kernel = model.force_kernel()
    scaled_kernel = model.force_kernel(scale=-1.0 / split.reduced_mass)     # -Q / m_eq
    u0, du0, yc0, vc0 = split.split(y)
    z = np.stack([u0, du0] if zero_force else [u0, du0, yc0, vc0])

    def relative(t: np.ndarray | None, zj: np.ndarray, out: np.ndarray) -> None:
        out[0] = zj[1]
        if t is None:
            scaled_kernel(zj[0], zj[1], out[1, ...])
        else:
            f = forcing(t)
            out[1] = split.relative_acceleration(kernel(zj[0], zj[1], out[1, ...]), f)
            out[2] = zj[3]
            out[3] = split.centre_acceleration(f)

    def relative_one(t: np.ndarray | None, zj: np.ndarray, out: np.ndarray) -> None:
        # one design: scalar arithmetic beats in-place array calls
        q = model.force(zj[0], zj[1])
        out[0] = zj[1]
        if t is None:
            out[1] = split.relative_acceleration(q)
        else:
            f = forcing(t)
            out[1] = split.relative_acceleration(q, f)
            out[2] = zj[3]
            out[3] = split.centre_acceleration(f)

    hz, rz = _explicit_rk(relative if z.ndim > 1 else relative_one, z, dt, n_steps,
                          lambda zz: zz[0], lambda zz: zz[1], model, tab,
                          needs_time=not zero_force)
    if zero_force:
        t = np.arange(n_steps + 1).reshape((-1,) + (1,) * (y.ndim - 1)) * dt
        yc, vc, ac = yc0 + vc0 * t, np.broadcast_to(vc0, hz[:, 0].shape), 0.0
    else:
        yc, vc, ac = hz[:, 2], hz[:, 3], rz[:, 3]
    y1, y2 = split.join(hz[:, 0], yc)
    v1, v2 = split.join(hz[:, 1], vc)
    a1, a2 = split.join(rz[:, 1], ac)
    return [y1, y2, v1, v2, a1, a2], n_eval


def _dop853(model: Isolator, forcing: Callable, y0: np.ndarray, t_out: np.ndarray,
            rtol: float, atol: float) -> tuple[np.ndarray, int, int]:
    """Adaptive reference for one design; history of shape ``(nt, 4)``."""
    lo, hi = float(model.u_min), float(model.u_max)

    def fun(t: float, y: np.ndarray) -> np.ndarray:
        return state_derivative(model, forcing, t, y)

    def lower(t: float, y: np.ndarray) -> float:
        return y[0] - y[1] - lo

    def upper(t: float, y: np.ndarray) -> float:
        return hi - (y[0] - y[1])

    events = []
    if math.isfinite(lo):
        lower.terminal = True  # type: ignore[attr-defined]
        events.append(lower)
    if math.isfinite(hi):
        upper.terminal = True  # type: ignore[attr-defined]
        events.append(upper)
    with np.errstate(invalid="ignore", divide="ignore"):
        sol = solve_ivp(fun, (0.0, float(t_out[-1])), y0, method="DOP853", dense_output=True,
                        rtol=rtol, atol=atol, events=events or None)
    u_last = float(sol.y[0, -1] - sol.y[1, -1])
    near = lo if abs(u_last - lo) < abs(u_last - hi) else hi
    if sol.status == 1 or (sol.status == -1 and abs(u_last - near) < 0.05 * (hi - lo)):
        if sol.status == 1:
            te = [e for e in sol.t_events if len(e)][0][0]
            ye = [e for e in sol.y_events if len(e)][0][0]
            u, why = float(ye[0] - ye[1]), ""
        else:  # the step size collapsed at the singular end of the range
            te, u, why = float(sol.t[-1]), u_last, " (the adaptive step size collapsed there)"
        raise model.limit_error(u, t=te, upper=abs(u - hi) < abs(u - lo),
                                context=f"; integration stopped{why}")
    if sol.status != 0:
        raise ConvergenceError(f"adaptive integration (DOP853) failed at t = {sol.t[-1]:.6g}: "
                               f"{sol.message}")
    y_out = sol.sol(t_out)
    if not np.all(np.isfinite(y_out)):
        raise ConvergenceError("adaptive integration (DOP853) produced non-finite values")
    return y_out.T, int(sol.t.size - 1), int(sol.nfev)


def integrate(model: Isolator, t_end: ArrayLike, dt: ArrayLike = 0.01, *,
              forcing: ForcingLike = None, y0: ArrayLike | None = None,
              impulse: ArrayLike = 0.0, impulse_m2: ArrayLike = 0.0,
              method: str = "rk4", rtol: float = 1e-10, atol: float = 1e-13,
              check_step: bool = True) -> TimeResponse:
    """Integrate the equations of motion from ``t = 0`` to ``t_end``.

    Parameters
    ----------
    model : Isolator
        Any isolator (one design or a batch).
    t_end : float or array of shape (B,)
        End time(s), ``> 0``.
    dt : float or array of shape (B,)
        RK4 step; for ``"dop853"`` the spacing of the output grid.  An array
        gives each design its own step.
    forcing : None, number or callable ``F(t)``
        External force on ``m1`` (broadcasting against the design axis, e.g.
        :class:`~biqs.models.forcing.Harmonic` with an array of frequencies).
    y0 : array_like of shape (4,) or (4, B), optional
        Initial ``[y1, y2, y1', y2']`` before the impulses; rest by default.
    impulse, impulse_m2 : float or array
        Impulses on ``m1`` and ``m2`` at ``t = 0`` (Eq. 17).
    method : {"rk4", "dop853"}
        Fixed-step batched RK4, or the adaptive reference (per design).
    rtol, atol : float
        Tolerances of ``"dop853"``.
    check_step : bool
        Check ``dt`` against the design's natural period (RK4 only).

    Returns
    -------
    TimeResponse

    Raises
    ------
    ParameterError
        Bad arguments, or an RK4 step beyond the stability limit.
    GeometryLimitError
        The linkage left its valid range.
    """
    if method not in METHODS:
        raise ParameterError(f"method must be one of {', '.join(METHODS)}, got {method!r}")
    t_end_arr = np.asarray(t_end, dtype=float)
    dt_arr = np.asarray(dt, dtype=float)
    for name, arr in (("t_end", t_end_arr), ("dt", dt_arr)):
        if arr.ndim > 1 or arr.size == 0:
            raise ParameterError(f"{name} must be a number or a 1-D array, got shape {arr.shape}")
        for v in arr.reshape(-1):
            check_positive(name, float(v))
    if np.any(dt_arr > t_end_arr):
        raise ParameterError(f"dt = {dt!r} must not exceed t_end = {t_end!r}")
    check_positive("rtol", rtol)
    check_nonnegative("atol", atol)
    force = as_forcing(forcing)
    y = _initial_state(model, y0, impulse, impulse_m2)
    try:
        batch = np.broadcast_shapes(model.batch_shape, y.shape[1:], np.shape(force(0.0)),
                                    dt_arr.shape, t_end_arr.shape)
    except ValueError:
        raise ParameterError("the model, y0, impulses, forcing, dt and t_end have incompatible "
                             "batch shapes") from None
    if len(batch) > 1:
        raise ParameterError(f"only one batch axis is supported, got batch shape {batch}")
    if y.ndim == 1 and batch:
        y = y[:, None]
    y = np.ascontiguousarray(np.broadcast_to(y, (4,) + batch))
    steps = np.ceil(t_end_arr / dt_arr - 1e-9).astype(int)
    n_steps = int(np.max(steps))
    stored = (n_steps + 1) * max(int(np.prod(batch)), 1) * 8 * 14      # bytes of all histories
    if stored > MAX_HISTORY_BYTES:
        raise ParameterError(
            f"t_end / dt = {n_steps} steps x {max(int(np.prod(batch)), 1)} design(s) would store "
            f"{stored / 1e9:.3g} GB of time history, more than the limit of "
            f"{MAX_HISTORY_BYTES / 1e9:g} GB; use a larger dt, a shorter t_end or fewer designs")
    per_design = dt_arr.ndim == 1 or t_end_arr.ndim == 1

    if method == "rk4":
        if check_step:
            check_step_size(model, dt_arr)
        series, n_eval = _rk4(model, force, y, np.broadcast_to(dt_arr, batch).copy()
                              if dt_arr.ndim else dt_arr, n_steps)
        steps_taken = n_steps
    else:
        history = np.full((n_steps + 1, 4) + batch, np.nan)
        n_eval = steps_taken = 0
        for b in (range(batch[0]) if batch else [None]):
            sub = model.design(b) if b is not None and model.batch_shape else model
            dtb = float(dt_arr[b]) if dt_arr.ndim else float(dt_arr)
            nb = int(steps[b]) if steps.ndim else int(steps)
            t_out = dtb * np.arange(nb + 1)

            def f_b(t: float, b: int | None = b) -> np.ndarray:
                value = np.asarray(force(t), dtype=float)
                return np.broadcast_to(value, batch)[b] if b is not None else value

            y_b = y[:, b] if b is not None else y
            hist, ns, nf = _dop853(sub, f_b, y_b, t_out, rtol, atol)
            if b is None:
                history[: nb + 1] = hist
            else:
                history[: nb + 1, :, b] = hist
            steps_taken += ns
            n_eval += nf
        series = [history[:, i] for i in range(4)]
        tt = np.arange(n_steps + 1).reshape((-1,) + (1,) * len(batch)) * dt_arr
        with np.errstate(invalid="ignore"):
            q = model.force(series[0] - series[1], series[2] - series[3])
            series.extend(accelerations(model, q, force(tt), series[1]))

    index = np.arange(n_steps + 1).reshape((-1,) + (1,) * len(batch))
    t = index * dt_arr
    if per_design and np.any(steps < n_steps):
        past = index > steps                 # samples beyond each design's own end time
        for x in series:
            np.copyto(x, np.nan, where=past)
    t_grid = t if per_design else np.arange(n_steps + 1) * float(dt_arr)
    y1, y2, v1, v2, a1, a2 = series
    return TimeResponse(t=t_grid, y1=y1, y2=y2, v1=v1, v2=v2, a1=a1, a2=a2, method=method,
                        dt=dt_arr if dt_arr.ndim else float(dt_arr), n_steps=steps_taken,
                        n_evaluations=n_eval, model=model)
