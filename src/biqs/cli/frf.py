"""``biqs frf``: the frequency response by harmonic balance (Sections 3.2, 4.1-4.5)."""

from __future__ import annotations

import warnings
from typing import Any

import click
import numpy as np

from ..analysis.frequency.response import (FrequencyResponse, frequency_response,
    transmissibility_db)
from ..analysis.frequency.steady_state import SteadyStateComparison
from ..errors import ParameterError
from ..models import SMD
from ..models.loads.multitone import MultiTone
from .messages import CliError, fmt, handle_errors
from .design import build_design
from .options import ConceptCommand, model_options, output_options, params_options
from .output import json_text, prepare_output, prepare_table_and_figure, write_columns, write_figure
from .progress import progress_option
from .frf_nonlinear import draw_extras, extra_json, extra_lines, extras

__all__ = ["frf", "omega_grid", "harmonics_order", "number_list", "periodic_force"]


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


def harmonics_order(text: str) -> int | str:
    """``--harmonics``: ``"auto"`` or a positive integer (checked by the library)."""
    if text.strip().lower() == "auto":
        return "auto"
    try:
        return int(text)
    except ValueError:
        raise CliError(f"--harmonics must be a positive integer or 'auto', got {text!r}") from None


def number_list(text: str, option: str) -> tuple[float, ...]:
    """A comma-separated list of numbers (``--tones``, ``--phases``)."""
    try:
        return tuple(float(v) for v in text.split(","))
    except ValueError:
        raise CliError(f"{option} must be a comma-separated list of numbers, "
                       f"got {text!r}") from None


def periodic_force(force: float, force_given: bool, tones: str | None, phases: str | None
                   ) -> float | MultiTone:
    """The force of ``frf``: ``--force`` (``A cos(ω t)``), or ``--tones`` with ``--phases``."""
    if tones is None:
        if phases is not None:
            raise CliError("--phases gives the phases of --tones; give --tones too")
        return force
    if force_given:
        raise CliError("--force and --tones both give the force (A cos(ω t) is --tones A): "
                       "give one")
    return MultiTone(number_list(tones, "--tones"),
                     None if phases is None else number_list(phases, "--phases"))


def _describe(load: float | MultiTone) -> str:
    """The force as a formula for a title."""
    return (f"{load.describe()} (N, ω in rad/s)" if isinstance(load, MultiTone)
            else f"{load:g} N cos(ω t), ω in rad/s")


def _rk4_check(curve: FrequencyResponse, points: int,
               progress: bool | None) -> SteadyStateComparison:
    """Steady states of long RK4 runs at ``points`` frequencies across the curve (Fig. 8).

    A limit of the library (e.g. the memory of the time histories) is
    reported with advice in the options of ``frf``, not the library's arguments.
    """
    try:
        return curve.compare_steady_state(points, progress=progress)
    except ParameterError as exc:
        reason, advice, _ = str(exc).partition("; use ")
        hint = ("; use fewer --rk4-points or a higher lowest --omega (the lowest frequency "
                "needs the longest runs)") if advice else ""
        raise CliError(f"the RK4 check of --rk4-points {points}: {reason}{hint}") from None


@click.command(cls=ConceptCommand)
@params_options
@model_options
@click.option("--omega", "omega_text", default="0.3:30:1000", show_default=True,
              help="Frequencies: START:STOP:COUNT or a list (rad/s). Continuation follows the "
                   "curve from the first to the last (it sets its own points).")
@click.option("--force", "force", type=float, default=2.0, show_default=True,
              help="Force amplitude A of F = A cos(omega t).")
@click.option("--tones", "tones_text", default=None, metavar="A1,A2,...",
              help="A multi-tone force F = sum_k A_k cos(k omega t + phi_k) instead of --force "
                   "(harmonics k = 1..K of omega; --harmonics must be >= K, or auto).")
@click.option("--phases", "phases_text", default=None, metavar="P1,P2,...",
              help="Phases phi_k (rad) of --tones, one per tone [default: zeros].")
