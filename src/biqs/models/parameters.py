"""Design parameters declared as data, and the isolators built from them.

Every isolator concept declares its design parameters as a tuple of
:class:`Parameter` (name, units, default, a one-line description and a
:class:`Domain`), so that everything that handles designs generically (the
concept catalogue :mod:`biqs.models.concepts`, and through it the command line,
TOML studies, optimisation and the explorer) reads the names, units, defaults
and bounds from one place instead of repeating them per concept.

:class:`DeclaredIsolator` is the base of the concepts whose constructor takes
exactly their declared parameters as keywords (the QZS, the geometric damping,
the custom force law): it validates each against its domain, keeps it as a
read-only array of shape ``()`` or ``(B,)``, and derives the batch shape,
:meth:`~DeclaredIsolator.design` and ``__repr__`` from the declaration.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, ClassVar, Mapping

import numpy as np
from numpy.typing import ArrayLike

from .._validation import as_real_array, plain
from ..errors import ParameterError
from .base import Isolator

__all__ = ["Domain", "Alias", "Parameter", "Declared", "DeclaredIsolator", "REAL", "POSITIVE",
           "NONNEGATIVE", "POSITIVE_INTEGER", "INERTER", "M1", "M2", "KB", "read_only",
           "check_u_range"]


def _number(value: float) -> str:
    return repr(float(value)) if math.isfinite(value) else str(value)


@dataclass(frozen=True)
class Domain:
    """The values a parameter may take: ``low (<|<=) value (<|<=) high``, optionally whole.

    Attributes
    ----------
    low, high : float
        The bounds (``-inf`` / ``inf``: none).
    low_closed, high_closed : bool
        Whether the bound itself is allowed.
    integer : bool
        Whether the value must be a whole number (``2.0`` counts as one).
    low_text, high_text : str, optional
        How messages write the bounds (e.g. ``"pi/2 (1.5708 rad, 90 deg)"``).
    """

    low: float = -math.inf
    high: float = math.inf
    low_closed: bool = False
    high_closed: bool = False
    integer: bool = False
    low_text: str | None = None
    high_text: str | None = None

    def contains(self, values: ArrayLike) -> np.ndarray:
        """Boolean mask of the finite ``values`` inside the domain (same shape)."""
        x = np.asarray(values, dtype=float)
        ok = np.isfinite(x)
        with np.errstate(invalid="ignore"):
            ok &= (x >= self.low) if self.low_closed else (x > self.low)
            ok &= (x <= self.high) if self.high_closed else (x < self.high)
            if self.integer:
                ok &= np.floor(x) == x
        return ok

    def describe(self, name: str) -> str:
        """The domain in words, e.g. ``"k > 0"``, ``"0 < theta0 < pi/2"``, ``"n integer >= 1"``."""
        lo = self.low_text or f"{self.low:g}"
        hi = self.high_text or f"{self.high:g}"
        lo_op, hi_op = ("<=" if self.low_closed else "<"), ("<=" if self.high_closed else "<")
        whole = " integer" if self.integer else ""
        if math.isfinite(self.low) and math.isfinite(self.high):
            return f"{lo} {lo_op} {name}{whole} {hi_op} {hi}"
        if math.isfinite(self.low):
            return f"{name}{whole} {'>=' if self.low_closed else '>'} {lo}"
        if math.isfinite(self.high):
            return f"{name}{whole} {hi_op} {hi}"
        return f"{name} a finite{whole or ' real'} number"

    def message(self, name: str, value: float) -> str:
        """Why ``value`` is outside the domain ("" when it is inside).

        The words are those of :mod:`biqs._validation` (``"k must be > 0, got -1.0"``),
        so that a design refused by a catalogue reads as the constructor's error.
        """
        value = float(value)
        if self.contains(value):
            return ""
        if not math.isfinite(value):
            return f"{name} must be finite, got {value!r}"
        if self.integer and math.isfinite(self.low) and not math.isfinite(self.high) \
                and self.low_closed and self.low == 1.0:
            if not value.is_integer():
                return f"{name} must be a positive integer, got {value!r}"
            return f"{name} must be a positive integer (>= 1), got {int(value)!r}"
        if self.integer and not value.is_integer():
            return f"{name} must be a whole number, got {value!r}"
        if math.isfinite(self.low) and math.isfinite(self.high):
            lo = self.low_text or _number(self.low)
            hi = self.high_text or _number(self.high)
            lo_op, hi_op = ("<=" if self.low_closed else "<"), ("<=" if self.high_closed else "<")
            return f"{name} must satisfy {lo} {lo_op} {name} {hi_op} {hi}, got {value!r}"
        if math.isfinite(self.low):
            op = ">=" if self.low_closed else ">"
            return f"{name} must be {op} {self.low_text or f'{self.low:g}'}, got {value!r}"
        op = "<=" if self.high_closed else "<"
        return f"{name} must be {op} {self.high_text or f'{self.high:g}'}, got {value!r}"

    def check(self, name: str, value: ArrayLike) -> np.ndarray:
        """``value`` as a float array of shape ``()`` or ``(B,)``, or the ParameterError of
        its first entry outside the domain (naming the design for a batch)."""
        arr = as_real_array(name, value, max_ndim=1)
        ok = self.contains(arr)
        if not np.all(ok):
            flat = arr.reshape(-1)
            first = int(np.argmin(ok.reshape(-1)))
            where = f" (design {first})" if arr.ndim else ""
            bad = float(flat[first])
            raise ParameterError(self.message(name, bad) + where, field=name, value=bad,
                                 limit=self.low if bad <= self.low else self.high)
        return arr


#: Any finite number.
REAL = Domain()
#: ``> 0``.
POSITIVE = Domain(low=0.0)
#: ``>= 0``.
NONNEGATIVE = Domain(low=0.0, low_closed=True)
#: A whole number ``>= 1``.
POSITIVE_INTEGER = Domain(low=1.0, low_closed=True, integer=True)


@dataclass(frozen=True)
class Alias:
    """Another key for a parameter, in other units: ``parameter = scale * alias``.

    Attributes
    ----------
    name : str
        The key (e.g. ``"theta0_deg"``, the BIQS angle in degrees in TOML files).
    units : str
    scale : float
        Multiplies the alias's value into the parameter's units.
    domain : Domain
        The alias's own domain (its messages name the alias).
    """

    name: str
    units: str
    scale: float
    domain: Domain


@dataclass(frozen=True)
class Parameter:
    """One design parameter of an isolator concept.

    Attributes
    ----------
    name : str
        Its keyword, TOML key and study coordinate (``"kv"``, ``"Cd"``, ``"theta0"``).
    units : str
        SI units as written in the docs (``"N/m"``, ``"N s/m"``, ``"rad"``, ``"1"``).
    default : float or None
        The value of a design that does not give it; None: it must be given.
    description : str
        One line saying what it is.
    domain : Domain
        The values it may take.
    aliases : tuple of Alias
        Other keys accepted for it (``theta0_deg`` for ``theta0``).
    """

    name: str
    units: str
    default: float | None
    description: str
    domain: Domain = REAL
    aliases: tuple[Alias, ...] = ()

    @property
    def flag(self) -> str:
        """Its command-line flag: ``--kv``, ``--cd``, ``--l0``."""
        return "--" + self.name.lower().replace("_", "-")

    @property
    def flags(self) -> tuple[str, ...]:
        """Its flag and those of its aliases: ``("--theta0", "--theta0-deg")``."""
        return (self.flag,) + tuple("--" + a.name.lower().replace("_", "-") for a in self.aliases)

    @property
    def integer(self) -> bool:
        """Whether it takes whole numbers only (the BIQS layers ``n``)."""
        return self.domain.integer

    def describe(self) -> str:
        """One line for help texts, e.g. ``"kv: spring along the line of motion (N/m; kv >= 0;
        default 1000)"``."""
        default = "required" if self.default is None else f"default {self.default:g}"
        units = f"{self.units}; " if self.units else ""
        return (f"{self.name}: {self.description} ({units}{self.domain.describe(self.name)}; "
                f"{default})")


