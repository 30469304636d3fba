"""Pseudo-arclength continuation of ``R(x, w) = 0`` in ``(x, w)``, built from small parts.

* :func:`tangent` — the unit tangent of the solution curve;
* :func:`correct` — Newton on the augmented system ``[R; t.(z - z_pred)] = 0``;
* :class:`StepRule` — the arclength step from the corrector's effort;
* the stop rule — ``w`` past the end, too many points, or a step below the minimum.

Everything is done in scaled variables ``z = [x / x_scale, w / w_scale]`` so
that the arclength weighs displacement coefficients and frequency alike.  A
fold (turning point in ``w``) shows as a sign change of the tangent's ``w``
component between two points; it is located on the segment by linear
interpolation of that component.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from ..errors import ConvergenceError, GeometryLimitError, ParameterError

__all__ = ["ContinuationResult", "Fold", "StepRule", "tangent", "correct", "continue_curve"]

#: ``evaluate(x, w) -> (R, dR/dx, dR/dw)`` for one point, ``x`` of shape (n,).
Evaluate = Callable[[np.ndarray, float], tuple[np.ndarray, np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class Fold:
    """A turning point of the curve in ``w``: ``index`` is the path point before it."""

    omega: float
    x: np.ndarray = field(repr=False)
    index: int
    kind: str          # "right": a local maximum of w (the curve turns back down); "left": a minimum


@dataclass(frozen=True)
class ContinuationResult:
    """Path of a continuation: ``x`` (P, n), ``omega`` (P,), tangents, folds, diagnostics."""

    x: np.ndarray
    omega: np.ndarray
    tangents: np.ndarray
    folds: tuple[Fold, ...]
    iterations: np.ndarray
    residual_norm: np.ndarray
    steps_rejected: int
    message: str
    stopped_by_geometry: bool


@dataclass
class StepRule:
    """Arclength step control: grow when the corrector is quick, shrink when it is slow."""

    ds: float
    ds_min: float
    ds_max: float
    target_iterations: int = 4

    def after_success(self, iterations: int) -> None:
        """After a converged corrector: scale ``ds`` by a factor in [0.5, 2], within its bounds."""
        factor = np.clip(2.0 ** ((self.target_iterations - iterations) / 2.0), 0.5, 2.0)
        self.ds = float(np.clip(self.ds * factor, self.ds_min, self.ds_max))

    def after_failure(self) -> bool:
        """Halve the step; False when it would fall below the minimum."""
        self.ds *= 0.5
        return self.ds >= self.ds_min


def tangent(J: np.ndarray, Rw: np.ndarray, previous: np.ndarray | None) -> np.ndarray:
    """Unit tangent ``t`` with ``[J Rw] t = 0``, oriented along ``previous``.

    Solves ``[J Rw; p^T] t = [0; 1]`` with ``p = previous`` (or the ``w``
    direction at the start), then normalises.
    """
    n = J.shape[0]
    p = previous if previous is not None else np.eye(n + 1)[n]
    A = np.zeros((n + 1, n + 1))
    A[:n, :n], A[:n, n], A[n] = J, Rw, p
    rhs = np.zeros(n + 1)
    rhs[n] = 1.0
    try:
        t = np.linalg.solve(A, rhs)
    except np.linalg.LinAlgError:
        t = np.linalg.lstsq(A, rhs, rcond=None)[0]
    t /= np.linalg.norm(t)
    return t if previous is None or t @ previous >= 0 else -t


def correct(evaluate_scaled: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]],
            z_pred: np.ndarray, t: np.ndarray, tol: float, max_iter: int = 12
            ) -> tuple[np.ndarray, int, float, bool]:
    """Newton on ``[R(z); t.(z - z_pred)] = 0``; returns ``(z, iterations, ||R||, converged)``."""
    z = z_pred.copy()
    n = z.size - 1
    for it in range(1, max_iter + 1):
        R, Jx, Jw = evaluate_scaled(z)
        if not np.all(np.isfinite(R)):
            return z, it, np.inf, False
        norm = float(np.max(np.abs(R)))
        A = np.zeros((n + 1, n + 1))
        A[:n, :n], A[:n, n], A[n] = Jx, Jw, t
        rhs = np.concatenate([R, [t @ (z - z_pred)]])
        try:
            dz = np.linalg.solve(A, rhs)
        except np.linalg.LinAlgError:
            return z, it, norm, False
        z = z - dz
        if norm <= tol and np.max(np.abs(dz)) < 1e-6:
            return z, it, norm, True
    R = evaluate_scaled(z)[0]
    norm = float(np.max(np.abs(R))) if np.all(np.isfinite(R)) else np.inf
    return z, max_iter, norm, norm <= tol


def continue_curve(evaluate: Evaluate, x0: np.ndarray, omega_start: float, omega_end: float, *,
                   x_scale: np.ndarray, f_scale: float, tol: float = 1e-10,
                   ds: float = 0.05, ds_min: float = 1e-6, ds_max: float = 0.5,
                   max_points: int = 20000,
                   check: Callable[[np.ndarray, float], None] | None = None) -> ContinuationResult:
    """Follow the solution curve from ``(x0, omega_start)`` until ``omega`` passes ``omega_end``.

    Parameters
    ----------
    evaluate : callable
        ``evaluate(x, w) -> (R, dR/dx, dR/dw)`` at one point.
    x0 : ndarray (n,)
        A solution (or a good guess) at ``omega_start``.
    x_scale : ndarray (n,)
        Scale of the unknowns; ``f_scale`` the scale of the residual.
    ds, ds_min, ds_max : float
        Initial, smallest and largest arclength step (scaled variables).
    check : callable, optional
        ``check(x, w)`` raises (e.g. :class:`GeometryLimitError`) when a point is
        not admissible; continuation then stops there with a message.
    """
    if omega_start == omega_end:
        raise ParameterError("omega_start and omega_end must differ")
    direction = 1.0 if omega_end > omega_start else -1.0
    w_scale = max(abs(omega_start), abs(omega_end))
    xs = np.asarray(x_scale, dtype=float)

    def scaled(z: np.ndarray):
        x, w = z[:-1] * xs, z[-1] * w_scale
        R, Jx, Jw = evaluate(x, w)
        return R / f_scale, Jx * xs[None, :] / f_scale, Jw * w_scale / f_scale

    # first point: a plain Newton solve at fixed omega
    x = np.array(x0, dtype=float)
    for it in range(50):
        R, Jx, _ = evaluate(x, omega_start)
        if np.max(np.abs(R)) / f_scale <= tol:
            break
        x = x - np.linalg.solve(Jx, R)
    else:
        raise ConvergenceError(f"continuation could not solve its first point at omega = "
                               f"{omega_start:.6g}")
    z = np.concatenate([x / xs, [omega_start / w_scale]])
    R, Jx, Jw = scaled(z)
    t = tangent(Jx, Jw, None)
    if t[-1] * direction < 0:
        t = -t
    path, tangents, iters, norms = [z], [t], [0], [float(np.max(np.abs(R)))]
    rule = StepRule(ds, ds_min, ds_max)
    rejected = 0
    message = "reached omega_end"
    geometry = False
    while True:
        if len(path) >= max_points:
            message = f"stopped after {max_points} points before omega_end"
            break
        z_new, it, norm, ok = correct(scaled, z + rule.ds * t, t, tol)
        if ok and check is not None:
            try:
                check(z_new[:-1] * xs, z_new[-1] * w_scale)
            except GeometryLimitError as exc:
                message = f"stopped: {exc}"
                geometry = True
                break
        if not ok:
            rejected += 1
            if not rule.after_failure():
                message = (f"stopped at omega = {z[-1] * w_scale:.6g}: the corrector failed with "
                           f"the smallest step {ds_min:g}")
                break
            continue
        R, Jx, Jw = scaled(z_new)
        t_new = tangent(Jx, Jw, t)
        z, t = z_new, t_new
        path.append(z)
        tangents.append(t)
        iters.append(it)
        norms.append(norm)
        rule.after_success(it)
        if (z[-1] * w_scale - omega_end) * direction >= 0:
            break
        if (z[-1] * w_scale - omega_start) * direction < 0 and \
                abs(z[-1] * w_scale - omega_start) > 0.5 * abs(omega_end - omega_start):
            message = (f"stopped: the curve turned back and left the frequency window below "
                       f"omega = {z[-1] * w_scale:.6g}")
            break
    Z, T = np.array(path), np.array(tangents)
    folds = []
    for i in range(len(path) - 1):
        a, b = T[i, -1], T[i + 1, -1]
        if a * b < 0:
            s = a / (a - b)
            zf = Z[i] + s * (Z[i + 1] - Z[i])
            kind = "right" if a > 0 else "left"      # omega has a local max / min there
            folds.append(Fold(omega=float(zf[-1] * w_scale), x=zf[:-1] * xs, index=i, kind=kind))
    return ContinuationResult(x=Z[:, :-1] * xs, omega=Z[:, -1] * w_scale, tangents=T,
                              folds=tuple(folds), iterations=np.array(iters),
                              residual_norm=np.array(norms) * 1.0, steps_rejected=rejected,
                              message=message, stopped_by_geometry=geometry)
