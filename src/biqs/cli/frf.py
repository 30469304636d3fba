"""``biqs frf``: the frequency response by harmonic balance (Sections 3.2, 4.1-4.5)."""

from __future__ import annotations

import json
from typing import Any

import click
import numpy as np

from ..analysis.frequency_response import (FrequencyResponse, SteadyState, frequency_response,
                                           steady_state_amplitudes)
from ..errors import ParameterError
from ..models import SMD
from .messages import CliError, fmt, handle_errors
from .options import build_params, make_model, model_options, output_options, params_options
from .output import prepare_output, prepare_table_and_figure, write_columns, write_figure
from .progress import call_with_progress, progress_option

__all__ = ["frf", "omega_grid", "frf_summaries"]


def omega_grid(text: str) -> np.ndarray:
    """``start:stop:count`` (evenly spaced) or a comma-separated list."""
    try:
        if ":" in text:
            parts = text.split(":")
            if len(parts) != 3:
                raise ValueError
            start, stop, count = float(parts[0]), float(parts[1]), int(parts[2])
            if count < 1:
                raise CliError(f"--omega needs a count >= 1, got {count}")
            return np.linspace(start, stop, count)
        return np.array([float(v) for v in text.split(",") if v.strip()])
    except ValueError:
        raise CliError(f"--omega must be START:STOP:COUNT or a comma-separated list, "
                       f"got {text!r}") from None


def frf_summaries(curves: dict[str, FrequencyResponse], isolator: str,
                  steady: SteadyState | None) -> tuple[dict, dict | None, dict[str, np.ndarray]]:
    """Per curve its summary, the RK4 check and the CSV columns — all of frf's summarising.

    The one place where the CLI computes from results rather than printing
    them: the peaks of a path, the HB curve interpolated at the RK4
    frequencies, and the columns of ``--csv``.  When
    :class:`~biqs.FrequencyResponse` has methods for these, this function is
    replaced by their calls.

    Returns
    -------
    summary : dict
        Per curve name: peaks of ``A_y1`` and ``A_y2``, maximum ``T_d``, folds,
        unstable points, residual and solver facts.
    check : dict or None
        ``points`` and ``max_relative_difference_y1`` of the HB curve against RK4.
    columns : dict of arrays of shape (P,)
        The CSV columns: every column of the main curve, and the amplitudes and
        ``T_d`` of the others, prefixed by their names.
    """
    from ..analysis.frequency_response import peaks

    def curve_peaks(omega: np.ndarray, values: np.ndarray) -> list[dict[str, float]]:
        # local maxima of a monotone sweep; on a path that turns back, its highest point
        steps = np.diff(omega)
        if np.all(steps > 0) or np.all(steps < 0):
            return [{"omega": w, "amplitude": a} for w, a in peaks(omega, values)]
        k = int(np.argmax(values))
        return [{"omega": float(omega[k]), "amplitude": float(values[k])}]

    summary = {}
    for name, f in curves.items():
        td = f.transmissibility
        k = int(np.nanargmax(td))
        summary[name] = {
            "peaks_y1": curve_peaks(f.omega, f.amplitude_y1),
            "peaks_y2": curve_peaks(f.omega, f.amplitude_y2),
            "max_transmissibility": {"omega": float(f.omega[k]), "value": float(td[k])},
            "folds": [{"omega": fd.omega, "kind": fd.kind} for fd in f.folds],
            "unstable_points": int(np.sum(~f.stable)) if f.stable is not None else None,
            "max_residual": float(np.max(f.residual_norm)),
            "points": int(f.omega.size), "harmonics": f.harmonics, "samples": f.samples,
            "method": f.method, "solver": f.solver, "message": f.message,
        }
    check = None
    if steady is not None:
        hb = curves[isolator]
        order = np.argsort(hb.omega)
        at = np.interp(steady.omega, hb.omega[order], hb.amplitude_y1[order])
        check = {"points": int(steady.omega.size),
                 "max_relative_difference_y1": float(np.max(np.abs(at / steady.amplitude_y1 - 1)))}
    columns: dict[str, np.ndarray] = {}
    for name, f in curves.items():
        prefix = "" if name == isolator else f"{name}_"
        columns.update({prefix + k: v for k, v in f.as_columns().items()
                        if not prefix or k in ("amplitude_y1", "amplitude_y2", "transmissibility")})
    return summary, check, columns


def _rk4_check(model, omega: np.ndarray, force: float, points: int,
               progress: bool | None) -> SteadyState:
    """Steady states of long RK4 runs at ``points`` frequencies across ``omega`` (Fig. 8).

    A limit of the library (e.g. the memory of the time histories) is
    reported with advice in the options of ``frf``, not the library's arguments.
    """
    try:
        return call_with_progress(steady_state_amplitudes, model,
                                  np.linspace(omega.min(), omega.max(), points), force,
                                  progress=progress)
    except ParameterError as exc:
        reason, advice, _ = str(exc).partition("; use ")
        hint = ("; use fewer --rk4-points or a higher lowest --omega (the lowest frequency "
                "needs the longest runs)") if advice else ""
        raise CliError(f"the RK4 check of --rk4-points {points}: {reason}{hint}") from None


