"""Which isolator concept? Each concept optimised under the same load, objective and constraints.

:func:`compare` runs :func:`~biqs.design.search.optimization.optimize` (the
optimisation of ``biqs optimize``: differential evolution, or NSGA-II for two
objectives, each generation one batch of designs) once per concept of a
:class:`~biqs.design.config.compare.CompareConfig`, evaluates every metric of
each concept's best design, and says which concept wins and by how much
(:attr:`CompareResult.sentence`).  The winner is the best feasible concept in
the first objective; a concept with no feasible design never wins.  A best
design that sits on a bound of its concept's design space (the optimum may lie
beyond it), or that has not decayed by ``t_end`` (its ``decay_time`` is NaN), is
flagged in the summary and the sentence (:attr:`ConceptOutcome.cautions`).
:func:`best_histories` and :func:`best_frequency_responses` are the responses
of the best designs (the figures of ``biqs compare``).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping

import numpy as np

from ...analysis.frequency.response import frequency_response
from ...analysis.time.impulse import ImpulseResponse, impulse_response
from ...analysis.time.transient import transient_response
from ...errors import ParameterError
from ...models.base import Isolator
from ...models.concept_spec import Concept
from ...status import Status
from ..config.compare import CompareConfig, load_compare_config, parse_compare_config
from ..config.load import LOAD_PARAMETERS
from ..config.objectives import Constraint, OptimizationConfig
from ..engine.chunk import chunk_settings, compute_chunk, study_metrics
from ..metrics.catalogue import metric
from .optimization import OptimizationResult, optimize

__all__ = ["compare", "CompareResult", "ConceptOutcome", "best_histories",
           "best_frequency_responses", "BOUND_FRACTION", "on_bounds"]

#: A best value closer to an end of its range than this fraction of the range is on it
#: (an optimiser stopped after a few generations lands near a bound, not on it).
BOUND_FRACTION = 0.01


def on_bounds(best: Mapping[str, float], ranges: Mapping[str, tuple[float, float]]
              ) -> tuple[tuple[str, float, str, tuple[float, float]], ...]:
    """The free parameters of ``best`` on an end of their range: ``(name, value, "low" or
    "high", (low, high))`` each, within :data:`BOUND_FRACTION` of the range's width."""
    out = []
    for name, (low, high) in ranges.items():
        if name not in best:
            continue
        value, width = float(best[name]), high - low
        for end, bound in (("low", low), ("high", high)):
            if abs(value - bound) <= BOUND_FRACTION * width:
                out.append((name, value, end, (float(low), float(high))))
    return tuple(out)


@dataclass(frozen=True)
class ConceptOutcome:
    """One concept of a comparison: its best design and every metric of it.

    Attributes
    ----------
    label : str
        Its key in ``[concepts]``.
    concept : Concept
    parameters : dict of str to float
        The best design, every parameter of the concept (``theta0`` in rad).
    free : dict of str to float
        Its free parameters (those optimised).
    metrics : dict of str to float
        Every metric the configuration computes, of the best design.
    feasible : bool
        Whether it meets every constraint.
    violation : float
        Its total relative violation (0 when feasible).
    evaluations : int
        Designs evaluated to find it.
    seconds : float
    optimization : OptimizationResult
        The whole optimisation (history, Pareto front).
    model : Isolator
        The best design's model (one design).
    status : Status
        How the best design's computation ended (``NOT_DECAYED``: its response
        has not decayed by ``t_end``).
    status_message : str
        Its failures in words ("" when ok).
    at_bounds : tuple of (name, value, end, (low, high))
        Its free parameters on an end of their range (:func:`on_bounds`): the
        optimum may lie outside the design space.
    """

    label: str
    concept: Concept
    parameters: dict[str, float]
    free: dict[str, float]
    metrics: dict[str, float]
    feasible: bool
    violation: float
    evaluations: int
    seconds: float
    optimization: OptimizationResult
    model: Isolator
    status: Status = Status.OK
    status_message: str = ""
    at_bounds: tuple[tuple[str, float, str, tuple[float, float]], ...] = ()

    @property
    def cautions(self) -> tuple[str, ...]:
        """What to doubt about the best design, in words: each bound it sits on, and a
        response that has not decayed (empty when neither)."""
        out = [f"{name} = {value:.4g} on the {end} end of its range [{lo:.4g}, {hi:.4g}] "
               "(the optimum may lie outside)" for name, value, end, (lo, hi) in self.at_bounds]
        if self.status == Status.NOT_DECAYED:
            out.append("its response has not decayed by t_end (decay_time is NaN; "
                       "a longer t_end would say when it does)")
        elif self.status != Status.OK:
            out.append(f"{self.status.label}: {self.status_message}")
        return tuple(out)

    def as_dict(self) -> dict[str, Any]:
        """Plain data (an entry of ``compare.json``)."""
        return {"isolator": self.concept.as_dict(), "parameters": self.parameters,
                "free": self.free, "metrics": self.metrics, "feasible": self.feasible,
                "violation": self.violation, "evaluations": self.evaluations,
                "seconds": self.seconds, "message": self.optimization.message,
                "status": self.status.label,
                "at_bounds": [{"parameter": name, "value": value, "end": end,
                               "range": list(bounds)}
                              for name, value, end, bounds in self.at_bounds],
                "cautions": list(self.cautions)}


