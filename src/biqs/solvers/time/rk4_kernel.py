"""The one compiled RK4 over designs (numba): every time-domain metric of a batch, streamed.

:func:`rk4_kernel` builds, for a model's force law, the kernel that integrates
``B`` designs with the paper's classical RK4 (Section 3, Eq. 18) and keeps,
per design, only the running extremes that the metrics of Section 4.6 need —
no time history is stored.  It repeats, operation by operation, what the
batched numpy path does (:func:`biqs.solvers.time.rk.integrate_rk` on the
model's force, then :func:`biqs.analysis.time.impulse.history_metrics`), so the
two agree to rounding.  Its variants are run-time arguments of the one source:

* **the state.**  ``kb = 0``: the relative and centre-of-mass split of
  :class:`~biqs.models.equations.CentreOfMass`, ``z = [u, u', y_c, y_c']`` with
  ``u'' = F_u / m1' - Q(u, u') / (m_eq + b)`` and ``y_c'' = F_c / M`` (``b`` the
  inerter, ``m1' = m1`` without one); ``kb > 0``: the full state
  ``z = [y1, y2, y1', y2']`` of Eqs. (13)-(14), the inerter's share applied to the
  accelerations (:func:`~biqs.models.equations.inerter_correction`) in the blocks that
  have one.  The two differ only in
  their rates (``rates``) and in how a sample is read off the state; the
  step, its weighted sum and the range check are the same code;
* **the load.**  The external force of every stage comes from
  :mod:`biqs.solvers.time.lane_loads` (a pulse or a sampled history on ``m1``
  or ``m2``).  The free response after an ideal impulse (Eq. 17) is the
  variant without load: zero force, the impulse in the initial velocity, and
  the centre of mass moving freely, ``y_c = y_c(0) + y_c'(0) t`` exactly, as
  the numpy path has it (``z`` then integrates ``[u, u']`` alone);
* **the SRS.**  With filters, the acceleration ``a1`` or ``a2`` of every sample
  feeds the shock response spectrum's oscillators as it is computed
  (:mod:`biqs.solvers.time.srs_kernel`); with none, nothing is fed.

The internal force is the model's :class:`~biqs.models.base.ForceLaw`,
``Q = force(p, u, u')`` with ``p`` one design's row of
:attr:`~biqs.models.base.Isolator.packed_constants`: every isolator runs here,
each law compiled once (:func:`biqs._jit.for_law`).  The extremes, the
streamed decay time and the range check are :mod:`biqs.solvers.time.lanes`'.

After every step ``u`` is checked against the linkage's open range
``u_min < u < u_max`` (as :func:`~biqs.solvers.time.rk.explicit_rk` does); a
design that leaves it is marked with ``u`` and ``u'`` at both ends of that step,
from which the caller builds the numpy path's message; the others go on.
Designs run in parallel (``numba.prange``) on numba's threads; each thread
advances a block of :data:`~biqs.solvers.time.lanes.LANES` designs together,
stage by stage, in loops without branches that the compiler turns into
vector instructions.  :func:`biqs.solvers.time.streamed.stream_response` is
the entry point from models.
"""

from __future__ import annotations

import warnings

import numpy as np

from ... import _jit
from .lanes import (BODY_COLUMNS, COLUMNS, DUEND, GAIN1, GAIN2, INVERSE_MEQ, KB, LANES, M1, M2,
    TRACKED, UEND, V1END, V2END, W1, W2, Y2END, finish, gather, inertia, lane_constants,
    left_range, observe, start)
from .lane_loads import (CENTROID, LOAD_COLUMNS, STAGE_END, STAGE_MID, STAGE_START,
    drift_velocity, external)
from .rk import RK4
from .srs_kernel import srs_sample, srs_tail

__all__ = ["rk4_kernel", "run_kernel", "warm", "COMPILE_SECONDS", "NO_SRS"]

#: Seconds the kernel takes to compile on a 2-core machine for one law and one constants
#: count, what a call compiles (numba's typing of the inlined force and loads is most of
#: it); the warm-up compiles each count of the law's :attr:`~biqs.models.base.ForceLaw.sizes`.
COMPILE_SECONDS = 20.0
#: The ``srs`` argument without filters: ``(of, b, a, factor, zeros)``.
NO_SRS = (0, np.zeros((0, 3)), np.zeros((0, 3)), 1, 0)

# the RK4 tableau as plain floats (compile-time constants of the kernel)
_RK_A2, _RK_A3 = RK4.a[1][0], RK4.a[3][2]            # a[2][1] = a[1][0], as RK4 requires
_RK_C1 = RK4.c[1]
_RK_B0, _RK_B1, _RK_B2, _RK_B3 = RK4.b
assert RK4.a[2] == (0.0, _RK_A2) and RK4.a[3][:2] == (0.0, 0.0) and RK4.c[2] == _RK_C1
_NBODY, _NLOAD, _NOUT = len(BODY_COLUMNS), len(LOAD_COLUMNS), len(COLUMNS)


