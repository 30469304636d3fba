"""``biqs sensitivity CONFIG.toml --out DIR``: Sobol' indices (:func:`biqs.design.sensitivity`).

Writes ``DIR/sobol.csv`` (one row per metric and parameter), ``DIR/sobol.json``
and ``DIR/sobol.png`` (bar charts); refuses to replace them without ``--overwrite``.
"""

from __future__ import annotations

import csv
from pathlib import Path
from typing import Any

import click

from ..design.search.sensitivity import sensitivity as run_sensitivity
from ..plotting.search import plot_sobol
from ..design.config.uq import load_sensitivity_config
from .messages import fmt, handle_errors
from .options import overwrite_option
from .output import json_text, Output, _replacing, prepare_folder, prepare_output, write_figure
from .progress import progress_option

__all__ = ["sensitivity", "prepare_files", "write_json", "write_rows"]


def prepare_files(out: str, names: tuple[str, ...], overwrite: bool) -> dict[str, Output]:
    """Check ``out`` (a folder) and the files ``names`` in it before the work starts."""
    folder = prepare_folder(out)
    return {name: prepare_output(str(Path(folder) / name), "--out", overwrite) for name in names}


def write_json(output: Output, data: Any) -> None:
    """``data`` as indented JSON, written whole or not at all."""
    with _replacing(output.path) as target:
        target.write_text(json_text(data, indent=2) + "\n", encoding="utf-8")


def write_rows(output: Output, rows: list[dict[str, Any]]) -> None:
    """A CSV of ``rows`` (dicts with the same keys), written whole or not at all."""
    with _replacing(output.path) as target, target.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)


@click.command("sensitivity")
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--out", "out", required=True, type=click.Path(file_okay=False),
              help="Output folder: sobol.csv, sobol.json, sobol.png.")
@overwrite_option
@progress_option
@handle_errors
def sensitivity(config: str, out: str, overwrite: bool, progress: bool | None) -> None:
    """Sobol' first-order and total indices of the metrics of CONFIG (a TOML file)."""
    files = prepare_files(out, ("sobol.csv", "sobol.json", "sobol.png"), overwrite)
    result = run_sensitivity(load_sensitivity_config(config), progress=progress)
    figure = plot_sobol(result)       # before any file is written
    write_rows(files["sobol.csv"], result.rows())
    write_json(files["sobol.json"], result.as_dict())
    write_figure(figure, files["sobol.png"])
    click.echo(f"{result.evaluations} designs ({result.samples} base samples); ST (S1) per "
               f"parameter:")
    for i, metric in enumerate(result.metrics):
        cells = ", ".join(f"{p} {fmt(result.ST[i, j])} ({fmt(result.S1[i, j])})"
                          for j, p in enumerate(result.parameters))
        click.echo(f"  {metric}: {cells}")
    click.echo(f"wrote {Path(out) / 'sobol.csv'}, sobol.json, sobol.png")
