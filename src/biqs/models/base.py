"""The isolator contract shared by every model.

An isolator is a two-mass system: the capture mechanism ``m1`` (coordinate
``y1``, forced by ``F(t)``) and the platform ``m2`` (``y2``, optionally tied to
the ground by ``kb``), joined by an internal force ``Q(u, u')`` of the relative
displacement ``u = y1 - y2``::

    m1 y1'' + Q(u, u')         = F(t)
    m2 y2'' - Q(u, u') + kb y2 = 0

with ``Q = D(u) u' + G(u)``: a displacement-dependent damping ``D`` and an
elastic force ``G``.  Every solver of :mod:`biqs.solvers` works on this
contract, so the BIQS forms and the SMD share all machinery.

Designs are vectorised: each parameter is a numpy array of shape ``()`` (one
design) or ``(B,)`` (a batch of ``B`` designs), and broadcasts against states
whose *last* axis is the design axis.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod

import numpy as np
from numpy.typing import ArrayLike

from ..errors import GeometryLimitError, ParameterError

__all__ = ["Isolator", "polynomial_force_degree"]


def polynomial_force_degree(damping: tuple[ArrayLike, ...], elastic: tuple[ArrayLike, ...]) -> int:
    """Total degree of ``Q = D(u) u' + G(u)`` from the coefficients of ``D`` and ``G``.

    ``damping[i]`` and ``elastic[i]`` multiply ``u**i`` (arrays over designs);
    a coefficient that is zero in every design does not count.  ``D(u) u'`` has
    degree ``deg D + 1`` (no damping at all counts as degree 0).
    """
    def degree(coefficients: tuple[ArrayLike, ...]) -> int:
        nonzero = [i for i, c in enumerate(coefficients) if np.any(np.asarray(c) != 0)]
        return max(nonzero, default=-1)

    return max(degree(damping) + 1, degree(elastic), 0)


class Isolator(ABC):
    """Base class of the isolator models (see the module docstring).

    Subclasses set the array attributes ``m1, m2, kb, u_min, u_max``, the
    attributes :attr:`bound_names` and :attr:`polynomial_degree`, and
    implement :meth:`damping`, :meth:`damping_slope`, :meth:`elastic_force`,
    :meth:`stiffness` and :meth:`potential`.

    Attributes
    ----------
    m1, m2, kb : ndarray, shape ``()`` or ``(B,)``
        Masses and the ground spring of the two-mass system.
    u_min, u_max : ndarray, shape ``()`` or ``(B,)``
        The open interval ``u_min < u < u_max`` on which the model holds
        (``-inf`` / ``inf`` when it is unbounded).
    bound_names : tuple of two str
        What happens physically at ``u_min`` and at ``u_max``, for messages
        (e.g. ``("rods folded flat, s = l", "rods straight, s = 0")``).  The
        solvers take every model-specific word from here.
    polynomial_degree : int or None
        Total degree of ``Q(u, u')`` as a polynomial in ``u`` and ``u'``, or
        None when ``Q`` is not a polynomial.  It decides how many samples make
        the alternating frequency-time evaluation of the harmonic balance
        exact (:func:`biqs.solvers.harmonic_balance.default_samples`).
    """

    m1: np.ndarray
    m2: np.ndarray
    kb: np.ndarray
    u_min: np.ndarray
    u_max: np.ndarray
    bound_names: tuple[str, str] = ("lower limit", "upper limit")
    polynomial_degree: int | None = None

    # ----------------------------------------------------------------- sizes
    @property
    def batch_shape(self) -> tuple[int, ...]:
        """``()`` for one design, ``(B,)`` for a batch."""
        return np.broadcast_shapes(*(np.shape(v) for v in self._design_arrays()))

    @property
    def batch_size(self) -> int:
        """Number of designs (1 for a single design)."""
        return int(np.prod(self.batch_shape, dtype=int))

    @abstractmethod
    def _design_arrays(self) -> tuple[np.ndarray, ...]:
        """All per-design arrays (for the batch shape)."""

    @abstractmethod
    def design(self, index: int) -> "Isolator":
        """The single design number ``index`` of a batch."""

    # --------------------------------------------------------------- physics
    @abstractmethod
    def damping(self, u: ArrayLike) -> np.ndarray:
        """Damping coefficient ``D(u)`` of the internal force."""

    @abstractmethod
    def damping_slope(self, u: ArrayLike) -> np.ndarray:
        """``dD/du``."""

    @abstractmethod
    def elastic_force(self, u: ArrayLike) -> np.ndarray:
        """Elastic part ``G(u)`` of the internal force."""

    @abstractmethod
    def stiffness(self, u: ArrayLike) -> np.ndarray:
        """Tangent stiffness ``dG/du``."""

    @abstractmethod
    def potential(self, u: ArrayLike) -> np.ndarray:
        """Elastic energy ``V(u)`` with ``dV/du = G(u)``, ``V(0) = 0``."""

    @property
    def linear_damping(self) -> np.ndarray:
        """``D(0)``: the damping of the linearised isolator."""
        return self.damping(np.zeros(self.batch_shape))

    @property
    def linear_stiffness(self) -> np.ndarray:
        """``G'(0)``: the stiffness of the linearised isolator."""
        return self.stiffness(np.zeros(self.batch_shape))

    def force(self, u: ArrayLike, du: ArrayLike) -> np.ndarray:
        """Internal force ``Q(u, u') = D(u) u' + G(u)``."""
        return self.damping(u) * du + self.elastic_force(u)

    def force_kernel(self, scale: ArrayLike = 1.0):
        """A fast ``kernel(u, du, out)`` that writes ``scale * Q(u, u')`` into ``out``.

        The integrators call it in their inner loop; subclasses may return a
        specialised in-place version.  ``u``, ``du`` and ``out`` are arrays of one
        shape; ``scale`` broadcasts with the design axis.
        """
        def kernel(u: np.ndarray, du: np.ndarray, out: np.ndarray) -> np.ndarray:
            out[...] = scale * self.force(u, du)
            return out
        return kernel

    def force_derivatives(self, u: ArrayLike, du: ArrayLike
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Q, dQ/du, dQ/du')`` at ``(u, u')``."""
        d = self.damping(u)
        return (d * du + self.elastic_force(u),
                self.damping_slope(u) * du + self.stiffness(u),
                d)

    # -------------------------------------------------------------- validity
    def inside(self, u: ArrayLike) -> np.ndarray:
        """Boolean mask of ``u_min < u < u_max``."""
        u = np.asarray(u)
        return (u > self.u_min) & (u < self.u_max)

    def bounds(self, design: int | None = None) -> tuple[float, float]:
        """``(u_min, u_max)`` of one design (index into the batch; ignored for one design)."""
        pick = () if design is None or not self.batch_shape else (design,)
        return (float(np.broadcast_to(self.u_min, self.batch_shape)[pick]),
                float(np.broadcast_to(self.u_max, self.batch_shape)[pick]))

    def limit_error(self, u: float, *, design: int | None = None, t: float | None = None,
                    omega: float | None = None, upper: bool | None = None,
                    context: str = "") -> GeometryLimitError:
        """The :class:`~biqs.errors.GeometryLimitError` for ``u`` having left the valid range.

        The one place where that error is written: every solver calls it.

        Parameters
        ----------
        u : float
            The relative displacement reached (outside the range, on a bound,
            or not a number).
        design : int, optional
            Index of the design (batch column) at fault; selects its bounds
            when the model is a batch.
        t, omega : float, optional
            When (time) or at which forcing frequency it happened.
        upper : bool, optional
            Which bound was crossed; by default the one ``u`` lies beyond (or
            the nearer one).  Needed when ``u`` is not a number.
        context : str
            Appended to the message (e.g. what the solver does now).

        Returns
        -------
        GeometryLimitError
            With ``.u``, ``.bound``, ``.bound_name``, ``.t``, ``.omega``, ``.design``.
        """
        lo, hi = self.bounds(design)
        u = float(u)
        if upper is None and math.isfinite(u):
            upper = u >= hi or (u > lo and abs(u - hi) < abs(u - lo))
        if upper is None:
            bound, bound_name, what = math.nan, "a finite value", "it became non-finite"
        else:
            side = "u_max" if upper else "u_min"
            bound = hi if upper else lo
            bound_name = f"{side} ({self.bound_names[1 if upper else 0]})"
            what = f"it left its valid range across {bound_name} = {bound:.6g}"
        at = "".join(f" at {label} = {value:.6g}" for label, value in (("t", t), ("omega", omega))
                     if value is not None)
        of_design = "" if design is None else f" (design {design})"
        message = (f"u = y1 - y2{at} reaches u = {u:.6g}, outside the linkage's valid range "
                   f"{lo:.6g} < u < {hi:.6g}{of_design}: {what}{context}")
        return GeometryLimitError(message, u=u, bound=bound, bound_name=bound_name, t=t,
                                  omega=omega, design=design)

    def check_u(self, u: ArrayLike, where: ArrayLike | None = None, label: str = "t") -> None:
        """Raise :class:`~biqs.errors.GeometryLimitError` if any ``u`` leaves the range.

        Parameters
        ----------
        u : array_like
            Relative displacements, designs on the last axis.
        where : array_like, optional
            The time (or frequency) of each entry of ``u`` (broadcastable).
        label : {"t", "omega"}
            What ``where`` is.
        """
        if label not in ("t", "omega"):
            raise ParameterError(f"label must be 't' or 'omega', got {label}", field="label",
                                 value=label)
        u = np.asarray(u, dtype=float)
        ok = self.inside(u)
        if np.all(ok):
            return
        idx = np.unravel_index(int(np.argmin(ok)), ok.shape)
        at = None
        if where is not None:
            at = float(np.broadcast_to(np.asarray(where, dtype=float), u.shape)[idx])
        raise self.limit_error(float(u[idx]), design=int(idx[-1]) if self.batch_shape and u.ndim
                               else None, **{label: at})
