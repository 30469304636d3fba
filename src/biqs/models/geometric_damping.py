"""Geometric nonlinear damping: dampers across the line of motion (Tang & Brennan).

B. Tang, M. J. Brennan, "A comparison of two nonlinear damping mechanisms in a
vibration isolator", J. Sound Vib. 332 (2013) 510-520.  An axial spring ``k``
and damper ``Cd`` act in parallel with two dampers ``ch`` of length ``lh`` that
lie across the line of motion at ``u = 0`` (their far ends fixed at the distance
``lh`` on either side).  A damper's extension rate is ``u u' / sqrt(u**2 + lh**2)``
and its force acts along it, whose axial part is ``u / sqrt(u**2 + lh**2)`` of
it; the two together give::

    Q(u, u') = k u + Cd u' + 2 ch u**2 u' / (u**2 + lh**2)
    D(u)     = dQ/du' = Cd + 2 ch u**2 / (u**2 + lh**2)     (equivalent damping)

``D`` rises from ``Cd`` at rest to ``Cd + 2 ch`` for ``|u| >> lh``: the dampers
hardly act on small vibrations and fully on large ones.  Over a cycle of
``u = U cos(omega t)`` they dissipate ``pi omega U**2 c_eq`` with the harmonic
equivalent damping (the integral of ``D(u) u'**2`` over the cycle)::

    c_eq(U) = Cd + 2 ch (1 + 2 b**2 - 2 b sqrt(1 + b**2)),   b = lh / U

which tends to ``Cd + ch U**2 / (2 lh**2)`` for ``U << lh`` and to ``Cd + 2 ch``
for ``U >> lh``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from .base import ForceLaw
from .parameters import INERTER, KB, M1, M2, NONNEGATIVE, POSITIVE, DeclaredIsolator, Parameter

__all__ = ["GeometricDamping", "GEOMETRIC_DAMPING_LAW"]


def geometric_damping_force(p, u, du):
    """``Q = k u + (Cd + 2 ch u**2 / (u**2 + lh**2)) u'``; ``p = (k, Cd, 2 ch, lh**2)``."""
    u2 = u * u
    return p[0] * u + (p[1] + p[2] * u2 / (u2 + p[3])) * du


def geometric_damping_derivatives(p, u, du):
    """``(dQ/du, dQ/du')``: ``k + 4 ch lh**2 u u' / (u**2 + lh**2)**2`` and ``D(u)``."""
    u2 = u * u
    r = u2 + p[3]
    return p[0] + 2.0 * p[2] * p[3] * u * du / (r * r), p[1] + p[2] * u2 / r


#: The force of the axial spring and damper with the two transverse dampers.
GEOMETRIC_DAMPING_LAW = ForceLaw("geometric-damping", geometric_damping_force,
                                 geometric_damping_derivatives, sizes=(4,))


class GeometricDamping(DeclaredIsolator):
    """Tang & Brennan's isolator with geometric nonlinear damping, between two free masses.

    Parameters
    ----------
    m1, m2 : float or array of shape (B,)
        Capture-mechanism and platform masses, kg, ``> 0``.
    k : float or array
        Axial spring, N/m, ``>= 0``.
    Cd : float or array
        Axial (linear) damper, N s/m, ``>= 0``.
    ch : float or array
        Each of the two transverse dampers, N s/m, ``>= 0``.
    lh : float or array
        Their length at rest (the distance of their far ends from the line of
        motion), m, ``> 0``.
    kb : float or array
        Spring from the platform to the ground, N/m, ``>= 0`` (0 in space).
    inerter : float or array
        Inerter ``b`` between the masses, kg, ``>= 0`` (the force ``b u''``).
    u_range : (float, float)
        The physical stroke (unbounded by default).
    bound_names : (str, str)
        What its ends are, for messages.

    Notes
    -----
    ``Q`` is rational in ``u``: ``polynomial_degree`` is None.  The linearised
    isolator has stiffness ``k`` and damping ``Cd`` (the transverse dampers act
    at second order only).

    Examples
    --------
    >>> iso = GeometricDamping()
    >>> float(iso.linear_damping), round(float(iso.damping(10.0)), 3)   # Cd, then ~ Cd + 2 ch
    (0.5, 40.499)
    """

    law = GEOMETRIC_DAMPING_LAW
    polynomial_degree = None
    DESIGN_PARAMETERS = (
        M1, M2,
        Parameter("k", "N/m", 1200.0, "axial spring", NONNEGATIVE),
        Parameter("Cd", "N s/m", 0.5, "axial linear damper", NONNEGATIVE),
        Parameter("ch", "N s/m", 20.0, "each of the two dampers across the line of motion",
                  NONNEGATIVE),
        Parameter("lh", "m", 0.05, "length of the transverse dampers at rest", POSITIVE),
        KB,
        INERTER,
    )
    DESIGN_OPTIONS = ("u_range",)

    def __init__(self, m1: ArrayLike = 2.0, m2: ArrayLike = 100.0, k: ArrayLike = 1200.0,
                 Cd: ArrayLike = 0.5, ch: ArrayLike = 20.0, lh: ArrayLike = 0.05,
                 kb: ArrayLike = 0.0, inerter: ArrayLike = 0.0, *,
                 u_range: tuple[float, float] = (-np.inf, np.inf),
                 bound_names: tuple[str, str] = ("lower end of the stroke",
                                                 "upper end of the stroke")) -> None:
        shape = self._set_parameters(dict(m1=m1, m2=m2, k=k, Cd=Cd, ch=ch, lh=lh, kb=kb,
                                            inerter=inerter))
        self._set_range(u_range, bound_names, shape)

    def _options(self) -> dict:
        return {"u_range": self.u_range, "bound_names": self.bound_names}

    def _constants(self) -> tuple:
        return (self.k, self.Cd, 2.0 * self.ch, self.lh * self.lh)

    def equivalent_damping(self, u: ArrayLike) -> np.ndarray:
        """``D(u) = Cd + 2 ch u**2 / (u**2 + lh**2)`` (N s/m), designs on the last axis of ``u``."""
        return self.damping(u)

    def harmonic_equivalent_damping(self, amplitude: ArrayLike) -> np.ndarray:
        """``c_eq(U) = Cd + 2 ch (1 + 2 b**2 - 2 b sqrt(1 + b**2))``, ``b = lh / U`` (N s/m).

        The viscous damper that dissipates as much over a cycle of ``u = U cos(omega t)``
        (module docstring); ``c_eq(0) = Cd``.  Written as
        ``Cd + 2 ch / (1 + 2 b**2 + 2 b sqrt(1 + b**2))`` (the same number without the
        cancellation of ``2 b**2`` against ``2 b sqrt(1 + b**2)`` at small ``U``).
        """
        U = np.abs(np.asarray(amplitude, dtype=float))
        with np.errstate(divide="ignore", over="ignore"):      # U = 0: b = inf, factor 0
            b = self.lh / U
            factor = 1.0 / (1.0 + 2.0 * b * b + 2.0 * b * np.sqrt(1.0 + b * b))
        return self.Cd + 2.0 * self.ch * factor

    def potential(self, u: ArrayLike) -> np.ndarray:
        """Spring energy ``k u**2 / 2``."""
        u = np.asarray(u, dtype=float)
        return 0.5 * self.k * u * u
