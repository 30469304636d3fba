"""A compiled RK4 over designs that streams the impulse metrics (numba).

:func:`impulse_kernel` integrates the free response of ``B`` designs after an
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
that leaves it is marked (it gets
:data:`~biqs.design.metrics.STATUS_LINKAGE_LIMIT`) with ``u`` and ``u'`` at
both ends of that step, from which the caller builds the numpy path's message;
the others go on.  Designs run in parallel (``numba.prange``) on numba's
threads (``numba.set_num_threads`` or ``NUMBA_NUM_THREADS``); each thread
advances a block of :data:`LANES` designs together, stage by stage, in loops
without branches that the compiler turns into vector instructions.  Compiled
code is cached on disk (``cache=True``): only the first run compiles.
:func:`biqs.design.stream.stream_impulse` is the entry point from models.
"""

from __future__ import annotations

import math
import time

import numba
import numpy as np

from ..analysis.impulse import DECAY_FRACTION
from ..solvers.rk import RK4

__all__ = ["impulse_kernel", "compile_kernel", "LANES", "FORM_EXACT", "FORM_POLYNOMIAL",
           "COLUMNS", "N_COEFFICIENTS"]

#: Designs advanced together by one thread.
LANES = 32
#: Force codes of the kernel: the exact BIQS force, or a polynomial ``D(u) u' + G(u)``.
FORM_EXACT = 0
FORM_POLYNOMIAL = 1

#: The columns of the kernel's output, one row per design (see :func:`impulse_kernel`).
COLUMNS = ("max_abs_y1", "max_abs_y2", "max_abs_v1", "max_abs_v2", "max_abs_a1", "max_abs_a2",
           "u_top", "u_bottom", "decay_time", "v1_end", "v2_end",
           "left_range", "leave_step", "u0", "du0", "u1", "du1")
_Y1, _Y2, _V1, _V2, _A1, _A2, _UTOP, _UBOTTOM, _DECAY, _V1END, _V2END = range(11)
_STATUS, _STEP, _U0, _DU0, _U1, _DU1 = range(11, 17)
_NOUT = len(COLUMNS)
#: Columns of the force coefficients: exact ``(s0, 1/2n, l**2, cD, l cos(theta0), 2k/n, Cd)``,
#: or polynomial ``(d0..d3, e0..e4, scale)`` of ``scale (D(u) u' + G(u))``.
N_COEFFICIENTS = 10
_NCOEF = N_COEFFICIENTS

_JIT = dict(cache=True, error_model="numpy", nogil=True)
# the RK4 tableau as plain floats (compile-time constants of the kernel)
_RK_A2, _RK_A3 = RK4.a[1][0], RK4.a[3][2]            # a[2][1] = a[1][0], as RK4 requires
_RK_B0, _RK_B1, _RK_B2, _RK_B3 = RK4.b
assert RK4.a[2] == (0.0, _RK_A2) and RK4.a[3][:2] == (0.0, 0.0)


@numba.njit(inline="always", **_JIT)
def _observe(tr, j, k, t, x1, x2, v1, v2, a1, a2, drift):
    """Fold sample ``k`` of lane ``j`` (raw ``y1, y2, y1', y2', y1'', y2''``) into its extremes.

    ``t`` is the time the drift line ``drift * t`` is measured from (``k dt``
    after an impulse, ``k dt - t_c`` after a load of centroid ``t_c``).

    ``tr[:, j]`` holds ``max|y1 - v_d t|, max|y2 - v_d t|, max|v1|, max|v2|,
    max|a1|, max|a2|, max u, min u`` and the decay state: the running maximum
    ``M`` of ``|u|``, the index of the last sample above ``0.02 M``, ``|u|``
    there and at the sample after it, and whether that sample is still awaited.
    Written with selects, not branches, so that a loop over lanes vectorizes.
    """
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
    """The exact force of lane ``j``, in the order of :meth:`biqs.BIQS.force_kernel`.

    ``Q = K2 s x / r + (cD / r**2 + Cd) u'`` with the columns ``cf[:, j] = (s0,
    1/2n, l**2, cD, l cos(theta0), K2 = 2k/n, Cd)``, ``cD``, ``K2`` and ``Cd``
    pre-scaled (by ``-1 / m_eq`` in the relative coordinates).
    """
    d = u * cf[1, j]
    s = cf[0, j] - d
    w = cf[2, j] - s * s
    den = math.sqrt(w) * cf[4, j] + w
    return ((d * s) * (s + cf[0, j]) / den) * cf[5, j] + (cf[3, j] / w + cf[6, j]) * du


@numba.njit(inline="always", **_JIT)
def _exact_full(cf, j, u, du):
    """The exact force of lane ``j``, in the order of :meth:`biqs.BIQS.force` (unscaled)."""
    s = cf[0, j] - u * cf[1, j]
    r = math.sqrt(cf[2, j] - s * s)
    elastic = cf[5, j] * s * ((u * cf[1, j]) * (cf[0, j] + s) / (r + cf[4, j])) / r
    return (cf[3, j] / (cf[2, j] - s * s) + cf[6, j]) * du + elastic


