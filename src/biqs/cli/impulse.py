"""``biqs impulse``: the response to an impulse (Section 4.6, Eq. 17)."""

from __future__ import annotations

import json
from typing import Any

import click

from ..analysis.impulse import impulse_response
from .messages import fmt, handle_errors
from .options import build_params, make_model, model_options, output_options, params_options
from .output import prepare_table_and_figure, write_columns, write_figure
from .progress import progress_option

__all__ = ["impulse", "CSV_COLUMNS"]

#: The time series written by ``--csv`` (attributes of :class:`~biqs.ImpulseResponse`).
CSV_COLUMNS = ("t", "y1", "y2", "v1", "v2", "a1", "a2", "y1_vibration", "y2_vibration")


@click.command()
@params_options
@model_options
@click.option("--impulse", type=float, default=0.6, show_default=True, help="Impulse on m1 (N s).")
@click.option("--impulse-m2", "impulse_m2", type=float, default=0.0, show_default=True,
              help="Impulse on the platform m2 (N s).")
@click.option("--t-end", "t_end", type=float, default=10.0, show_default=True)
@click.option("--dt", type=float, default=0.01, show_default=True)
@click.option("--method", type=click.Choice(["rk4", "dop853"]), default="rk4", show_default=True)
@output_options("Print the metrics as JSON.", "Write the time series.",
                "Write a PNG of the six panels of Fig. 20.")
@progress_option
@handle_errors
def impulse(config: str | None, isolator: str, form: str | None, impulse: float,
            impulse_m2: float, t_end: float, dt: float, method: str, as_json: bool,
            csv_path: str | None, plot_path: str | None, overwrite: bool,
            progress: bool | None, **flags: Any) -> None:
    """Response to an impulse on the capture mechanism (Section 4.6)."""
    csv_out, plot_out = prepare_table_and_figure(csv_path, plot_path, overwrite, as_json)
    to_stdout = csv_out is not None and csv_out.is_stdout
    p = build_params(config, **flags)
    model = make_model(p, isolator, form)
    r = impulse_response(model, impulse=impulse, t_end=t_end, dt=dt,
                           method=method, impulse_m2=impulse_m2, progress=progress)
    metrics = r.metrics.as_dict()
    if csv_out:
        write_columns(csv_out, {name: getattr(r, name) for name in CSV_COLUMNS})
    if plot_out:
        from .. import plotting

        with plotting.style():
            axes = plotting.impulse_panels(
                r, title=f"{isolator.upper()} ({model.form}), impulse I = {impulse:g}")
            write_figure(axes.flat[0].figure, plot_out)
    if as_json:
        click.echo(json.dumps({"isolator": isolator, "form": model.form, "impulse": impulse,
                               "impulse_m2": impulse_m2,
                               "t_end": t_end, "dt": dt, "method": method,
                               "params": p.as_dict(), "metrics": metrics}, indent=2))
        return
    if to_stdout:
        return      # standard output carries the CSV only
    for name, value in metrics.items():
        click.echo(f"{name:16s} {fmt(value)}")
