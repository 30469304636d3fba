"""Standard errors, 95 % intervals, correlations and identifiability from the Jacobian.

At the optimum ``theta`` of the weighted residual ``r`` (``N`` entries, ``p``
parameters), with ``J = dr/dtheta`` (N, p) in the parameters' own units, the
linearised covariance of the estimate is ``s**2 (J^T J)^-1`` with
``s**2 = r.r / (N - p)``, the residual variance per degree of freedom (1 when
the noise levels are right; taking it from the residual keeps the intervals
honest when they are not).  The 95 % interval of each parameter is
``theta +- t_{0.975, N-p} std``.  ``J^T J`` is inverted through the singular
values of ``J`` with its columns scaled to unit norm, whose condition number
measures how well the records tell the parameters apart.

Two parameters that the records cannot tell apart (``|correlation| > 0.99``,
or a condition number above :data:`MAX_CONDITION`) get a warning that names
the pair and what record would separate them.  A bootstrap (residual
resampling, :func:`bootstrap_samples`) gives the intervals without the
linearisation on request.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np
from scipy import stats

__all__ = ["Covariance", "covariance", "identifiability_warnings", "bootstrap_samples",
           "MAX_CORRELATION", "MAX_CONDITION"]

#: Two parameters correlated beyond this cannot be told apart.
MAX_CORRELATION = 0.99
#: Condition number of the column-scaled Jacobian beyond which the fit is ill-posed.
MAX_CONDITION = 1e6


@dataclass(frozen=True)
class Covariance:
    """The linearised uncertainty of an estimate (module docstring).

    Attributes
    ----------
    matrix : ndarray (p, p)
        ``s**2 (J^T J)^-1``, in the parameters' units.
    std : ndarray (p,)
        Standard errors.
    ci95 : ndarray (p, 2)
        95 % intervals ``theta +- t std``.
    correlation : ndarray (p, p)
    condition : float
        Condition number of the column-scaled Jacobian.
    residual_variance : float
        ``s**2``.
    dof : int
        ``N - p``.
    """

    matrix: np.ndarray
    std: np.ndarray
    ci95: np.ndarray
    correlation: np.ndarray
    condition: float
    residual_variance: float
    dof: int


def covariance(theta: np.ndarray, r: np.ndarray, J: np.ndarray) -> Covariance:
    """The :class:`Covariance` of the estimate ``theta`` (p,) with residual ``r`` (N,) and
    Jacobian ``J`` (N, p) (``dr/dtheta``, the parameters' units)."""
    N, p = J.shape
    dof = max(N - p, 1)
    s2 = float(r @ r) / dof
    norms = np.linalg.norm(J, axis=0)
    scale = np.where(norms > 0, norms, 1.0)
    U, sv, Vt = np.linalg.svd(J / scale, full_matrices=False)
    condition = float(sv[0] / sv[-1]) if sv[-1] > 0 else float("inf")
    keep = sv > sv[0] * 1e-14
    inverse = (Vt[keep].T / sv[keep] ** 2) @ Vt[keep]
    cov = s2 * inverse / np.outer(scale, scale)
    cov[:, norms == 0] = cov[norms == 0, :] = np.inf
    std = np.sqrt(np.abs(np.diag(cov)))
    with np.errstate(invalid="ignore", divide="ignore"):
        corr = cov / np.outer(std, std)
    np.fill_diagonal(corr, 1.0)
    t = float(stats.t.ppf(0.975, dof))
    ci = np.stack([theta - t * std, theta + t * std], axis=1)
    return Covariance(matrix=cov, std=std, ci95=ci, correlation=corr, condition=condition,
                      residual_variance=s2, dof=dof)


def _separating_record(kinds: set[str]) -> str:
    if kinds == {"time"}:
        return "a record at a larger impulse or force (the nonlinear terms grow with the " \
               "stroke) or a frequency record"
    if kinds == {"frequency"}:
        return "a frequency record at another force amplitude or an impact test"
    return "a record at another load level"


def identifiability_warnings(free: Sequence[str], cov: Covariance, kinds: set[str],
                             on_bound: Sequence[bool] = ()) -> list[str]:
    """Plain warnings for the parameter pairs the records cannot tell apart (module
    docstring); ``kinds`` the kinds of the records (``"time"``, ``"frequency"``).

    A parameter whose standard error is not finite has no correlation (NaN): it gets a
    warning of its own, not a pair's, unless ``on_bound`` (p,) marks it as lying on a
    bound (the caller's warning says so).
    """
    out = []
    p = len(free)
    suggest = _separating_record(kinds)
    bound = list(on_bound) + [False] * (p - len(on_bound))
    for i in range(p):
        if not np.isfinite(cov.std[i]) and not bound[i]:
            out.append(f"the uncertainty of {free[i]} is unknown: the residual does not change "
                       f"with it at the estimate; add {suggest}")
    for i in range(p):
        for j in range(i + 1, p):
            rho = float(cov.correlation[i, j])
            if np.isfinite(rho) and abs(rho) > MAX_CORRELATION:
                out.append(f"{free[i]} and {free[j]} cannot be told apart by these records "
                           f"(correlation {rho:.3f}): only a combination of them is "
                           f"identified, and their intervals are wide; add {suggest} to "
                           "separate them")
    if cov.condition > MAX_CONDITION and not out and np.all(np.isfinite(cov.std)):
        out.append(f"the fit is ill-conditioned (condition number {cov.condition:.3g} of the "
                   f"scaled Jacobian): the records do not determine every parameter; add "
                   f"{suggest}")
    return out


def bootstrap_samples(refit: Callable[[np.ndarray], np.ndarray | None], r: np.ndarray,
                      slices: Sequence[slice], samples: int, seed: int) -> np.ndarray:
    """Parameter estimates of ``samples`` bootstrap replicas (residual resampling).

    Parameters
    ----------
    refit : callable ``refit(offset) -> theta or None``
        The estimate from data whose residual is shifted by ``offset`` (N,) (None when
        it fails).
    r : ndarray (N,)
        The weighted residual at the optimum, ``(model - data) / sigma``.
    slices : sequence of slice
        Each channel's entries (residuals are resampled within their channel).
    samples : int
    seed : int

    Returns
    -------
    ndarray (S, p)
        The replicas' estimates (S <= samples: failed refits dropped).

    Notes
    -----
    A replica's data are the fitted model plus the data's own residuals drawn
    with replacement within each channel: with ``r*`` the drawn residuals,
    its residual at any ``theta'`` is ``r(theta') - r + r*``, the data's
    residual shifted by ``offset = r* - r``.
    """
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(samples):
        drawn = np.empty_like(r)
        for where in slices:
            part = r[where]
            drawn[where] = part[rng.integers(0, part.size, part.size)]
        estimate = refit(drawn - r)
        if estimate is not None:
            out.append(estimate)
    return np.array(out).reshape(len(out), -1)