@click.option("--harmonics", "harmonics_text", default="auto", show_default=True,
              help="HB order N (1 is the paper's method), or 'auto': the smallest order whose "
                   "amplitudes change by less than 1e-6 when two harmonics are added.")
@click.option("--stability", type=click.Choice(["hill", "floquet", "none"]), default="hill",
              show_default=True,
              help="Floquet multipliers by Hill's method, by RK4 (the reference), or none "
                   "(then no period doublings or Neimark-Sacker bifurcations are looked for).")
@click.option("--strategy", type=click.Choice(["sweep", "continuation"]), default=None,
              help="How the curve is followed: a sweep of the given frequencies (jumping at "
                   "folds) or pseudo-arclength continuation through them.  [default: sweep]")
@click.option("--method", "old_method", type=click.Choice(["sweep", "continuation"]),
              default=None, hidden=True, help="Deprecated name of --strategy.")
@click.option("--solver", type=click.Choice(["newton", "oia"]), default="newton", show_default=True,
              help="The solver of the harmonic-balance equations at each frequency: Newton, or "
                   "the paper's Jacobian-free optimal iterative algorithm (OIA).")
@click.option("--branch-switching", is_flag=True,
              help="Also follow the period-2 branch born at each period doubling (HB at "
                   "omega/2, continuation, stability): in the JSON, text and plot.")
@click.option("--compare-smd", is_flag=True, help="Also solve the equivalent SMD (Fig. 17).")
@click.option("--db", "in_db", is_flag=True,
              help="Transmissibility also in dB (20 log10 T_d): CSV column, JSON, text.")
@click.option("--rk4-points", type=int, default=0, show_default=True,
              help="Check against the steady state of long RK4 runs at this many frequencies "
                   "(Fig. 8); written to FILE_rk4.csv beside --csv.")
@click.option("--backbone", "with_backbone", is_flag=True,
              help="Also the backbone (free undamped oscillation of u) up to the linkage limit: "
                   "printed, in the JSON and drawn over the curves.")
@click.option("--fold-curve", "fold_text", default=None, metavar="F_LO:F_HI",
              help="Also the fold pair against the force from F_HI down, and the cusp (the force "
                   "where the jumps begin); with --plot, FILE_fold_curve.png beside it.")
@click.option("--isolas", "with_isolas", is_flag=True,
              help="Also search the --omega window for detached branches (isolas) at --force, "
                   "from the backbone (and the fold curve with --fold-curve): printed (or 'no "
                   "isola found' with the range searched), JSON key isolas, drawn on --plot.")
@output_options("Print a JSON summary (peaks, folds).", "Write every point.",
                "Write a PNG of A_y1, A_y2 and T_d against omega.")
