"""``biqs fit RECORD.csv [RECORD2.csv ...] --free k,Cd [PARAMS] --out DIR``: identification.

The records are time records (column ``t`` and any of ``a1, a2, y1, y2, u``,
with the load from ``--impulse I``, a column ``F`` or ``--force-csv F.csv``) or
frequency records (column ``omega`` and any of ``amplitude_y1, amplitude_y2,
transmissibility``, with ``--force A``); PARAMS, ``--isolator`` and ``--form``
give the start design (the fixed parameters and the free ones' start values).
``--impulse`` and ``--force`` take one value for every record of their kind or
one per record, in order.  Writes into ``DIR``:

* ``fit.json`` — :meth:`~biqs.identify.result.FitResult.as_dict` (estimates with
  standard errors and 95 % intervals, the correlation matrix, the residual, the
  status and the warnings);
* ``fitted.toml`` — the fitted design as a ``--config`` file (``biqs impulse
  --config DIR/fitted.toml`` predicts with it);
* ``residuals.csv`` — every sample with the model's value and the residual;
* ``fit.png`` — data against model per channel, with the residuals;
* ``rfs.png`` — the restoring-force surface of the first time record that allows
  it, beside the fitted model's.

Nothing is replaced without ``--overwrite``; every file is checked first, and a
bad record is refused before any work with one line naming the problem.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import click

from ..identify import FitResult, TimeRecord, fit as fit_records, read_records, restoring_force
from ..identify.estimate import MULTISTART, STARTS
from ..identify.records import DIRECTIONS
from ..models.loads import MASSES
from ..status import Status
from .messages import CliError, handle_errors
from ..models.concept_spec import Concept
from .design import build_design, design_toml
from .options import ConceptCommand, model_options, overwrite_option, \
    params_options
from .progress import progress_option
from .output import json_text, _replacing, prepare_folder, prepare_output, write_figure

__all__ = ["fit", "fitted_toml", "OUTPUTS"]

#: The files written into ``--out``.
OUTPUTS = ("fit.json", "fitted.toml", "residuals.csv", "fit.png", "rfs.png")


def _numbers(text: str | None, option: str) -> list[float] | None:
    if text is None:
        return None
    try:
        return [float(x) for x in text.split(",")]
    except ValueError:
        raise CliError(f"{option} takes a number or a comma-separated list, got {text!r}") \
            from None


def _pairs(items: tuple[str, ...], option: str, form: str) -> dict[str, str]:
    out = {}
    for item in items:
        name, sep, value = item.partition("=")
        if not sep or not name.strip() or not value.strip():
            raise CliError(f"{option} takes {form}, got {item!r}")
        out[name.strip()] = value.strip()
    return out


def _bounds(items: tuple[str, ...]) -> dict[str, tuple[float, float]]:
    out = {}
    for name, value in _pairs(items, "--bounds", "NAME=LOW:HIGH").items():
        try:
            lo, hi = (float(x) for x in value.split(":"))
        except ValueError:
            raise CliError(f"--bounds takes NAME=LOW:HIGH, got {name}={value}") from None
        out[name] = (lo, hi)
    return out


def fitted_toml(result: FitResult) -> str:
    """The fitted design as a ``--config`` file: the concept's design file.

    :func:`~biqs.cli.design.design_toml` of the fitted concept (``isolator``, the
    BIQS's ``form``, a stroke or a custom force) and every parameter of the fitted
    design, under comments giving each estimate with its standard error and 95 %
    interval; every command's ``--config`` reads it back.
    """
    lines = [f"biqs fit: {result.concept} fitted to "
             f"{', '.join(r.name for r in result.records)} ({result.status.label}"
             f"{'' if result.status is Status.OK else ': ' + result.message})"]
    for p in result.parameters.values():
        lines.append(f"{p.name} = {p.value:.6g} +- {p.std:.3g} {p.units} (95 % "
                     f"[{p.ci95[0]:.6g}, {p.ci95[1]:.6g}])")
    concept = Concept(result.concept, **{k: v for k, v in result.options.items()
                                         if k in ("form", "force", "u_range", "equivalent")})
    return design_toml(concept, dict(result.values), tuple(lines))


def _write_residuals(path: Path, result: FitResult) -> None:
    columns = result.residual_rows()
    with _replacing(path) as target, target.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(list(columns))
        writer.writerows(zip(*columns.values()))


@click.command("fit", cls=ConceptCommand)
@click.argument("records", nargs=-1, required=True, type=click.Path(dir_okay=False))
@click.option("--free", "free", required=True,
              help="The parameters to identify, comma-separated (e.g. k,Cd).")
@params_options
@model_options
@click.option("--impulse", default=None,
              help="Impulse (N s) of the time records: one for all, or one per record.")
@click.option("--force-csv", "force_csv", multiple=True, type=click.Path(dir_okay=False),
              help="A measured force history t,F on the record's clock (once per time record).")
@click.option("--force", "force", default=None,
              help="Force amplitude A (N) of the frequency records: one for all, or per record.")
@click.option("--on", type=click.Choice(list(MASSES)), default="m1", show_default=True,
              help="The mass the load acts on.")
@click.option("--trigger", type=float, default=0.0, show_default=True,
              help="When the impulse acts (s); earlier samples are a pre-trigger lead-in.")
@click.option("--direction", type=click.Choice(list(DIRECTIONS)), default=None,
              help="Sweep direction of the frequency records [inferred from omega's order].")
@click.option("--bounds", "bounds", multiple=True,
              help="NAME=LOW:HIGH, the search bounds of a free parameter [start / 10 to x 10].")
@click.option("--noise", "noise", multiple=True,
              help="CHANNEL=SIGMA, a channel's noise level [estimated].")
@click.option("--multistart", type=int, default=MULTISTART, show_default=True,
              help="Sobol points screened over the bounds before the local searches.")
@click.option("--starts", type=int, default=STARTS, show_default=True,
              help="Local least-squares searches from the best screened points.")
@click.option("--seed", type=int, default=0, show_default=True)
@click.option("--bootstrap", type=int, default=0, show_default=True,
              help="Bootstrap replicas (residual resampling) for the intervals.")
@click.option("--out", "out", required=True, type=click.Path(file_okay=False),
              help="Folder of fit.json, fitted.toml, residuals.csv, fit.png, rfs.png.")
@click.option("--json", "as_json", is_flag=True, help="Print fit.json instead of the summary.")
@overwrite_option
@progress_option
@handle_errors
def fit(records: tuple[str, ...], free: str, config: str | None, isolator: str | None,
        form: str | None, impulse: str | None, force_csv: tuple[str, ...], force: str | None,
        on: str, trigger: float, direction: str | None, bounds: tuple[str, ...],
        noise: tuple[str, ...], multistart: int, starts: int, seed: int, bootstrap: int,
        out: str, as_json: bool, overwrite: bool, progress: bool | None, **flags: Any) -> None:
    """Identify an isolator's parameters from measured records (least squares)."""
    for name, value in (("--multistart", multistart), ("--starts", starts),
                        ("--bootstrap", bootstrap)):
        if value < 0:
            raise CliError(f"{name} must be >= 0, got {value}")
    sigmas = {}
    for name, value in _pairs(noise, "--noise", "CHANNEL=SIGMA").items():
        sigmas[name] = _numbers(value, "--noise")[0]
    names = [n.strip() for n in free.split(",") if n.strip()]
    model = build_design(config, isolator, form, **flags).model
    loaded = read_records(records, impulse=_numbers(impulse, "--impulse"),
                          force_csv=list(force_csv) or None, force=_numbers(force, "--force"),
                          on=on, trigger=trigger, direction=direction, noise=sigmas)
    folder = prepare_folder(out)
    outputs = {name: prepare_output(str(folder / name), f"--out {name}", overwrite)
               for name in OUTPUTS}
    result = fit_records(model, loaded, names, _bounds(bounds) or None, multistart=multistart,
                         starts=starts, seed=seed, bootstrap=bootstrap, progress=progress)
    document = result.as_dict()
    with _replacing(outputs["fit.json"].path) as target:
        target.write_text(json_text(document, indent=2) + "\n")
    with _replacing(outputs["fitted.toml"].path) as target:
        target.write_text(fitted_toml(result))
    _write_residuals(outputs["residuals.csv"].path, result)
    from .. import plotting

    with plotting.style():
        axes = plotting.fit_panels(result)
        write_figure(axes[0, 0].figure, outputs["fit.png"])
        surface = next((s for s in (restoring_force(r, result.model) for r in loaded
                                    if isinstance(r, TimeRecord)) if s is not None), None)
        if surface is not None:
            axes = plotting.restoring_force_panels(surface, result.model)
            write_figure(axes[0, 0].figure, outputs["rfs.png"])
    for warning in result.warnings:
        click.echo(f"biqs: warning: {warning}", err=True)
    if surface is None:
        click.echo("biqs: warning: rfs.png not written: no time record holds an acceleration "
                   "with a displacement or both accelerations", err=True)
    if as_json:
        click.echo(json_text(document, indent=2))
        return
    click.echo(result.summary())
    written = [n for n in OUTPUTS if n != "rfs.png" or surface is not None]
    click.echo(f"wrote {', '.join(str(folder / n) for n in written)}")