@dataclass(frozen=True)
class CompareResult:
    """What :func:`compare` found: every concept's best design, and the winner.

    Attributes
    ----------
    outcomes : dict of str to ConceptOutcome
        By label, in the configuration's order.
    objectives : tuple of (metric, sense)
    constraints : tuple of Constraint
    winner : str or None
        The best feasible concept in the first objective (None: none is feasible).
    sentence : str
        Which concept wins and by how much, in words.
    seconds : float
    """

    outcomes: dict[str, ConceptOutcome]
    objectives: tuple[tuple[str, str], ...]
    constraints: tuple[Constraint, ...]
    winner: str | None
    sentence: str
    seconds: float

    def summary(self) -> str:
        """The comparison in a few lines: one per concept, then :attr:`sentence`."""
        lines = []
        for label, o in self.outcomes.items():
            shown = ", ".join(f"{name} = {o.metrics[name]:.4g} {metric(name).units}"
                              for name in self._shown())
            state = "feasible" if o.feasible else f"INFEASIBLE (violation {o.violation:.3g})"
            lines.append(f"{label:>18s}: {shown}; {state}; {o.evaluations} designs")
            lines += [f"{'':>18s}  caution: {c}" for c in o.cautions]
        return "\n".join(lines + [self.sentence])

    def _shown(self) -> list[str]:
        names = [name for name, _ in self.objectives] + [c.metric for c in self.constraints]
        return list(dict.fromkeys(names))

    def as_dict(self) -> dict[str, Any]:
        """Plain data (``compare.json``)."""
        objective: dict[str, list[str]] = {}
        for name, sense in self.objectives:
            objective.setdefault(sense, []).append(name)
        return {"concepts": {k: o.as_dict() for k, o in self.outcomes.items()},
                "objective": objective,
                "constraints": [c.describe() for c in self.constraints],
                "winner": self.winner, "sentence": self.sentence, "seconds": self.seconds}

    def to_xarray(self):
        """The comparison as an :class:`xarray.Dataset` with dimension ``concept``.

        Every metric (``units``, ``long_name``), ``feasible``, ``violation``,
        ``evaluations``, and each design parameter of any concept (NaN for a
        concept without it; the ``units`` of the first concept that has it).
        """
        import xarray as xr

        labels = list(self.outcomes)
        data: dict[str, Any] = {}
        names = list(dict.fromkeys(k for o in self.outcomes.values() for k in o.metrics))
        for name in names:
            m = metric(name)
            data[name] = ("concept", [o.metrics.get(name, math.nan)
                                      for o in self.outcomes.values()],
                          {"units": m.units, "long_name": m.long_name})
        data["feasible"] = ("concept", [o.feasible for o in self.outcomes.values()],
                            {"long_name": "the best design meets every constraint"})
        data["violation"] = ("concept", [o.violation for o in self.outcomes.values()],
                             {"units": "1", "long_name": "total relative constraint violation"})
        data["evaluations"] = ("concept", [o.evaluations for o in self.outcomes.values()],
                               {"units": "1", "long_name": "designs evaluated"})
        units: dict[str, str] = {}
        for o in self.outcomes.values():
            for p in o.concept.parameters(tuple(o.parameters)):
                units.setdefault(p.name, p.units or "1")
        for name, unit in units.items():
            if name in data:
                continue
            data[name] = ("concept", [o.parameters.get(name, math.nan)
                                      for o in self.outcomes.values()],
                          {"units": unit, "long_name": f"best design's parameter {name}"})
        coords = {"concept": labels,
                  "isolator": ("concept", [o.concept.isolator for o in self.outcomes.values()])}
        return xr.Dataset(data, coords=coords,
                          attrs={"title": "biqs compare", "winner": self.winner or "",
                                 "sentence": self.sentence})

    def to_dataframe(self):
        """:meth:`to_xarray` as a :class:`pandas.DataFrame`, one row per concept."""
        return self.to_xarray().to_dataframe()