@progress_option
@handle_errors
def frf(config: str | None, isolator: str, form: str | None, omega_text: str,
        force: float, tones_text: str | None, phases_text: str | None, harmonics_text: str,
        stability: str, strategy: str | None, old_method: str | None, solver: str,
        branch_switching: bool, compare_smd: bool, in_db: bool, rk4_points: int,
        with_backbone: bool, fold_text: str | None, with_isolas: bool, as_json: bool, csv_path: str | None,
        plot_path: str | None, overwrite: bool, progress: bool | None, **flags: Any) -> None:
    """Frequency response to F = A cos(ω t), or --tones, by HB (Sections 3.2, 4.1-4.5)."""
    given = click.get_current_context().get_parameter_source("force")
    load = periodic_force(force, given is not click.core.ParameterSource.DEFAULT, tones_text,
                          phases_text)
    if old_method is not None:
        if strategy is not None and strategy != old_method:
            raise CliError(f"--method {old_method} contradicts --strategy {strategy} "
                           f"(--method is the old name of --strategy: give one)")
        warnings.warn("--method is deprecated for frf; use --strategy", DeprecationWarning,
                      stacklevel=1)
    strategy = strategy or old_method or "sweep"
    csv_out, plot_out = prepare_table_and_figure(csv_path, plot_path, overwrite, as_json)
    to_stdout = csv_out is not None and csv_out.is_stdout
    rk4_out = folds_out = None
    if plot_out and fold_text is not None:
        folds_out = prepare_output(str(plot_out.sibling("_fold_curve.png")), "--plot", overwrite)
    if csv_out and rk4_points:
        if to_stdout:
            raise CliError("--rk4-points writes its table beside the --csv file; "
                           "give --csv a file name, not -")
        rk4_out = prepare_output(str(csv_out.sibling("_rk4.csv")), "--csv", overwrite)
    design = build_design(config, isolator, form, **flags)
    isolator = design.isolator
    omega = omega_grid(omega_text)
    if strategy == "continuation" and ":" not in omega_text and omega.size > 2:
        raise CliError(f"--strategy continuation follows the curve from the first to the last "
                       f"--omega and would ignore the {omega.size - 2} value(s) between; "
                       f"give two values, e.g. --omega {omega_text.split(',')[0].strip()},"
                       f"{omega_text.split(',')[-1].strip()}")
    if compare_smd and isolator == "smd":
        raise CliError("--compare-smd compares the BIQS with its SMD; with --isolator smd "
                       "there is nothing to compare (drop one of them)")
    if rk4_points < 0:
        raise CliError(f"--rk4-points must be >= 0, got {rk4_points}")
    harmonics = harmonics_order(harmonics_text)
    method = None if stability == "none" else stability
    model = design.model
    curves = {isolator: frequency_response(model, omega, load, harmonics, strategy=strategy,
                                           solver=solver, stability=method, progress=progress,
                                           branch_switching=branch_switching)}
    if compare_smd:
        # on the same points as the BIQS (the continuation path, if that was asked for)
        curves["smd"] = frequency_response(SMD.equivalent(design.biqs_params("--compare-smd")), curves[isolator].omega, load,
                                           harmonics, strategy="sweep", stability=method,
                                           progress=progress)
    check = _rk4_check(curves[isolator], rk4_points, progress) if rk4_points else None
    found = extras(model, curves[isolator], harmonics, with_backbone, fold_text, progress,
                   with_isolas, method)
    if rk4_out and check is not None:
        write_columns(rk4_out, check.as_columns())
    if csv_out:
        columns: dict[str, np.ndarray] = {}
        for name, f in curves.items():
            columns.update(f.as_columns() if name == isolator else
                           f.as_columns(prefix=f"{name}_", amplitudes_only=True))
            if in_db:
                columns[("" if name == isolator else f"{name}_") + "transmissibility_db"] = \
                    f.transmissibility_db
        write_columns(csv_out, columns)
    if plot_out:
        from .. import plotting

        with plotting.style():
            axes = plotting.frequency_response_panels(
                list(curves.values()), labels=[n.upper() for n in curves],
                title=f"F = {_describe(load)}, HB{curves[isolator].harmonics} ({strategy})")
            if check is not None:
                plotting.steady_state_markers(axes, check.steady)
            folds_figure = draw_extras(axes, found)
            write_figure(axes[0].figure, plot_out)
            if folds_figure is not None and folds_out is not None:
                write_figure(folds_figure, folds_out)
    if as_json:
        summaries = {n: f.summary() for n, f in curves.items()}
        if in_db:
            for summary in summaries.values():
                summary["max_transmissibility_db"] = float(
                    transmissibility_db(summary["max_transmissibility"]["value"]))
        tones = None if not isinstance(load, MultiTone) else \
            {"amplitudes": list(load.amplitudes), "phases": list(load.phases)}
        click.echo(json_text({"force": curves[isolator].force_amplitude, "tones": tones,
                               "params": design.as_dict(), "curves": summaries,
                               "rk4_check": None if check is None else check.summary(),
                               **extra_json(found)},
                              indent=2))
        return
    if not to_stdout:       # else standard output carries the CSV only
        lines = [] if check is None else check.summary_lines()
        for name, f in curves.items():
            lines += f.summary_lines(label=name)
            if in_db:
                lines.append(f"  max T_d: {float(transmissibility_db(f.maximum().value)):.4g} dB")
        click.echo("\n".join(lines + extra_lines(found)))
