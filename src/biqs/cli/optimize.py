"""``biqs optimize CONFIG.toml --out DIR``: the best design, or a Pareto front.

Writes into ``DIR``:

* ``best.toml`` — the best design as a design file (``isolator = ...``, the
  concept's parameters, :func:`~biqs.cli.design.design_toml`, and the load it was
  scored under with its ``t_end`` and ``dt``), so ``biqs impulse --config
  DIR/best.toml`` scores it as the optimisation did and ``frf``/``robustness
  --config`` take it;
* ``result.json`` — :meth:`~biqs.design.search.optimization.OptimizationResult.as_dict`,
  the configuration, and the reference design's metrics;
* for two or more objectives, ``pareto.csv`` (the front) and ``pareto.png``
  (the front in the first two objectives, the paper's reference design and its
  equivalent SMD marked).

No file is replaced without ``--overwrite``; every file is checked first.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click
import numpy as np

from ..design.config.objectives import load_optimization_config
from ..design.search.optimization import OptimizationResult, optimize, reference_metrics
from ..design.config.study import ImpulseSettings
from ..design.metrics.catalogue import metric
from .messages import fmt, handle_errors
from .design import design_toml
from .options import overwrite_option
from .output import json_text, _replacing, prepare_folder, prepare_output, write_columns, write_figure
from .progress import progress_option

__all__ = ["optimize_command", "best_toml", "load_command", "pareto_axes"]


def load_command(settings: ImpulseSettings, best: dict[str, float]) -> str:
    """The ``biqs impulse`` flags of the load the designs were scored under (and its step).

    ``best.toml`` holds the load in its ``[impulse]`` or ``[load]`` table, so
    ``biqs impulse --config best.toml`` applies it as it is; these flags say the same
    on the command line (a ``[space]`` axis over the load's impulse or duration
    takes the best design's value).
    """
    load = settings.load
    impulse = best.get("impulse", settings.impulse)
    flags = f"--impulse {impulse!r}"
    if load is not None and load.kind == "csv":
        flags = "--force-csv FILE (the [load] file of the optimisation)"
    elif load is not None and load.kind != "impulse":
        flags += f" --pulse {load.kind} --duration {best.get('duration', load.duration)!r}"
    return f"{flags} --on {settings.on} --t-end {settings.t_end!r} --dt {settings.dt!r}"


def _toml_value(value: Any) -> str:
    return repr(value) if isinstance(value, float) else f'"{value}"' if isinstance(value, str) \
        else str(value)


def load_table(result: OptimizationResult, settings: ImpulseSettings) -> str:
    """The ``[impulse]`` or ``[load]`` table of a design file: the load the best design was
    scored under, with its ``on``, ``t_end`` and ``dt``."""
    load = settings.load
    table: dict[str, Any] = {"impulse": float(result.best.get("impulse", settings.impulse))}
    if load is not None and load.kind != "impulse":
        table = {"kind": load.kind} | ({"file": load.history.source} if load.kind == "csv"
                                       else table | {"duration": float(result.best.get(
                                           "duration", load.duration))})
    table |= {"on": settings.on, "t_end": float(settings.t_end), "dt": float(settings.dt)}
    name = "load" if load is not None and load.kind != "impulse" else "impulse"
    return "\n".join([f"[{name}]"] + [f"{k} = {_toml_value(v)}" for k, v in table.items()]) + "\n"


def best_toml(result: OptimizationResult, settings: ImpulseSettings | None = None,
              name: str = "best.toml", command: str = "biqs optimize") -> str:
    """The best design as a ``--config`` design file.

    ``isolator``, the concept's parameters (:func:`~biqs.cli.design.design_toml`:
    ``Cd``, ``theta0_deg``) and, with ``settings`` (the optimisation's
    ``[impulse]``/``[load]``), the load and its ``t_end`` and ``dt``: ``biqs impulse
    --config best.toml`` scores the design as the optimisation did, ``frf`` and
    ``robustness --config`` take the design, and the parameter lines paste into a
    study's ``[fixed]``.
    """
    comments = [f"{command}: {result.message}"]
    if settings is not None:
        comments.append(f"scored as the optimisation did: biqs impulse --config {name} "
                        f"(the same as {load_command(settings, result.best)})")
    text = design_toml(result.concept, result.parameters, tuple(comments))
    return text if settings is None else text + "\n" + load_table(result, settings)


def pareto_axes(pareto: dict[str, np.ndarray], names: tuple[str, str],
                references: dict[str, dict[str, float]], ax: Any = None) -> Any:
    """Plot a front in two objectives with the reference designs marked; return the Axes."""
    from ..plotting import new_figure

    if ax is None:
        ax = new_figure(size=(6.0, 4.5))[1][0, 0]
    x, y = names
    ax.plot(pareto[x], pareto[y], "o-", ms=3, lw=1, label="Pareto front")
    for (label, values), marker in zip(references.items(), ("*", "s")):
        ax.plot([values[x]], [values[y]], marker, ms=10, label=label)
    ax.set_xlabel(f"{x} ({metric(x).units})")
    ax.set_ylabel(f"{y} ({metric(y).units})")
    ax.legend()
    return ax


@click.command("optimize")
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--out", "out", required=True, type=click.Path(file_okay=False),
              help="Folder of best.toml, result.json (and pareto.csv, pareto.png).")
@overwrite_option
@progress_option
@handle_errors
def optimize_command(config: str, out: str, overwrite: bool, progress: bool | None) -> None:
    """Optimise the designs of CONFIG (a TOML file): a best design or a Pareto front."""
    settings = load_optimization_config(config)
    folder = prepare_folder(out)
    names = ["best.toml", "result.json"] + (["pareto.csv", "pareto.png"]
                                            if settings.pareto else [])
    outputs = {name: prepare_output(str(folder / name), f"--out {name}", overwrite)
               for name in names}
    result = optimize(settings, progress=progress)
    references = reference_metrics(settings)
    with _replacing(outputs["best.toml"].path) as target:
        target.write_text(best_toml(result, settings.study.impulse))
    document = result.as_dict() | {"config": settings.as_dict(), "references": references}
    with _replacing(outputs["result.json"].path) as target:
        target.write_text(json_text(document) + "\n")
    if result.pareto is not None:
        write_columns(outputs["pareto.csv"], result.pareto)
        ax = pareto_axes(result.pareto, (settings.objectives[0][0], settings.objectives[1][0]),
                         references)
        write_figure(ax.figure, outputs["pareto.png"])
    state = "feasible" if result.feasible else "INFEASIBLE"
    objectives = ", ".join(f"{k} = {fmt(v)}" for k, v in result.objectives.items())
    click.echo(f"{folder}: {result.message}; best ({state}): {objectives}; "
               f"{result.evaluations} evaluations in {result.seconds:.1f} s")
