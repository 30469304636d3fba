"""The explorer's design as a design file (TOML), and a design file read back.

A design file names the concept and its options, then its parameters by name::

    # a design of biqs explore
    isolator = "qzs"            # biqs | smd | qzs | geometric-damping | polynomial | custom
    m1 = 2.0
    kv = 1000.0
    ...
    inerter = 0.0
    [custom]                    # the custom force law only
    force = "k*u + k3*u**3 + c*du"

with ``form`` for the BIQS, its angle as ``theta0_deg`` (degrees) and ``u_range
= [lo, hi]`` for a stroke: the keys of the design files of ``biqs impulse
--config`` and of the best designs ``biqs optimize`` and ``biqs compare``
write (DESIGN.md, "Isolator concepts").  :func:`read_design_toml` is strict:
bytes that are not UTF-8 TOML, an unknown concept, key or option, a value that
is not a number or is out of its domain are refused with one line naming it,
through the reader of every biqs design file
(:func:`biqs.models.concept_spec.parse_concept`, then the concept's own checks).  Nothing in the file is executed
(a force law is parsed, never evaluated).  No Panel here.
"""

from __future__ import annotations

import math
import tomllib
from pathlib import Path
from typing import Any

from ..errors import ParameterError
from ..models.concept_spec import CONCEPT_KEYS, Concept, parameter_names, parse_concept
from ..models.concept_spec import design_toml as concept_toml
from .design import ExplorerDesign

__all__ = ["design_toml", "read_design_toml"]


def design_toml(design: ExplorerDesign) -> str:
    """The design file of ``design``: its concept, options and every parameter, written
    by the writer of every biqs design file (:func:`biqs.models.concept_spec.design_toml`:
    the angle in degrees to :data:`~biqs.models.concept_spec.DEGREE_DIGITS` significant
    digits, every other float so that it reads back exactly), units as comments.
    """
    concept = Concept(design.isolator, form=design.form if design.isolator == "biqs" else None,
                      force=design.force if design.isolator == "custom" else None,
                      u_range=design.u_range)
    return concept_toml(concept, design.values, (f"a design of biqs explore "
                                                 f"({design.isolator}): biqs impulse --config "
                                                 "THIS_FILE",), units=True)


def _parse(data: bytes, name: str) -> dict[str, Any]:
    try:
        return tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError as exc:
        raise ParameterError(f"design file {name} is not TOML text: byte "
                             f"0x{exc.object[exc.start]:02x} at position {exc.start} is not "
                             "UTF-8", field="config", value=name) from None
    except tomllib.TOMLDecodeError as exc:
        raise ParameterError(f"design file {name} is not valid TOML: {exc}", field="config",
                             value=name) from None


def read_design_toml(data: bytes, name: str = "imported.toml") -> dict[str, Any]:
    """The design of a design file, as fields of :class:`~biqs.explorer.design.ExplorerDesign`.

    Parameters
    ----------
    data : bytes
        The file's bytes.
    name : str
        The file's name, for messages (its folder is dropped).

    Returns
    -------
    dict
        ``isolator``, ``values`` (every parameter of the concept by name, defaults
        filled in, ``theta0`` in rad), and ``form``, ``force``, ``u_range`` when the
        file gives them.

    Raises
    ------
    ParameterError
        Naming the file and what is wrong (``field="config"``).
    """
    name = Path(name).name
    table = _parse(data, name)
    given = {key: table.pop(key) for key in list(table) if key in CONCEPT_KEYS}
    try:        # the concept's keys read as every design file of biqs reads them
        concept = parse_concept(given, f"design file {name}")
        names = parameter_names(concept, table)          # cd is Cd, l0 is L0
        values = {names[key]: _value(key, value) for key, value in table.items()}
        batch = concept.build(values)
    except (ParameterError, TypeError, ValueError) as exc:
        text = str(exc)
        raise ParameterError(text if f"design file {name}" in text
                             else f"design file {name}: {text}", field="config",
                             value=name) from None
    if batch.model is None:
        raise ParameterError(f"design file {name}: {batch.message[0]}", field="config",
                             value=name)
    fields: dict[str, Any] = {"isolator": concept.isolator,
                              "values": {key: float(column[0])
                                         for key, column in batch.table.items()}}
    if concept.form is not None:
        fields["form"] = concept.form
    if concept.force is not None:
        fields["force"] = concept.force
    if concept.u_range is not None:
        fields["u_range"] = tuple(concept.u_range)
    return fields


def _value(key: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ParameterError(f"{key} must be a finite number, got {value!r}", field=key)
    return float(value)
