"""A polynomial isolator: ``Q = D(u) u' + G(u)`` with polynomial ``D`` and ``G``.

``D(u) = sum_i d_i u**i`` and ``G(u) = sum_i g_i u**i`` (``g_0 = 0``).  The
Taylor forms of the BIQS (Eqs. 19-20) and the SMD (Eqs. 25-26) are special
cases and share its law (:data:`POLYNOMIAL_LAW`); a Duffing isolator is
``Polynomial(m1, m2, damping=(c,), elastic=(0, k, 0, k3))``.

As design parameters (the concept catalogue, TOML files) the coefficients are
named ``c0, c1, ...`` (``D``'s, N s/m**(i+1)) and ``k1, k2, ...`` (``G``'s,
N/m**i); by default ``c0 = 1`` N s/m and ``k1 = 1200`` N/m (the linear part of
the examples' Duffing isolator) and every other coefficient is 0.
"""

from __future__ import annotations

import re
from typing import Any, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_real_array, check_nonnegative, check_positive, plain
from ..errors import ParameterError
from .base import ForceLaw, Isolator, polynomial_force_degree
from .parameters import INERTER, KB, M1, M2, NONNEGATIVE, REAL, Declared, Parameter

__all__ = ["Polynomial", "POLYNOMIAL_LAW", "COEFFICIENT_COUNTS", "polynomial_constants"]


def polynomial_force(p, u, du):
    """``D(u) u' + G(u)`` by Horner's rule; ``p = (d_0..d_{n-1}, g_0..g_{n-1})``."""
    n = len(p) // 2
    damping = p[n - 1]
    elastic = p[2 * n - 1]
    for i in range(n - 2, -1, -1):
        damping = damping * u + p[i]
        elastic = elastic * u + p[n + i]
    return damping * du + elastic


def polynomial_derivatives(p, u, du):
    """``(D'(u) u' + G'(u), D(u))``: Horner's rule carried with the derivative."""
    n = len(p) // 2
    damping = p[n - 1]
    elastic = p[2 * n - 1]
    damping_slope = 0.0 * u
    stiffness = 0.0 * u
    for i in range(n - 2, -1, -1):
        damping_slope = damping_slope * u + damping
        damping = damping * u + p[i]
        stiffness = stiffness * u + elastic
        elastic = elastic * u + p[n + i]
    return damping_slope * du + stiffness, damping + 0.0 * u


#: The coefficient counts of ``D`` and ``G`` that the law's kernels are compiled for: the
#: SMD's (2) and the Taylor BIQS's (5).  A polynomial with fewer pads up to the next
#: (zeros of higher order change no value), so that it runs the same compiled kernels.
COEFFICIENT_COUNTS = (2, 5)

#: The law of every polynomial isolator (the Taylor BIQS, the SMD, :class:`Polynomial`).
POLYNOMIAL_LAW = ForceLaw("polynomial", polynomial_force, polynomial_derivatives,
                          sizes=tuple(2 * n for n in COEFFICIENT_COUNTS))


def polynomial_constants(damping: Sequence[ArrayLike], elastic: Sequence[ArrayLike]
                         ) -> tuple[ArrayLike, ...]:
    """The law's ``p`` for the coefficients of ``D`` and ``G``, each padded with zeros to the
    same length: the next of :data:`COEFFICIENT_COUNTS` (or their own beyond)."""
    n = max(len(damping), len(elastic), 1)
    n = next((count for count in COEFFICIENT_COUNTS if count >= n), n)
    zero = 0.0
    return (tuple(damping) + (zero,) * (n - len(damping))
            + tuple(elastic) + (zero,) * (n - len(elastic)))


_COEFFICIENT = re.compile(r"(c|k)([0-9]+)")


def _coefficient_parameter(name: str) -> Parameter | None:
    """The parameter ``c<i>`` (``D``'s ``u**i``) or ``k<i>`` (``G``'s ``u**i``, ``i >= 1``), or None."""
    match = _COEFFICIENT.fullmatch(name)
    if match is None or (match[1] == "k" and int(match[2]) == 0) or match[2] != str(int(match[2])):
        return None
    i = int(match[2])
    if match[1] == "c":
        return Parameter(name, f"N s/m^{i + 1}" if i else "N s/m", 0.0,
                         f"damping coefficient of u^{i} in D(u)", REAL)
    return Parameter(name, f"N/m^{i}" if i > 1 else "N/m", 0.0,
                     f"stiffness coefficient of u^{i} in G(u)", NONNEGATIVE if i == 1 else REAL)


#: The design parameters besides the coefficients.
_MASSES = (M1, M2,
           KB,
           INERTER)
#: Defaults of ``c0`` (N s/m) and ``k1`` (N/m): the linear part of the examples' Duffing isolator.
_DEFAULT_C0, _DEFAULT_K1 = 1.0, 1200.0


