"""The warm-started frequency sweep of many designs at once (paper Section 4.5).

:func:`batch_sweep` gives every design of a batch the response curve that
:func:`biqs.analysis.sweep.sweep` gives it alone — each point the solution
reached from its predecessor, a jump where the branch ends at a fold — but
steps through the frequencies with *one* batched Newton over all designs at
each frequency (:class:`~biqs.design.batch_hb.BatchHarmonicBalance`):

1. the first frequency from the linear responses;
2. each next frequency from the previous solutions; where Newton fails, the
   step is split (:func:`biqs.analysis.sweep.solve_from`: halves of the
   failed step, at most :data:`~biqs.analysis.sweep.SUBSTEP_HALVINGS`), all
   failing designs at once;
3. where the substeps fail too, the branch has ended (a fold): the design
   lands on the solution reached from the linear response there.

The rare designs that need more — a force homotopy at the first frequency,
or a backward sweep to land after a jump — take the single-design functions
of :mod:`biqs.analysis.sweep` for that step, so the semantics stay one.  A
design whose orbit leaves the linkage's range, or that no solve reaches,
stops with its status and message; the others go on.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis.sweep import (SUBSTEP_HALVINGS, reach_backwards, solve_by_force_homotopy,
                              solve_failure, solve_points)
from ..errors import ConvergenceError, GeometryLimitError
from ..solvers.harmonic_balance import HarmonicBalance
from ..solvers.nonlinear import newton
from .batch_hb import BatchHarmonicBalance
from .metrics import STATUS_LINKAGE_LIMIT, STATUS_NOT_CONVERGED, STATUS_OK

__all__ = ["BatchCurves", "batch_sweep", "batch_solve", "LANDING_BLOCK"]

#: A backward landing looks for the next point solved from the linear response in blocks
#: of this many frequencies (it is usually one of the next few).
LANDING_BLOCK = 4


@dataclass(frozen=True)
class BatchCurves:
    """Swept response curves of ``B`` designs at the same ``P`` frequencies.

    Attributes
    ----------
    omega : ndarray (P,)
        The frequencies in the order swept.
    coefficients : ndarray (B, P, n)
        HB coefficients of every design at every frequency (NaN where it failed).
    status : ndarray of int8 (B,)
        :data:`~biqs.design.metrics.STATUS_OK`, or why the design failed.
    message : ndarray of object (B,)
        The failure's message (``""`` when none).
    """

    omega: np.ndarray
    coefficients: np.ndarray
    status: np.ndarray
    message: np.ndarray


def batch_solve(bhb: BatchHarmonicBalance, omega: np.ndarray, design: np.ndarray,
                x0: np.ndarray, tol: float, max_iter: int = 50):
    """Newton on the problems ``(omega, design)`` (K,) from ``x0`` (K, n), scaled as a sweep is.

    The scales are those of :func:`biqs.analysis.sweep.solve_points` (the
    linear response at each problem's frequency); returns the
    :class:`~biqs.solvers.nonlinear.SolveResult`.
    """
    xs, fs = bhb.scales(omega, design)
    return newton(bhb.equations(omega, design), x0, tol=tol, max_iter=max_iter, x_scale=xs,
                  f_scale=fs, raise_on_failure=False)


def _substeps(bhb, design, w_from, x_from, w_to, tol):
    """Batched :func:`~biqs.analysis.sweep.solve_from` after its first solve failed.

    Returns the solutions (K, n) at ``w_to`` and a success mask (K,).
    """
    K = design.size
    w, x = w_from.copy(), x_from.copy()
    h = 0.5 * (w_to - w_from)
    smallest = np.abs(w_to - w_from) / 2**SUBSTEP_HALVINGS
    done = np.zeros(K, dtype=bool)
    live = np.abs(h) >= smallest
    while live.any():
        k = np.flatnonzero(live)
        target = np.where(np.abs(w_to[k] - w[k]) <= np.abs(h[k]) * (1 + 1e-9), w_to[k],
                          w[k] + h[k])
        trial = batch_solve(bhb, target, design[k], x[k], tol)
        good, bad = k[trial.success], k[~trial.success]
        w[good], x[good] = target[trial.success], trial.x[trial.success]
        done[good] = target[trial.success] == w_to[good]
        h[bad] *= 0.5
        live = ~done & (np.abs(h) >= smallest)
    return x, done


class _Sweep:
    """The state of one batched sweep: solutions, statuses, the single-design fallbacks."""

    def __init__(self, bhb: BatchHarmonicBalance, omega: np.ndarray, tol: float) -> None:
        self.bhb, self.omega, self.tol = bhb, omega, tol
        B, P = bhb.designs, omega.size
        self.X = np.full((B, P, bhb.size), np.nan)
        self.status = np.full(B, STATUS_OK, dtype=np.int8)
        self.message = np.full(B, "", dtype=object)

    def single(self, d: int) -> HarmonicBalance:
        """The HB of design ``d`` alone (for the rare single-design steps)."""
        bhb = self.bhb
        return HarmonicBalance(bhb.model.design(d), bhb.harmonics, bhb.force_amplitude,
                               bhb.basis.samples)

    def fail(self, d: int, exc: Exception) -> None:
        """Design ``d`` stops with the status of ``exc``."""
        self.status[d] = STATUS_LINKAGE_LIMIT if isinstance(exc, GeometryLimitError) \
            else STATUS_NOT_CONVERGED
        self.message[d] = str(exc)
        self.X[d] = np.nan

    def outside(self, d: int, j: int, x: np.ndarray) -> None:
        """Design ``d`` stops: its solution ``x`` at point ``j`` leaves the linkage's range."""
        try:
            self.single(d).check_orbit(x[None], self.omega[j:j + 1])
        except GeometryLimitError as exc:
            self.fail(d, exc)

    def first(self) -> None:
        """Point 0 of every design: from the linear response, else by a force homotopy."""
        bhb, w0 = self.bhb, float(self.omega[0])
        design = np.arange(bhb.designs)
        omega = np.full(design.size, w0)
        r = batch_solve(bhb, omega, design, bhb.linear_guess(omega, design), self.tol)
        ok = r.success & bhb.orbit_inside(r.x, design)
        self.X[ok, 0] = r.x[ok]
        for d in np.flatnonzero(~ok):
            hb = self.single(int(d))
            again = solve_by_force_homotopy(hb, self.omega[:1], "newton", self.tol)
            try:
                if not again.success[0]:
                    raise solve_failure(hb, w0, again.x[0], again, "newton")
                hb.check_orbit(again.x, self.omega[:1])
            except (GeometryLimitError, ConvergenceError) as exc:
                self.fail(int(d), exc)
                continue
            self.X[d, 0] = again.x[0]

    def step(self, j: int) -> None:
        """Point ``j`` of every running design, from its point ``j - 1``."""
        bhb, tol = self.bhb, self.tol
        design = np.flatnonzero(self.status == STATUS_OK)
        if design.size == 0:
            return
        omega = np.full(design.size, self.omega[j])
        prev = self.X[design, j - 1]
        r = batch_solve(bhb, omega, design, prev, tol)
        x, solved = r.x, r.success.copy()
        if not solved.all():                     # split the step where Newton fails
            k = np.flatnonzero(~solved)
            xk, ok = _substeps(bhb, design[k], np.full(k.size, self.omega[j - 1]), prev[k],
                               omega[k], tol)
            x[k[ok]], solved[k[ok]] = xk[ok], True
        inside = bhb.orbit_inside(x, design)
        for i in np.flatnonzero(solved & ~inside):          # a sweep cannot pass the limit
            self.outside(int(design[i]), j, x[i])
        keep = solved & inside
        self.X[design[keep], j] = x[keep]
        jump = np.flatnonzero(~solved)
        if jump.size:
            self.land(j, design[jump])

    def land(self, j: int, design: np.ndarray) -> None:
        """After a jump at point ``j``: the solution reached from the linear response there."""
        bhb = self.bhb
        omega = np.full(design.size, self.omega[j])
        r = batch_solve(bhb, omega, design, bhb.linear_guess(omega, design), self.tol)
        ok = r.success & bhb.orbit_inside(r.x, design)
        self.X[design[ok], j] = r.x[ok]
        for d in design[~ok]:
            self.land_backwards(int(d), j)

    def land_backwards(self, d: int, j: int) -> None:
        """Design ``d`` lands at ``j`` by :func:`~biqs.analysis.sweep.reach_backwards`."""
        hb, omega = self.single(d), self.omega
        X = np.zeros((omega.size, hb.size))
        ok = np.zeros(omega.size, dtype=bool)
        start = j + 1
        while start < omega.size and not ok[j + 1:].any():   # the next point solved directly
            stop = min(start + LANDING_BLOCK, omega.size)
            lin = solve_points(hb, omega[start:stop], hb.linear_guess(omega[start:stop]),
                               "newton", self.tol)
            X[start:stop], ok[start:stop] = lin.x, lin.success & hb.orbit_inside(lin.x)
            start = stop
        failure = solve_points(hb, omega[j:j + 1], self.X[d, j - 1][None], "newton", self.tol)
        try:
            self.X[d, j] = reach_backwards(hb, omega, X, ok, j, "newton", self.tol, failure)[0]
        except (GeometryLimitError, ConvergenceError) as exc:
            self.fail(d, exc)


def batch_sweep(bhb: BatchHarmonicBalance, omega: np.ndarray, tol: float = 1e-10
                ) -> BatchCurves:
    """The swept response curves of every design of ``bhb`` at the frequencies ``omega`` (P,).

    Parameters
    ----------
    bhb : BatchHarmonicBalance
        The HB equations of ``B`` designs.
    omega : ndarray (P,)
        Frequencies in the order of the sweep (increasing: an up-sweep).
    tol : float
        Newton's residual tolerance, relative to the force.

    Returns
    -------
    BatchCurves
        The same points as :func:`biqs.analysis.sweep.sweep` of each design
        (to the solver's tolerance), a status per design.
    """
    state = _Sweep(bhb, np.asarray(omega, dtype=float), tol)
    state.first()
    for j in range(1, state.omega.size):
        state.step(j)
    return BatchCurves(omega=state.omega, coefficients=state.X, status=state.status,
                       message=state.message)
