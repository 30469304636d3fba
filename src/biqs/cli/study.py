"""``biqs study run | show | plot | export``: design studies (:mod:`biqs.design`)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import click
import numpy as np

from .messages import CliError, fmt, handle_errors
from .options import overwrite_option
from .output import json_text, prepare_figure, prepare_output, write_figure
from .progress import progress_option

__all__ = ["study", "BEST_COUNT"]

#: How many designs ``show --best`` lists.
BEST_COUNT = 5


@click.group(invoke_without_command=True)
@click.pass_context
def study(ctx: click.Context) -> None:
    """Design studies: many designs, their metrics in a zarr store."""
    if ctx.invoked_subcommand is None:          # ``biqs study`` alone: its help, no error
        click.echo(ctx.get_help())


def _netcdf_output(path: str | None, overwrite: bool, option: str = "--netcdf"):
    if path is not None and not path.endswith(".nc"):
        raise CliError(f"{option} needs a .nc file name, got {path}")
    return prepare_output(path, option, overwrite)


@study.command("run")
@click.argument("config", type=click.Path(dir_okay=False))
@click.option("--out", "out", required=True, type=click.Path(),
              help="The zarr store (STUDY.zarr).")
@click.option("--workers", default="1", show_default=True,
              help="Local worker processes (a Dask LocalCluster); 1: in this process; "
                   "'all': one per core.")
@click.option("--scheduler", default=None, help="An existing Dask cluster, tcp://HOST:PORT.")
@click.option("--chunk-size", "chunk_size", type=click.IntRange(min=1), default=None,
              help="Designs per chunk [default: within 160 MB of memory per chunk].")
@click.option("--resume", is_flag=True, help="Compute only the chunks missing from --out.")
@click.option("--netcdf", "netcdf", type=click.Path(dir_okay=False), default=None,
              help="Also write the results as one netCDF file (.nc).")
@click.option("--json", "as_json", is_flag=True, help="Print the summary as JSON.")
@overwrite_option
@progress_option
@handle_errors
def run(config: str, out: str, workers: str, scheduler: str | None, chunk_size: int | None,
        resume: bool, netcdf: str | None, as_json: bool, overwrite: bool,
        progress: bool | None) -> None:
    """Compute the designs of CONFIG (a TOML file) into a zarr store."""
    from ..design.config.study import load_config
    from ..design.engine.store import export_netcdf
    from ..design.engine.estimate import LONG_STUDY_SECONDS
    from ..design.engine.runner import run_study

    if workers != "all":
        try:
            workers = int(workers)
        except ValueError:
            raise CliError(f"--workers must be a positive integer or 'all', got {workers!r}"
                           ) from None
        if workers < 1:
            raise CliError(f"--workers must be a positive integer or 'all', got {workers}")
    if scheduler is not None and workers != 1:
        raise CliError("give --workers or --scheduler, not both")
    netcdf_out = _netcdf_output(netcdf, overwrite)
    def announce(estimate) -> None:
        if estimate.seconds > LONG_STUDY_SECONDS:
            click.echo(f"biqs: {estimate.describe()}", err=True)

    summary = run_study(load_config(config), out, workers=workers, scheduler=scheduler,
                        resume=resume, overwrite=overwrite, progress=progress,
                        chunk_size=chunk_size, on_estimate=announce)
    if netcdf_out is not None:
        export_netcdf(out, netcdf_out.path, overwrite=overwrite)
    if as_json:
        click.echo(json_text(summary.as_dict(), indent=2))
        return
    click.echo(f"{summary.path}: {summary.designs} designs in {summary.chunks} chunks of "
               f"{summary.chunk_size}; computed {summary.computed} chunks ({summary.engine}) in "
               f"{summary.seconds:.1f} s")
    click.echo("status: " + ", ".join(f"{k} {v}" for k, v in summary.counts.items()))


def _summary(path: str, best: str | None, largest: bool) -> dict[str, Any]:
    """Counts, metric ranges (ok designs) and the best designs of a study."""
    from ..design.metrics.catalogue import METRICS
    from ..design.engine.store import open_study, study_attrs
    from ..status import computed

    attrs = study_attrs(path)
    ds = open_study(path)
    status = ds["status"].values
    codes = json.loads(attrs["biqs_status"])
    out: dict[str, Any] = {"path": path, "designs": int(status.size),
                           "config": attrs["biqs_config"],
                           "counts": {name: int(np.sum(status == int(code)))
                                      for code, name in sorted(codes.items(),
                                                               key=lambda c: int(c[0]) < 0)}}
    ok = computed(status)
    metrics = [name for name in METRICS if name in ds.data_vars] + \
        sorted(name for name in ds.data_vars if name.startswith("srs_"))    # [metrics] srs
    ranges = {}
    for name in metrics:
        values = ds[name].values[ok]
        finite = values[np.isfinite(values)]
        ranges[name] = {"units": ds[name].attrs.get("units", ""),
                        "min": float(finite.min()) if finite.size else None,
                        "max": float(finite.max()) if finite.size else None}
    out["ranges"] = ranges
    if best is not None:
        if best not in metrics:
            raise CliError(f"--best {best}: not a metric of this study; its metrics are "
                           f"{', '.join(metrics)}")
        values = np.where(ok, ds[best].values, np.nan)
        order = np.argsort(-values if largest else values, kind="stable")
        order = [int(i) for i in order[:BEST_COUNT] if np.isfinite(values[i])]
        chosen = ds.isel(design=order).load()
        coordinates = [name for name in ds.coords if name != "design"]   # the concept's own
        rows = []
        for j, i in enumerate(order):
            row = {"design": i}
            row.update({name: chosen[name].values[j].item() for name in coordinates})
            row.update({name: float(chosen[name].values[j]) for name in metrics})
            rows.append(row)
        out["best"] = {"metric": best, "largest": largest, "designs": rows}
    return out


@study.command("show")
@click.argument("path", type=click.Path(exists=True, file_okay=False))
@click.option("--best", default=None, help=f"List the {BEST_COUNT} best designs by this metric.")
@click.option("--largest", is_flag=True, help="Best = largest (default: smallest).")
@click.option("--json", "as_json", is_flag=True, help="Print as JSON.")
@handle_errors
def show(path: str, best: str | None, largest: bool, as_json: bool) -> None:
    """Counts, ranges of every metric and the best designs of a study."""
    summary = _summary(path, best, largest)
    if as_json:
        click.echo(json_text(summary, indent=2))
        return
    space = summary["config"]["space"]
    form = summary["config"].get("form")
    click.echo(f"{path}: {summary['designs']} designs ({space['sampling']}), "
               f"{summary['config']['isolator']}" + (f" ({form})" if form else ""))
    click.echo("status: " + ", ".join(f"{k} {v}" for k, v in summary["counts"].items()))
    if summary["counts"].get("pending"):
        click.echo(f"unfinished: resume with biqs study run CONFIG --out {path} --resume")
    click.echo(f"{'metric':28s} {'units':6s} {'min':>12s} {'max':>12s}   (ok designs)")
    for name, r in summary["ranges"].items():
        low, high = (fmt(v) if v is not None else "-" for v in (r["min"], r["max"]))
        click.echo(f"{name:28s} {r['units']:6s} {low:>12s} {high:>12s}")
    if "best" in summary:
        b = summary["best"]
        click.echo(f"best by {b['metric']} ({'largest' if b['largest'] else 'smallest'}):")
        varied = list(space["ranges"]) + list(space["choices"])      # a table: every field
        every = [k for k in b["designs"][0] if k not in ("design", b["metric"])] \
            if b["designs"] else []
        columns = ["design"] + (varied or every) + [b["metric"]]
        click.echo("  ".join(f"{c:>12s}" for c in columns))
        for row in b["designs"]:
            click.echo("  ".join(f"{row[c]:>12d}" if c == "design" else f"{fmt(row[c]):>12s}"
                                 for c in columns))


def _column(ds, name: str, option: str) -> tuple[np.ndarray, str]:
    if name not in ds.variables or name in ("status", "status_message"):
        names = [v for v in ds.variables if v not in ("status", "status_message")]
        raise CliError(f"{option} {name}: not a metric or parameter of this study; choose from "
                       f"{', '.join(sorted(names))}")
    units = ds[name].attrs.get("units", "")
    return ds[name].values.astype(float), f"{name} ({units})" if units else name


@study.command("plot")
@click.argument("path", type=click.Path(exists=True, file_okay=False))
@click.option("--x", "x", required=True, help="Metric or parameter on the x axis.")
@click.option("--y", "y", required=True, help="Metric or parameter on the y axis.")
@click.option("--color", default=None, help="Metric or parameter for the colour.")
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False),
              help="The figure (PNG).")
@overwrite_option
@handle_errors
def plot(path: str, x: str, y: str, color: str | None, out: str, overwrite: bool) -> None:
    """One point per design (hexagonal bins beyond 20,000 designs), ok designs only."""
    from ..design.engine.store import open_study, study_attrs

    from .. import plotting

    figure = prepare_figure(out, "--out", overwrite)
    study_attrs(path)
    ds = open_study(path)
    ok = ds["status"].values == 0
    (xs, xl), (ys, yl) = _column(ds, x, "--x"), _column(ds, y, "--y")
    cs, cl = _column(ds, color, "--color") if color else (None, None)
    keep = ok & np.isfinite(xs) & np.isfinite(ys) & (np.isfinite(cs) if cs is not None else True)
    if not keep.any():
        raise CliError(f"{path} has no ok design with finite {x} and {y} to plot")
    with plotting.style():
        axes = plotting.design_density(xs[keep], ys[keep], None if cs is None else cs[keep],
                                       labels=(xl, yl, cl),
                                       title=f"{Path(path).name}: {int(keep.sum()):,} designs")
        write_figure(axes.figure, figure)


@study.command("export")
@click.argument("path", type=click.Path(exists=True, file_okay=False))
@click.option("--out", "out", required=True, type=click.Path(dir_okay=False),
              help="The netCDF file (.nc).")
@overwrite_option
@handle_errors
def export(path: str, out: str, overwrite: bool) -> None:
    """Write a study as one netCDF file."""
    from ..design.engine.store import export_netcdf

    target = _netcdf_output(out, overwrite, "--out")
    try:
        export_netcdf(path, target.path, overwrite=overwrite)
    except OSError as exc:
        raise CliError(f"cannot write {out}: {exc.strerror or exc}") from None
    click.echo(f"wrote {out}")