@_jit.for_law("biqs.solvers.time.lanes", "biqs.solvers.time.lane_loads",
              "biqs.solvers.time.srs_kernel", "biqs.solvers.time.observation",
              "biqs.solvers.time.rk")
def rk4_kernel(force, derivatives, stamp):
    """The compiled RK4 over designs for one force law (see the module docstring).

    The returned kernel is ``kernel(constants, size, body, state0, bounds, full, free,
    code, load, ts, fs, n_load, first_sample, n_steps, dt, srs, out, srs_out)``:

    constants : ndarray, shape (B, P)
        The law's constants of each design (``packed_constants``).
    size : tuple of P floats
        Any tuple of ``P`` items: the kernel is compiled for each ``P``
        (:func:`~biqs.solvers.time.lanes.lane_constants`).
    body : ndarray, shape (B, len(BODY_COLUMNS))
        The masses (:data:`~biqs.solvers.time.lanes.BODY_COLUMNS`).
    state0 : ndarray, shape (B, 4)
        ``(y1, y2, y1', y2')`` at ``t = 0+`` (``full``), or ``(u, u', y_c, y_c')``.
    bounds : ndarray, shape (B, 2)
        ``(u_min, u_max)``.
    full : bool
        The full state (every design has ``kb > 0``), or the relative one (``kb = 0``).
    free : bool
        No load: ``n_load`` is 0 and the centre of mass moves freely.
    code, load, ts, fs, n_load
        The load (:mod:`~biqs.solvers.time.lane_loads`): its code, its columns
        per design (B, len(LOAD_COLUMNS)), a history's samples, and the steps
        until it has ended for every design.
    first_sample : int
        The first sample of the metrics' window (the load's onset).
    n_steps : int
        RK4 steps from ``t = 0+``.
    dt : float
        The step (s).
    srs : tuple
        ``(of, b, a, factor, zeros)``: the SRS of ``a1`` (0) or ``a2`` (1) by the
        filters ``b, a`` (F, 3) of :func:`~biqs.solvers.time.srs_kernel.filter_constants`
        (F = 0: none, :data:`NO_SRS`).
    out : ndarray, shape (B, len(COLUMNS))
        Filled with NaN and a 0 status column by the caller; rows of the
        :data:`~biqs.solvers.time.lanes.COLUMNS`.
    srs_out : ndarray, shape (B, F)
        The SRS of each design that stayed in range (NaN-filled by the caller).
    """
    @_jit.jitable(inline=True)
    def rates(full, centre, inerter, pt, size, body, z, k, h, ext, out):
        """The rate of Eq. (18) at ``k h + z`` on every lane, the load's ``ext`` added.

        Relative: ``[u', F_u / m1' - Q / (m_eq + b), y_c', F_c / M]``
        (:meth:`~biqs.models.equations.CentreOfMass.relative_acceleration`; the last
        two only if ``centre``; ``Q / (m_eq + b)`` as ``Q (1 / (m_eq + b))``: a division
        is the costliest operation of a stage);
        full: ``[y1', y2', (F1 - Q) / m1, (Q - kb y2) / m2 + F2 / m2]``
        (:func:`~biqs.models.equations.accelerations`), and with ``inerter`` its share
        ``a1 - (b / m1') (a1 - a2)``, ``a2 + (b / m2') (a1 - a2)``.
        """
        # Each row is a 1-D view taken before the loops, and each loop writes two rows: so
        # few pointers that LLVM's alias checks let it vectorize the loops.
        k0, k1, k2, k3, z0, z1, z2, z3 = k[0], k[1], k[2], k[3], z[0], z[1], z[2], z[3]
        out0, out1, out2, out3, ext0, ext1 = out[0], out[1], out[2], out[3], ext[0], ext[1]
        if full:
            m1, m2, kb = body[M1], body[M2], body[KB]
            for j in range(LANES):
                y1, y2 = k0[j] * h + z0[j], k1[j] * h + z1[j]
                p = lane_constants(pt, j, size)
                q = force(p, y1 - y2, (k2[j] * h + z2[j]) - (k3[j] * h + z3[j]))
                out2[j] = (ext0[j] - q) / m1[j]
                out3[j] = (q - kb[j] * y2) / m2[j] + ext1[j]
            if inerter:
                gain1, gain2 = body[GAIN1], body[GAIN2]
                for j in range(LANES):
                    d = out2[j] - out3[j]
                    out2[j] = out2[j] - gain1[j] * d
                    out3[j] = out3[j] + gain2[j] * d
            for j in range(LANES):
                out0[j], out1[j] = k2[j] * h + z2[j], k3[j] * h + z3[j]
        else:
            inverse_meq = body[INVERSE_MEQ]
            for j in range(LANES):
                u, du = k0[j] * h + z0[j], k1[j] * h + z1[j]
                out0[j] = du
                out1[j] = ext0[j] - force(lane_constants(pt, j, size), u, du) * inverse_meq[j]
            if centre:
                for j in range(LANES):
                    out2[j], out3[j] = k3[j] * h + z3[j], ext1[j]

    @_jit.jitable(nrt=False)
    def block(full, free, code, ts, fs, n_load, first_sample, n_steps, dt, srs, first, count,
              pt, size, body, lp, edges, state, vectors, ext, tr, st, out, srs_out):
        """RK4 of the designs ``first .. first + count - 1``, their data gathered in lanes.

        ``state`` (7, 4, lanes): ``z``, the next ``z``, the four stages' rates, and ``u, u'``
        before and after the step (full state); ``vectors`` (5, lanes): the drift, ``y_c(0)``,
        the SRS's previous and current input, and whether a lane runs.
        """
        of, sb, sa, factor, zeros = srs
        a2, a3, c1 = _RK_A2 * dt, _RK_A3 * dt, _RK_C1 * dt
        b0, b1, b2, b3 = _RK_B0 * dt, _RK_B1 * dt, _RK_B2 * dt, _RK_B3 * dt
        z, zn, k1, k2, k3, k4, rel = (state[0], state[1], state[2], state[3], state[4],
                                      state[5], state[6])
        drift, yc0, previous, xs, active = (vectors[0], vectors[1], vectors[2], vectors[3],
                                            vectors[4])
        centroid, w1, w2 = lp[CENTROID], body[W1], body[W2]
        z0, z1, z2, z3, r1, r2, r3 = z[0], z[1], z[2], z[3], k1[1], k1[2], k1[3]
        for j in range(LANES):
            yc0[j] = z2[j]
            active[j] = 1.0 if j < count else 0.0
            drift[j] = 0.0 if full else z3[j]         # the v_d of y_i - v_d (t - t_c)
            previous[j] = 0.0
        if not (full or free):
            drift_velocity(code, lp, ts, fs, body, n_load, dt, ext, drift)
        # the free relative variant moves the centre of mass exactly, y_c = y_c(0) + y_c'(0) t
        components = 2 if free and not full else 4
        centre = components == 4
        inerter = full and inertia(body)
        filters = sb.shape[0] > 0
        start(tr)
        ext[:, :] = 0.0
        left = 0
        for step in range(n_steps + 1):
            t = step * dt
            if not centre:
                for j in range(LANES):
                    z2[j] = yc0[j] + z3[j] * t
            # the four stages: the rate at the sample, at t + dt/2 (twice) and at t + dt
            for stage in range(4):
                if stage == 1:
                    if step >= first_sample:      # the sample into the extremes
                        if full:
                            for j in range(LANES):
                                observe(tr, j, step, t - centroid[j], z0[j], z1[j], z2[j],
                                        z3[j], r2[j], r3[j], drift[j])
                        else:                     # y_i = y_c +- (m_other / M) u (CentreOfMass.join)
                            for j in range(LANES):
                                observe(tr, j, step, t - centroid[j], z0[j] * w1[j] + z2[j],
                                        z0[j] * -w2[j] + z2[j], z1[j] * w1[j] + z3[j],
                                        z1[j] * -w2[j] + z3[j], r1[j] * w1[j] + r3[j],
                                        r1[j] * -w2[j] + r3[j], drift[j])
                    if filters:                   # a1 or a2 into the SRS filters
                        for j in range(LANES):
                            if full:
                                xs[j] = r2[j] if of == 0 else r3[j]
                            else:
                                xs[j] = r1[j] * (w1[j] if of == 0 else -w2[j]) + r3[j]
                        srs_sample(st, sb, sa, previous, xs, step, factor)
                    if step == n_steps:
                        break
                if not free and stage != 2:
                    at = STAGE_START if stage == 0 else STAGE_MID if stage == 1 else STAGE_END
                    external(full, code, lp, ts, fs, body, t + (0.0 if stage == 0 else c1 if
                             stage == 1 else dt), step, at, n_load, ext)
                h = 0.0 if stage == 0 else a2 if stage < 3 else a3
                rates(full, centre, inerter, pt, size, body, z, state[1 + stage] if stage else z,
                      h, ext, state[2 + stage])
            if step == n_steps:
                break
            for m in range(components):       # the weighted sum, in explicit_rk's order
                x, x1, x2, x3, x4, xn = z[m], k1[m], k2[m], k3[m], k4[m], zn[m]
                for j in range(LANES):
                    xn[j] = (((x[j] + x1[j] * b0) + x2[j] * b1) + x3[j] * b2) + x4[j] * b3
            if full:                          # u, u' at both ends of the step
                for j in range(LANES):
                    rel[0, j], rel[1, j] = z0[j] - z1[j], z2[j] - z3[j]
                    rel[2, j], rel[3, j] = zn[0, j] - zn[1, j], zn[2, j] - zn[3, j]
                left += left_range(active, step, rel[0], rel[1], rel[2], rel[3], edges[0],
                                   edges[1], first, out)
            else:
                left += left_range(active, step, z0, z1, zn[0], zn[1], edges[0], edges[1],
                                   first, out)
            if left == count:
                break
            for m in range(components):
                x, xn = z[m], zn[m]
                for j in range(LANES):
                    x[j] = xn[j]
        if filters:
            srs_tail(st, sb, sa, zeros)
        for j in range(count):
            if active[j] > 0.0:
                row = out[first + j]
                finish(tr, j, row, n_steps, dt)
                if full:
                    row[UEND], row[DUEND] = z0[j] - z1[j], z2[j] - z3[j]
                    row[Y2END], row[V1END], row[V2END] = z1[j], z2[j], z3[j]
                else:
                    row[UEND], row[DUEND] = z0[j], z1[j]
                    row[Y2END] = z0[j] * -w2[j] + z2[j]
                    row[V1END] = z1[j] * w1[j] + z3[j]
                    row[V2END] = z1[j] * -w2[j] + z3[j]
                for f in range(sb.shape[0]):
                    srs_out[first + j, f] = st[2, f, j]

    prange = _jit.numba().prange

    @_jit.jit(parallel=True)
    def kernel(constants, size, body, state0, bounds, full, free, code, load, ts, fs, n_load,
               first_sample, n_steps, dt, srs, out, srs_out):
        stamp
        designs = state0.shape[0]
        blocks = (designs + LANES - 1) // LANES
        for number in prange(blocks):
            first = number * LANES
            count = min(LANES, designs - first)
            pt = np.empty((len(size), LANES))
            gather(constants, first, count, pt)
            lane_body, lp, edges = (np.empty((_NBODY, LANES)), np.empty((_NLOAD, LANES)),
                                    np.empty((2, LANES)))
            gather(body, first, count, lane_body)
            gather(load, first, count, lp)
            gather(bounds, first, count, edges)
            state = np.zeros((7, 4, LANES))       # the free variant leaves y_c'' rows at 0
            gather(state0, first, count, state[0])
            block(full, free, code, ts, fs, n_load, first_sample, n_steps, dt, srs, first,
                  count, pt, size, lane_body, lp, edges, state, np.empty((5, LANES)),
                  np.zeros((2, LANES)), np.empty((TRACKED, LANES)),
                  np.zeros((3, srs[1].shape[0], LANES)), out, srs_out)

    return kernel


