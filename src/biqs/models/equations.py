"""The equations of motion of a two-mass isolator, written once (paper Eqs. 13-14 and 18).

For any :class:`~biqs.models.base.Isolator` with internal force ``Q(u, u')``
(``u = y1 - y2``)::

    m1 y1'' + Q             = F(t)                                 (Eq. 13)
    m2 y2'' - Q + kb y2     = 0                                    (Eq. 14)

and, as the first-order system of Eq. (18) with the state
``y = [y1, y2, y1', y2']``, ``y' = f(t, y)``.  Its Jacobian at a state is
:func:`tangent_matrix` (at rest it is the linear state matrix).

Without a ground spring (``kb = 0``) the pair separates into the relative
motion and the centre of mass (:class:`CentreOfMass`)::

    u''   = F / m1 - Q / m_eq,      m_eq = m1 m2 / (m1 + m2)
    y_c'' = F / (m1 + m2),          y_c  = (m1 y1 + m2 y2) / (m1 + m2)

a linear change of variables that the integrators and the Floquet analysis
use to halve their work.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Callable

import numpy as np
from numpy.typing import ArrayLike

from .base import Isolator

__all__ = ["accelerations", "state_derivative", "tangent_matrix", "dynamic_stiffness", "CentreOfMass"]


def accelerations(model: Isolator, q: ArrayLike, force: ArrayLike, y2: ArrayLike
                  ) -> tuple[np.ndarray, np.ndarray]:
    """``(y1'', y2'')`` from Eqs. (13)-(14) given the internal force ``q = Q(u, u')``.

    Parameters
    ----------
    model : Isolator
        Supplies ``m1, m2, kb`` (shape ``()`` or ``(B,)``).
    q, force, y2 : array_like
        Internal force, external force ``F`` on ``m1`` and the platform's
        displacement, broadcasting with the design axis (the last).
    """
    q = np.asarray(q)
    return (np.asarray(force) - q) / model.m1, (q - model.kb * np.asarray(y2)) / model.m2


def state_derivative(model: Isolator, forcing: Callable[[ArrayLike], ArrayLike], t: ArrayLike,
                     y: np.ndarray) -> np.ndarray:
    """Right-hand side of Eq. (18): ``d/dt [y1, y2, y1', y2']``.

    Parameters
    ----------
    y : ndarray, shape ``(4,) + S``
        The state; ``S`` broadcasts with the design axis.
    t : array_like
        Time(s), broadcasting with ``S``.

    Returns
    -------
    ndarray, shape ``(4,) + S``
    """
    y1, y2, v1, v2 = y
    a1, a2 = accelerations(model, model.force(y1 - y2, v1 - v2), forcing(t), y2)
    return np.stack(np.broadcast_arrays(v1, v2, a1, a2))


def tangent_matrix(model: Isolator, dq_du: ArrayLike, dq_ddu: ArrayLike) -> np.ndarray:
    """Jacobian of Eq. (18) with respect to ``[y1, y2, y1', y2']``.

    Parameters
    ----------
    dq_du, dq_ddu : array_like
        ``dQ/du`` and ``dQ/du'`` at the state (any shape broadcasting with the
        model's parameters).  At rest they are ``G'(0)`` and ``D(0)``, which
        gives the linear state matrix.

    Returns
    -------
    ndarray, shape ``S + (4, 4)``
        ``S`` the broadcast shape of the inputs and the parameters.
    """
    k, c = np.asarray(dq_du, dtype=float), np.asarray(dq_ddu, dtype=float)
    m1, m2, kb = (np.asarray(x, dtype=float) for x in (model.m1, model.m2, model.kb))
    A = np.zeros(np.broadcast_shapes(k.shape, c.shape, m1.shape, m2.shape, kb.shape) + (4, 4))
    A[..., 0, 2] = A[..., 1, 3] = 1.0
    A[..., 2, 0], A[..., 2, 1] = -k / m1, k / m1
    A[..., 2, 2], A[..., 2, 3] = -c / m1, c / m1
    A[..., 3, 0], A[..., 3, 1] = k / m2, -(k + kb) / m2
    A[..., 3, 2], A[..., 3, 3] = c / m2, -c / m2
    return A


def dynamic_stiffness(model: Isolator, s: ArrayLike, dq_du: ArrayLike, dq_ddu: ArrayLike
                      ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The linearised Eq. (18) in the Laplace domain: ``Z(s) = M s^2 + C s + K``.

    With the internal force linearised as ``Q ~ dq_du u + dq_ddu u'``, the
    forced motion ``F = A e^{st}`` has amplitudes ``Z [Y1, Y2] = [A, 0]``.

    Parameters
    ----------
    model : Isolator
    s : array_like
        Laplace variable, e.g. ``1j * omega``, shape ``(P,)`` or broadcastable.
    dq_du, dq_ddu : array_like
        Stiffness ``dQ/du`` and damping ``dQ/du'`` of the linearisation.

    Returns
    -------
    Z11, Z12, Z22 : ndarray
        The entries of the symmetric 2x2 matrix ``Z`` (``Z21 = Z12``).
    """
    s = np.asarray(s)
    q = np.asarray(dq_ddu) * s + np.asarray(dq_du)
    return model.m1 * s**2 + q, -q, model.m2 * s**2 + q + model.kb


@dataclass(frozen=True)
class CentreOfMass:
    """Relative and centre-of-mass coordinates of a free pair (``kb = 0``).

    Attributes
    ----------
    m1, m2 : ndarray, shape ``()`` or ``(B,)``
        The masses.
    """

    m1: np.ndarray
    m2: np.ndarray

    @classmethod
    def of(cls, model: Isolator) -> "CentreOfMass":
        """The split of ``model`` (whose ``kb`` must be 0: it is not checked here)."""
        return cls(np.asarray(model.m1, dtype=float), np.asarray(model.m2, dtype=float))

    @cached_property
    def total_mass(self) -> np.ndarray:
        """``M = m1 + m2``."""
        return self.m1 + self.m2

    @cached_property
    def reduced_mass(self) -> np.ndarray:
        """``m_eq = m1 m2 / (m1 + m2)``."""
        return self.m1 * self.m2 / self.total_mass

    @cached_property
    def weights(self) -> tuple[np.ndarray, np.ndarray]:
        """``(m2 / M, m1 / M)``: ``y1 = y_c + (m2/M) u`` and ``y2 = y_c - (m1/M) u``."""
        return self.m2 / self.total_mass, self.m1 / self.total_mass

    def relative_acceleration(self, q: ArrayLike, force: ArrayLike = 0.0) -> np.ndarray:
        """``u'' = F / m1 - Q / m_eq``."""
        return force / self.m1 - q / self.reduced_mass

    def centre_acceleration(self, force: ArrayLike) -> np.ndarray:
        """``y_c'' = F / M``."""
        return force / self.total_mass

    def split(self, y: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``(u, u', y_c, y_c')`` of a state ``[y1, y2, y1', y2']`` (first axis)."""
        y1, y2, v1, v2 = y
        M = self.total_mass
        return y1 - y2, v1 - v2, (self.m1 * y1 + self.m2 * y2) / M, (self.m1 * v1 + self.m2 * v2) / M

    def join(self, relative: np.ndarray, common: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """``(x1, x2)`` of the two masses from a relative and a common part.

        Works for displacements, velocities and accelerations alike: ``x1 = x_c +
        (m2/M) x_rel`` and ``x2 = x_c - (m1/M) x_rel``.
        """
        w1, w2 = self.weights
        first = np.multiply(relative, w1)
        first += common
        second = np.multiply(relative, -w2)
        second += common
        return first, second

    def relative_tangent_matrix(self, dq_du: ArrayLike, dq_ddu: ArrayLike) -> np.ndarray:
        """Jacobian of ``[u, u']' = [u', -Q / m_eq]`` (shape ``S + (2, 2)``)."""
        k, c = np.asarray(dq_du, dtype=float), np.asarray(dq_ddu, dtype=float)
        meq = self.reduced_mass
        A = np.zeros(np.broadcast_shapes(k.shape, c.shape, meq.shape) + (2, 2))
        A[..., 0, 1] = 1.0
        A[..., 1, 0] = -k / meq
        A[..., 1, 1] = -c / meq
        return A