@numba.njit(inline="always", **_JIT)
def _polynomial(cf, j, u, du):
    """``scale (D(u) u' + G(u))`` of lane ``j`` by Horner's rule (``biqs.models.biqs._horner``).

    ``cf[:, j] = (d0..d3, e0..e4, scale)``; unused high coefficients are 0,
    which leaves every finite value unchanged.
    """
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
def _full_stage(form, cf, mk, z, k, h, out):
    """The rate of Eq. (18) at ``k h + z`` on every lane (``z, k, out``: (4, lanes)).

    ``mk`` rows ``m1, m2, kb``; ``y1'' = (0 - Q) / m1``, ``y2'' = (Q - kb y2) / m2``
    as :func:`~biqs.models.equations.accelerations` without external force.
    """
    for j in range(z.shape[1]):
        y1, y2 = k[0, j] * h + z[0, j], k[1, j] * h + z[1, j]
        v1, v2 = k[2, j] * h + z[2, j], k[3, j] * h + z[3, j]
        u, du = y1 - y2, v1 - v2
        q = _exact_full(cf, j, u, du) if form == FORM_EXACT else _polynomial(cf, j, u, du)
        out[0, j], out[1, j] = v1, v2
        out[2, j], out[3, j] = (0.0 - q) / mk[0, j], (q - mk[2, j] * y2) / mk[1, j]


@numba.njit(**_JIT)
def _left(active, step, u0, du0, u1, du1, lo, hi, first, out):
    """Mark the active lanes whose new ``u1`` left ``lo < u < hi``; how many did."""
    count = 0
    for j in range(u1.size):
        if active[j] and not (u1[j] > lo[j] and u1[j] < hi[j]):
            active[j] = False
            count += 1
            row = out[first + j]
            row[_STATUS], row[_STEP] = 1.0, step
            row[_U0], row[_DU0], row[_U1], row[_DU1] = u0[j], du0[j], u1[j], du1[j]
    return count


@numba.njit(**_JIT)
def _lanes(coef, bounds, first, count):
    """The block's coefficients (columns per lane), bounds and active lanes.

    A lane past ``count`` repeats the block's first design (its numbers are
    computed and never used), so that every loop runs over all lanes.
    """
    cf = np.empty((_NCOEF, LANES))
    lo, hi = np.empty(LANES), np.empty(LANES)
    active = np.zeros(LANES, dtype=np.bool_)
    for j in range(LANES):
        i = first + (j if j < count else 0)
        for m in range(_NCOEF):
            cf[m, j] = coef[i, m]
        lo[j], hi[j] = bounds[i, 0], bounds[i, 1]
        active[j] = j < count
    return cf, lo, hi, active