class Polynomial(Declared, Isolator):
    """Two masses joined by ``Q = D(u) u' + G(u)`` with polynomial ``D`` and ``G``.

    Parameters
    ----------
    m1, m2 : float or array of shape (B,)
        Masses, kg, ``> 0``.
    damping : sequence of float or arrays
        ``d_0, d_1, ...`` of ``D(u)`` (N s/m, N s/m**2, ...).
    elastic : sequence of float or arrays
        ``g_0, g_1, ...`` of ``G(u)`` (N, N/m, N/m**2, ...); ``g_0`` must be 0 (no
        force at rest) and ``g_1 >= 0``.
    kb : float or array
        Spring to ground, N/m, ``>= 0``.
    inerter : float or array
        Inerter ``b`` between the masses, kg, ``>= 0``.
    u_range : (float, float)
        Valid range of ``u`` (unbounded by default).
    bound_names : (str, str)
        What the ends of ``u_range`` mean, for messages.

    Attributes
    ----------
    polynomial_degree : int
        Total degree of ``Q``: ``max(deg D + 1, deg G)``.

    Examples
    --------
    >>> duffing = Polynomial(2.0, 100.0, damping=(0.5,), elastic=(0.0, 100.0, 0.0, 1e4))
    >>> duffing.polynomial_degree
    3
    """

    law = POLYNOMIAL_LAW
    form = "polynomial"
    DESIGN_OPTIONS = ("u_range",)
    OPEN_PARAMETERS = "c<i> and k<i> (the coefficients of u**i in D and G: c1, k3, ...)"

    @classmethod
    def design_parameters(cls, keys: tuple[str, ...] = (), **options: Any
                          ) -> tuple[Parameter, ...]:
        """``m1, m2, kb, inerter, c0, k1`` and every other coefficient ``c<i>``, ``k<i>`` in ``keys``.

        ``c0 = 1`` N s/m and ``k1 = 1200`` N/m by default, the other coefficients 0.
        """
        c0, k1 = _coefficient_parameter("c0"), _coefficient_parameter("k1")
        coefficients = {"c0": Parameter("c0", c0.units, _DEFAULT_C0, c0.description, c0.domain),
                        "k1": Parameter("k1", k1.units, _DEFAULT_K1, k1.description, k1.domain)}
        for key in keys:
            parameter = _coefficient_parameter(key)
            if parameter is not None and key not in coefficients:
                coefficients[key] = parameter
        order = sorted(coefficients, key=lambda k: (k[0] == "k", int(k[1:])))
        return _MASSES + tuple(coefficients[k] for k in order)

    @classmethod
    def from_table(cls, values: Mapping[str, np.ndarray], u_range: tuple[float, float] = (
            -np.inf, np.inf), **options: Any) -> "Polynomial":
        """The batch of a table of ``m1, m2, kb, inerter`` and the coefficients ``c<i>``,
        ``k<i>``."""
        def coefficients(letter: str, start: int) -> list:
            found = {int(k[1:]): v for k, v in values.items() if _COEFFICIENT.fullmatch(k)
                     and k[0] == letter}
            return [found.get(i, 0.0) for i in range(start, max(found, default=start - 1) + 1)]

        return cls(values["m1"], values["m2"], damping=coefficients("c", 0),
                   elastic=[0.0] + coefficients("k", 1), kb=values.get("kb", 0.0),
                   inerter=values.get("inerter", 0.0), u_range=u_range, **options)

    def __init__(self, m1: ArrayLike, m2: ArrayLike, damping: Sequence[ArrayLike],
                 elastic: Sequence[ArrayLike], kb: ArrayLike = 0.0, inerter: ArrayLike = 0.0,
                 u_range: tuple[float, float] = (-np.inf, np.inf),
                 bound_names: tuple[str, str] = ("lower end of u_range", "upper end of u_range")
                 ) -> None:
        def field(name, value, check):
            arr = as_real_array(name, value, max_ndim=1)
            for v in arr.reshape(-1):
                check(name, float(v))
            return arr

        self.m1 = field("m1", m1, check_positive)
        self.m2 = field("m2", m2, check_positive)
        self.kb = field("kb", kb, check_nonnegative)
        self.b = field("inerter", inerter, check_nonnegative)
        d = [as_real_array(f"damping[{i}]", v, max_ndim=1) for i, v in enumerate(damping)] \
            or [np.asarray(0.0)]
        g = [as_real_array(f"elastic[{i}]", v, max_ndim=1) for i, v in enumerate(elastic)]
        if len(g) < 2 or np.any(g[0] != 0.0):
            raise ParameterError("elastic must start with g_0 = 0 (no force at rest) and give "
                                 f"g_1, got {plain([plain(x) for x in g])}", field="elastic",
                                 value=[plain(x) for x in g])
        for v in g[1].reshape(-1):
            check_nonnegative("elastic[1]", float(v))
        self.damping_coefficients, self.elastic_coefficients = tuple(d), tuple(g)
        try:
            shape = self.batch_shape
        except ValueError as exc:
            raise ParameterError(f"Polynomial parameters have incompatible shapes: {exc}",
                                 field="shape") from None
        lo, hi = (float(x) for x in u_range)
        if not lo < 0.0 < hi:
            raise ParameterError(f"u_range must contain u = 0, got ({lo:g}, {hi:g})",
                                 field="u_range", value=(lo, hi))
        self.u_min, self.u_max = np.full(shape, lo), np.full(shape, hi)
        self.bound_names = (str(bound_names[0]), str(bound_names[1]))
        self.polynomial_degree = polynomial_force_degree(self.damping_coefficients,
                                                         self.elastic_coefficients)
        self._u_range = (lo, hi)

    def __repr__(self) -> str:
        size = "" if not self.batch_shape else f", {self.batch_size} designs"
        return f"Polynomial(degree={self.polynomial_degree}{size})"

    def _constants(self) -> tuple[ArrayLike, ...]:
        return polynomial_constants(self.damping_coefficients, self.elastic_coefficients)

    def _design_arrays(self) -> tuple[np.ndarray, ...]:
        return (self.m1, self.m2, self.kb, self.b, *self.damping_coefficients,
                *self.elastic_coefficients)

    def design(self, index: int) -> "Polynomial":
        if not self.batch_shape:
            return self
        pick = lambda a: np.broadcast_to(a, self.batch_shape)[index]     # noqa: E731
        return Polynomial(pick(self.m1), pick(self.m2),
                          [pick(c) for c in self.damping_coefficients],
                          [pick(c) for c in self.elastic_coefficients], kb=pick(self.kb),
                          inerter=pick(self.b), u_range=self._u_range,
                          bound_names=self.bound_names)
