"""The design a command runs: any concept, from a design file and the PARAMS flags.

``--isolator`` chooses the concept (:data:`~biqs.models.concepts.CONCEPTS`);
its parameters are options named by :attr:`~biqs.models.parameters.Parameter.flags`
(``--kv --ko --l0 --a --cd`` for the QZS), or ``--param NAME=VALUE`` for any
parameter (a polynomial's coefficients ``c1, k3, ...``, a custom force's own
parameters); ``--force-law`` is the custom force ``Q(u, du)`` and ``--u-range
LO:HI`` a stroke.  ``--config FILE.toml`` is a design file: the concept's keys
(``isolator``, ``form``, ``u_range``, ``[custom] force``) and its parameters by
name, as ``biqs optimize`` and ``biqs compare`` write them (``best.toml``);
the flags override it.  A flag or key that is not a parameter of the concept
gets one line naming the concept's parameters (exit status 2).
"""

from __future__ import annotations

import math
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

import click

from ..models.concept_spec import CONCEPT_KEYS, Concept, parse_concept
from ..errors import ParameterError
from ..models.base import Isolator
from ..params import Params, canonical_keys
from .concept_help import design_option
from .messages import CliError

#: The load tables a design file may hold beside the design (:mod:`biqs.cli.design_file`).
LOAD_TABLE_NAMES = ("impulse", "load")

__all__ = ["LOAD_TABLE_NAMES", "read_toml", "CliDesign", "CONCEPT_FLAGS", "concept_options",
           "read_design_file", "build_design", "design_toml", "DEGREE_DIGITS"]

#: The flags of the concepts' declared parameters that the BIQS flags do not already give
#: (their help is read from the declarations: :mod:`biqs.cli.concept_help`).
CONCEPT_FLAGS = ("kv", "ko", "l0", "a", "ch", "lh", "c0", "k1")


def concept_options(func: Callable) -> Callable:
    """The concept flags: each concept's own parameters, ``--param``, ``--force-law``,
    ``--u-range``."""
    opts = [design_option(name) for name in CONCEPT_FLAGS]
    opts += [
        click.option("--param", "extra", multiple=True, metavar="NAME=VALUE",
                     help="Any parameter of the concept by name (repeatable): a polynomial's "
                          "c1, k3, ..., a custom force's own parameters."),
        click.option("--force-law", "force_law", default=None, metavar="EXPR",
                     help="The custom force Q(u, du), e.g. 'k*u + k3*u**3 + c*du' "
                          "(--isolator custom)."),
        click.option("--u-range", "u_range", default=None, metavar="LO:HI",
                     help="The stroke of the isolator: the valid range of u (m)."),
    ]
    for opt in reversed(opts):
        func = opt(func)
    return func


@dataclass(frozen=True)
class CliDesign:
    """One design of one concept, as the flags and the design file give it.

    Attributes
    ----------
    concept : Concept
    model : Isolator
        The one design (no batch).
    values : dict of str to float
        Every design parameter of the concept (defaults filled in; ``theta0`` in rad).
    """

    concept: Concept
    model: Isolator
    values: dict[str, float]

    @property
    def isolator(self) -> str:
        """The concept's name."""
        return self.concept.isolator

    @property
    def params(self) -> Params | None:
        """The BIQS design (of the BIQS, or of the BIQS whose equivalent SMD this is)."""
        if self.isolator == "biqs" or self.concept.equivalent:
            return Params(**{k: int(v) if k == "n" else v for k, v in self.values.items()})
        return None

    def biqs_params(self, what: str) -> Params:
        """:attr:`params`, or a CliError saying ``what`` needs a BIQS design."""
        if self.params is None:
            raise CliError(f"{what} compares a BIQS design with its equivalent SMD; isolator "
                           f"{self.isolator} has none (use --isolator biqs)")
        return self.params

    def as_dict(self) -> dict[str, Any]:
        """The design's parameters for JSON (the BIQS's as :meth:`Params.as_dict`)."""
        params = self.params
        return params.as_dict() if params is not None else dict(self.values)


def read_toml(path: str) -> dict[str, Any]:
    """A TOML file's table, or one line saying why it cannot be read."""
    try:
        return tomllib.loads(Path(path).read_bytes().decode("utf-8"))
    except OSError as exc:
        raise CliError(f"cannot read config file {path}: {exc.strerror}") from None
    except UnicodeDecodeError as exc:
        raise CliError(f"config file {path} is not TOML text: byte "
                       f"0x{exc.object[exc.start]:02x} at position {exc.start} is not UTF-8"
                       ) from None
    except tomllib.TOMLDecodeError as exc:
        raise CliError(f"config file {path} is not valid TOML: {exc}") from None


