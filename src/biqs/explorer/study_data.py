"""A design study (``biqs study run``) as the explorer shows it: columns, a box, a design.

:func:`load_study` reads the zarr store through :func:`biqs.design.engine.store.open_study`
(xarray) into plain arrays: the study's concept and its options (from the
store's ``biqs_config`` attribute, :func:`biqs.models.concept_spec.parse_concept`),
its coordinates (the concept's design parameters, their aliases such as
``theta0_deg``, and the load's ``impulse`` and ``duration`` when the study
varies them), the metrics that were computed, and each design's status.
:meth:`StudyData.inside` is a box selection, :meth:`StudyData.design` one
design as an :class:`~biqs.explorer.design.ExplorerDesign` of the study's
concept, with the study's load and solver settings (read by the design layer:
:func:`biqs.design.config.study.stored_settings`).  No Panel here.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..design.metrics.catalogue import METRICS, PARAMETERS, STATUS
from ..design.config.study import ImpulseSettings, stored_settings
from ..design.engine.store import LOAD_COORDINATES, open_study, study_attrs
from ..errors import ParameterError
from ..models import FORMS
from ..models.concept_spec import Concept, parse_concept
from ..params import Params
from ..status import computed
from .compute import SETTINGS
from .design import ISOLATORS, LOADS, ExplorerDesign

__all__ = ["StudyData", "load_study"]


@dataclass(frozen=True)
class StudyData:
    """The designs of a study and their metrics.

    Attributes
    ----------
    path : str
        The store.
    parameters : dict of str to ndarray (D,)
        The store's coordinates: the concept's design parameters (:attr:`names`,
        ``theta0`` in rad), then their aliases and the load's varied quantities.
    metrics : dict of str to ndarray (D,)
        The computed metrics (NaN where a design failed).
    status : ndarray of int (D,)
        A code of :data:`biqs.design.metrics.catalogue.STATUS` per design.
    units : dict of str to str
        Units of every column.
    concept : Concept
        The study's isolator concept and its options (form, custom force, ``u_range``).
    names : tuple of str
        The concept's design parameters, in the concept's order.
    config : dict
        The study's configuration (the store's ``biqs_config``).
    """

    path: str
    parameters: dict
    metrics: dict
    status: np.ndarray
    units: dict
    concept: Concept = field(default_factory=Concept)
    names: tuple[str, ...] = PARAMETERS
    config: dict = field(default_factory=dict)

    @property
    def size(self) -> int:
        """Number of designs ``D``."""
        return int(self.status.size)

    @property
    def columns(self) -> dict:
        """Parameters and metrics together, by name."""
        return {**self.parameters, **self.metrics}

    def values(self, index: int) -> dict[str, float]:
        """The design parameters of design ``index`` by name (an integer one as an int)."""
        return {name: self.parameters[name][index].item() for name in self.names}

    def params(self, index: int) -> Params:
        """The design ``index`` of a BIQS study as :class:`~biqs.params.Params`.

        Raises
        ------
        ParameterError
            The study is not one of BIQS designs.
        """
        if self.concept.isolator != "biqs":
            raise ParameterError(f"the designs of study {self.path} are {self.concept.label} "
                                 "designs, not BIQS designs", field="isolator",
                                 value=self.concept.isolator)
        values = self.values(index)
        values["n"] = int(values["n"])
        return Params(**values)

    def design(self, index: int, base: ExplorerDesign | None = None) -> ExplorerDesign:
        """Design ``index`` as the explorer shows it: the study's concept and options, the
        design's parameter values, the study's load (its ``impulse``, ``duration``, ``t_end``
        and ``dt``; the design's own impulse and duration where the study varies them)
        and periodic force; the other settings are ``base``'s.

        A design of the equivalent SMD (``isolator = "smd"``, ``equivalent = true``: BIQS
        designs whose model is their SMD) is shown as that SMD (``k = a1``, ``Cd = g0``).
        A load the explorer does not have (on ``m2``, a CSV history) leaves ``base``'s.

        Raises
        ------
        ParameterError
            A design the explorer's state refuses (:class:`ExplorerDesign`).
        """
        base = base or ExplorerDesign()
        concept, values = self.concept, self.values(index)
        if concept.isolator == "smd" and concept.resolved(values).equivalent:
            batch = concept.build({k: np.asarray([v]) for k, v in values.items()})
            if batch.model is None:
                raise ParameterError(f"design {index} of the study has no equivalent SMD: "
                                     f"{batch.message[0]}", field="isolator", value="smd")
            smd = batch.model.design(0)
            values = {name: float(getattr(smd, name))
                      for name in Concept("smd", equivalent=False).names}
        return base.replace(isolator=concept.isolator, values=values,
                            form=(concept.form or FORMS[0]) if concept.isolator == "biqs"
                            else base.form,
                            force=concept.force if concept.force is not None else base.force,
                            u_range=concept.u_range, **self._settings(index))

    def notes(self) -> tuple[str, ...]:
        """What :meth:`design` shows differently from the study, in words."""
        out = []
        if self.concept.isolator == "smd" and self.concept.resolved(self.names).equivalent:
            out.append("shown as its equivalent SMD (k = a1, Cd = g0)")
        impulse, _ = stored_settings(self.config)
        if impulse is not None and self._load(impulse) is None:
            kind = impulse.load.kind if impulse.load is not None else \
                self.config.get("load", {}).get("kind", "impulse")
            out.append(f"the study's load ({kind} on {impulse.on}) is not one "
                       "of the explorer's: the explorer's load is kept")
        return tuple(out)

    def _load(self, impulse: ImpulseSettings) -> dict[str, Any] | None:
        """The study's load as the explorer's fields (None: one the explorer does not have:
        on ``m2``, or a CSV history, whose stored settings have no ``load``)."""
        load = impulse.load
        if impulse.on != "m1" or (load is None and "load" in self.config):
            return None
        if load is None:
            return {"load": "impulse", "impulse": impulse.impulse}
        if load.kind not in LOADS:
            return None
        out = {"load": load.kind, "impulse": load.impulse}
        if load.duration is not None:
            out["duration"] = load.duration
        return out

    def _settings(self, index: int) -> dict[str, Any]:
        """The explorer's fields the study sets for design ``index`` (its settings as the
        design layer reads them: :func:`biqs.design.config.study.stored_settings`)."""
        out: dict[str, Any] = {}
        impulse, frequency = stored_settings(self.config)
        if impulse is not None:
            load = self._load(impulse)
            if load is not None:
                out.update(load)
                out.update({k: float(self.parameters[k][index]) for k in LOAD_COORDINATES
                            if k in self.parameters})
            out.update(t_end=impulse.t_end, dt=impulse.dt)
        if frequency is not None:
            out.update(omega=frequency.omega, force_amplitude=frequency.force_amplitude,
                       harmonics=frequency.harmonics)
        return out

    def inside(self, x: str, y: str, box: tuple[float, float, float, float]) -> np.ndarray:
        """Indices of the designs with column ``x`` in ``[box[0], box[1]]`` and ``y`` in
        ``[box[2], box[3]]`` (a box selection), each ``(K,)``."""
        cx, cy = self.columns[x], self.columns[y]
        x0, x1, y0, y1 = box
        keep = (cx >= min(x0, x1)) & (cx <= max(x0, x1)) & (cy >= min(y0, y1)) & \
            (cy <= max(y0, y1))
        return np.flatnonzero(keep)

    def status_name(self, index: int) -> str:
        """The status of design ``index`` in words."""
        return STATUS.get(int(self.status[index]), "pending")

    def ok(self) -> np.ndarray:
        """A mask of the designs whose metrics were computed (not decayed by ``t_end``
        counts: only its ``decay_time`` is NaN), ``(D,)``."""
        return computed(self.status)


def load_study(path: str | Path) -> StudyData:
    """Read a study's store into memory.

    Raises
    ------
    ParameterError
        ``path`` is not a study made by ``biqs study run``, or its concept is not one the
        explorer shows (one line naming it).
    """
    ds = open_study(path).load()
    config = study_attrs(path)["biqs_config"]
    concept = parse_concept(config, f"study {path}")
    _check_shown(concept, path)
    coords = [name for name in ds.coords if ds[name].dims == ("design",)]
    names = tuple(p.name for p in concept.parameters(coords) if p.name in coords)
    order = list(names) + sorted(set(coords) - set(names))
    parameters = {name: np.asarray(ds[name].values) for name in order}
    metrics = {name: np.asarray(ds[name].values, dtype=float) for name in METRICS
               if name in ds.data_vars}
    units = {name: str(ds[name].attrs.get("units", "")) for name in order}
    units.update({name: METRICS[name].units for name in metrics})
    return StudyData(path=str(path), parameters=parameters, metrics=metrics,
                     status=np.asarray(ds["status"].values, dtype=int), units=units,
                     concept=concept, names=names, config=config)


def _check_shown(concept: Concept, path: str | Path) -> None:
    """Refuse a concept the explorer has no page for (a ParameterError naming it)."""
    if concept.isolator not in ISOLATORS:
        raise ParameterError(f"the explorer cannot show study {path}: its isolator "
                             f"{concept.isolator!r} is not one of {', '.join(ISOLATORS)}",
                             field="isolator", value=concept.isolator, limit=ISOLATORS)
    clash = [name for name in concept.names if name in SETTINGS]
    if clash:
        raise ParameterError(f"the explorer cannot show study {path}: the parameter "
                             f"{clash[0]!r} of its custom force has the name of a control "
                             f"of the explorer ({', '.join(SETTINGS)})", field="custom.force",
                             value=clash[0])
