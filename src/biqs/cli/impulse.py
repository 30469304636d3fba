"""``biqs impulse``: the response to a capture load (Section 4.6, Eq. 17, or a finite pulse).

The load flags (shared with ``biqs srs``): ``--impulse I`` alone is the paper's
ideal impulse on ``m1``; with ``--pulse SHAPE --duration T`` the same impulse is
a finite pulse; with ``--force-csv FILE`` a measured force history (columns
``t,F``).  ``--on m2`` applies the load to the platform instead.  The metrics
are taken from the load's onset (a record may start late), and a response
that has not decayed by ``--t-end`` is said so in one warning line
(its ``decay_time`` is NaN, ``null`` in JSON).
"""

from __future__ import annotations

import math
from typing import Any, Callable

import click

from ..analysis.time.impulse import ImpulseResponse, impulse_response
from ..analysis.time.transient import transient_response
from ..solvers.time.integrator import DEFAULT_DT
from ..solvers.time.observation import DECAY_FRACTION
from ..quantities import METRICS
from ..models.base import Isolator
from ..models.linear import natural_frequencies
from ..models.loads import MASSES, PULSES, ForceHistory, Impulse, Load, pulse
from .messages import CliError, fmt, handle_errors
from .design import build_design
from .design_file import read_design_load
from .options import ConceptCommand, model_options, output_options, params_options
from .output import json_text, prepare_table_and_figure, write_columns, write_figure
from .progress import progress_option

__all__ = ["impulse", "CSV_COLUMNS", "load_options", "make_load", "load_response",
           "describe_load", "warn_if_not_decayed"]

#: The time series written by ``--csv`` (attributes of :class:`~biqs.ImpulseResponse`).
CSV_COLUMNS = ("t", "y1", "y2", "v1", "v2", "a1", "a2", "y1_vibration", "y2_vibration",
               "a1_mg", "a2_mg")


def load_options(func: Callable) -> Callable:
    """The load flags, and the time-integration flags that go with them."""
    opts = [
        click.option("--impulse", type=float, default=0.6, show_default=True,
                     help="Impulse of the load (N s): ideal (Eq. 17), or of the pulse."),
        click.option("--pulse", "pulse_name", type=click.Choice(list(PULSES)), default=None,
                     help="A finite pulse of the --impulse and --duration instead of the ideal "
                          "impulse."),
        click.option("--duration", type=float, default=None, help="Duration of --pulse (s)."),
        click.option("--force-csv", "force_csv", type=click.Path(dir_okay=False), default=None,
                     help="A measured force history: CSV with columns t,F (s, N)."),
        click.option("--on", type=click.Choice(list(MASSES)), default="m1", show_default=True,
                     help="The mass the load acts on."),
        click.option("--t-end", "t_end", type=float, default=10.0, show_default=True,
                     help="End of the response (s)."),
        click.option("--dt", type=float, default=DEFAULT_DT, show_default=True,
                     help="The step of the fixed-step RK4 (Eq. 18) and the sampling of the "
                          "histories (s)."),
        click.option("--method", type=click.Choice(["rk4", "dop853"]), default="rk4",
                     show_default=True,
                     help="The integrator: the paper's fixed-step RK4, or adaptive DOP853 "
                          "sampled every dt."),
    ]
    for opt in reversed(opts):
        func = opt(func)
    return func


def make_load(impulse: float, pulse_name: str | None, duration: float | None,
              force_csv: str | None, on: str) -> Load:
    """The load the flags describe.

    Raises
    ------
    CliError
        Flags that contradict each other.
    """
    ctx = click.get_current_context(silent=True)
    impulse_given = ctx is not None and ctx.get_parameter_source("impulse") not in (
        None, click.core.ParameterSource.DEFAULT)
    if pulse_name is not None and force_csv is not None:
        raise CliError("--pulse and --force-csv are two loads: give one")
    if duration is not None and pulse_name is None:
        raise CliError("--duration is the duration of a --pulse: give --pulse too")
    if pulse_name is not None and duration is None:
        raise CliError(f"--pulse {pulse_name} needs its --duration (s)")
    if force_csv is not None:
        if impulse_given:
            raise CliError("--impulse does not apply to --force-csv (its impulse is the "
                           "integral of the file's force)")
        return ForceHistory.from_csv(force_csv, on=on)
    if pulse_name is not None:
        return pulse(pulse_name, impulse, duration, on=on)   # type: ignore[arg-type]
    return Impulse(impulse, on=on)


