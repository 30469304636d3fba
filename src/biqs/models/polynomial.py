"""An isolator with polynomial damping and elastic force, for studies and tests.

``D(u) = sum_i d_i u**i`` and ``G(u) = sum_i g_i u**i`` (``g_0 = 0``): the
Taylor BIQS and the SMD are special cases; a Duffing isolator is
``damping=(c,)``, ``elastic=(0, k, 0, k3)``.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_real, check_nonnegative, check_positive, plain
from ..errors import ParameterError
from .base import Isolator, polynomial_force_degree
from .biqs import _horner

__all__ = ["PolynomialIsolator"]


class PolynomialIsolator(Isolator):
    """Two masses joined by ``Q = D(u) u' + G(u)`` with polynomial ``D`` and ``G``.

    Parameters
    ----------
    m1, m2 : float
        Masses, ``> 0``.
    damping : sequence of float
        ``d_0, d_1, ...`` of ``D(u)``.
    elastic : sequence of float
        ``g_0, g_1, ...`` of ``G(u)``; ``g_0`` must be 0 (no force at rest) and
        ``g_1 > 0``.
    kb : float
        Spring to ground, ``>= 0``.
    u_range : (float, float)
        Valid range of ``u`` (unbounded by default).
    bound_names : (str, str)
        What the ends of ``u_range`` mean, for messages.

    Attributes
    ----------
    polynomial_degree : int
        Total degree of ``Q``: ``max(deg D + 1, deg G)``.
    """

    form = "polynomial"

    def __init__(self, m1: float, m2: float, damping: Sequence[float], elastic: Sequence[float],
                 kb: float = 0.0, u_range: tuple[float, float] = (-np.inf, np.inf),
                 bound_names: tuple[str, str] = ("lower end of u_range", "upper end of u_range")
                 ) -> None:
        self.m1 = np.asarray(check_positive("m1", m1))
        self.m2 = np.asarray(check_positive("m2", m2))
        self.kb = np.asarray(check_nonnegative("kb", kb))
        d = [as_real(f"damping[{i}]", v) for i, v in enumerate(damping)] or [0.0]
        g = [as_real(f"elastic[{i}]", v) for i, v in enumerate(elastic)]
        if len(g) < 2 or g[0] != 0.0:
            raise ParameterError(f"elastic must start with g_0 = 0 and give g_1, got {plain(g)}",
                                 field="elastic", value=g)
        check_positive("elastic[1]", g[1])
        self._d = tuple(np.asarray(v) for v in d)
        self._g = tuple(np.asarray(v) for v in g)
        self._dd = tuple(np.asarray(i * v) for i, v in enumerate(d) if i) or (np.asarray(0.0),)
        self._dg = tuple(np.asarray(i * v) for i, v in enumerate(g) if i)
        self._v = (np.asarray(0.0),) + tuple(np.asarray(v / (i + 1)) for i, v in enumerate(g))
        self.u_min, self.u_max = np.asarray(float(u_range[0])), np.asarray(float(u_range[1]))
        self.bound_names = (str(bound_names[0]), str(bound_names[1]))
        self.polynomial_degree = polynomial_force_degree(self._d, self._g)

    def _design_arrays(self) -> tuple[np.ndarray, ...]:
        return (self.m1, self.m2, self.kb)

    def design(self, index: int) -> "PolynomialIsolator":
        return self

    def damping(self, u: ArrayLike) -> np.ndarray:
        return _horner(self._d, np.asarray(u, dtype=float))

    def damping_slope(self, u: ArrayLike) -> np.ndarray:
        return _horner(self._dd, np.asarray(u, dtype=float))

    def elastic_force(self, u: ArrayLike) -> np.ndarray:
        return _horner(self._g, np.asarray(u, dtype=float))

    def stiffness(self, u: ArrayLike) -> np.ndarray:
        return _horner(self._dg, np.asarray(u, dtype=float))

    def potential(self, u: ArrayLike) -> np.ndarray:
        return _horner(self._v, np.asarray(u, dtype=float))