def read_design_file(path: str) -> tuple[dict[str, Any], dict[str, Any]]:
    """A design file's concept keys (:data:`CONCEPT_KEYS`) and its parameter values."""
    data = read_toml(path)
    concept = {k: v for k, v in data.items() if k in CONCEPT_KEYS}
    values = canonical_keys({k: v for k, v in data.items()
                             if k not in CONCEPT_KEYS + LOAD_TABLE_NAMES}, f"config file {path}")
    for key, value in values.items():
        if isinstance(value, dict):
            raise CliError(f"[{key}] in config file {path} is not a design key: a design file "
                           "has the concept's parameters (and isolator, form, u_range, "
                           "[custom], and its load: [impulse] or [load])")
    return concept, values


def _range(text: str) -> list[float]:
    try:
        lo, hi = (float(x) for x in text.split(":"))
    except ValueError:
        raise CliError(f"--u-range must be LO:HI (m), e.g. -0.05:0.05, got {text!r}") from None
    return [lo, hi]


def _extra(items: tuple[str, ...]) -> dict[str, float]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip():
            raise CliError(f"--param must be NAME=VALUE, e.g. k3=2e6, got {item!r}")
        try:
            out[name.strip()] = float(value)
        except ValueError:
            raise CliError(f"--param {item}: the value of {name.strip()} must be a number, "
                           f"got {value.strip()!r}") from None
    return out


def _flag(name: str) -> str:
    return "--" + name.lower().replace("_", "-")


def build_design(config: str | None, isolator: str | None, form: str | None,
                 force_law: str | None = None, u_range: str | None = None,
                 extra: tuple[str, ...] = (), **flags: Any) -> CliDesign:
    """The design of the flags over the design file over the concept's defaults.

    Raises
    ------
    CliError
        A file that cannot be read, a flag or key that is not a parameter of the
        concept, ``--form`` with another concept than the BIQS, a value out of its
        domain (naming it), ``--isolator`` contradicting the file's.
    """
    file_concept, values = read_design_file(config) if config is not None else ({}, {})
    if isolator is not None and file_concept.get("isolator", isolator) != isolator:
        raise CliError(f"--isolator {isolator} contradicts isolator = "
                       f"{file_concept['isolator']!r} in {config}")
    data = dict(file_concept)
    name = isolator or data.get("isolator", "biqs")
    data["isolator"] = name
    if form is not None:
        if name != "biqs":
            raise CliError(f"--form {form} applies to the BIQS only; isolator {name} has no form "
                           "(drop --form or use --isolator biqs)")
        data["form"] = form
    if force_law is not None:
        data["custom"] = dict(data.get("custom", {})) | {"force": force_law}
    if u_range is not None:
        data["u_range"] = _range(u_range)
    if name == "custom" and "custom" in data and "u_range" in data and \
            "u_range" in data["custom"]:
        data["custom"]["u_range"] = data.pop("u_range")
    if name == "custom" and "force" not in data.get("custom", {}):
        raise CliError("--isolator custom needs its force law: --force-law 'k*u + c*du' (an "
                       "expression in u, du and the parameters), or [custom] force in --config")
    given_flags = {k: v for k, v in flags.items() if v is not None}
    keys = set(values) | set(given_flags) | set(_extra(extra))
    concept = parse_concept(data, config or "the command line")
    concept = concept.resolved(_names(concept, keys))
    if concept.isolator == "smd" and concept.equivalent and "equivalent" not in data:
        biqs_only = sorted(_names(concept, keys) - set(_all_names(
            Concept("smd", equivalent=False), set())) - {"impulse", "duration"})
        warnings.warn(f"the SMD is the equivalent of a BIQS design, because {', '.join(biqs_only)} "
                      "is a BIQS parameter: k and Cd are the BIQS's spring and damper; give only "
                      "m1, m2, k, Cd, kb, inerter for an SMD of its own", UserWarning,
                      stacklevel=2)
    by_dest = {_flag(n)[2:].replace("-", "_"): n for n in _all_names(concept, keys)}
    unknown = sorted(k for k in values if k.lower() not in by_dest)
    if unknown:
        raise CliError(f"unknown key(s) {', '.join(unknown)} in config file {config}; known "
                       f"keys: {', '.join(CONCEPT_KEYS)}, {', '.join(by_dest.values())}")
    table = {by_dest[key.lower()]: value for key, value in values.items()}
    overridden = {by_dest.get(k.lower(), k) for k in given_flags} | _names(concept,
                                                                          set(_extra(extra)))
    _check_file_values(concept, keys, {k: v for k, v in table.items() if k not in overridden},
                       config)
    for key, value in given_flags.items():
        if key.lower() not in by_dest:
            raise CliError(f"--{key.replace('_', '-')} is not a parameter of isolator {name}; "
                           f"its parameters are {_describe(concept, keys)}")
        table[by_dest[key.lower()]] = value
    table.update(_extra(extra))
    if "theta0_deg" in table and not 0.0 < _number("theta0-deg", table["theta0_deg"]) < 90.0:
        raise CliError(f"theta0-deg must satisfy 0 < theta0-deg < 90, got "
                       f"{table['theta0_deg']!r}")
    if concept.isolator == "biqs" or concept.equivalent:     # Params' own checks and words
        fields = {k: v for k, v in table.items() if k != "theta0_deg"}
        if "theta0_deg" in table:
            fields["theta0"] = math.radians(table["theta0_deg"])
        Params().replace(**fields)
    try:
        batch = concept.build(table)
    except ParameterError as exc:           # its words name the concept's parameters
        raise CliError(str(exc)) from None
    if batch.model is None:
        raise CliError(str(batch.message[0]))
    values_out = {k: float(v[0]) for k, v in batch.table.items()}
    return CliDesign(concept=concept, model=batch.model.design(0), values=values_out)


