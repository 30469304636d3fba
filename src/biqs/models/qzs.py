"""The three-spring quasi-zero-stiffness (QZS) isolator of Carrella, Brennan & Waters.

A. Carrella, M. J. Brennan, T. P. Waters, "Static analysis of a passive
vibration isolator with quasi-zero-stiffness characteristic", J. Sound Vib.
301 (2007) 678-689.  A spring ``kv`` along the line of motion acts in parallel
with two oblique springs ``ko`` of free length ``L0`` whose far ends are fixed
at the distance ``a`` on either side of the line of motion; at ``u = 0`` the
oblique springs lie across it (length ``a < L0``: compressed), so that their
axial components cancel and their negative stiffness offsets part of ``kv``.
With a damper ``Cd`` in parallel, the internal force is (exact, not a
polynomial)::

    Q(u, u') = kv u + 2 ko u (1 - L0 / sqrt(u**2 + a**2)) + Cd u'
    K(u)     = dQ/du = kv + 2 ko (1 - L0 a**2 / (u**2 + a**2)**(3/2))
    K(0)     = kv + 2 ko (1 - L0/a)          (linear stiffness, >= 0 required)

The QZS condition ``kv = 2 ko (L0/a - 1)`` makes ``K(0) = 0``; near it the force
is the cubic ``Q ~ K(0) u + (ko L0 / a**3) u**3`` (from ``1/sqrt(u**2 + a**2) =
(1/a)(1 - u**2/(2 a**2) + ...)``), the paper's cubic approximation.  In the
paper's non-dimensional variables ``x = u/L0``, ``gamma = a/L0`` (``= cos theta0``,
the springs' inclination when unloaded) and ``alpha = ko/kv``, the force is
``Q/(kv L0) = x + 2 alpha x (1 - 1/sqrt(x**2 + gamma**2))`` and the QZS condition
``alpha = gamma / (2 (1 - gamma))``.  ``K(u)`` is smallest at ``u = 0``, so a
design stable at rest (``K(0) >= 0``) has one equilibrium.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .base import ForceLaw
from .parameters import INERTER, KB, M1, M2, NONNEGATIVE, POSITIVE, DeclaredIsolator, Parameter

__all__ = ["QZS", "QZS_LAW", "qzs_kv", "QZS_TOLERANCE"]

#: A linear stiffness ``K(0)`` negative by at most this fraction of ``2 ko L0 / a`` (the
#: oblique springs' negative stiffness) is rounding of the QZS condition: it counts as 0.
QZS_TOLERANCE = 1e-9


def qzs_force(p, u, du):
    """``Q = K(0) u + (2 ko L0/a) u**3 / (s (s + a)) + Cd u'``, ``s = sqrt(u**2 + a**2)``.

    ``p = (K(0), 2 ko L0 / a, a**2, a, Cd)``.  The same function as the module's
    ``kv u + 2 ko u (1 - L0/s)``, written with ``1/a - 1/s = u**2 / (a s (s + a))``
    so that it has no cancellation of the terms ``kv u`` and ``2 ko u (1 - L0/a)``
    (equal and opposite at the QZS condition).
    """
    s = np.sqrt(u * u + p[2])
    return p[0] * u + p[1] * (u * u * u) / (s * (s + p[3])) + p[4] * du


def qzs_derivatives(p, u, du):
    """``(dQ/du, dQ/du')``: ``K(u) = K(0) + (2 ko L0/a) u**2 (s**2 + a s + a**2) / (s**3 (s + a))``
    (``K(u) - K(0) = 2 ko L0 (1/a - a**2/s**3)`` without cancellation) and ``Cd``."""
    s = np.sqrt(u * u + p[2])
    stiffness = p[0] + p[1] * (u * u) * (s * s + p[3] * s + p[2]) / (s * s * s * (s + p[3]))
    return stiffness, p[4] + 0.0 * u


#: The exact three-spring force (module docstring).
QZS_LAW = ForceLaw("qzs", qzs_force, qzs_derivatives, sizes=(5,))


def qzs_kv(ko: ArrayLike, L0: ArrayLike, a: ArrayLike) -> np.ndarray:
    """The vertical stiffness of the QZS condition, ``kv = 2 ko (L0/a - 1)`` (N/m).

    With it the linear stiffness ``kv + 2 ko (1 - L0/a)`` is zero (and
    :class:`QZS` takes it as exactly zero).

    Examples
    --------
    >>> float(qzs_kv(600.0, 0.1, 0.05))
    1200.0
    """
    return 2.0 * np.asarray(ko, dtype=float) * (np.asarray(L0, dtype=float) / a - 1.0)


class QZS(DeclaredIsolator):
    """Carrella's three-spring quasi-zero-stiffness isolator between two free masses.

    Parameters
    ----------
    m1, m2 : float or array of shape (B,)
        Capture-mechanism and platform masses, kg, ``> 0``.
    kv : float or array
        The spring along the line of motion, N/m, ``>= 0``.
    ko : float or array
        Each of the two oblique springs, N/m, ``>= 0``.
    L0 : float or array
        Free length of the oblique springs, m, ``> 0``.
    a : float or array
        Distance of their far ends from the line of motion, m, ``0 < a <= L0``
        (``a/L0 = cos theta0``, their inclination when unloaded).
    Cd : float or array
        Linear damper, N s/m, ``>= 0``.
    kb : float or array
        Spring from the platform to the ground, N/m, ``>= 0`` (0 in space).
    inerter : float or array
        Inerter ``b`` between the masses, kg, ``>= 0`` (the force ``b u''``).
    u_range : (float, float)
        The physical stroke ``lo < u < hi`` (unbounded by default); solvers stop at it.
    bound_names : (str, str)
        What its ends are, for messages.

    Raises
    ------
    ParameterError
        A parameter out of its domain, ``a > L0``, or a design unstable at rest
        (``kv + 2 ko (1 - L0/a) < 0``: ``kv`` below the QZS condition).

    Notes
    -----
    The force and its derivatives are the module's, exact (``polynomial_degree``
    is None).  At the QZS condition the linear natural frequencies are both 0.

    Examples
    --------
    >>> iso = QZS()
    >>> round(float(iso.linear_stiffness), 9)          # 1000 + 1200 (1 - 0.1/0.06)
    200.0
    >>> quasi_zero = QZS(kv=qzs_kv(600.0, 0.1, 0.06))
    >>> float(quasi_zero.linear_stiffness)
    0.0
    """

    law = QZS_LAW
    polynomial_degree = None
    DESIGN_PARAMETERS = (
        M1, M2,
        Parameter("kv", "N/m", 1000.0, "spring along the line of motion", NONNEGATIVE),
        Parameter("ko", "N/m", 600.0, "each of the two oblique springs", NONNEGATIVE),
        Parameter("L0", "m", 0.1, "free length of the oblique springs", POSITIVE),
        Parameter("a", "m", 0.06, "distance of the oblique springs' far ends from the line of "
                  "motion (a <= L0)", POSITIVE),
        Parameter("Cd", "N s/m", 4.0, "linear damper", NONNEGATIVE),
        KB,
        INERTER,
    )
    DESIGN_OPTIONS = ("u_range",)

    def __init__(self, m1: ArrayLike = 2.0, m2: ArrayLike = 100.0, kv: ArrayLike = 1000.0,
                 ko: ArrayLike = 600.0, L0: ArrayLike = 0.1, a: ArrayLike = 0.06,
                 Cd: ArrayLike = 4.0, kb: ArrayLike = 0.0, inerter: ArrayLike = 0.0, *,
                 u_range: tuple[float, float] = (-np.inf, np.inf),
                 bound_names: tuple[str, str] = ("lower end of the stroke",
                                                 "upper end of the stroke")) -> None:
        shape = self._set_parameters(dict(m1=m1, m2=m2, kv=kv, ko=ko, L0=L0, a=a, Cd=Cd, kb=kb,
                                            inerter=inerter))
        self._set_range(u_range, bound_names, shape)

    @classmethod
    def design_errors(cls, values, **options) -> np.ndarray:
        """``a > L0``, and a design unstable at rest (``kv`` below the QZS condition)."""
        shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
        kv, ko, L0, a = (np.broadcast_to(np.asarray(values[k], dtype=float), shape).reshape(-1)
                         for k in ("kv", "ko", "L0", "a"))
        qzs = qzs_kv(ko, L0, a)
        too_far = a > L0
        unstable = ~too_far & (kv - qzs < -QZS_TOLERANCE * 2.0 * ko * L0 / a)
        errors = np.full(kv.shape, "", dtype=object)
        for i in np.flatnonzero(too_far):
            errors[i] = (f"a must be <= L0 (the oblique springs' far ends lie within their free "
                         f"length of the line of motion), got a = {float(a[i])!r}, "
                         f"L0 = {float(L0[i])!r}")
        for i in np.flatnonzero(unstable):
            errors[i] = (f"the QZS isolator is unstable at rest: its linear stiffness "
                         f"kv + 2 ko (1 - L0/a) = {float(kv[i] - qzs[i]):.6g} N/m is negative; "
                         f"kv must be at least the QZS condition kv = 2 ko (L0/a - 1) = "
                         f"{float(qzs[i]):.6g} N/m, got kv = {float(kv[i])!r}")
        return errors.reshape(shape)

    def _options(self) -> dict:
        return {"u_range": self.u_range, "bound_names": self.bound_names}

    @property
    def qzs_kv(self) -> np.ndarray:
        """``2 ko (L0/a - 1)``: the ``kv`` that would make this design quasi-zero-stiff."""
        return qzs_kv(self.ko, self.L0, self.a)

    @property
    def cubic_stiffness(self) -> np.ndarray:
        """``ko L0 / a**3`` (N/m**3): the cubic term of the force near ``u = 0``."""
        return self.ko * self.L0 / self.a**3

    def _constants(self) -> tuple:
        linear = np.maximum(self.kv - self.qzs_kv, 0.0)      # rounding of the QZS condition: 0
        return (linear, 2.0 * self.ko * self.L0 / self.a, self.a * self.a, self.a, self.Cd)

    def potential(self, u: ArrayLike) -> np.ndarray:
        """Spring energy ``V = kv u**2/2 + ko ((s - L0)**2 - (a - L0)**2)``, ``s = sqrt(u**2 + a**2)``.

        Written as ``kv u**2/2 + ko u**2 (s + a - 2 L0) / (s + a)`` (``s - a = u**2/(s + a)``).
        """
        u = np.asarray(u, dtype=float)
        s = np.sqrt(u * u + self.a * self.a)
        return 0.5 * self.kv * u * u + self.ko * u * u * (s + self.a - 2.0 * self.L0) / (s + self.a)