#: The inerter of every concept: ``b`` (kg) between the masses, the force ``b u''``
#: (:class:`~biqs.models.base.Isolator`; 0, none, by default).
INERTER = Parameter("inerter", "kg", 0.0, "inerter between the masses (the force b u'')",
                    NONNEGATIVE)
#: The capture-mechanism mass every concept has (the two-mass system of the contract).
M1 = Parameter("m1", "kg", 2.0, "capture-mechanism mass (with the captured target)", POSITIVE)
#: The platform mass every concept has.
M2 = Parameter("m2", "kg", 100.0, "platform mass", POSITIVE)
#: The spring from the platform to the ground every concept has (0 in space).
KB = Parameter("kb", "N/m", 0.0, "spring from the platform to the ground (0 in space)",
               NONNEGATIVE)


def read_only(value: ArrayLike) -> np.ndarray:
    """A float array that cannot be written to (a model's parameters are frozen)."""
    arr = np.array(value, dtype=float)
    arr.flags.writeable = False
    return arr


def check_u_range(u_range: tuple[float, float]) -> tuple[float, float]:
    """``(lo, hi)`` as floats with ``lo < 0 < hi`` (the rest state inside), or a ParameterError."""
    try:
        lo, hi = (float(x) for x in u_range)
    except (TypeError, ValueError):
        raise ParameterError(f"u_range must be two numbers (lo, hi), got {plain(u_range)}",
                             field="u_range", value=u_range) from None
    if math.isnan(lo) or math.isnan(hi) or not lo < 0.0 < hi:
        raise ParameterError(f"u_range must contain u = 0 (lo < 0 < hi), got ({lo:g}, {hi:g})",
                             field="u_range", value=(lo, hi))
    return lo, hi