def _outcome(label: str, config: OptimizationConfig, result: OptimizationResult
             ) -> ConceptOutcome:
    """Every metric of the best design of one concept's optimisation."""
    study = config.study
    designs = {k: np.array([v]) for k, v in result.parameters.items()}
    designs |= {k: np.array([result.best[k]]) for k in LOAD_PARAMETERS if k in result.best}
    values = compute_chunk(chunk_settings(study), designs)
    metrics = {m.name: float(values[m.name][0]) for m in study_metrics(study)}
    model = study.concept.build({k: v for k, v in designs.items()
                                 if k not in LOAD_PARAMETERS}).model.design(0)
    return ConceptOutcome(label=label, concept=study.concept, parameters=dict(result.parameters),
                          free=dict(result.best), metrics=metrics, feasible=result.feasible,
                          violation=result.violation, evaluations=result.evaluations,
                          seconds=result.seconds, optimization=result, model=model,
                          status=Status(int(values["status"][0])),
                          status_message=str(values["status_message"][0]),
                          at_bounds=on_bounds(result.best, study.space.ranges))


def _sentence(outcomes: dict[str, ConceptOutcome], objectives, constraints
              ) -> tuple[str | None, str]:
    """The winner and the sentence that says it, with the cautions of the concepts it names."""
    winner, text, named = _verdict(outcomes, objectives, constraints)
    for o in named:
        if o.cautions:
            text += f" Caution, {o.label}'s best design: {'; '.join(o.cautions)}."
    return winner, text


def _verdict(outcomes: dict[str, ConceptOutcome], objectives, constraints
             ) -> tuple[str | None, str, tuple[ConceptOutcome, ...]]:
    """The winner, the sentence that says it and the concepts the sentence names."""
    name, sense = objectives[0]
    unit = metric(name).units
    sign = 1.0 if sense == "minimize" else -1.0
    limits = " and ".join(c.describe() for c in constraints)
    feasible = sorted((o for o in outcomes.values() if o.feasible),
                      key=lambda o: sign * o.metrics[name])
    if not feasible:
        least = min(outcomes.values(), key=lambda o: o.violation)
        return None, (f"No concept meets the constraints ({limits}); the least violating is "
                      f"{least.label} (violation {least.violation:.3g})."), (least,)
    best = feasible[0]
    pareto = " (first objective; the Pareto fronts show the trade-off)" \
        if len(objectives) > 1 else ""
    head = f"{best.label} wins{pareto}: {name} = {best.metrics[name]:.4g} {unit}"
    if len(feasible) == 1:
        others = [o.label for o in outcomes.values() if o is not best]
        tail = f"; it is the only concept that meets {limits}" if others and limits else ""
        return best.label, head + tail + ".", (best,)
    second = feasible[1]
    a, b = best.metrics[name], second.metrics[name]
    word = "lower" if sense == "minimize" else "higher"
    by = f"{100 * abs(a - b) / abs(b):.1f} % {word} than" if b != 0 else f"{word} than"
    return best.label, f"{head}, {by} {second.label} ({b:.4g} {unit}).", (best, second)


