"""The catalogue of isolator concepts: their names, their design parameters, their batch models.

Everything that handles designs generically (TOML studies, the command line,
optimisation, the explorer) names a concept by its key in :data:`CONCEPTS` and
reads its design parameters (:class:`~biqs.models.parameters.Parameter`: name,
units, default, description, domain) from :func:`design_parameters`.  A table
of parameter arrays, as a design space or a TOML file produces it, becomes a
batch model with :func:`build_models`, which validates each design on its own:
a design out of range gets :attr:`~biqs.status.Status.INVALID_DESIGN` and the
message of the :class:`~biqs.errors.ParameterError` its constructor would
raise, and does not stop the others.  The same table gives the same model,
whether it was read from TOML or written in Python (the BIQS angle may be given
as ``theta0`` in radians or as ``theta0_deg``, the key of TOML files).

>>> batch = build_models("qzs", {"kv": [700.0, 800.0, 1000.0], "Cd": 2.0})
>>> [s.label for s in batch.statuses]
['invalid design', 'ok', 'ok']
>>> batch.model, batch.index.tolist()
(QZS(2 designs), [1, 2])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping

import numpy as np
from numpy.typing import ArrayLike

from .._validation import plain
from ..errors import ParameterError
from ..params import canonical_keys
from ..status import Status
from .base import Isolator
from .biqs import BIQS, FORMS
from .custom import CustomIsolator
from .geometric_damping import GeometricDamping
from .parameters import Alias, Parameter, read_only
from .polynomial import Polynomial
from .qzs import QZS
from .smd import SMD

__all__ = ["CONCEPTS", "ConceptBatch", "concept_class", "concept_name", "design_parameters",
           "build_models", "OPTIONS"]

#: The concepts by their TOML / command-line name.
CONCEPTS: Mapping[str, type] = {
    "biqs": BIQS,
    "smd": SMD,
    "qzs": QZS,
    "geometric-damping": GeometricDamping,
    "polynomial": Polynomial,
    "custom": CustomIsolator,
}

#: What each option of :func:`build_models` is.
OPTIONS = {
    "form": "the BIQS model: " + ", ".join(FORMS),
    "force": "the custom force law Q(u, du), an expression",
    "u_range": "the valid range (lo, hi) of u, the stroke",
    "equivalent": "smd: the table holds BIQS designs, the model is their equivalent SMD",
}


def concept_class(name: str) -> type:
    """The class of the concept called ``name`` (a key of :data:`CONCEPTS`)."""
    try:
        return CONCEPTS[name]
    except (KeyError, TypeError):
        raise ParameterError(f"unknown isolator {name!r}; the isolators are "
                             f"{', '.join(CONCEPTS)}", field="isolator", value=name,
                             limit=tuple(CONCEPTS)) from None


def concept_name(model: Isolator) -> str:
    """The catalogue name of a model's concept (``"biqs"`` for every BIQS form)."""
    for name, cls in CONCEPTS.items():
        if type(model) is cls:
            return name
    for name, cls in CONCEPTS.items():
        if isinstance(model, cls):
            return name
    raise ParameterError(f"{type(model).__name__} is not a concept of the catalogue "
                         f"({', '.join(CONCEPTS)})", field="isolator", value=type(model).__name__)


def _options(name: str, options: Mapping[str, Any]) -> dict[str, Any]:
    """The options that apply to concept ``name`` (None: not given), or a ParameterError."""
    cls = concept_class(name)
    given = {k: v for k, v in options.items() if v is not None}
    for key in given:
        if key not in cls.DESIGN_OPTIONS:
            takes = ", ".join(cls.DESIGN_OPTIONS) or "none"
            raise ParameterError(f"option {key!r} ({OPTIONS.get(key, 'unknown')}) does not apply "
                                 f"to isolator {name!r}, whose options are: {takes}", field=key,
                                 value=given[key])
    if name == "custom" and "force" not in given:
        raise ParameterError("isolator 'custom' needs its force law: force = \"...\" (an "
                             "expression in u, du and the parameters)", field="force")
    if "u_range" in given:
        given["u_range"] = tuple(given["u_range"])
    if "equivalent" in given:
        given["equivalent"] = bool(given["equivalent"])
    return given


