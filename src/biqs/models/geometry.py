"""Kinematics of one BIQS layer (paper Section 2.1, Eqs. 1, 2 and 12).

All functions are vectorised: ``u`` (relative displacement ``y1 - y2``) and the
design parameters broadcast against each other with numpy rules (designs on
the last axis).  Complex ``u`` is allowed (it is used to check Taylor
coefficients by a Cauchy integral); nothing here validates the domain, see
:func:`valid_range` and :meth:`biqs.models.base.Isolator.check_u`.

With ``s(u) = l sin(theta0) - u / (2 n)`` (horizontal half-span of a rod) and
``r(u) = sqrt(l**2 - s**2)`` (its vertical projection):

* ``x   = r - l cos(theta0)``                       (Eq. 1, joint A's rise)
* ``phi = theta0 - arcsin(s / l)``                  (Eq. 2, rod rotation)
* ``dx/du = s / (2 n r)``, ``dphi/du = 1 / (2 n r)`` (Eq. 12, ``dx/dy1 = dx/du``)
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

__all__ = [
    "half_span",
    "rise",
    "vertical_projection",
    "rotation",
    "drise_du",
    "drotation_du",
    "valid_range",
]


def half_span(u: ArrayLike, n: ArrayLike, l: ArrayLike, theta0: ArrayLike) -> np.ndarray:
    """``s(u) = l sin(theta0) - u / (2 n)``."""
    return np.asarray(l) * np.sin(theta0) - np.asarray(u) / (2.0 * np.asarray(n))


def vertical_projection(u: ArrayLike, n: ArrayLike, l: ArrayLike, theta0: ArrayLike) -> np.ndarray:
    """``r(u) = sqrt(l**2 - s(u)**2)``, the rod's vertical projection."""
    s = half_span(u, n, l, theta0)
    return np.sqrt(np.asarray(l) ** 2 - s * s)


def rise(u: ArrayLike, n: ArrayLike, l: ArrayLike, theta0: ArrayLike) -> np.ndarray:
    """Vertical displacement ``x`` of the joint A, Eq. (1).

    Evaluated as ``x = (u/2n)(l sin(theta0) + s) / (r + l cos(theta0))``, equal to
    ``r - l cos(theta0)`` without its cancellation near ``u = 0``.
    """
    s0 = np.asarray(l) * np.sin(theta0)
    d = np.asarray(u) / (2.0 * np.asarray(n))
    r = vertical_projection(u, n, l, theta0)
    return d * (s0 + (s0 - d)) / (r + np.asarray(l) * np.cos(theta0))


def rotation(u: ArrayLike, n: ArrayLike, l: ArrayLike, theta0: ArrayLike) -> np.ndarray:
    """Rotation ``phi`` of rod A, Eq. (2): ``theta0 - arctan(s / r)``."""
    s = half_span(u, n, l, theta0)
    r = vertical_projection(u, n, l, theta0)
    return np.asarray(theta0) - np.arctan(s / r)


def drise_du(u: ArrayLike, n: ArrayLike, l: ArrayLike, theta0: ArrayLike) -> np.ndarray:
    """``dx/du = dx/dy1 = -dx/dy2 = s / (2 n r)``, Eq. (12)."""
    s = half_span(u, n, l, theta0)
    return s / (2.0 * np.asarray(n) * vertical_projection(u, n, l, theta0))


def drotation_du(u: ArrayLike, n: ArrayLike, l: ArrayLike, theta0: ArrayLike) -> np.ndarray:
    """``dphi/du = dphi/dy1 = -dphi/dy2 = 1 / (2 n r)``, Eq. (12)."""
    return 1.0 / (2.0 * np.asarray(n) * vertical_projection(u, n, l, theta0))


def valid_range(n: ArrayLike, l: ArrayLike, theta0: ArrayLike) -> tuple[np.ndarray, np.ndarray]:
    """Open interval of ``u`` on which the linkage exists, ``0 < s(u) < l``.

    Returns ``(u_min, u_max) = (2 n l (sin(theta0) - 1), 2 n l sin(theta0))``:
    at ``u_min`` the rods fold flat (``s = l``, the damping of Eq. 23 becomes
    infinite); at ``u_max`` they stand straight (``s = 0``), beyond which the
    formulas continue into a non-physical branch (``phi > theta0``).
    """
    span = 2.0 * np.asarray(n, dtype=float) * np.asarray(l, dtype=float)
    sin0 = np.sin(np.asarray(theta0, dtype=float))
    return span * (sin0 - 1.0), span * sin0
