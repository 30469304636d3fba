"""A compiled RK4 over designs that streams the impulse metrics (numba).

:func:`stream_impulse` integrates the free response of ``B`` designs after an
impulse (Eq. 17) with the paper's classical RK4 (Section 3, Eq. 18) and keeps,
per design, only the running extremes that the metrics of Section 4.6 need —
no time history is stored.  It repeats, operation by operation, what the
batched numpy path does (:func:`biqs.solvers.rk.integrate_rk` on the model's
force, then :func:`biqs.analysis.impulse.impulse_metrics`), so the two agree
to rounding:

* ``kb = 0``: the relative and centre-of-mass split of
  :class:`~biqs.models.equations.CentreOfMass`, ``u'' = -Q(u, u') / m_eq``
  integrated, ``y_c = y_c(0) + y_c'(0) t`` exact (no external force);
* ``kb > 0``: the full state ``[y1, y2, y1', y2']`` of Eqs. (13)-(14).

The internal force ``Q = D(u) u' + G(u)`` is either the exact BIQS force
(Eqs. 13-14 and 23, the cancellation-free form of
:meth:`biqs.BIQS.elastic_force`) or a polynomial (the Taylor forms of
Eqs. 19-20 and 24, and the SMD of Eqs. 25-26, whose ``D = Cd`` and ``G = k u``
are polynomials of degree 0 and 1).

The decay time (the last time ``|u|`` exceeds 2 % of its maximum, linearly
interpolated with the next sample) is streamed exactly: the kernel keeps the
running maximum ``M`` of ``|u|`` and the index of the last sample above
``0.02 M``.  Whenever ``M`` grows, that index becomes the current sample (a
new maximum lies above its own threshold); after the true maximum every
comparison uses the final threshold, so the index is the one the whole
history would give.  The sample after it is kept for the interpolation.

After every step ``u`` is checked against the linkage's open range
``u_min < u < u_max`` (as :func:`~biqs.solvers.rk.explicit_rk` does); a design
that leaves it stops there with :data:`~biqs.design.metrics.STATUS_LINKAGE_LIMIT`
and the states at both ends of that step, the others go on.  Designs run in
parallel (``numba.prange``) on numba's threads (``numba.set_num_threads`` or
``NUMBA_NUM_THREADS``); each thread advances a block of :data:`LANES`
designs together, whose independent operations fill the processor's
pipelines.  Compiled code is cached on disk (``cache=True``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from ..analysis.impulse import DECAY_FRACTION
from ..errors import ParameterError
from ..models.base import Isolator
from ..models.biqs import BIQS
from ..models.smd import SMD
from ..models.equations import CentreOfMass
from ..solvers.rk import RK4

__all__ = ["StreamedImpulse", "stream_impulse", "compile_kernel", "LANES", "FORM_EXACT",
           "FORM_POLYNOMIAL"]

#: Designs advanced together by one thread.
LANES = 32
#: Force codes of the kernel: the exact BIQS force, or a polynomial ``D(u) u' + G(u)``.
FORM_EXACT = 0
FORM_POLYNOMIAL = 1

# columns of the kernel's per-design output
_Y1, _Y2, _V1, _V2, _A1, _A2, _UTOP, _UBOTTOM, _DECAY, _V1END, _V2END = range(11)
_STATUS, _STEP, _U0, _DU0, _U1, _DU1 = range(11, 17)
_NOUT = 17
# columns of the force coefficients: exact (s0, 1/2n, l**2, cD, l cos(theta0), 2k/n, Cd), or
# polynomial (D: d0..d3, G: e0..e4, scale)
_NCOEF = 10

_JIT = dict(cache=True, error_model="numpy", nogil=True)
# the RK4 tableau as plain floats (compile-time constants of the kernel)
_RK_A2, _RK_A3 = RK4.a[1][0], RK4.a[3][2]            # a[2][1] = a[1][0], as RK4 requires
_RK_B0, _RK_B1, _RK_B2, _RK_B3 = RK4.b
assert RK4.a[2] == (0.0, _RK_A2) and RK4.a[3][:2] == (0.0, 0.0)


@numba.njit(inline="always", **_JIT)
def _force(form, c, u, du):
    """The internal force ``Q(u, u')`` (scaled by ``c``), in the numpy path's operation order."""
    if form == FORM_EXACT:
        # BIQS.force_kernel: K2 s x / r + (cD / r**2 + Cd) u', every constant pre-scaled
        d = u * c[1]
        s = c[0] - d
        w = c[2] - s * s
        den = math.sqrt(w) * c[4] + w
        return ((d * s) * (s + c[0]) / den) * c[5] + (c[3] / w + c[6]) * du
    # Horner's rule as biqs.models.biqs._horner, then scale * (D u' + G)
    damping = ((c[3] * u + c[2]) * u + c[1]) * u + c[0]
    elastic = (((c[8] * u + c[7]) * u + c[6]) * u + c[5]) * u + c[4]
    return c[9] * (damping * du + elastic)


@numba.njit(inline="always", **_JIT)
def _exact_force_full(c, u, du):
    """``BIQS.force``: ``D(u) u' + G(u)`` of the exact form, as the full-state path evaluates it."""
    s = c[0] - u * c[1]
    r = math.sqrt(c[2] - s * s)
    elastic = c[5] * s * ((u * c[1]) * (c[0] + s) / (r + c[4])) / r
    return (c[3] / (c[2] - s * s) + c[6]) * du + elastic


@numba.njit(inline="always", **_JIT)
def _full_rates(form, c, body, y1, y2, v1, v2):
    """``(y1'', y2'')`` of Eqs. (13)-(14) without external force (``body = m1, m2, kb``)."""
    u = y1 - y2
    du = v1 - v2
    q = _exact_force_full(c, u, du) if form == FORM_EXACT else _force(form, c, u, du)
    return (0.0 - q) / body[0], (q - body[2] * y2) / body[1]


@numba.njit(inline="always", **_JIT)
def _observe(tr, j, k, dt, x1, x2, v1, v2, a1, a2, drift):
    """Fold sample ``k`` of lane ``j`` (raw ``y1, y2, y1', y2', y1'', y2''``) into its extremes.

    ``tr[:, j]`` holds ``max|y1 - v_d t|, max|y2 - v_d t|, max|v1|, max|v2|,
    max|a1|, max|a2|, max u, min u`` and the decay state: the running maximum
    ``M`` of ``|u|``, the index of the last sample above ``0.02 M``, ``|u|``
    there and at the sample after it, and whether that sample is still awaited.
    Written with selects, not branches, so that a loop over lanes vectorizes.
    """
    t = k * dt
    e = abs(x1 - t * drift)
    tr[0, j] = e if e > tr[0, j] else tr[0, j]
    e = abs(x2 - t * drift)
    tr[1, j] = e if e > tr[1, j] else tr[1, j]
    e = abs(v1)
    tr[2, j] = e if e > tr[2, j] else tr[2, j]
    e = abs(v2)
    tr[3, j] = e if e > tr[3, j] else tr[3, j]
    e = abs(a1)
    tr[4, j] = e if e > tr[4, j] else tr[4, j]
    e = abs(a2)
    tr[5, j] = e if e > tr[5, j] else tr[5, j]
    u = x1 - x2
    tr[6, j] = u if u > tr[6, j] else tr[6, j]
    tr[7, j] = u if u < tr[7, j] else tr[7, j]
    a = abs(u)
    peak = a if a > tr[8, j] else tr[8, j]
    tr[8, j] = peak
    above = a > DECAY_FRACTION * peak
    tr[9, j] = k if above else tr[9, j]
    tr[10, j] = a if above else tr[10, j]
    tr[11, j] = a if above or tr[12, j] > 0.0 else tr[11, j]
    tr[12, j] = 1.0 if above else 0.0


@numba.njit(**_JIT)
def _finish(tr, j, out, n_steps, dt):
    """Metrics of lane ``j`` from its running extremes (``out`` one row of the result)."""
    for i in range(6):
        out[i] = tr[i, j]
    out[_UTOP] = tr[6, j]
    out[_UBOTTOM] = tr[7, j]
    peak = tr[8, j]
    threshold = DECAY_FRACTION * peak
    last = int(tr[9, j])
    nxt = min(last + 1, n_steps)
    s0, s1 = tr[10, j], tr[11, j]
    w = 0.0
    if nxt > last and math.isfinite(s1) and s0 != s1:
        w = min(max((s0 - threshold) / (s0 - s1), 0.0), 1.0)
    t0, t1 = last * dt, nxt * dt
    out[_DECAY] = t0 + w * (t1 - t0) if peak > 0.0 else 0.0


@numba.njit(**_JIT)
def _start(tr):
    """Empty extremes for every lane of ``tr`` (13, lanes)."""
    tr[:, :] = 0.0
    tr[6, :] = -np.inf
    tr[7, :] = np.inf


@numba.njit(inline="always", **_JIT)
def _exact(cf, j, u, du):
    """The exact force of lane ``j`` (coefficient rows of ``cf``), as :func:`_force` computes it."""
    d = u * cf[1, j]
    s = cf[0, j] - d
    w = cf[2, j] - s * s
    den = math.sqrt(w) * cf[4, j] + w
    return ((d * s) * (s + cf[0, j]) / den) * cf[5, j] + (cf[3, j] / w + cf[6, j]) * du


@numba.njit(inline="always", **_JIT)
def _polynomial(cf, j, u, du):
    """The polynomial force of lane ``j``, as :func:`_force` computes it."""
    damping = ((cf[3, j] * u + cf[2, j]) * u + cf[1, j]) * u + cf[0, j]
    elastic = (((cf[8, j] * u + cf[7, j]) * u + cf[6, j]) * u + cf[5, j]) * u + cf[4, j]
    return cf[9, j] * (damping * du + elastic)


@numba.njit(**_JIT)
def _stage(form, cf, u, du, ku, kd, h, out_d, out_q):
    """One RK4 stage of ``[u, u']`` on every lane: ``u' = kd h + du``, rate ``Q(ku h + u, u')``.

    A loop without branches over arrays of runtime length, which the compiler
    turns into vector instructions (the form is chosen outside the loop).
    """
    if form == FORM_EXACT:
        for j in range(u.size):
            d = kd[j] * h + du[j]
            out_d[j] = d
            out_q[j] = _exact(cf, j, ku[j] * h + u[j], d)
    else:
        for j in range(u.size):
            d = kd[j] * h + du[j]
            out_d[j] = d
            out_q[j] = _polynomial(cf, j, ku[j] * h + u[j], d)


@numba.njit(**_JIT)
def _rates(form, cf, u, du, out_q):
    """The rate ``-Q(u, u') / m_eq`` of every lane at its state."""
    if form == FORM_EXACT:
        for j in range(u.size):
            out_q[j] = _exact(cf, j, u[j], du[j])
    else:
        for j in range(u.size):
            out_q[j] = _polynomial(cf, j, u[j], du[j])


@numba.njit(**_JIT)
def _block_relative(form, coef, state0, body, bounds, n_steps, dt, first, count, out):
    """RK4 of ``[u, u']`` for designs ``first .. first + count - 1`` (``kb = 0``).

    ``state0`` rows ``(u, u', y_c, y_c')`` at ``t = 0+``; ``body`` rows
    ``(m1, m2, kb, m2 / M, m1 / M)``; ``coef`` scaled by ``-1 / m_eq``.  Each
    stage runs over all :data:`LANES` lanes in a loop without branches (a lane
    past ``count`` repeats the block's first design, and a design that left
    the range goes on computing unused numbers), so that the compiler
    vectorizes it; the rare exits are looked at in a loop of their own.
    """
    a2, a3 = _RK_A2 * dt, _RK_A3 * dt
    b0, b1, b2, b3 = _RK_B0 * dt, _RK_B1 * dt, _RK_B2 * dt, _RK_B3 * dt
    cf = np.empty((_NCOEF, LANES))
    u, du, q1 = np.empty(LANES), np.empty(LANES), np.empty(LANES)
    d2, d3, d4 = np.empty(LANES), np.empty(LANES), np.empty(LANES)
    q2, q3, q4 = np.empty(LANES), np.empty(LANES), np.empty(LANES)
    un, dn = np.empty(LANES), np.empty(LANES)
    w1, w2, yc0, vc = np.empty(LANES), np.empty(LANES), np.empty(LANES), np.empty(LANES)
    lo, hi = np.empty(LANES), np.empty(LANES)
    tr = np.empty((13, LANES))
    _start(tr)
    active = np.zeros(LANES, dtype=np.bool_)
    for j in range(LANES):
        i = first + (j if j < count else 0)
        for m in range(_NCOEF):
            cf[m, j] = coef[i, m]
        u[j], du[j] = state0[i, 0], state0[i, 1]
        w1[j], w2[j], yc0[j], vc[j] = body[i, 3], body[i, 4], state0[i, 2], state0[i, 3]
        lo[j], hi[j] = bounds[i, 0], bounds[i, 1]
        active[j] = j < count
    _rates(form, cf, u, du, q1)
    left = 0
    for step in range(n_steps + 1):
        t = step * dt
        for j in range(LANES):
            yc = yc0[j] + vc[j] * t
            _observe(tr, j, step, dt, u[j] * w1[j] + yc, u[j] * (-w2[j]) + yc,
                     du[j] * w1[j] + vc[j], du[j] * (-w2[j]) + vc[j], q1[j] * w1[j] + 0.0,
                     q1[j] * (-w2[j]) + 0.0, vc[j])
        if step == n_steps:
            break
        _stage(form, cf, u, du, du, q1, a2, d2, q2)
        _stage(form, cf, u, du, d2, q2, a2, d3, q3)
        _stage(form, cf, u, du, d3, q3, a3, d4, q4)
        for j in range(LANES):       # the weighted sum, in explicit_rk's order
            un[j] = (((u[j] + du[j] * b0) + d2[j] * b1) + d3[j] * b2) + d4[j] * b3
            dn[j] = (((du[j] + q1[j] * b0) + q2[j] * b1) + q3[j] * b2) + q4[j] * b3
        for j in range(LANES):
            if active[j] and not (un[j] > lo[j] and un[j] < hi[j]):
                active[j] = False
                left += 1
                row = out[first + j]
                row[_STATUS], row[_STEP] = 1.0, step
                row[_U0], row[_DU0], row[_U1], row[_DU1] = u[j], du[j], un[j], dn[j]
        if left == count:
            break
        u[:] = un
        du[:] = dn
        _rates(form, cf, u, du, q1)
    for j in range(count):
        if active[j]:
            i = first + j
            _finish(tr, j, out[i], n_steps, dt)
            out[i, _V1END] = du[j] * w1[j] + vc[j]
            out[i, _V2END] = du[j] * (-w2[j]) + vc[j]


@numba.njit(**_JIT)
def _block_full(form, coef, state0, body, bounds, n_steps, dt, first, count, out):
    """RK4 of ``[y1, y2, y1', y2']`` (Eq. 18) for designs ``first .. first + count - 1``.

    ``state0`` rows ``(y1, y2, y1', y2')`` at ``t = 0+``; ``body`` rows
    ``(m1, m2, kb, ., .)``; ``coef`` unscaled.
    """
    a2, a3 = _RK_A2 * dt, _RK_A3 * dt
    b = np.array([_RK_B0 * dt, _RK_B1 * dt, _RK_B2 * dt, _RK_B3 * dt])
    z = np.empty((LANES, 4))
    zn = np.empty((LANES, 4))
    zj = np.empty((LANES, 4))
    k = np.empty((LANES, 4))
    tr = np.empty((13, LANES))
    _start(tr)
    active = np.zeros(LANES, dtype=np.bool_)
    for j in range(count):
        i = first + j
        for m in range(4):
            z[j, m] = state0[i, m]
        active[j] = True
    rate = np.empty((LANES, 2))        # (y1'', y2'') at the current state
    for j in range(count):
        i = first + j
        rate[j, 0], rate[j, 1] = _full_rates(form, coef[i], body[i], z[j, 0], z[j, 1], z[j, 2],
                                             z[j, 3])
    for step in range(n_steps + 1):
        running = False
        for j in range(count):
            if active[j]:
                running = True
                _observe(tr, j, step, dt, z[j, 0], z[j, 1], z[j, 2], z[j, 3], rate[j, 0],
                         rate[j, 1], 0.0)
        if step == n_steps or not running:
            break
        for j in range(count):       # stage 1: the rate at the state
            if active[j]:
                k[j, 0], k[j, 1], k[j, 2], k[j, 3] = z[j, 2], z[j, 3], rate[j, 0], rate[j, 1]
                for m in range(4):
                    zn[j, m] = z[j, m] + k[j, m] * b[0]
        for stage in range(1, 4):
            h = a3 if stage == 3 else a2
            for j in range(count):
                if active[j]:
                    i = first + j
                    for m in range(4):
                        zj[j, m] = k[j, m] * h + z[j, m]
                    r1, r2 = _full_rates(form, coef[i], body[i], zj[j, 0], zj[j, 1], zj[j, 2],
                                         zj[j, 3])
                    k[j, 0], k[j, 1], k[j, 2], k[j, 3] = zj[j, 2], zj[j, 3], r1, r2
                    for m in range(4):
                        zn[j, m] = zn[j, m] + k[j, m] * b[stage]
        for j in range(count):
            if not active[j]:
                continue
            i = first + j
            un = zn[j, 0] - zn[j, 1]
            if not (un > bounds[i, 0] and un < bounds[i, 1]):
                active[j] = False
                row = out[i]
                row[_STATUS], row[_STEP] = 1.0, step
                row[_U0], row[_DU0] = z[j, 0] - z[j, 1], z[j, 2] - z[j, 3]
                row[_U1], row[_DU1] = un, zn[j, 2] - zn[j, 3]
                continue
            for m in range(4):
                z[j, m] = zn[j, m]
            rate[j, 0], rate[j, 1] = _full_rates(form, coef[i], body[i], z[j, 0], z[j, 1],
                                                 z[j, 2], z[j, 3])
    for j in range(count):
        if active[j]:
            i = first + j
            _finish(tr, j, out[i], n_steps, dt)
            out[i, _V1END], out[i, _V2END] = z[j, 2], z[j, 3]


@numba.njit(parallel=True, **_JIT)
def _kernel(form, full, coef, state0, body, bounds, n_steps, dt, out):
    """Every block of :data:`LANES` designs, in parallel over numba's threads."""
    size = state0.shape[0]
    blocks = (size + LANES - 1) // LANES
    for block in numba.prange(blocks):
        first = block * LANES
        count = min(LANES, size - first)
        if full:
            _block_full(form, coef, state0, body, bounds, n_steps, dt, first, count, out)
        else:
            _block_relative(form, coef, state0, body, bounds, n_steps, dt, first, count, out)


@dataclass(frozen=True)
class StreamedImpulse:
    """What the kernel keeps of ``B`` free responses (every array has shape ``(B,)``).

    Attributes
    ----------
    max_abs_y1, max_abs_y2 : ndarray
        ``max |y_i - v t|`` with ``v = y_c'(0)`` the centre-of-mass velocity
        (``kb = 0``) or ``v = 0`` (``kb > 0``), m.
    max_abs_v1, max_abs_v2, max_abs_a1, max_abs_a2 : ndarray
        ``max |y_i'|`` (m/s) and ``max |y_i''|`` (m/s**2).
    u_top, u_bottom : ndarray
        ``max u`` and ``min u`` of ``u = y1 - y2``, m.
    decay_time : ndarray
        Last time ``|u| > 0.02 max |u|``, interpolated (0 at rest), s.
    v1_end, v2_end : ndarray
        ``y1'`` and ``y2'`` at the last step, m/s.
    left_range : ndarray of bool
        The design left ``u_min < u < u_max``; its other entries are then NaN
        except the four below.
    leave_step : ndarray of int
        The step ``k`` (from ``t = k dt`` to ``(k + 1) dt``) at whose end it
        left (-1 if it did not).
    u0, du0, u1, du1 : ndarray
        ``u`` and ``u'`` at both ends of that step (NaN if it did not leave).
    """

    max_abs_y1: np.ndarray
    max_abs_y2: np.ndarray
    max_abs_v1: np.ndarray
    max_abs_v2: np.ndarray
    max_abs_a1: np.ndarray
    max_abs_a2: np.ndarray
    u_top: np.ndarray
    u_bottom: np.ndarray
    decay_time: np.ndarray
    v1_end: np.ndarray
    v2_end: np.ndarray
    left_range: np.ndarray
    leave_step: np.ndarray
    u0: np.ndarray
    du0: np.ndarray
    u1: np.ndarray
    du1: np.ndarray


def _per_design(value, size: int) -> np.ndarray:
    return np.ascontiguousarray(np.broadcast_to(np.asarray(value, dtype=float), (size,)))


def _force_coefficients(model: Isolator, size: int, scale: np.ndarray) -> tuple[int, np.ndarray]:
    """The kernel's force code and coefficients ``(B, 10)``, ``Q`` multiplied by ``scale``.

    The constants are the model's own arrays, so the kernel multiplies the
    very numbers the numpy path does.
    """
    coef = np.zeros((size, _NCOEF))
    if isinstance(model, BIQS) and model.form == "exact":
        s0, h, l2, cD, _, _, _, lc, K2 = model._exact_constants()   # the numpy path's constants
        for col, value in enumerate((s0, h, l2, scale * cD, lc, scale * K2, scale * model.Cd)):
            coef[:, col] = _per_design(value, size)
        return FORM_EXACT, coef
    if isinstance(model, BIQS):        # Taylor forms, Eqs. (19)-(20) and (24)
        damping = model.gammas if model.form == "taylor" else model.gammas[:1]
        elastic = (0.0,) + tuple(model.alphas)
    elif isinstance(model, SMD):        # D = Cd, G = k u (Eqs. 25-26)
        damping, elastic = (model.Cd,), (0.0, model.k)
    else:
        raise ParameterError(f"the compiled kernel integrates the BIQS and the SMD, not "
                             f"{type(model).__name__}; use backend='numpy'", field="model",
                             value=type(model).__name__, limit=("BIQS", "SMD"))
    for col, value in enumerate(damping):
        coef[:, col] = _per_design(value, size)
    for col, value in enumerate(elastic):
        coef[:, 4 + col] = _per_design(value, size)
    coef[:, 9] = _per_design(scale, size)
    return FORM_POLYNOMIAL, coef


def compile_kernel() -> float:
    """Compile (or load from the cache) the kernel for both state forms; the seconds it took."""
    import time

    start = time.perf_counter()
    for full in (False, True):
        out = np.full((1, _NOUT), np.nan)
        _kernel(FORM_EXACT, full, np.zeros((1, _NCOEF)), np.zeros((1, 4)), np.ones((1, 5)),
                np.array([[-1.0, 1.0]]), 1, 0.1, out)
    return time.perf_counter() - start


def stream_impulse(model: Isolator, y0: np.ndarray, n_steps: int, dt: float) -> StreamedImpulse:
    """The free response (no external force) of ``B`` designs by compiled RK4, streamed.

    Parameters
    ----------
    model : BIQS or SMD
        A batch of ``B`` designs (any BIQS form, or the SMD).
    y0 : ndarray, shape (4, B) or (4,)
        ``[y1, y2, y1', y2']`` at ``t = 0+`` (after the impulses, Eq. 17).
    n_steps : int
        Fixed RK4 steps; samples at ``t = k dt``, ``k = 0 .. n_steps``.
    dt : float
        Step, s.

    Returns
    -------
    StreamedImpulse
    """
    size = model.batch_size
    y0 = np.ascontiguousarray(np.broadcast_to(np.asarray(y0, dtype=float).reshape(4, -1),
                                              (4, size)))
    m1, m2, kb = (_per_design(x, size) for x in (model.m1, model.m2, model.kb))
    lo, hi = _per_design(model.u_min, size), _per_design(model.u_max, size)
    out = np.full((size, _NOUT), np.nan)
    out[:, _STATUS] = 0.0
    full = kb > 0
    split = CentreOfMass(m1, m2)
    w1, w2 = split.weights
    body = np.stack([m1, m2, kb, w1, w2], axis=1)
    bounds = np.stack([lo, hi], axis=1)
    for use_full in (False, True):
        pick = np.flatnonzero(full == use_full)
        if pick.size == 0:
            continue
        if use_full:
            form, coef = _force_coefficients(model, size, np.ones(size))
            state0 = y0.T
        else:
            form, coef = _force_coefficients(model, size, -1.0 / split.reduced_mass)
            state0 = np.stack(split.split(y0), axis=1)
        part = np.full((pick.size, _NOUT), np.nan)
        part[:, _STATUS] = 0.0
        _kernel(form, use_full, np.ascontiguousarray(coef[pick]),
                np.ascontiguousarray(state0[pick]), np.ascontiguousarray(body[pick]),
                np.ascontiguousarray(bounds[pick]), int(n_steps), float(dt), part)
        out[pick] = part
    left = out[:, _STATUS] > 0
    return StreamedImpulse(
        max_abs_y1=out[:, _Y1], max_abs_y2=out[:, _Y2], max_abs_v1=out[:, _V1],
        max_abs_v2=out[:, _V2], max_abs_a1=out[:, _A1], max_abs_a2=out[:, _A2],
        u_top=out[:, _UTOP], u_bottom=out[:, _UBOTTOM], decay_time=out[:, _DECAY],
        v1_end=out[:, _V1END], v2_end=out[:, _V2END], left_range=left,
        leave_step=np.where(left, out[:, _STEP], -1).astype(np.int64),
        u0=out[:, _U0], du0=out[:, _DU0], u1=out[:, _U1], du1=out[:, _DU1])