class Declared:
    """The declaration of a concept's design parameters (a mixin of the isolator classes).

    A concept class sets :attr:`DESIGN_PARAMETERS` (and :attr:`DESIGN_OPTIONS`, the
    keywords of its catalogue build besides the parameters), may refuse
    combinations of values in :meth:`design_errors`, and builds its batch model
    from a table of parameter arrays in :meth:`from_table`.
    """

    #: The design parameters, in the constructor's order.
    DESIGN_PARAMETERS: ClassVar[tuple[Parameter, ...]] = ()
    #: The keywords of the catalogue's build besides the parameters (e.g. ``u_range``).
    DESIGN_OPTIONS: ClassVar[tuple[str, ...]] = ()
    #: The parameters a key may name besides the declared ones, in words (a polynomial's
    #: coefficients), for messages; empty when there are none.
    OPEN_PARAMETERS: ClassVar[str] = ""

    @classmethod
    def design_parameters(cls, keys: tuple[str, ...] = (), **options: Any
                          ) -> tuple[Parameter, ...]:
        """The design parameters of a model built with ``options`` from a table whose columns
        are ``keys`` (only concepts with open-ended parameters, the polynomial's
        coefficients, look at them): :attr:`DESIGN_PARAMETERS`."""
        return cls.DESIGN_PARAMETERS

    @classmethod
    def design_errors(cls, values: Mapping[str, np.ndarray], **options: Any) -> np.ndarray:
        """Why each design of ``values`` (arrays of one shape, each inside its domain) is
        refused: an array of str, ``""`` where the design is fine.  None refused here."""
        shape = np.broadcast_shapes(*(np.shape(v) for v in values.values()))
        return np.full(shape, "", dtype=object)

    @classmethod
    def from_table(cls, values: Mapping[str, np.ndarray], **options: Any):
        """The batch model of a table of valid parameter arrays (the catalogue's constructor)."""
        return cls(**values, **options)


class DeclaredIsolator(Declared, Isolator):
    """An isolator whose constructor takes its declared :attr:`DESIGN_PARAMETERS` as keywords.

    A subclass calls :meth:`_set_parameters` from its ``__init__`` with the given
    values (validated against their domains and :meth:`design_errors`) and
    returns the constructor's other keywords from :meth:`_options`, so that
    :meth:`design` rebuilds one design of a batch.
    """

    def _set_parameters(self, values: Mapping[str, ArrayLike], **options: Any) -> tuple[int, ...]:
        """Validate ``values`` against the declaration, set them as read-only attributes, and
        return the batch shape; refused combinations raise the first :meth:`design_errors`."""
        arrays = {}
        for parameter in self.design_parameters(**options):
            arrays[parameter.name] = read_only(parameter.domain.check(parameter.name,
                                                                      values[parameter.name]))
        try:
            shape = np.broadcast_shapes(*(a.shape for a in arrays.values()))
        except ValueError as exc:
            raise ParameterError(f"{type(self).__name__} parameters have incompatible shapes: "
                                 f"{exc}", field="shape") from None
        errors = np.asarray(self.design_errors(arrays, **options), dtype=object).reshape(-1)
        bad = [i for i, e in enumerate(errors) if e]
        if bad:
            where = f" (design {bad[0]})" if shape else ""
            raise ParameterError(str(errors[bad[0]]) + where, field=type(self).__name__)
        self._values = arrays
        for name in self._attribute_names():
            setattr(self, name, arrays[name])
        if INERTER.name in arrays:                # the contract's ``b``
            self.b = arrays[INERTER.name]
        return shape

    def _attribute_names(self) -> tuple[str, ...]:
        """The parameters that are also attributes (all of a declared concept but the
        inerter, which is the contract's ``b``)."""
        return tuple(name for name in self._values if name != INERTER.name)

    @property
    def parameter_values(self) -> dict[str, np.ndarray]:
        """The design parameters by name (read-only arrays of shape ``()`` or ``(B,)``)."""
        return dict(self._values)

    def _design_arrays(self) -> tuple[np.ndarray, ...]:
        return tuple(self.parameter_values.values())

    def _set_range(self, u_range: tuple[float, float], bound_names: tuple[str, str],
                   shape: tuple[int, ...]) -> None:
        """``u_min``, ``u_max`` (arrays of ``shape``) and :attr:`bound_names` from the options."""
        lo, hi = check_u_range(u_range)
        self.u_range = (lo, hi)
        self.u_min, self.u_max = read_only(np.full(shape, lo)), read_only(np.full(shape, hi))
        self.bound_names = (str(bound_names[0]), str(bound_names[1]))

    def _options(self) -> dict[str, Any]:
        """The constructor's keywords other than the design parameters."""
        return {}

    def design(self, index: int) -> "DeclaredIsolator":
        """The single design number ``index`` of a batch (the model itself for one design)."""
        if not self.batch_shape:
            return self
        picked = {name: np.broadcast_to(value, self.batch_shape)[index]
                  for name, value in self.parameter_values.items()}
        return self.from_table(picked, **self._options())

    def __repr__(self) -> str:
        if self.batch_shape:
            return f"{type(self).__name__}({self.batch_size} designs)"
        inner = ", ".join(f"{name}={float(value):g}"
                          for name, value in self.parameter_values.items()
                          if name != INERTER.name or float(value) != 0.0)
        return f"{type(self).__name__}({inner})"
