"""The BIQS isolator: exact equations of motion and their Taylor forms.

* ``form="exact"`` — Eqs. (13)-(14): with ``nx = 3 n + 1``,
  ``s = l sin(theta0) - u/(2n)`` and ``r = sqrt(l**2 - s**2)``::

      D(u) = nx c / (2 n**2 r**2) + Cd                                   (Eq. 23)
      G(u) = -k u / n**2 - (2 k l cos(theta0) / n) s / r + 2 k l sin(theta0) / n

* ``form="taylor"`` — Eqs. (19)-(20): ``D ~ gamma0 + gamma1 u + gamma2 u**2 + gamma3 u**3``
  and ``G ~ alpha1 u + alpha2 u**2 + alpha3 u**3 + alpha4 u**4`` with the coefficients printed
  in Section 3.1.  ``gamma0..gamma3`` and ``alpha1..alpha3`` are the true Taylor coefficients
  of ``D`` and ``G``.  The paper's ``alpha4`` is **not** the full fourth-order
  coefficient of ``G``: it keeps only the part that comes from the third-order
  expansion ``g~_3`` of ``1/r``.  The paper's value is used here, so that the
  form reproduces the paper; :func:`true_alpha4` gives the exact coefficient.
* ``form="taylor-linear-damping"`` — the Taylor form with ``gamma1 = gamma2 = gamma3 = 0``
  (the linear-damping counterpart of Fig. 18).
"""

from __future__ import annotations

import math
from typing import Any, Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike

from .._validation import plain
from ..errors import ParameterError
from ..params import Params
from . import geometry
from .base import ForceLaw, Isolator, polynomial_force_degree
from .parameters import (NONNEGATIVE, POSITIVE, POSITIVE_INTEGER, Alias, Declared, Domain,
    Parameter)
from .polynomial import POLYNOMIAL_LAW, polynomial_constants

__all__ = ["BIQS", "FORMS", "EXACT_LAW", "BIQS_PARAMETERS", "taylor_gammas", "taylor_alphas", "true_alpha4"]

FORMS = ("exact", "taylor", "taylor-linear-damping")


def _field(params: Sequence[Params], name: str) -> np.ndarray:
    return np.array([getattr(p, name) for p in params], dtype=float)


def taylor_gammas(n: ArrayLike, theta0: ArrayLike, l: ArrayLike, c: ArrayLike,
                  Cd: ArrayLike) -> tuple[np.ndarray, ...]:
    """Damping coefficients ``(gamma0, gamma1, gamma2, gamma3)`` of Eq. (24), Section 3.1."""
    n = np.asarray(n, dtype=float)
    nx = 3.0 * n + 1.0
    sec = 1.0 / np.cos(theta0)
    tan = np.tan(theta0)
    gamma0 = nx * c / (2 * n**2 * l**2) * sec**2 + Cd
    gamma1 = -nx * c / (2 * n**3 * l**3) * tan * sec**3
    gamma2 = nx * c / (8 * n**4 * l**4) * (sec**6 + 3 * tan**2 * sec**4)
    gamma3 = -nx * c / (4 * n**5 * l**5) * (tan * sec**7 + tan**3 * sec**5)
    return gamma0, gamma1, gamma2, gamma3


def taylor_alphas(n: ArrayLike, theta0: ArrayLike, l: ArrayLike, k: ArrayLike
                  ) -> tuple[np.ndarray, ...]:
    """Stiffness coefficients ``(alpha1, alpha2, alpha3, alpha4)`` as printed in Section 3.1.

    ``alpha4`` is the paper's truncated value (see the module docstring).
    """
    n = np.asarray(n, dtype=float)
    sec = 1.0 / np.cos(theta0)
    tan = np.tan(theta0)
    alpha1 = k / n**2 * (sec**2 - 1.0)
    alpha2 = -3 * k / (4 * n**3 * l) * sec**3 * tan
    alpha3 = -k / (8 * n**4 * l**2) * sec**6 * (2 * np.cos(2 * theta0) - 3)
    alpha4 = -k / (32 * n**5 * l**3) * sec**6 * (9 * np.sin(theta0) - np.sin(3 * theta0))
    return alpha1, alpha2, alpha3, alpha4


