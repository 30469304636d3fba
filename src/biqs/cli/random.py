"""``biqs random``: Monte Carlo random response to a stationary random force, and its linear estimate.

The force's one-sided PSD comes from ``--psd FILE`` (CSV columns ``f,S`` in
Hz and N²/Hz, joined in log-log unless ``--linear``) or from ``--band LO:HI
--level S`` (flat).  ``--realisations R`` records of ``--duration`` seconds,
drawn from ``--seed``, are integrated in one batched run; the table (or
``--json``) gives every metric's mean, standard error, 95 % interval and
percentiles beside the equivalent-linear RMS; ``--csv`` writes the metrics of
each realisation (one row each).
"""

from __future__ import annotations

from typing import Any

import click
import numpy as np

from ..analysis.time.random import RANDOM_METRICS, random_response
from ..models.loads import MASSES
from ..models.loads.psd import PSD
from ..models.loads.random import RandomForce
from .messages import CliError, handle_errors
from .design import build_design
from .options import ConceptCommand, model_options, params_options
from .output import json_text, prepare_table_and_figure, write_columns
from .progress import progress_option

__all__ = ["random_command", "make_psd"]


def make_psd(psd_csv: str | None, band: str | None, level: float | None,
             linear: bool) -> PSD:
    """The PSD of ``--psd FILE`` or of ``--band LO:HI --level S``.

    Raises
    ------
    CliError
        Both or neither given, a band that is not ``LO:HI``, a level without a band.
    """
    if psd_csv is not None and (band is not None or level is not None):
        raise CliError("--psd gives the PSD from a file and --band/--level a flat one: give one")
    if psd_csv is not None:
        return PSD.from_csv(psd_csv, interpolation="linear" if linear else "loglog")
    if band is None:
        raise CliError("give the force's PSD: --psd FILE.csv (columns f,S) or --band LO:HI "
                       "--level S")
    if level is None:
        raise CliError("--band needs its --level (N²/Hz)")
    parts = band.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        low, high = float(parts[0]), float(parts[1])
    except ValueError:
        raise CliError(f"--band must be LO:HI (Hz), got {band!r}") from None
    return PSD.band(low, high, level)


@click.command("random", cls=ConceptCommand)
@params_options
@model_options
@click.option("--psd", "psd_csv", type=click.Path(dir_okay=False), default=None,
              help="The force's one-sided PSD: CSV with columns f,S (Hz, N²/Hz).")
@click.option("--linear", is_flag=True, help="Join the --psd points linearly (default: log-log).")
@click.option("--band", default=None, help="A flat PSD from LO to HI Hz (LO:HI).")
@click.option("--level", type=float, default=None, help="Level of --band (N²/Hz).")
@click.option("--duration", type=float, default=60.0, show_default=True,
              help="Length of each realisation (s).")
@click.option("--realisations", type=int, default=20, show_default=True,
              help="Number of realisations R (>= 2).")
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the realisations.")
@click.option("--sample-rate", "sample_rate", type=float, default=None,
              help="Sample rate of the force (Hz).  [default: 10 x the highest PSD frequency]")
@click.option("--on", type=click.Choice(list(MASSES)), default="m1", show_default=True,
              help="The mass the force acts on.")
@click.option("--dt", type=float, default=None,
              help="Time step (s).  [default: the largest <= min(0.01, 1/(10 f_max)) dividing "
                   "the duration]")
@click.option("--discard", type=float, default=None,
              help="Start-up time left out of the metrics (s).  [default: the linearised "
                   "modes' decay to 0.1 %]")
@click.option("--method", type=click.Choice(["rk4", "dop853"]), default="rk4", show_default=True)
@click.option("--json", "as_json", is_flag=True,
              help="Print the statistics (and each realisation's values) as JSON.")
@click.option("--csv", "csv_path", type=click.Path(dir_okay=False, allow_dash=True),
              help="Write the metrics of each realisation, one row each; '-' writes it to "
                   "standard output (alone).")
@click.option("--overwrite", is_flag=True, help="Replace output files that exist (refused otherwise).")
@progress_option
@handle_errors
def random_command(config: str | None, isolator: str, form: str | None, psd_csv: str | None,
                   linear: bool, band: str | None, level: float | None, duration: float,
                   realisations: int, seed: int, sample_rate: float | None, on: str,
                   dt: float | None, discard: float | None, method: str, as_json: bool,
                   csv_path: str | None, overwrite: bool, progress: bool | None,
                   **flags: Any) -> None:
    """Random response (Monte Carlo, with its sampling error) to a force of given PSD."""
    csv_out, _ = prepare_table_and_figure(csv_path, None, overwrite, as_json)
    design = build_design(config, isolator, form, **flags)
    model, isolator = design.model, design.isolator
    psd = make_psd(psd_csv, band, level, linear)
    rate = 10.0 * psd.highest_frequency if sample_rate is None else sample_rate
    load = RandomForce(psd, duration=duration, sample_rate=rate, on=on, seed=seed,
                       realisations=realisations)
    r = random_response(model, load, dt=dt, method=method, discard=discard, progress=progress)
    if csv_out:
        columns = {"realisation": np.arange(load.first, load.first + load.realisations)}
        columns.update({name: r.metrics[name].values for name in RANDOM_METRICS})
        write_columns(csv_out, columns)
    if as_json:
        click.echo(json_text({"isolator": isolator, "form": getattr(model, "form", None), "params": design.as_dict(),
                               "psd": {"frequency_hz": psd.frequency.tolist(),
                                       "density": psd.density.tolist(),
                                       "interpolation": psd.interpolation},
                               **r.as_dict()}, indent=2))
        return
    if csv_out is not None and csv_out.is_stdout:
        return      # standard output carries the CSV only
    click.echo(r.summary())