def load_response(model: Isolator, load: Load, t_end: float, dt: float, method: str,
                  progress: bool | None) -> ImpulseResponse:
    """The response to the load of :func:`make_load`."""
    if isinstance(load, Impulse):
        return impulse_response(model, impulse=load.impulse, t_end=t_end, dt=dt, method=method,
                                impulse_on=load.on, progress=progress)
    return transient_response(model, load, t_end=t_end, dt=dt, method=method, progress=progress)


def warn_if_not_decayed(r: ImpulseResponse, t_end: float) -> None:
    """One warning line when the response has not decayed by ``t_end``."""
    if not bool(r.metrics.decayed):
        click.echo(f"biqs: warning: the response has not decayed by t_end = {t_end:g} s (|u| "
                   f"may still exceed {100 * DECAY_FRACTION:g} % of its maximum after it): "
                   "decay_time is NaN; use a longer --t-end", err=True)


def describe_load(load: Load) -> dict[str, Any]:
    """The load as plain data for JSON."""
    out: dict[str, Any] = {"kind": getattr(load, "name", "") or type(load).__name__.lower(),
                           "impulse": load.impulse, "duration": load.duration, "on": load.on}
    if isinstance(load, Impulse):
        out["kind"] = "impulse"
    if isinstance(load, ForceHistory):
        out.update(kind="force-csv", file=load.source, samples=int(load.t.size),
                   onset=load.onset)
    return out


@click.command(cls=ConceptCommand)
@params_options
@model_options
@load_options
@output_options("Print the metrics as JSON.", "Write the time series.",
                "Write a PNG of the six panels of Fig. 20.")
@progress_option
@handle_errors
def impulse(config: str | None, isolator: str | None, form: str | None, impulse: float,
            pulse_name: str | None, duration: float | None,
            force_csv: str | None, on: str, t_end: float, dt: float, method: str,
            as_json: bool, csv_path: str | None, plot_path: str | None, overwrite: bool,
            progress: bool | None, **flags: Any) -> None:
    """Response to an impulse or a finite load on the capture mechanism (Section 4.6).

    Accelerations are reported in m/s2 and in mg; the metrics are taken from the
    load's onset (the drift line through its centroid), decay_time counted from it.
    """
    csv_out, plot_out = prepare_table_and_figure(csv_path, plot_path, overwrite, as_json)
    to_stdout = csv_out is not None and csv_out.is_stdout
    design = build_design(config, isolator, form, **flags)
    model, isolator = design.model, design.isolator
    impulse, pulse_name, duration, force_csv, on, t_end, dt = read_design_load(
        config).load_flags(dict(impulse=impulse, pulse_name=pulse_name, duration=duration,
                                force_csv=force_csv, on=on, t_end=t_end, dt=dt)).values()
    load = make_load(impulse, pulse_name, duration, force_csv, on)
    r = load_response(model, load, t_end, dt, method, progress)
    metrics = r.metrics.as_dict()
    omega = natural_frequencies(model)
    if csv_out:
        write_columns(csv_out, {name: getattr(r, name) for name in CSV_COLUMNS})
    if plot_out:
        from .. import plotting

        what = f"impulse I = {load.impulse:g} N s" if isinstance(load, Impulse) and load.on == "m1" \
            else f"{describe_load(load)['kind']} load on {load.on}, I = {load.impulse:.4g} N s"
        with plotting.style():
            axes = plotting.impulse_panels(r, title=f"{isolator.upper()} ({getattr(model, 'form', isolator)}), {what}")
            write_figure(axes.flat[0].figure, plot_out)
    warn_if_not_decayed(r, t_end)       # after the files: a failed write's error comes first
    if as_json:
        click.echo(json_text({"isolator": isolator, "form": getattr(model, "form", None), "impulse": r.impulse,
                               "impulse_on": load.on, "load": describe_load(load),
                               "t_end": t_end, "dt": dt, "method": method,
                               "params": design.as_dict(), "metrics": metrics,
                               "units": {name: METRICS[name].units for name in metrics
                                         if name in METRICS},
                               "natural_frequencies": list(omega),
                               "natural_frequencies_hz": [w / (2 * math.pi) for w in omega]},
                              indent=2))
        return
    if to_stdout:
        return      # standard output carries the CSV only
    for name, value in metrics.items():
        shown = value if isinstance(value, bool) else "nan" if value is None else fmt(value)
        units = METRICS[name].units if name in METRICS else ""
        units = {"1": f"(fraction of {model.range_name})" if name == "stroke_margin" else "",
                 "": ""}.get(units, units)
        click.echo(f"{name:17s} {shown} {units}".rstrip())
    equation = ", Eq. 22" if isolator == "biqs" else ""
    click.echo(f"{'natural_frequency':17s} {fmt(omega[-1])} rad/s = "
               f"{fmt(omega[-1] / (2 * math.pi))} Hz (Omega2{equation})")