def true_alpha4(n: ArrayLike, theta0: ArrayLike, l: ArrayLike, k: ArrayLike) -> np.ndarray:
    """The exact fourth-order Taylor coefficient ``G''''(0) / 24`` of the elastic force.

    From ``G' = -k/n**2 + k l**3 cos(theta0) / (n**2 r**3)`` and
    ``r' = s / (2 n r)``, three more derivatives give
    ``G'''' = -3 k l**3 cos(theta0) s (15 l**2 + 20 s**2) / (8 n**5 r**9)``; at
    ``u = 0`` (``s = l sin(theta0)``, ``r = l cos(theta0)``)::

        alpha4 = -5 k sin(theta0) (3 + 4 sin(theta0)**2) / (64 n**5 l**3 cos(theta0)**8)

    The paper's value, ``-k sin(theta0) (3 + 2 sin(theta0)**2) / (16 n**5 l**3 cos(theta0)**6)``,
    is about half of it at ``theta0 = pi/6``.
    """
    n = np.asarray(n, dtype=float)
    sin, cos = np.sin(theta0), np.cos(theta0)
    return -5 * k * sin * (3 + 4 * sin**2) / (64 * n**5 * l**3 * cos**8)


def exact_force(p, u, du):
    """``Q = D(u) u' + G(u)`` of Eqs. (13)-(14) and (23).

    ``p = (s0, h, l**2, cD, k/n**2, k l**3 cos(theta0)/n**2, l cos(theta0), 2k/n, Cd)``
    with ``s0 = l sin(theta0)``, ``h = 1/(2n)``, ``cD = nx c / (2 n**2)``.  With
    ``s = s0 - u h`` and ``r = sqrt(l**2 - s**2)``, ``D = cD / r**2 + Cd`` and
    ``G = (2k/n) s x / r``, the rise ``x = r - l cos(theta0)`` written as
    ``(u h)(s0 + s) / (r + l cos(theta0))``: the same function as Eq. (13)
    without its cancellation of terms of size ``2 k l / n`` (which limits the
    printed form to an absolute accuracy of ~1e-14 N, too coarse for tiny forcing).
    """
    d = u * p[1]
    s = p[0] - d
    r2 = p[2] - s * s
    elastic = p[7] * (d * s) * (p[0] + s) / (r2 + p[6] * np.sqrt(r2))
    return elastic + (p[3] / r2 + p[8]) * du


def exact_derivatives(p, u, du):
    """``(dQ/du, dQ/du')``: ``D' u' + G'`` with ``D' = -2 h cD s / r**4`` and
    ``G' = k l**3 cos(theta0) / (n**2 r**3) - k / n**2``, and ``D``."""
    s = p[0] - u * p[1]
    r2 = p[2] - s * s
    return (-2.0 * p[1] * p[3] * s / (r2 * r2) * du + p[5] / (r2 * np.sqrt(r2)) - p[4],
            p[3] / r2 + p[8])


#: The exact BIQS force, Eqs. (13)-(14) and (23).
EXACT_LAW = ForceLaw("biqs-exact", exact_force, exact_derivatives, sizes=(9,))


def _horner(coefficients: Sequence[np.ndarray], u: np.ndarray) -> np.ndarray:
    """``sum_i coefficients[i] u**i`` by Horner's rule."""
    out = coefficients[-1] * np.ones_like(u)
    for c in coefficients[-2::-1]:
        out = out * u + c
    return out


_REFERENCE = Params()


def _with_inerter(params: Sequence[Params], inerter: ArrayLike) -> list[Params]:
    """``params`` with the inerter ``inerter`` (a number, or one per design)."""
    values = np.asarray(inerter, dtype=float)
    if values.ndim > 1 or (values.ndim == 1 and values.shape[0] not in (1, len(params))):
        raise ParameterError(f"inerter must be a number or one value per design ({len(params)}), "
                             f"got shape {values.shape}", field="inerter", value=inerter)
    values = np.broadcast_to(values, (len(params),))
    return [p.replace(inerter=float(v)) for p, v in zip(params, values)]


def _declared(name: str, units: str, description: str, domain: Domain,
              aliases: tuple[Alias, ...] = ()) -> Parameter:
    """A BIQS design parameter whose default is the paper's reference value (:class:`Params`)."""
    return Parameter(name, units, float(getattr(_REFERENCE, name)), description, domain, aliases)


