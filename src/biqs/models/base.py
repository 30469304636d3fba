"""The isolator contract shared by every model.

An isolator is a two-mass system: the capture mechanism ``m1`` (coordinate
``y1``, forced by ``F(t)``) and the platform ``m2`` (``y2``, optionally tied to
the ground by ``kb``), joined by an internal force ``Q(u, u')`` of the relative
displacement ``u = y1 - y2`` (and, optionally, an inerter ``b``)::

    m1 y1'' + b (y1'' - y2'') + Q(u, u')         = F(t)
    m2 y2'' - b (y1'' - y2'') - Q(u, u') + kb y2 = 0

that is ``M y'' + ... `` with the mass matrix ``M = [[m1 + b, -b], [-b, m2 + b]]``
(:attr:`Isolator.mass_matrix`).  The inerter is written once, here and in
:mod:`biqs.models.equations`; every concept has it (keyword ``inerter``, 0 by default)
and every solver takes it from the contract.

Every solver of :mod:`biqs.solvers` works on this contract alone, so that every
concept (the BIQS forms, the SMD, polynomial isolators, ...) shares all the
machinery.  A model writes its physics **once**, as a :class:`ForceLaw`: two
plain functions of the packed constants ``p`` of a design (:attr:`Isolator.constants`)
and of ``(u, u')``, which run on numpy arrays as they are and which every
compiled kernel takes as its force (:mod:`biqs._jit`).

Designs are vectorised: each parameter is a numpy array of shape ``()`` (one
design) or ``(B,)`` (a batch of ``B`` designs), and broadcasts against states
whose *last* axis is the design axis.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike

from ..errors import GeometryLimitError, ParameterError

__all__ = ["Isolator", "ForceLaw", "LAWS", "polynomial_force_degree"]

#: Every force law made in this process, by name (``biqs warmup`` compiles their kernels).
LAWS: dict[str, "ForceLaw"] = {}


@dataclass(frozen=True)
class ForceLaw:
    """A model's internal force ``Q(u, u')``, written once.

    Attributes
    ----------
    name : str
        What the law is (messages, the names of compiled kernels).
    force : callable ``force(p, u, du) -> Q``
        The internal force.
    derivatives : callable ``derivatives(p, u, du) -> (dQ/du, dQ/du')``
        Its partial derivatives.
    sizes : tuple of int
        The lengths ``P`` of ``p`` that its models pack.  The compiled RK4
        unrolls its loops over ``p`` and so is compiled for each length:
        ``biqs warmup`` compiles it for these, and another length compiles at
        its first use.

    Notes
    -----
    ``p`` holds the constants of the law, ``p[0], p[1], ...``: in numpy, each
    ``p[i]`` is an array over designs (shape ``()`` or ``(B,)``) that
    broadcasts against ``u`` and ``du`` (designs on their last axis); in a
    compiled kernel ``p`` is one design's row of floats and ``u``, ``du`` are
    floats.  Both functions use only arithmetic, numpy's elementwise functions
    (``np.sqrt``, ``np.exp``, ...), indexing of ``p`` and loops over its length,
    so that the same source serves both (numba compiles it into each kernel).
    """

    name: str
    force: Callable
    derivatives: Callable
    sizes: tuple[int, ...] = ()

    def __post_init__(self) -> None:
        LAWS.setdefault(self.name, self)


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


#: Gauss-Legendre nodes and weights on [0, 1] for :meth:`Isolator.potential` (exact for
#: polynomial forces of degree up to 31).
_GL_NODES, _GL_WEIGHTS = np.polynomial.legendre.leggauss(16)
_GL_NODES, _GL_WEIGHTS = 0.5 * (_GL_NODES + 1.0), 0.5 * _GL_WEIGHTS


def _full(x: ArrayLike, shape: tuple[int, ...]) -> np.ndarray:
    """``x`` as a writable float array of ``shape`` (a law's constant derivative is a scalar)."""
    x = np.asarray(x)
    x = x if x.dtype.kind in "fc" else x.astype(float)
    return x if x.shape == shape else np.array(np.broadcast_to(x, shape))


class Isolator(ABC):
    """Base class of the isolator models (see the module docstring).

    A subclass sets the class attribute :attr:`law` and the array attributes
    ``m1, m2, kb, u_min, u_max`` (and ``b`` if it has an inerter), sets
    :attr:`bound_names` and :attr:`polynomial_degree`, and implements
    :meth:`_constants` (the law's ``p``), :meth:`_design_arrays` and
    :meth:`design`.  Everything else (the force on numpy arrays, its
    derivatives, the linearisation, the elastic energy, the range checks) is
    derived here from the law.

    Attributes
    ----------
    law : ForceLaw
        The internal force ``Q(u, u')`` and its derivatives.
    m1, m2, kb : ndarray, shape ``()`` or ``(B,)``
        Masses and the ground spring of the two-mass system.
    b : ndarray, shape ``()`` or ``(B,)``
        The inerter between the masses, kg (0: none): the force ``b u''``
        (:attr:`inerter` is the same array under its keyword's name).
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
        exact (:func:`biqs.solvers.hb.basis.default_samples`).
    """

    law: ForceLaw            # a class attribute, or per instance (a custom law)
    m1: np.ndarray
    m2: np.ndarray
    kb: np.ndarray
    b: np.ndarray = np.asarray(0.0)
    u_min: np.ndarray
    u_max: np.ndarray
    bound_names: tuple[str, str] = ("lower limit", "upper limit")
    #: What the valid range of ``u`` is, for messages ("the linkage's valid range" of a BIQS).
    range_name: str = "the isolator's stroke"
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

    # ---------------------------------------------------------------- masses
    @property
    def inerter(self) -> np.ndarray:
        """The inerter ``b`` (kg) between the masses, shape ``()`` or ``(B,)``."""
        return self.b

    @property
    def has_inerter(self) -> bool:
        """Whether any design has an inerter (``b != 0``): the solvers take the
        inerter's terms only then, so that a model without one computes exactly what it
        computes without them."""
        return bool(np.any(np.asarray(self.b) != 0.0))

    @property
    def mass_matrix(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(M11, M12, M22)`` of the symmetric mass matrix ``M = [[m1 + b, -b], [-b, m2 + b]]``
        (each of shape ``batch_shape``)."""
        b = np.asarray(self.b, dtype=float)
        shape = self.batch_shape
        return tuple(np.broadcast_to(np.asarray(x, dtype=float), shape).copy()
                     for x in (self.m1 + b, -b, self.m2 + b))

    # --------------------------------------------------------------- physics
    @abstractmethod
    def _constants(self) -> tuple[ArrayLike, ...]:
        """The law's constants ``p[0], p[1], ...``, each of shape ``()`` or ``(B,)``."""

    @cached_property
    def constants(self) -> np.ndarray:
        """The law's ``p``: shape ``(P,) + batch_shape`` (read-only)."""
        p = np.stack(np.broadcast_arrays(*(np.asarray(c, dtype=float)
                                           for c in self._constants()),
                                         np.zeros(self.batch_shape))[:-1])
        p.flags.writeable = False
        return p

    @cached_property
    def packed_constants(self) -> np.ndarray:
        """The law's ``p`` of each design as a row, ``(B, P)`` C-contiguous (``B = 1`` for
        one design): what the compiled kernels read."""
        p = self.constants.reshape(self.constants.shape[0], -1)
        rows = np.ascontiguousarray(p.T)
        rows.flags.writeable = False
        return rows

    def force(self, u: ArrayLike, du: ArrayLike) -> np.ndarray:
        """Internal force ``Q(u, u')``."""
        return self.law.force(self.constants, np.asarray(u), du)

    def force_derivatives(self, u: ArrayLike, du: ArrayLike
                          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(Q, dQ/du, dQ/du')`` at ``(u, u')``."""
        u = np.asarray(u)
        q = self.law.force(self.constants, u, du)
        dq_du, dq_ddu = self.law.derivatives(self.constants, u, du)
        shape = np.broadcast_shapes(u.shape, np.shape(du), self.batch_shape)
        return tuple(_full(x, shape) for x in (q, dq_du, dq_ddu))

    def elastic_force(self, u: ArrayLike) -> np.ndarray:
        """The conservative part ``G(u) = Q(u, 0)``."""
        u = np.asarray(u)
        return self.law.force(self.constants, u, np.zeros_like(u))

    def stiffness(self, u: ArrayLike) -> np.ndarray:
        """Tangent stiffness ``dG/du = dQ/du (u, 0)``."""
        u = np.asarray(u)
        dq_du, _ = self.law.derivatives(self.constants, u, np.zeros_like(u))
        return _full(dq_du, np.broadcast_shapes(u.shape, self.batch_shape))

    def damping(self, u: ArrayLike) -> np.ndarray:
        """Damping coefficient ``dQ/du' (u, 0)``: ``D(u)`` of a force ``D(u) u' + G(u)``."""
        u = np.asarray(u)
        _, dq_ddu = self.law.derivatives(self.constants, u, np.zeros_like(u))
        return _full(dq_ddu, np.broadcast_shapes(u.shape, self.batch_shape))

    def potential(self, u: ArrayLike) -> np.ndarray:
        """Elastic energy ``V(u) = int_0^u G`` (``V(0) = 0``), by 16-point Gauss-Legendre.

        Exact for polynomial forces of degree up to 31; a model with a closed form
        may override it.
        """
        u = np.asarray(u)
        nodes = u[..., None] * _GL_NODES
        values = np.moveaxis(self.elastic_force(np.moveaxis(nodes, -1, 0)), 0, -1)
        return u * np.sum(values * _GL_WEIGHTS, axis=-1)

    @property
    def linear_damping(self) -> np.ndarray:
        """``dQ/du'`` at rest: the damping of the linearised isolator."""
        zero = np.zeros(self.batch_shape)
        return _full(self.law.derivatives(self.constants, zero, zero)[1], self.batch_shape)

    @property
    def linear_stiffness(self) -> np.ndarray:
        """``dQ/du`` at rest: the stiffness of the linearised isolator."""
        zero = np.zeros(self.batch_shape)
        return _full(self.law.derivatives(self.constants, zero, zero)[0], self.batch_shape)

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
        message = (f"u = y1 - y2{at} reaches u = {u:.6g}, outside {self.range_name} "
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
        u = np.asarray(u)
        ok = self.inside(u)
        if np.all(ok):
            return
        idx = np.unravel_index(int(np.argmin(ok)), ok.shape)
        at = None
        if where is not None:
            at = float(np.broadcast_to(np.asarray(where, dtype=float), u.shape)[idx])
        raise self.limit_error(float(u[idx]), design=int(idx[-1]) if self.batch_shape and u.ndim
                               else None, **{label: at})