def _print_text(summary: dict, check: dict | None) -> None:
    if check is not None:
        click.echo(f"RK4 check at {check['points']} frequencies: A_y1 within "
                   f"{100 * check['max_relative_difference_y1']:.3g} % of the HB curve")
    for name, item in summary.items():
        click.echo(f"{name.upper()}: {item['points']} points, HB{item['harmonics']}, "
                   f"max residual {item['max_residual']:.2e}, {item['message']}")
        for pk in item["peaks_y1"]:
            click.echo(f"  peak of A_y1: {fmt(pk['amplitude'])} at omega = {fmt(pk['omega'])}")
        mt = item["max_transmissibility"]
        click.echo(f"  max T_d: {fmt(mt['value'])} at omega = {fmt(mt['omega'])}")
        for fd in item["folds"]:
            click.echo(f"  fold ({fd['kind']}) at omega = {fmt(fd['omega'])}")


@click.command()
@params_options
@model_options
@click.option("--omega", "omega_text", default="0.3:30:1000", show_default=True,
              help="Frequencies: START:STOP:COUNT or a list (rad/s). Continuation follows the "
                   "curve from the first to the last (it sets its own points).")
@click.option("--force", "force", type=float, default=2.0, show_default=True,
              help="Force amplitude A of F = A cos(omega t).")
@click.option("--harmonics", type=int, default=1, show_default=True, help="HB order N.")
@click.option("--method", type=click.Choice(["sweep", "continuation"]), default="sweep",
              show_default=True)
@click.option("--solver", type=click.Choice(["newton", "oia"]), default="newton", show_default=True)
@click.option("--compare-smd", is_flag=True, help="Also solve the equivalent SMD (Fig. 17).")
@click.option("--rk4-points", type=int, default=0, show_default=True,
              help="Check against the steady state of long RK4 runs at this many frequencies "
                   "(Fig. 8); written to FILE_rk4.csv beside --csv.")
@output_options("Print a JSON summary (peaks, folds).", "Write every point.",
                "Write a PNG of A_y1, A_y2 and T_d against omega.")
@progress_option
@handle_errors
def frf(config: str | None, isolator: str, form: str | None, omega_text: str,
        force: float, harmonics: int, method: str, solver: str, compare_smd: bool,
        rk4_points: int, as_json: bool, csv_path: str | None, plot_path: str | None,
        overwrite: bool, progress: bool | None, **flags: Any) -> None:
    """Frequency response to F = A cos(omega t) by harmonic balance (Sections 3.2, 4.1-4.5)."""
    csv_out, plot_out = prepare_table_and_figure(csv_path, plot_path, overwrite, as_json)
    to_stdout = csv_out is not None and csv_out.is_stdout
    rk4_out = None
    if csv_out and rk4_points:
        if to_stdout:
            raise CliError("--rk4-points writes its table beside the --csv file; "
                           "give --csv a file name, not -")
        rk4_out = prepare_output(str(csv_out.sibling("_rk4.csv")), "--csv", overwrite)
    p = build_params(config, **flags)
    omega = omega_grid(omega_text)
    if method == "continuation" and ":" not in omega_text and omega.size > 2:
        raise CliError(f"--method continuation follows the curve from the first to the last "
                       f"--omega and would ignore the {omega.size - 2} value(s) between; "
                       f"give two values, e.g. --omega {omega_text.split(',')[0].strip()},"
                       f"{omega_text.split(',')[-1].strip()}")
    if compare_smd and isolator == "smd":
        raise CliError("--compare-smd compares the BIQS with its SMD; with --isolator smd "
                       "there is nothing to compare (drop one of them)")
    if rk4_points < 0:
        raise CliError(f"--rk4-points must be >= 0, got {rk4_points}")
    model = make_model(p, isolator, form)
    curves = {isolator: call_with_progress(frequency_response, model, omega, force, harmonics,
                                           method, solver, progress=progress)}
    if compare_smd:
        # on the same points as the BIQS (the continuation path, if that was asked for)
        curves["smd"] = call_with_progress(frequency_response, SMD.equivalent(p),
                                           curves[isolator].omega, force, harmonics, "sweep",
                                           progress=progress)
    steady = (_rk4_check(model, curves[isolator].omega, force, rk4_points, progress)
              if rk4_points else None)
    summary, check, columns = frf_summaries(curves, isolator, steady)
    if rk4_out and steady is not None:
        write_columns(rk4_out, {"omega": steady.omega, "amplitude_y1": steady.amplitude_y1,
                                "amplitude_y2": steady.amplitude_y2})
    if csv_out:
        write_columns(csv_out, columns)
    if plot_out:
        from .. import plotting

        with plotting.style():
            labels = [n.upper() for n in curves]
            axes = plotting.frequency_response_panels(
                list(curves.values()), labels=labels,
                title=f"F = {force:g} cos(omega t), HB{harmonics} ({method})")
            if steady is not None:
                for ax, values in zip(axes, (steady.amplitude_y1, steady.amplitude_y2)):
                    ax.plot(steady.omega, values, "o", color="k", markersize=3,
                            label="RK4 steady state")
                axes[0].legend()
            write_figure(axes[0].figure, plot_out)
    if as_json:
        click.echo(json.dumps({"force": force, "params": p.as_dict(), "curves": summary,
                               "rk4_check": check}, indent=2))
        return
    if not to_stdout:       # else standard output carries the CSV only
        _print_text(summary, check)