#: The BIQS design parameters: the fields of :class:`~biqs.params.Params`, with its checks.
BIQS_PARAMETERS = (
    _declared("m1", "kg", "capture-mechanism mass (with the captured target)", POSITIVE),
    _declared("m2", "kg", "platform mass", POSITIVE),
    _declared("k", "N/m", "horizontal spring of each layer", POSITIVE),
    _declared("n", "1", "number of layers", POSITIVE_INTEGER),
    _declared("theta0", "rad", "assembly angle of the rods",
              Domain(0.0, math.pi / 2, low_text="0", high_text="pi/2 (1.5708 rad, 90 deg)"),
              (Alias("theta0_deg", "deg", math.pi / 180.0,
                     Domain(0.0, 90.0, low_text="0", high_text="90")),)),
    _declared("l", "m", "rod length", POSITIVE),
    _declared("c", "N m s", "rotational friction of each joint", NONNEGATIVE),
    _declared("Cd", "N s/m", "linear damper between the masses", NONNEGATIVE),
    _declared("kb", "N/m", "spring from the platform to the ground (0 in space)", NONNEGATIVE),
    _declared("inerter", "kg", "inerter between the masses (the force b u'')", NONNEGATIVE),
)


class BIQS(Declared, Isolator):
    """The bio-inspired quadrilateral-shape isolator (paper Sections 2-3).

    Parameters
    ----------
    params : Params or sequence of Params
        One design, or a batch of designs (then every array attribute has shape
        ``(B,)`` and forces broadcast against states whose last axis is ``B``).
    form : {"exact", "taylor", "taylor-linear-damping"}
        Exact equations (13)-(14), the third-order Taylor form (19)-(20) with the
        paper's coefficients, or the Taylor form with linear damping only.
    inerter : float or array of shape (B,), optional
        An inerter ``b`` (kg) between the masses instead of the designs' own
        (:attr:`Params.inerter <biqs.params.Params.inerter>`, 0 by default).

    Attributes
    ----------
    gammas : tuple of 4 arrays
        ``gamma0..gamma3`` of Eq. (24).
    alphas : tuple of 4 arrays
        ``alpha1..alpha4`` of Eq. (20) (paper values, ``alpha4`` truncated).
    u_min, u_max : arrays
        Valid range of ``u`` (:func:`biqs.models.geometry.valid_range`).
    bound_names : (str, str)
        ``("rods folded flat, s = l", "rods straight, s = 0")``: what the
        linkage does at ``u_min`` and ``u_max``.
    polynomial_degree : int or None
        4 for the Taylor forms (Eqs. 19-20: ``gamma3 u**3 u'`` and ``alpha4 u**4``),
        None for the exact form.

    Examples
    --------
    >>> iso = BIQS(Params())
    >>> round(float(iso.alphas[0]), 6)
    100.0
    """

    bound_names = ("rods folded flat, s = l", "rods straight, s = 0")
    range_name = "the linkage's valid range"
    DESIGN_PARAMETERS = BIQS_PARAMETERS
    DESIGN_OPTIONS = ("form",)

    def __init__(self, params: Params | Sequence[Params] | None = None, form: str = "exact",
                 inerter: ArrayLike | None = None) -> None:
        if form not in FORMS:
            raise ParameterError(f"form must be one of {', '.join(FORMS)}, got {form!r}",
                                 field="form", value=form, limit=FORMS)
        if params is None:
            params = Params()
        if isinstance(params, Params):
            self.params: Params | tuple[Params, ...] = params
            plist: Sequence[Params] = [params]
            squeeze = True
        else:
            plist = tuple(params)
            if not plist or not all(isinstance(p, Params) for p in plist):
                raise ParameterError("params must be a Params or a non-empty sequence of Params",
                                     field="params")
            self.params = tuple(plist)
            squeeze = False
        if inerter is not None:
            if squeeze and np.ndim(inerter) == 1:          # one design, a batch of inerters
                plist, squeeze = [params] * len(np.asarray(inerter)), False
            plist = _with_inerter(plist, inerter)
            self.params = plist[0] if squeeze else tuple(plist)
        get = (lambda name: _field(plist, name)[0]) if squeeze else (lambda name: _field(plist, name))
        self.form = form
        self.m1, self.m2, self.k = get("m1"), get("m2"), get("k")
        self.n, self.theta0, self.l = get("n"), get("theta0"), get("l")
        self.c, self.Cd, self.kb = get("c"), get("Cd"), get("kb")
        self.b = get("inerter")
        self.gammas = taylor_gammas(self.n, self.theta0, self.l, self.c, self.Cd)
        self.alphas = taylor_alphas(self.n, self.theta0, self.l, self.k)
        self.u_min, self.u_max = geometry.valid_range(self.n, self.l, self.theta0)
        g = self.gammas if form == "taylor" else (self.gammas[0], 0.0 * self.gammas[0])
        self._damping_poly = tuple(np.asarray(x) for x in g)
        self._elastic_poly = (0.0 * self.alphas[0],) + tuple(self.alphas)
        self._potential_poly = (0.0 * self.alphas[0],) + tuple(
            x / (i + 1) for i, x in enumerate(self._elastic_poly))
        self.polynomial_degree = None if form == "exact" else \
            polynomial_force_degree(self._damping_poly, self._elastic_poly)

    @classmethod
    def from_table(cls, values: Mapping[str, np.ndarray], form: str = "exact",
                   **options: Any) -> "BIQS":
        """The batch of the designs of a table of :class:`Params` fields (arrays of one length)."""
        columns = {name: np.atleast_1d(np.asarray(v)) for name, v in values.items()}
        size = np.broadcast_shapes(*(c.shape for c in columns.values()))[0] if columns else 1
        columns = {name: np.broadcast_to(c, (size,)) for name, c in columns.items()}
        params = [Params(**{name: (int(c[i]) if name == "n" else float(c[i]))
                            for name, c in columns.items()}) for i in range(size)]
        return cls(params, form=form)

    # ---------------------------------------------------------------- helpers
    def __repr__(self) -> str:
        size = "" if not self.batch_shape else f", {self.batch_size} designs"
        inerter = f", inerter={plain(self.b)}" if self.has_inerter else ""
        return f"BIQS(form={self.form!r}{inerter}{size})"

    def _design_arrays(self) -> tuple[np.ndarray, ...]:
        return (self.m1, self.m2, self.k, self.n, self.theta0, self.l, self.c, self.Cd, self.kb,
                self.b)

    def design(self, index: int) -> "BIQS":
        if isinstance(self.params, Params):
            return self
        return BIQS(self.params[index], form=self.form)

    @property
    def n_joints(self) -> np.ndarray:
        """``nx = 3 n + 1`` (Eq. 5)."""
        return 3.0 * self.n + 1.0

    # ---------------------------------------------------------------- physics
    @property
    def law(self) -> ForceLaw:
        """:data:`EXACT_LAW`, or the polynomial law of the Taylor forms."""
        return EXACT_LAW if self.form == "exact" else POLYNOMIAL_LAW

    def _constants(self) -> tuple:
        if self.form != "exact":
            return polynomial_constants(self._damping_poly, self._elastic_poly)
        n, l, th, k = self.n, self.l, self.theta0, self.k
        return (l * np.sin(th), 1.0 / (2.0 * n), l * l, self.n_joints * self.c / (2.0 * n * n),
                k / (n * n), k * l**3 * np.cos(th) / (n * n), l * np.cos(th), 2.0 * k / n,
                self.Cd)

    def potential(self, u: ArrayLike) -> np.ndarray:
        """Spring energy: exact ``V = 2 k x**2`` (Eq. 4 with Eq. 1), or the
        integral of the Taylor polynomial of ``G``."""
        if self.form == "exact":
            x = geometry.rise(u, self.n, self.l, self.theta0)
            return 2.0 * self.k * x * x
        return _horner(self._potential_poly, np.asarray(u))

    # ------------------------------------------------------------- kinematics
    def rise(self, u: ArrayLike) -> np.ndarray:
        """Joint rise ``x(u)``, Eq. (1)."""
        return geometry.rise(u, self.n, self.l, self.theta0)

    def rotation(self, u: ArrayLike) -> np.ndarray:
        """Rod rotation ``phi(u)``, Eq. (2)."""
        return geometry.rotation(u, self.n, self.l, self.theta0)
