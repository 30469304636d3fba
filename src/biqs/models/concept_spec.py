"""The isolator concept of a configuration: which model a table of designs is, with its options.

Every design configuration (a study, an optimisation, a sensitivity or
robustness run, one concept of a comparison) names its model by a key of
:data:`~biqs.models.concepts.CONCEPTS` and the options of that concept::

    isolator = "qzs"            # biqs | smd | qzs | geometric-damping | polynomial | custom
    form = "exact"              # the BIQS only
    u_range = [-0.05, 0.05]     # the stroke of a qzs, geometric-damping, polynomial or custom
    equivalent = true           # smd only: the designs are BIQS designs, the model their SMD
    [custom]
    force = "k*u + k3*u**3 + c*du"   # the custom force law (and u_range may go here)

A :class:`Concept` holds that choice, validated when made; its
:meth:`~Concept.parameters` are the design parameters the configuration's
``[space]`` and ``[fixed]`` may name, and :meth:`~Concept.build` turns a table
of designs into a :class:`~biqs.models.concepts.ConceptBatch` (a model of the
valid designs and a status per design).  The SMD's parameters are its own
(``m1 m2 k Cd kb``) unless the designs name a BIQS parameter it does not have
(``n``, ``theta0``, ``l``, ``c``): then, as ``equivalent = true`` says, each
design is a BIQS design and the model is its equivalent SMD (``Cd = g0``,
``k = a1``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Iterable, Mapping

from .._validation import plain
from ..errors import ParameterError
from .biqs import FORMS
from .concepts import CONCEPTS, ConceptBatch, build_models, concept_class
from .parameters import Parameter, check_u_range

__all__ = ["Concept", "CONCEPT_KEYS", "parse_concept", "as_concept", "parameter_names",
           "design_toml", "DEGREE_DIGITS"]

#: The top-level keys of a configuration that choose the concept.
CONCEPT_KEYS = ("isolator", "form", "u_range", "equivalent", "custom")
_CUSTOM_KEYS = ("force", "u_range")


@dataclass(frozen=True)
class Concept:
    """An isolator concept and its options (:func:`~biqs.models.concepts.build_models`).

    Parameters
    ----------
    isolator : str
        A key of :data:`~biqs.models.concepts.CONCEPTS`.
    form : str, optional
        The BIQS form (``"exact"`` when None).
    force : str, optional
        The custom force law ``Q(u, du)`` (required by ``"custom"``).
    u_range : (float, float), optional
        The stroke ``(lo, hi)`` of a concept that takes one (m).
    equivalent : bool, optional
        ``"smd"`` only: the designs are BIQS designs (None: decided by their keys).

    Raises
    ------
    ParameterError
        An unknown concept, an option the concept does not take, a custom
        concept without its force, a bad force expression or ``u_range``.

    Examples
    --------
    >>> Concept("qzs").names
    ('m1', 'm2', 'kv', 'ko', 'L0', 'a', 'Cd', 'kb', 'inerter')
    >>> Concept("smd").resolved(["k", "n"]).equivalent
    True
    """

    isolator: str = "biqs"
    form: str | None = None
    force: str | None = None
    u_range: tuple[float, float] | None = None
    equivalent: bool | None = None

    def __post_init__(self) -> None:
        cls = concept_class(self.isolator)
        if self.u_range is not None:
            object.__setattr__(self, "u_range", check_u_range(self.u_range))
        if self.form is not None and self.form not in FORMS:
            raise ParameterError(f"form must be one of {', '.join(FORMS)}, got {plain(self.form)}",
                                 field="form", value=self.form, limit=FORMS)
        if self.equivalent is not None and not isinstance(self.equivalent, bool):
            raise ParameterError(f"equivalent must be true or false, got "
                                 f"{plain(self.equivalent)}", field="equivalent",
                                 value=self.equivalent)
        if self.force is not None and not isinstance(self.force, str):
            raise ParameterError(f"custom.force must be an expression (a string), got "
                                 f"{plain(self.force)}", field="custom.force", value=self.force)
        for key, value in self._given().items():
            if key not in cls.DESIGN_OPTIONS:
                takes = ", ".join(cls.DESIGN_OPTIONS) or "none"
                raise ParameterError(f"{key} does not apply to isolator {self.isolator!r} (its "
                                     f"options: {takes})", field=key, value=value)
        if self.isolator == "custom" and self.force is None:
            raise ParameterError("isolator 'custom' needs its force law: [custom] force = \"...\" "
                                 "(an expression in u, du and the parameters)",
                                 field="custom.force")
        self.parameters()                  # a custom force is parsed (and refused) here

    def _given(self) -> dict[str, Any]:
        return {k: v for k, v in (("form", self.form), ("force", self.force),
                                  ("u_range", self.u_range), ("equivalent", self.equivalent))
                if v is not None}

    @property
    def options(self) -> dict[str, Any]:
        """The keywords of :func:`~biqs.models.concepts.build_models` (those given)."""
        return self._given()

    @property
    def is_default(self) -> bool:
        """Whether this is the exact BIQS, the default of every configuration."""
        return self.isolator == "biqs" and self.form in (None, FORMS[0])

    @property
    def label(self) -> str:
        """How outputs name it: ``"qzs"``, ``"biqs (taylor)"``."""
        return self.isolator + (f" ({self.form})" if self.form not in (None, FORMS[0]) else "")

    def resolved(self, keys: Iterable[str]) -> "Concept":
        """This concept with the SMD's ``equivalent`` decided by the designs' ``keys``."""
        if self.isolator != "smd" or self.equivalent is not None:
            return self
        own = {name for p in concept_class("smd").DESIGN_PARAMETERS for name in (p.name,)}
        keys = set(keys)
        if not keys:
            return self
        return Concept("smd", equivalent=bool(keys - own - {"impulse", "duration"}))

    def parameters(self, keys: Iterable[str] = ()) -> tuple[Parameter, ...]:
        """The design parameters of a table whose columns are ``keys``."""
        concept = self.resolved(keys)
        return concept_class(self.isolator).design_parameters(tuple(keys), **concept.options)

    @property
    def names(self) -> tuple[str, ...]:
        """The names of :meth:`parameters` (without table keys)."""
        return tuple(p.name for p in self.parameters())

    def build(self, table: Mapping[str, Any]) -> ConceptBatch:
        """The batch model of a table of designs, with a status per design."""
        concept = self.resolved(table)
        return build_models(self.isolator, table, **concept.options)

    def as_dict(self) -> dict[str, Any]:
        """The TOML form: ``isolator`` and the options given (``force`` under ``custom``)."""
        out: dict[str, Any] = {"isolator": self.isolator}
        if self.form is not None:
            out["form"] = self.form
        if self.u_range is not None:
            out["u_range"] = list(self.u_range)
        if self.equivalent is not None:
            out["equivalent"] = self.equivalent
        if self.force is not None:
            out["custom"] = {"force": self.force}
        return out


def parse_concept(data: Mapping[str, Any], source: str) -> Concept:
    """The :class:`Concept` of a parsed configuration's top-level keys (:data:`CONCEPT_KEYS`).

    Raises
    ------
    ParameterError
        Naming the key and ``source``.
    """
    for key in ("isolator", "form"):
        if key in data and not isinstance(data[key], str):
            raise ParameterError(f"{key} in {source} must be a name, got {plain(data[key])}",
                                 field=key, value=data[key])
    name = data.get("isolator", "biqs")
    if name not in CONCEPTS:
        raise ParameterError(f"isolator must be one of {', '.join(CONCEPTS)}, got {plain(name)} "
                             f"(in {source})", field="isolator", value=name,
                             limit=tuple(CONCEPTS))
    custom = data.get("custom", {})
    if not isinstance(custom, dict):
        raise ParameterError(f"custom in {source} must be a table (force = \"...\"), got "
                             f"{plain(custom)}", field="custom", value=custom)
    unknown = sorted(set(custom) - set(_CUSTOM_KEYS))
    if unknown:
        raise ParameterError(f"unknown key custom.{unknown[0]} in {source}; the keys of [custom] "
                             f"are {', '.join(_CUSTOM_KEYS)}", field=f"custom.{unknown[0]}")
    if custom and name != "custom":
        raise ParameterError(f"[custom] in {source} is the force law of isolator = \"custom\", "
                             f"not of {name!r}", field="custom", value=name)
    if "u_range" in data and "u_range" in custom:
        raise ParameterError(f"u_range is given twice in {source} (top level and [custom])",
                             field="u_range")
    u_range = custom.get("u_range", data.get("u_range"))
    if u_range is not None and (not isinstance(u_range, list) or len(u_range) != 2):
        raise ParameterError(f"u_range in {source} must be [low, high] (m), got {plain(u_range)}",
                             field="u_range", value=u_range)
    try:
        return Concept(name, form=data.get("form"), force=custom.get("force"),
                       u_range=None if u_range is None else tuple(u_range),
                       equivalent=data.get("equivalent"))
    except ParameterError as exc:
        if source in str(exc):
            raise
        raise ParameterError(f"{exc} (in {source})", field=exc.field, value=exc.value,
                             limit=exc.limit) from None


def as_concept(isolator: "str | Concept", form: str | None = None) -> Concept:
    """``isolator`` as a :class:`Concept`: itself, or the concept of that name (``form``: the
    BIQS's; ignored by the others, whose model has no form)."""
    if isinstance(isolator, Concept):
        return isolator
    if not isinstance(isolator, str) or isolator not in CONCEPTS:
        raise ParameterError(f"isolator must be one of {', '.join(CONCEPTS)}, got "
                             f"{plain(isolator)}", field="isolator", value=isolator,
                             limit=tuple(CONCEPTS))
    return Concept(isolator, form=form if isolator == "biqs" else None)


def parameter_names(concept: Concept, keys: Iterable[str]) -> dict[str, str]:
    """Each key of ``keys`` as the parameter (or alias) of ``concept`` it names, its case
    ignored (``cd`` is ``Cd``, ``l0`` is ``L0``); a key that names none maps to itself.

    The SMD's names are those of the BIQS whose equivalent it may be too, so that a
    key decides :meth:`Concept.resolved`.

    Examples
    --------
    >>> parameter_names(Concept("qzs"), ["l0", "cd", "kv"])
    {'l0': 'L0', 'cd': 'Cd', 'kv': 'kv'}
    """
    keys = tuple(keys)
    widest = Concept(concept.isolator, force=concept.force,
                     equivalent=True if concept.isolator == "smd" else None)
    parameters = widest.parameters(keys)
    known = {name.lower(): name for p in parameters
             for name in (p.name, *(a.name for a in p.aliases))}
    return {key: known.get(key.lower(), key) for key in keys}


#: Significant digits of an angle written in degrees (the radian-to-degree rounding, about
#: 1e-15, is below them; no measurement resolves an angle to 1e-12).
DEGREE_DIGITS = 12


def design_toml(concept: Concept, values: Mapping[str, float], comments: tuple[str, ...] = (),
                units: bool = False) -> str:
    """The design file (``--config``) of one design: the concept's keys and its parameters.

    The BIQS angle is written as ``theta0_deg`` (degrees) in :data:`DEGREE_DIGITS`
    significant digits (so that 30 degrees, stored in radians, reads back as
    ``30.0``, not ``29.999999999999996``), whole numbers as integers, every other
    value as its shortest round-trip form.

    Parameters
    ----------
    concept : Concept
    values : mapping of str to float
        The design's parameters by name (``theta0`` in rad).
    comments : tuple of str
        Lines of the file's header (each written after ``#`` and a space).
    units : bool
        Each parameter's unit as a comment after it.

    Examples
    --------
    >>> print(design_toml(Concept("biqs"), {"n": 2, "theta0": math.radians(30.0)}), end="")
    isolator = "biqs"
    form = "exact"
    n = 2
    theta0_deg = 30.0
    """
    lines = [f"# {c}" for c in comments]
    lines.append(f"isolator = {_quoted(concept.isolator)}")
    if concept.isolator == "biqs":
        lines.append(f"form = {_quoted(concept.form or FORMS[0])}")
    if concept.u_range is not None:
        lines.append(f"u_range = [{float(concept.u_range[0])!r}, {float(concept.u_range[1])!r}]")
    declared = {p.name: p for p in concept.parameters(tuple(values))}
    for key, value in values.items():
        parameter = declared.get(key)
        unit = parameter.units if parameter is not None else ""
        if key == "theta0" and concept.isolator in ("biqs", "smd") and "n" in values:
            line = f"theta0_deg = {float(f'{math.degrees(value):.{DEGREE_DIGITS}g}')!r}"
            unit = parameter.aliases[0].units if parameter is not None and parameter.aliases \
                else "deg"
        elif parameter is not None and parameter.integer:
            line = f"{key} = {int(value)}"
        else:
            line = f"{key} = {float(value)!r}"
        lines.append(line + (f"  # {unit}" if units and unit not in ("", "1") else ""))
    if concept.force is not None:
        lines += ["[custom]", "force = " + _quoted(concept.force)]
    return "\n".join(lines) + "\n"


def _quoted(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