def run_kernel(law, constants: np.ndarray, body: np.ndarray, state0: np.ndarray,
               bounds: np.ndarray, full: bool, free: bool, code: int, load: np.ndarray,
               ts: np.ndarray, fs: np.ndarray, n_load: int, first_sample: int, n_steps: int,
               dt: float, srs: tuple, out: np.ndarray, srs_out: np.ndarray) -> None:
    """Call the kernel of ``law`` with its arguments in the one set of types it is compiled for
    (the arguments of :func:`rk4_kernel`'s kernel; ``constants`` (B, P))."""
    as_rows = lambda a: np.ascontiguousarray(a, dtype=np.float64)      # noqa: E731
    of, b, a, factor, zeros = srs
    kernel = rk4_kernel(law)
    with warnings.catch_warnings():
        # numba's pedantic check of the phi nodes of inlined helpers, noise while compiling
        warnings.simplefilter("ignore", _jit.numba().core.errors.NumbaIRAssumptionWarning)
        kernel(as_rows(constants), (0.0,) * constants.shape[1], as_rows(body), as_rows(state0),
               as_rows(bounds), bool(full), bool(free), int(code), as_rows(load), as_rows(ts),
               as_rows(fs), int(n_load), int(first_sample), int(n_steps), float(dt),
               (int(of), as_rows(b), as_rows(a), int(factor), int(zeros)), out, srs_out)


def warm(law) -> None:
    """Compile (or load from numba's cache) the kernel of ``law`` for each constants count of
    its :attr:`~biqs.models.base.ForceLaw.sizes`.  ``law`` None: nothing (every kernel here
    takes a law)."""
    if law is None:
        return
    for count in law.sizes:
        empty = np.zeros((0, count))
        run_kernel(law, empty, np.zeros((0, _NBODY)), np.zeros((0, 4)), np.zeros((0, 2)),
                   False, True, 0, np.zeros((0, _NLOAD)), np.zeros(1), np.zeros(1), 0, 0, 1,
                   0.01, NO_SRS, np.zeros((0, _NOUT)), np.zeros((0, 0)))