def compare(config: CompareConfig | Mapping[str, Any] | str | Path,
            progress: bool | None = None) -> CompareResult:
    """Optimise each concept of ``config`` and say which one wins.

    Parameters
    ----------
    config : CompareConfig, mapping or path
        The configuration (:mod:`biqs.design.config.compare`), its TOML document
        as a dict, or its file.
    progress : bool or None
        A bar of generations per concept; None: on a terminal for a long run.

    Returns
    -------
    CompareResult

    Raises
    ------
    ParameterError
        A bad configuration (before any concept is optimised).

    Examples
    --------
    >>> r = compare({"impulse": {"impulse": 0.6, "t_end": 4.0},
    ...              "objective": {"minimize": ["max_abs_a2"]},
    ...              "constraints": {"max_abs_u": {"max": 0.035}},
    ...              "optimizer": {"population": 8, "generations": 4},
    ...              "concepts": {"smd": {"ranges": {"k": [20.0, 400.0]}}}}, progress=False)
    >>> r.winner, r.outcomes["smd"].feasible
    ('smd', True)
    """
    if isinstance(config, (str, Path)):
        config = load_compare_config(config)
    elif not isinstance(config, CompareConfig):
        if not isinstance(config, Mapping):
            raise ParameterError("config must be a CompareConfig, its TOML document or its file",
                                 field="config")
        config = parse_compare_config(dict(config))
    start = time.perf_counter()
    outcomes = {}
    for label, concept in config.concepts.items():
        outcomes[label] = _outcome(label, concept, optimize(concept, progress=progress))
    first = config.first
    winner, sentence = _sentence(outcomes, first.objectives, first.constraints)
    return CompareResult(outcomes=outcomes, objectives=first.objectives,
                         constraints=first.constraints, winner=winner, sentence=sentence,
                         seconds=time.perf_counter() - start)


def best_histories(result: CompareResult, config: CompareConfig, progress: bool | None = False
                   ) -> dict[str, ImpulseResponse]:
    """The time histories of every concept's best design under the comparison's load.

    The ideal impulse by :func:`~biqs.impulse_response`, a finite load by
    :func:`~biqs.transient_response`, with the ``t_end`` and ``dt`` of ``[impulse]``
    (a load quantity the space varies takes the best design's value).
    """
    out = {}
    for label, o in result.outcomes.items():
        settings = config.concepts[label].study.impulse
        if settings is None:
            continue
        impulse = o.free.get("impulse", settings.impulse)
        if settings.load is None or settings.load.kind == "impulse":
            out[label] = impulse_response(o.model, impulse=impulse, t_end=settings.t_end,
                                          dt=settings.dt, impulse_on=settings.on,
                                          progress=progress)
        else:
            load = settings.load.build(impulse=impulse, duration=o.free.get("duration"))
            out[label] = transient_response(o.model, load, t_end=settings.t_end, dt=settings.dt,
                                            progress=progress)
    return out


def best_frequency_responses(result: CompareResult, config: CompareConfig,
                             omega: np.ndarray | None = None, progress: bool | None = False
                             ) -> dict[str, Any]:
    """The frequency responses (harmonic balance) of every concept's best design.

    Under ``F = A cos(omega t)`` of ``[frequency]`` (its grid, force amplitude
    and order), or, without it, 120 frequencies from 0.3 to 30 rad/s, A = 2 N
    and HB3; ``omega`` replaces the grid.
    """
    settings = config.first.study.frequency
    grid = (settings.omega if settings is not None else (0.3, 30.0, 120))
    omega = np.linspace(grid[0], grid[1], int(grid[2])) if omega is None else omega
    force = settings.force_amplitude if settings is not None else 2.0
    harmonics = settings.harmonics if settings is not None else 3
    return {label: frequency_response(o.model, omega, force, harmonics, progress=progress)
            for label, o in result.outcomes.items()}
