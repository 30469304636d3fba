"""The configuration of a design study, from a TOML file or from Python.

The TOML schema (DESIGN.md, "Studies"); every table but ``[space]`` is
optional::

    isolator = "biqs"          # or smd, qzs, geometric-damping, polynomial, custom
    form = "exact"             # the BIQS's: or "taylor", "taylor-linear-damping"
    [space]
    sampling = "sobol"         # sobol | lhs | random | grid | table
    samples = 4096             # grid: points per range; table: ignored
    seed = 1
    table = "designs.csv"      # sampling = "table" (relative to the config file)
    [space.ranges]             # continuous, [low, high]
    k = [800.0, 2000.0]
    [space.choices]            # discrete values
    n = [2, 3, 4, 5]
    [fixed]                    # the rest; default: the paper's reference design
    m1 = 2.0
    [impulse]                  # impulse metrics (Eq. 17), on m1 unless on = "m2"
    impulse = 0.6
    t_end = 10.0
    dt = 0.005
    backend = "numpy"          # optional: impulse_metrics' default otherwise
    [frequency]                # periodic metrics (harmonic balance)
    omega = [0.3, 30.0, 200]   # start, stop, points
    force_amplitude = 2.0
    harmonics = 3
    backend = "numpy"          # optional: periodic_metrics' default otherwise
    [load]                     # optional: a finite load instead of the ideal impulse
    kind = "half-sine"         # impulse | half-sine | rectangular | triangular
    impulse = 0.6              #   | sawtooth | haversine | csv (with file = "F.csv")
    duration = 0.05
    on = "m1"
    [metrics]                  # optional: SRS values of each design's a1 or a2
    srs = { of = "a2", q = 10, frequencies_hz = [5, 10, 50] }

The ranges, choices and fixed values name the concept's own parameters
(:mod:`biqs.models.concept_spec`: a stroke ``u_range``, the SMD's
``equivalent``, and a custom force law in ``[custom] force = "..."``); the
parameters not named take the concept's defaults.  A study without ``[impulse]`` and ``[frequency]`` computes the impulse
metrics with the defaults.  With ``[load]`` (:mod:`biqs.design.config.load`)
the transient metrics are those of that load (``[impulse]`` then keeps
``t_end``, ``dt`` and ``backend``; the load's ``impulse`` and ``duration``
may instead be ranged or chosen in ``[space]``); ``[metrics] srs``
(:mod:`biqs.design.metrics.srs`) adds SRS metrics.  Every error — an unknown
key or table, a value of the wrong type or out of range — is one
:class:`~biqs.errors.ParameterError` naming the key and the file.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ..._validation import plain
from ...errors import ParameterError
from ...models import FORMS
from ...models.concept_spec import CONCEPT_KEYS, Concept, as_concept, parse_concept
from .load import LOAD_PARAMETERS, LoadSettings, parse_load
from ..metrics.srs import parse_metrics
from .settings import FrequencySettings, ImpulseSettings
from .space import DesignSpace
from .toml_file import read_toml

__all__ = ["StudyConfig", "ImpulseSettings", "FrequencySettings", "load_config", "parse_config",
           "stored_settings"]

@dataclass(frozen=True)
class StudyConfig:
    """A design study: the designs, the model, and the metrics to compute.

    Attributes
    ----------
    space : DesignSpace
    isolator : str or Concept
        The concept (:data:`~biqs.models.concepts.CONCEPTS`): the space's own
        when this is the default ``"biqs"``; another one re-validates the space
        against that concept's parameters.  Kept as the concept's name
        (:attr:`concept` has its options).
    form : {"exact", "taylor", "taylor-linear-damping"}
        The BIQS model (ignored by the other concepts).
    impulse : ImpulseSettings or None
        Impulse metrics; None: not computed.
    frequency : FrequencySettings or None
        Periodic metrics; None: not computed.
    source : str
        Where the configuration came from (a file name, or ``"python"``).
    """

    space: DesignSpace
    isolator: str = "biqs"
    form: str = FORMS[0]
    impulse: ImpulseSettings | None = field(default_factory=ImpulseSettings)
    frequency: FrequencySettings | None = None
    source: str = "python"

    def __post_init__(self) -> None:
        if not isinstance(self.space, DesignSpace):
            raise ParameterError("space must be a DesignSpace", field="space")
        if self.form not in FORMS:
            raise ParameterError(f"form must be one of {', '.join(FORMS)}, got "
                                 f"{plain(self.form)}", field="form", value=self.form,
                                 limit=FORMS)
        concept = as_concept(self.isolator, self.form)
        if concept.is_default and not self.space.concept.is_default:
            concept = self.space.concept
        elif concept != self.space.concept:
            object.__setattr__(self, "space", replace(self.space, isolator=concept))
        concept = self.space.concept
        object.__setattr__(self, "isolator", concept.isolator)
        object.__setattr__(self, "form", concept.form or FORMS[0])
        if self.impulse is None and self.frequency is None:
            raise ParameterError("a study needs impulse or frequency settings (or both)",
                                 field="impulse")

    @property
    def concept(self) -> Concept:
        """The isolator concept with its options (the space's)."""
        return self.space.concept

    def as_dict(self) -> dict[str, Any]:
        """The configuration as plain data, the schema of the TOML file (for the attributes)."""
        out: dict[str, Any] = self.concept.as_dict() | {"form": self.form,
                                                        "space": self.space.as_dict()}
        if self.isolator != "biqs":
            out.pop("form")
        for name in ("impulse", "frequency"):
            settings = getattr(self, name)
            if settings is not None:
                values = {k: v for k, v in vars(settings).items()
                          if v is not None and k not in ("load", "srs")}
                out[name] = {k: list(v) if isinstance(v, tuple) else v for k, v in values.items()}
        if self.impulse is not None and self.impulse.load is not None:
            for key in ("impulse", "on"):
                out["impulse"].pop(key)
            out["load"] = self.impulse.load.as_dict()
        if self.impulse is not None and self.impulse.srs is not None:
            out["metrics"] = {"srs": self.impulse.srs.as_dict()}
        return out


_TOP = {"space", "fixed", "impulse", "frequency", "load", "metrics"} | set(CONCEPT_KEYS)
_SPACE = {"sampling", "samples", "seed", "table", "ranges", "choices"}
_IMPULSE = {"impulse", "t_end", "dt", "on", "backend"}
_FREQUENCY = {"omega", "force_amplitude", "harmonics", "backend"}


def _table(data: dict, key: str, allowed: set[str] | None, where: str) -> dict:
    value = data.get(key, {})
    if not isinstance(value, dict):
        raise ParameterError(f"{key} in {where} must be a table, got {plain(value)}", field=key,
                             value=value)
    if allowed is not None:
        unknown = sorted(set(value) - allowed)
        if unknown:
            raise ParameterError(f"unknown key {key}.{unknown[0]} in {where}; the keys of [{key}] "
                                 f"are {', '.join(sorted(allowed))}", field=f"{key}.{unknown[0]}")
    return value


def parse_config(data: dict[str, Any], source: str = "python",
                 folder: Path | None = None) -> StudyConfig:
    """A :class:`StudyConfig` from the parsed TOML ``data`` (the schema above).

    Parameters
    ----------
    data : dict
        The TOML document.
    source : str
        Named in every error (the file).
    folder : Path, optional
        Where a relative ``space.table`` is (default: the current folder).

    Raises
    ------
    ParameterError
        Naming the key and ``source``.
    """
    try:
        return _parse(data, source, folder)
    except ParameterError as exc:
        if source in str(exc):
            raise
        raise ParameterError(f"{exc} (in {source})", field=exc.field, value=exc.value,
                             limit=exc.limit) from None


def _parse(data: dict[str, Any], source: str, folder: Path | None) -> StudyConfig:
    unknown = sorted(set(data) - _TOP)
    if unknown:
        raise ParameterError(f"unknown key {unknown[0]} in {source}; the keys are "
                             f"{', '.join(sorted(_TOP))}", field=unknown[0])
    if "space" not in data:
        raise ParameterError(f"{source} has no [space] table", field="space")
    space = _table(data, "space", _SPACE, source)
    ranges = _table(space, "ranges", None, source)
    choices = _table(space, "choices", None, source)
    fixed = _table(data, "fixed", None, source)
    table = space.get("table")
    if table is not None:
        if not isinstance(table, str):
            raise ParameterError(f"space.table in {source} must be a file name, got "
                                 f"{plain(table)}", field="space.table", value=table)
        table = Path(table) if folder is None or Path(table).is_absolute() else folder / table
    kwargs = {k: space[k] for k in ("sampling", "samples", "seed") if k in space}
    concept = parse_concept(data, source)
    design_space = DesignSpace(ranges={k: tuple(v) if isinstance(v, list) else v
                                       for k, v in ranges.items()},
                               choices=choices, fixed=fixed, table=table, isolator=concept,
                               **kwargs)
    impulse = frequency = None
    if "impulse" in data or "frequency" not in data or "load" in data or "metrics" in data:
        impulse = _impulse(data, source, folder, design_space)
    if "frequency" in data:
        values = dict(_table(data, "frequency", _FREQUENCY, source))
        if isinstance(values.get("omega"), list):
            values["omega"] = tuple(values["omega"])
        frequency = FrequencySettings(**values)
    return StudyConfig(space=design_space, isolator=design_space.concept,
                       form=design_space.concept.form or FORMS[0], impulse=impulse,
                       frequency=frequency, source=source)


def _impulse(data: dict[str, Any], source: str, folder: Path | None,
             space: DesignSpace) -> ImpulseSettings:
    """``[impulse]``, ``[load]`` and ``[metrics]``: what the transient metrics are of."""
    values = dict(_table(data, "impulse", _IMPULSE, source))
    varied = {name: tuple(space.ranges[name]) if name in space.ranges else
              tuple(space.choices[name]) for name in LOAD_PARAMETERS
              if name in space.ranges or name in space.choices}
    if "load" in data:
        given = sorted({"impulse", "on"} & set(values))
        if given:
            raise ParameterError(f"impulse.{given[0]} in {source}: with a [load] table the "
                                 f"load's impulse and mass are given there", field=
                                 f"impulse.{given[0]}", value=values[given[0]])
        settings = ImpulseSettings(**values)       # t_end and dt checked first
        load = parse_load(data["load"], source, folder, t_end=settings.t_end, dt=settings.dt,
                          space_values=varied, ranged=tuple(n for n in varied
                                                            if n in space.ranges))
        values["load"] = load
    elif varied:
        name = next(iter(varied))
        if name == "duration":
            raise ParameterError(f"[space] varies duration in {source}, which needs a pulse "
                                 f"([load] kind = ...)", field="duration")
        if "impulse" in values:
            raise ParameterError(f"impulse is given in [impulse] and varied in [space] of "
                                 f"{source}; give it once", field="impulse.impulse")
        values["impulse"] = varied["impulse"][0]
    if "metrics" in data:
        values["srs"] = parse_metrics(data["metrics"], source)
    return ImpulseSettings(**values)


def load_config(path: str | Path) -> StudyConfig:
    """Read and validate a study's TOML file (:func:`parse_config`).

    Raises
    ------
    ParameterError
        The file cannot be read, is not TOML, or breaks the schema (naming the key).
    """
    path = Path(path)
    return parse_config(read_toml(path), source=str(path), folder=path.parent)


def stored_settings(data: dict[str, Any]) -> tuple[ImpulseSettings | None,
                                                   FrequencySettings | None]:
    """The impulse and frequency settings of a configuration as :meth:`StudyConfig.as_dict`
    writes it (a study's ``biqs_config``), validated as :func:`parse_config` validates them.

    A CSV load keeps only its file's name and digest there, not its samples: its
    settings are the ideal impulse's on the same mass (``load`` None); ``data["load"]``
    still names it.

    Raises
    ------
    ParameterError
        A stored value out of its domain (naming it).
    """
    impulse = frequency = None
    if "impulse" in data:
        values = {k: tuple(v) if isinstance(v, list) else v for k, v in data["impulse"].items()}
        load = dict(data.get("load", {}))
        if load.get("kind") == "csv":
            values["on"] = load.get("on", "m1")
        elif load:
            values["load"] = LoadSettings(**load)
        impulse = ImpulseSettings(**values)
    if "frequency" in data:
        values = dict(data["frequency"])
        if isinstance(values.get("omega"), list):
            values["omega"] = tuple(values["omega"])
        frequency = FrequencySettings(**values)
    return impulse, frequency