def design_parameters(name: str, keys: tuple[str, ...] = (), **options: Any
                      ) -> tuple[Parameter, ...]:
    """The design parameters of concept ``name`` (with ``options``; ``keys`` the columns of a
    table, which name a polynomial's coefficients).

    Examples
    --------
    >>> [p.name for p in design_parameters("qzs")]
    ['m1', 'm2', 'kv', 'ko', 'L0', 'a', 'Cd', 'kb', 'inerter']
    >>> [p.name for p in design_parameters("custom", force="k*u + c*du")]
    ['m1', 'm2', 'kb', 'inerter', 'c', 'k']
    """
    return concept_class(name).design_parameters(tuple(keys), **_options(name, options))


@dataclass(frozen=True)
class ConceptBatch:
    """The models of a table of designs of one concept, and the status of each design.

    Attributes
    ----------
    concept : str
        Its catalogue name.
    options : dict
        The options it was built with (``form``, ``force``, ``u_range``, ``equivalent``).
    parameters : tuple of Parameter
        The design parameters of the table.
    table : dict of str to ndarray (B,)
        Every design parameter of every design (defaults filled in, aliases
        converted: ``theta0`` in radians), as given (invalid values included).
    status : ndarray of int8 (B,)
        :class:`~biqs.status.Status` codes: ``OK`` or ``INVALID_DESIGN``.
    message : ndarray of str (B,)
        Why a design is invalid ("" where it is fine).
    index : ndarray of int (V,)
        The rows of the table that the model's designs are, in order.
    model : Isolator or None
        The batch of the ``V`` valid designs (None when there is none).
    """

    concept: str
    options: dict
    parameters: tuple[Parameter, ...]
    table: dict
    status: np.ndarray
    message: np.ndarray
    index: np.ndarray
    model: Isolator | None

    @property
    def size(self) -> int:
        """Number of designs in the table (``B``)."""
        return int(self.status.shape[0])

    @property
    def valid(self) -> np.ndarray:
        """Boolean mask (B,) of the designs that are in :attr:`model`."""
        return self.status == Status.OK

    @property
    def statuses(self) -> list[Status]:
        """:attr:`status` as :class:`~biqs.status.Status` members."""
        return [Status(int(s)) for s in self.status]


def _given_columns(parameters: tuple[Parameter, ...], table: Mapping[str, ArrayLike], name: str
                   ) -> dict[str, tuple[np.ndarray, Alias | None]]:
    """The table's columns as given (float arrays) by the name of their parameter, with the
    alias they were given under; a ParameterError for an unknown key, a key given twice, or a
    value that is not a number."""
    by_key = {p.name: (p, None) for p in parameters}
    by_key.update({a.name: (p, a) for p in parameters for a in p.aliases})
    columns: dict[str, np.ndarray] = {}
    for key, value in canonical_keys(table, f"the parameters of isolator {name!r}").items():
        if key not in by_key:
            known = ", ".join(by_key)
            more = getattr(concept_class(name), "OPEN_PARAMETERS", "")
            known += f", and {more}" if more else ""
            raise ParameterError(f"unknown parameter {key!r} of isolator {name!r}; its "
                                 f"parameters are {known}", field=key, limit=tuple(by_key))
        parameter, alias = by_key[key]
        if parameter.name in columns:
            raise ParameterError(f"parameter {parameter.name} is given twice (as "
                                 f"{parameter.name} and {alias.name if alias else key}); give it "
                                 "once", field=parameter.name)
        try:
            column = np.asarray(value, dtype=float)
        except (TypeError, ValueError):
            raise ParameterError(f"parameter {key} must be numbers, got {plain(value)}",
                                 field=key, value=value) from None
        if column.ndim > 1:
            raise ParameterError(f"parameter {key} must be a number or a 1-D array, got shape "
                                 f"{column.shape}", field=key, value=value)
        columns[parameter.name] = (column, alias)
    return columns


