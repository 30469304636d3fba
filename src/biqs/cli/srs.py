"""``biqs srs``: the shock response spectrum of the isolator's response to a capture load.

The design and load flags are those of ``biqs impulse``; ``--of`` picks the
acceleration (``a2``, the platform, by default), ``--q`` the oscillators'
damping, ``--freq`` or ``--freq-range`` their natural frequencies (Hz).
``--compare-smd`` computes the equivalent SMD's spectrum under the same load
too, and the ratio.
"""

from __future__ import annotations

from typing import Any

import click
import numpy as np

from ..analysis.time.shock import DEFAULT_Q, ShockSpectrum, frequency_grid, response_srs
from ..models import SMD
from .impulse import describe_load, load_options, load_response, make_load
from .messages import CliError, fmt, handle_errors
from .design import build_design
from .options import ConceptCommand, model_options, output_options, params_options
from .output import json_text, prepare_table_and_figure, write_columns, write_figure
from .progress import progress_option

__all__ = ["srs", "frequencies"]


def frequencies(freq: str | None, freq_range: str | None) -> np.ndarray:
    """The natural frequencies of ``--freq LIST`` or ``--freq-range LO:HI:N`` (log-spaced)."""
    if freq is not None and freq_range is not None:
        raise CliError("--freq and --freq-range both give the frequencies: give one")
    if freq is not None:
        try:
            return np.array([float(v) for v in freq.split(",") if v.strip()])
        except ValueError:
            raise CliError(f"--freq must be a comma-separated list of Hz, got {freq!r}") from None
    text = freq_range or "0.1:20:100"
    parts = text.split(":")
    try:
        if len(parts) != 3:
            raise ValueError
        low, high, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise CliError(f"--freq-range must be LO:HI:N (Hz, Hz, count), got {text!r}") from None
    return frequency_grid(low, high, count)


@click.command(cls=ConceptCommand)
@params_options
@model_options
@load_options
@click.option("--of", "of", type=click.Choice(["a1", "a2"]), default="a2", show_default=True,
              help="The acceleration: of m1 (a1) or of the platform m2 (a2).")
@click.option("--q", "q", type=float, default=DEFAULT_Q, show_default=True,
              help="Q = 1/(2 zeta) of the oscillators.")
@click.option("--freq", "freq", default=None, help="Natural frequencies, Hz: a list 1,2,5.")
@click.option("--freq-range", "freq_range", default=None,
              help="LO:HI:N, N log-spaced frequencies in Hz.  [default: 0.1:20:100]")
@click.option("--signs", is_flag=True, help="Also the positive and negative spectra.")
@click.option("--compare-smd", is_flag=True, help="Also the equivalent SMD, and the ratio.")
@output_options("Print the spectrum as JSON (frequency_hz, srs in m/s2, srs_mg, ...).",
                "Write the spectrum.", "Write a PNG of the SRS (log-log) and the ratio.")
@progress_option
@handle_errors
def srs(config: str | None, isolator: str, form: str | None, impulse: float,
        pulse_name: str | None, duration: float | None, force_csv: str | None, on: str,
        t_end: float, dt: float, method: str, of: str, q: float, freq: str | None,
        freq_range: str | None, signs: bool, compare_smd: bool, as_json: bool,
        csv_path: str | None, plot_path: str | None, overwrite: bool, progress: bool | None,
        **flags: Any) -> None:
    """Shock response spectrum (maximax absolute acceleration) of the response to a load."""
    csv_out, plot_out = prepare_table_and_figure(csv_path, plot_path, overwrite, as_json)
    to_stdout = csv_out is not None and csv_out.is_stdout
    if compare_smd and isolator == "smd":
        raise CliError("--compare-smd compares the BIQS with its SMD; with --isolator smd "
                       "there is nothing to compare (drop one of them)")
    f = frequencies(freq, freq_range)
    design = build_design(config, isolator, form, **flags)
    isolator = design.isolator
    load = make_load(impulse, pulse_name, duration, force_csv, on)
    models = {isolator: design.model}
    if compare_smd:
        models["smd"] = SMD.equivalent(design.biqs_params("--compare-smd"))
    spectra: dict[str, ShockSpectrum] = {}
    for name, model in models.items():
        r = load_response(model, load, t_end, dt, method, progress)
        spectra[name] = response_srs(r, f, q, of=of, signs=signs)
    main = spectra[isolator]
    ratio = main.srs / spectra["smd"].srs if compare_smd else None
    if csv_out:
        columns = main.as_columns()
        if compare_smd:
            columns.update(smd_srs=spectra["smd"].srs, smd_srs_mg=spectra["smd"].srs_mg,
                           ratio=ratio)
        write_columns(csv_out, columns)
    if plot_out:
        from .. import plotting

        with plotting.style():
            axes = plotting.shock_spectrum_panels(
                list(spectra.values()), labels=[n.upper() for n in spectra],
                title=f"SRS of {of}, Q = {q:g}, {describe_load(load)['kind']}"
                      f" load on {on}")
            write_figure(axes[0].figure, plot_out)
    if as_json:
        out = {"isolator": isolator, "form": getattr(models[isolator], "form", None), "of": of,
               "load": describe_load(load), "t_end": t_end, "dt": dt,
               "method": method, "params": design.as_dict(), **main.as_dict()}
        if compare_smd:
            out["smd"] = spectra["smd"].as_dict()
            out["ratio"] = ratio.tolist()     # type: ignore[union-attr]
        click.echo(json_text(out, indent=2))
        return
    if to_stdout:
        return      # standard output carries the CSV only
    header = f"{'f (Hz)':>12s} {'SRS (m/s2)':>14s} {'SRS (mg)':>12s}"
    click.echo(header + (f" {'SMD (m/s2)':>14s} {'ratio':>8s}" if compare_smd else ""))
    for i, fi in enumerate(main.frequency_hz):
        line = f"{fmt(fi):>12s} {fmt(main.srs[i]):>14s} {fmt(main.srs_mg[i]):>12s}"
        if compare_smd:
            line += f" {fmt(spectra['smd'].srs[i]):>14s} {fmt(ratio[i]):>8s}"  # type: ignore[index]
        click.echo(line)
