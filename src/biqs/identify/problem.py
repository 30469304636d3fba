"""The weighted least-squares problem: residuals and their Jacobian, batched.

The unknowns are the free parameters mapped onto the unit box,
``z = (theta - lo) / (hi - lo)`` in ``[0, 1]^p``, so that every parameter has
the same scale.  The residual of channel ``c`` of a record is
``(model - data) / sigma_c``, stacked over every channel of every record
(``N`` entries): with the right noise levels its sum of squares is
chi-square distributed.  :meth:`Problem.evaluate` computes the residual at a
point *and* its Jacobian by central differences (one-sided at a bound, or
where a neighbour fails) from the ``2 p + 1`` designs evaluated together in
one batched run: the batch costs about what one design does, so the Jacobian
is ready when the optimiser asks for it.  Where the two one-sided differences
of an entry disagree by more than :data:`JUMP_RATIO`, a neighbour has jumped to
another branch of a swept curve (the fold moved across a measured frequency):
that is no slope, and the smaller one is taken.  A point whose design fails (refused,
out of its range, no periodic solution) gets :data:`FAILED_RESIDUAL` in every
entry, which the optimiser's trust region steps back from.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..solvers.progress import Progress
from .evaluate import Evaluator

__all__ = ["Channel", "Problem", "FAILED_RESIDUAL", "STEP"]

#: The residual entry of a failed design (every entry).
FAILED_RESIDUAL = 1e3
#: The finite-difference step in the unit box.
STEP = 1e-5
#: One-sided differences further apart than this factor straddle a jump.
JUMP_RATIO = 10.0


@dataclass(frozen=True)
class Channel:
    """One measured channel of one record, with its noise level.

    Attributes
    ----------
    record : int
        Index of the record.
    name : str
        The channel (``"a1"``, ``"amplitude_y1"``, ...).
    data : ndarray (n,)
    sigma : float
        Its noise level (standard deviation), in its units.
    source : str
        Where ``sigma`` comes from: ``"given"``, ``"smoother"`` (the residual of a local
        smoother, :func:`~biqs.identify.noise.noise_level`) or ``"residual"`` (the fit's
        own residual).
    """

    record: int
    name: str
    data: np.ndarray = field(repr=False)
    sigma: float
    source: str


@dataclass
class Problem:
    """Residuals of the channels for points of the unit box (module docstring).

    Attributes
    ----------
    evaluator : Evaluator
    channels : tuple of Channel
    lo, hi : ndarray (p,)
        The bounds of the free parameters.
    offset : ndarray (N,) or None
        Added to every residual (a bootstrap replica's data).
    evaluations : int
        Designs evaluated so far.
    bar : Progress or None
        Advanced by the designs of each evaluation (:class:`biqs.solvers.progress.Progress`).
    """

    evaluator: Evaluator
    channels: tuple[Channel, ...]
    lo: np.ndarray
    hi: np.ndarray
    offset: np.ndarray | None = None
    evaluations: int = 0
    bar: Progress | None = field(default=None, repr=False)
    _cache: dict = field(default_factory=dict, repr=False)

    @property
    def size(self) -> int:
        """``N``, the number of residual entries."""
        return int(sum(c.data.size for c in self.channels))

    @property
    def slices(self) -> list[slice]:
        """Where each channel's entries lie in the residual vector."""
        out, start = [], 0
        for c in self.channels:
            out.append(slice(start, start + c.data.size))
            start += c.data.size
        return out

    def theta(self, z: np.ndarray) -> np.ndarray:
        """The parameters of points ``z`` of the unit box (..., p)."""
        return self.lo + np.asarray(z) * (self.hi - self.lo)

    def unit(self, theta: np.ndarray) -> np.ndarray:
        """The points of the unit box of parameters ``theta`` (..., p)."""
        return (np.asarray(theta) - self.lo) / (self.hi - self.lo)

    def residuals(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The residual vectors (B, N) of points ``z`` (B, p) and which succeeded (B,)."""
        z = np.atleast_2d(z)
        predictions, ok = self.evaluator.predict(self.theta(z))
        self.evaluations += z.shape[0]
        if self.bar is not None:
            self.bar.advance(z.shape[0])
        R = np.empty((z.shape[0], self.size))
        for c, where in zip(self.channels, self.slices):
            R[:, where] = (predictions[c.record][c.name] - c.data) / c.sigma
        if self.offset is not None:
            R += self.offset
        R[~ok] = FAILED_RESIDUAL
        return R, ok

    def predictions(self, z: np.ndarray) -> list[dict[str, np.ndarray]]:
        """Every record's channels at one point ``z`` (p,) (arrays (n,))."""
        predictions, _ = self.evaluator.predict(self.theta(np.asarray(z)[None, :]))
        return [{k: v[0] for k, v in p.items()} for p in predictions]

    def evaluate(self, z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The residual (N,) at ``z`` (p,) and its Jacobian (N, p) in the unit box, from one
        batched run of ``2 p + 1`` designs (cached for the last points)."""
        z = np.asarray(z, dtype=float)
        key = z.tobytes()
        if key in self._cache:
            return self._cache[key]
        p = z.size
        up = np.minimum(z + STEP, 1.0)
        down = np.maximum(z - STEP, 0.0)
        points = np.vstack([z[None, :], np.where(np.eye(p, dtype=bool), up, z),
                            np.where(np.eye(p, dtype=bool), down, z)])
        R, ok = self.residuals(points)
        r = R[0]
        J = np.zeros((r.size, p))
        for j in range(p):
            if not ok[0]:
                break
            sides = [(R[1 + j] - r) / (up[j] - z[j]) if ok[1 + j] and up[j] > z[j] else None,
                     (r - R[1 + p + j]) / (z[j] - down[j]) if ok[1 + p + j] and down[j] < z[j]
                     else None]
            sides = [d for d in sides if d is not None]
            if len(sides) == 2:
                J[:, j] = _central(*sides)
            elif sides:
                J[:, j] = sides[0]
        if len(self._cache) > 8:
            self._cache.clear()
        self._cache[key] = (r, J)
        return r, J

    def fun(self, z: np.ndarray) -> np.ndarray:
        """The residual at ``z`` (for :func:`scipy.optimize.least_squares`)."""
        return self.evaluate(z)[0]

    def jac(self, z: np.ndarray) -> np.ndarray:
        """The Jacobian at ``z`` (for :func:`scipy.optimize.least_squares`)."""
        return self.evaluate(z)[1]


def _central(forward: np.ndarray, backward: np.ndarray) -> np.ndarray:
    """The central difference of two one-sided ones, entry by entry, except where they
    differ by more than :data:`JUMP_RATIO`: there one neighbour lies on another branch
    (a swept curve jumps at a fold between them), a jump and not a slope, and the smaller
    one-sided difference is the slope."""
    small = np.where(np.abs(forward) < np.abs(backward), forward, backward)
    big = np.maximum(np.abs(forward), np.abs(backward))
    jump = big > JUMP_RATIO * np.abs(small) + 1e-12 * np.max(big, initial=0.0)
    return np.where(jump & (big > 0), small, 0.5 * (forward + backward))