def build_models(name: str, table: Mapping[str, ArrayLike], *, form: str | None = None,
                 force: str | None = None, u_range: tuple[float, float] | None = None,
                 equivalent: bool | None = None) -> ConceptBatch:
    """The batch model of concept ``name`` for a table of designs, with a status per design.

    Parameters
    ----------
    name : str
        A key of :data:`CONCEPTS`.
    table : mapping of str to float or array_like (B,)
        Design parameters by name (``theta0_deg`` is accepted for the BIQS ``theta0``);
        scalars apply to every design; a parameter left out takes its default.
    form : str, optional
        The BIQS form (``"exact"`` by default).
    force : str, optional
        The custom force law (required for ``"custom"``).
    u_range : (float, float), optional
        The stroke of a QZS, geometric-damping, polynomial or custom isolator.
    equivalent : bool, optional
        ``"smd"`` only: the table holds BIQS designs, the model is their equivalent SMD.

    Returns
    -------
    ConceptBatch

    Raises
    ------
    ParameterError
        For the table as a whole: an unknown concept, option or parameter, a
        parameter given twice or not as numbers, columns of different lengths,
        a required parameter (the custom force's) missing, a bad force
        expression.  A design whose values are out of range is not an error: its
        status says so.
    """
    options = _options(name, {"form": form, "force": force, "u_range": u_range,
                              "equivalent": equivalent})
    cls = concept_class(name)
    parameters = cls.design_parameters(tuple(table), **options)
    given = _given_columns(parameters, table, name)
    lengths = {k: c.shape[0] for k, (c, _) in given.items() if c.ndim == 1}
    if len(set(lengths.values())) > 1:
        raise ParameterError(f"design parameters of different lengths: {lengths}",
                             field="designs")
    size = next(iter(lengths.values()), 1)
    values, message = _checked_values(parameters, given, size, name)
    rows = np.flatnonzero(message == "")
    if rows.size:                                     # combinations the concept refuses
        message[rows] = np.asarray(cls.design_errors({k: v[rows] for k, v in values.items()},
                                                     **options), dtype=object)
    index = np.flatnonzero(message == "")
    status = np.where(message == "", Status.OK, Status.INVALID_DESIGN).astype(np.int8)
    model = cls.from_table({k: v[index] for k, v in values.items()}, **options) \
        if index.size else None
    status.flags.writeable = message.flags.writeable = index.flags.writeable = False
    return ConceptBatch(concept=name, options=options, parameters=parameters,
                        table={k: read_only(v) for k, v in values.items()}, status=status,
                        message=message, index=index, model=model)


def _checked_values(parameters: tuple[Parameter, ...],
                    given: Mapping[str, tuple[np.ndarray, Alias | None]], size: int, name: str
                    ) -> tuple[dict[str, np.ndarray], np.ndarray]:
    """Every parameter's values (B,) in its own units (defaults filled in, aliases converted),
    and per design the message of its first value outside its domain ("" if none)."""
    missing = [p.name for p in parameters if p.name not in given and p.default is None]
    if len(missing) == 1:
        raise ParameterError(f"parameter {missing[0]} of isolator {name!r} has no default: "
                             "give its value", field=missing[0])
    if missing:
        raise ParameterError(f"parameters {', '.join(missing)} of isolator {name!r} have no "
                             "default: give their values", field=missing[0],
                             limit=tuple(missing))
    values: dict[str, np.ndarray] = {}
    message = np.full(size, "", dtype=object)
    for parameter in parameters:
        if parameter.name in given:
            column, alias = given[parameter.name]
            column = np.broadcast_to(column, (size,))
        else:
            column, alias = np.full(size, parameter.default), None
        domain, key = (alias.domain, alias.name) if alias else (parameter.domain, parameter.name)
        for i in np.flatnonzero(~domain.contains(column) & (message == "")):
            message[i] = domain.message(key, column[i])
        values[parameter.name] = column * alias.scale if alias else np.array(column)
    return values, message