@numba.njit(**_JIT)
def _block_relative(form, coef, state0, body, bounds, n_steps, dt, first, count, out):
    """RK4 of ``[u, u']`` for designs ``first .. first + count - 1`` (``kb = 0``).

    ``state0`` rows ``(u, u', y_c, y_c')`` at ``t = 0+``; ``body`` rows
    ``(m1, m2, kb, m2 / M, m1 / M)``; ``coef`` scaled by ``-1 / m_eq``.  Each
    stage runs over all :data:`LANES` lanes in a loop without branches (a
    design that left the range goes on computing unused numbers), so that the
    compiler vectorizes it; the rare exits are looked at in a loop of their own.
    """
    a2, a3 = _RK_A2 * dt, _RK_A3 * dt
    b0, b1, b2, b3 = _RK_B0 * dt, _RK_B1 * dt, _RK_B2 * dt, _RK_B3 * dt
    cf, lo, hi, active = _lanes(coef, bounds, first, count)
    u, du, q1 = np.empty(LANES), np.empty(LANES), np.empty(LANES)
    d2, d3, d4 = np.empty(LANES), np.empty(LANES), np.empty(LANES)
    q2, q3, q4 = np.empty(LANES), np.empty(LANES), np.empty(LANES)
    un, dn = np.empty(LANES), np.empty(LANES)
    w1, w2, yc0, vc = np.empty(LANES), np.empty(LANES), np.empty(LANES), np.empty(LANES)
    for j in range(LANES):
        i = first + (j if j < count else 0)
        u[j], du[j], yc0[j], vc[j] = state0[i, 0], state0[i, 1], state0[i, 2], state0[i, 3]
        w1[j], w2[j] = body[i, 3], body[i, 4]
    tr = np.empty((13, LANES))
    _start(tr)
    _stage(form, cf, u, du, u, du, 0.0, d2, q1)     # the rate at the initial state
    left = 0
    for step in range(n_steps + 1):
        t = step * dt
        for j in range(LANES):       # the sample: y_i = y_c +- (m_other / M) u (CentreOfMass.join)
            yc = yc0[j] + vc[j] * t
            _observe(tr, j, step, t, u[j] * w1[j] + yc, u[j] * (-w2[j]) + yc,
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
        left += _left(active, step, u, du, un, dn, lo, hi, first, out)
        if left == count:
            break
        u[:] = un
        du[:] = dn
        _stage(form, cf, u, du, u, du, 0.0, d2, q1)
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
    ``(m1, m2, kb, ., .)``; ``coef`` unscaled.  Lanes as in :func:`_block_relative`.
    """
    a2, a3 = _RK_A2 * dt, _RK_A3 * dt
    b0, b1, b2, b3 = _RK_B0 * dt, _RK_B1 * dt, _RK_B2 * dt, _RK_B3 * dt
    cf, lo, hi, active = _lanes(coef, bounds, first, count)
    z, zn = np.empty((4, LANES)), np.empty((4, LANES))
    k1, k2, k3, k4 = (np.empty((4, LANES)), np.empty((4, LANES)), np.empty((4, LANES)),
                      np.empty((4, LANES)))
    mk = np.empty((3, LANES))
    rel = np.empty((4, LANES))          # u, u' at both ends of the step
    for j in range(LANES):
        i = first + (j if j < count else 0)
        for m in range(4):
            z[m, j] = state0[i, m]
        for m in range(3):
            mk[m, j] = body[i, m]
    tr = np.empty((13, LANES))
    _start(tr)
    _full_stage(form, cf, mk, z, z, 0.0, k1)       # the rate at the initial state
    left = 0
    for step in range(n_steps + 1):
        for j in range(LANES):
            _observe(tr, j, step, step * dt, z[0, j], z[1, j], z[2, j], z[3, j], k1[2, j],
                     k1[3, j], 0.0)
        if step == n_steps:
            break
        _full_stage(form, cf, mk, z, k1, a2, k2)
        _full_stage(form, cf, mk, z, k2, a2, k3)
        _full_stage(form, cf, mk, z, k3, a3, k4)
        for m in range(4):
            for j in range(LANES):
                zn[m, j] = (((z[m, j] + k1[m, j] * b0) + k2[m, j] * b1) + k3[m, j] * b2) + \
                    k4[m, j] * b3
        for j in range(LANES):
            rel[0, j], rel[1, j] = z[0, j] - z[1, j], z[2, j] - z[3, j]
            rel[2, j], rel[3, j] = zn[0, j] - zn[1, j], zn[2, j] - zn[3, j]
        left += _left(active, step, rel[0], rel[1], rel[2], rel[3], lo, hi, first, out)
        if left == count:
            break
        z[:, :] = zn
        _full_stage(form, cf, mk, z, z, 0.0, k1)
    for j in range(count):
        if active[j]:
            i = first + j
            _finish(tr, j, out[i], n_steps, dt)
            out[i, _V1END], out[i, _V2END] = z[2, j], z[3, j]


@numba.njit(parallel=True, **_JIT)
def impulse_kernel(form, full, coef, state0, body, bounds, n_steps, dt, out):
    """The free response of ``B`` designs by RK4, streamed into ``out`` (compiled, parallel).

    Parameters
    ----------
    form : int
        :data:`FORM_EXACT` or :data:`FORM_POLYNOMIAL`.
    full : bool
        Integrate ``[y1, y2, y1', y2']`` (for ``kb > 0``), or ``[u, u']`` with
        the centre of mass moving freely (``kb = 0``).
    coef : ndarray, shape (B, N_COEFFICIENTS)
        Force coefficients (see :data:`N_COEFFICIENTS`); scaled by ``-1 / m_eq``
        when ``full`` is false.
    state0 : ndarray, shape (B, 4)
        ``(y1, y2, y1', y2')`` at ``t = 0+`` (full), or ``(u, u', y_c, y_c')``.
    body : ndarray, shape (B, 5)
        ``(m1, m2, kb, m2 / M, m1 / M)``.
    bounds : ndarray, shape (B, 2)
        ``(u_min, u_max)``.
    n_steps : int
    dt : float
    out : ndarray, shape (B, len(COLUMNS))
        Filled with NaN and a 0 status column by the caller; rows of the
        :data:`COLUMNS`.

    Blocks of :data:`LANES` designs run in parallel (``numba.prange``) on
    numba's threads.
    """
    size = state0.shape[0]
    blocks = (size + LANES - 1) // LANES
    for block in numba.prange(blocks):
        first = block * LANES
        count = min(LANES, size - first)
        if full:
            _block_full(form, coef, state0, body, bounds, n_steps, dt, first, count, out)
        else:
            _block_relative(form, coef, state0, body, bounds, n_steps, dt, first, count, out)


def compile_kernel() -> float:
    """Compile :func:`impulse_kernel` (or load it from numba's cache); the seconds it took.

    One compilation serves every form and both state forms (they are run-time
    arguments).
    """
    start = time.perf_counter()
    out = np.full((1, _NOUT), np.nan)
    impulse_kernel(FORM_EXACT, False, np.zeros((1, _NCOEF)), np.zeros((1, 4)), np.ones((1, 5)),
                   np.array([[-1.0, 1.0]]), 1, 0.1, out)
    return time.perf_counter() - start