def _number(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise CliError(f"{key} must be a finite number, got {value!r}")
    return float(value)


def _check_file_values(concept: Concept, keys: set[str], table: dict[str, Any],
                       config: str | None) -> None:
    """Each parameter value the design file gives a number within its domain, or one line
    naming the file, the parameter, its value and its limit."""
    domains = {}
    for parameter in concept.parameters(tuple(keys)):
        domains[parameter.name] = parameter.domain
        domains.update({a.name: a.domain for a in parameter.aliases})
    for name, value in table.items():
        domain = domains.get(name)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or \
                not math.isfinite(value):
            words = domain.describe(name) if domain is not None else ""
            within = f" ({words})" if words and not words.endswith("number") else ""
            raise CliError(f"{name} in config file {config} must be a finite number{within}, "
                           f"got {value!r}")
        if domain is not None and not bool(domain.contains(float(value))):
            message = domain.message(name, float(value))
            where = f"{name} in config file {config}"
            raise CliError(where + message[len(name):] if message.startswith(name + " ")
                           else f"config file {config}: {message}")


def _names(concept: Concept, keys: set[str]) -> set[str]:
    """``keys`` as parameter names (a flag's ``cd`` is ``Cd``, ``l0`` is ``L0``)."""
    known = {n.lower(): n for n in _all_names(Concept(concept.isolator, force=concept.force,
                                                      equivalent=True
                                                      if concept.isolator == "smd" else None),
                                              keys)}
    return {known.get(k.lower(), k) for k in keys}


def _all_names(concept: Concept, keys: set[str]) -> list[str]:
    parameters = concept.parameters(tuple(keys))
    return [p.name for p in parameters] + [a.name for p in parameters for a in p.aliases]


def _describe(concept: Concept, keys: set[str]) -> str:
    return " ".join(_flag(n) for n in _all_names(concept, keys) if n != "theta0")


#: Significant digits of an angle written in degrees (the radian-to-degree rounding, about
#: 1e-15, is below them; no measurement resolves an angle to 1e-12).
DEGREE_DIGITS = 12


def design_toml(concept: Concept, values: dict[str, float], comments: tuple[str, ...] = ()
                ) -> str:
    """A design file (``--config``) of one design: the concept's keys and its parameters.

    The BIQS angle is written as ``theta0_deg`` (degrees) in :data:`DEGREE_DIGITS`
    significant digits (so that 30 degrees, stored in radians, reads back as
    ``30.0``, not ``29.999999999999996``), whole numbers as integers, every other
    value as its shortest round-trip form.
    """
    lines = [f"# {c}" for c in comments]
    lines.append(f"isolator = {concept.isolator!r}".replace("'", '"'))
    if concept.isolator == "biqs":
        lines.append(f'form = "{concept.form or "exact"}"')
    if concept.u_range is not None:
        lines.append(f"u_range = [{concept.u_range[0]!r}, {concept.u_range[1]!r}]")
    whole = {p.name for p in concept.parameters(tuple(values)) if p.integer}
    for key, value in values.items():
        if key == "theta0" and concept.isolator in ("biqs", "smd") and "n" in values:
            lines.append(f"theta0_deg = {float(f'{math.degrees(value):.{DEGREE_DIGITS}g}')!r}")
        elif key in whole:
            lines.append(f"{key} = {int(value)}")
        else:
            lines.append(f"{key} = {float(value)!r}")
    if concept.force is not None:
        lines += ["[custom]", "force = " + _quoted(concept.force)]
    return "\n".join(lines) + "\n"


def _quoted(text: str) -> str:
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'

