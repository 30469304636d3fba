"""The ``biqs`` command line.

Bad input — an unknown flag, an unknown config key, a value out of range, a
geometry that breaks, a solver that fails — prints one line on stderr and exits
with status 2; there is never a traceback.
"""

from __future__ import annotations

import csv
import functools
import json
import math
import sys
import tomllib
from pathlib import Path
from typing import Any, Callable

import click
import numpy as np

from . import __version__
from .errors import BiqsError
from .models import BIQS, FORMS, SMD, natural_frequencies, true_alpha4
from .models.base import Isolator
from .params import Params

#: Config-file keys and flags, mapped to Params fields.
PARAM_KEYS = {"m1": "m1", "m2": "m2", "k": "k", "n": "n", "theta0_deg": "theta0",
              "l": "l", "c": "c", "cd": "Cd", "kb": "kb"}


class CliError(click.ClickException):
    """A one-line error with exit status 2."""

    exit_code = 2


def _params_options(func: Callable) -> Callable:
    """The PARAMS flags shared by every command."""
    opts = [
        click.option("--config", "config", type=click.Path(dir_okay=False),
                     help="TOML file with keys " + ", ".join(PARAM_KEYS) + " (flags override it)."),
        click.option("--m1", type=float, help="Capture-mechanism mass m1 (kg) [2]."),
        click.option("--m2", type=float, help="Platform mass m2 (kg) [100]."),
        click.option("--k", type=float, help="Spring stiffness k (N/m) [1200]."),
        click.option("--n", type=int, help="Number of layers n [2]."),
        click.option("--theta0-deg", "theta0_deg", type=float, help="Assembly angle (deg) [30]."),
        click.option("--l", type=float, help="Rod length l (m) [0.2]."),
        click.option("--c", type=float, help="Joint friction c [0.2]."),
        click.option("--cd", type=float, help="Linear damper Cd (N s/m) [0.1]."),
        click.option("--kb", type=float, help="Spring to ground kb (N/m) [0]."),
    ]
    for opt in reversed(opts):
        func = opt(func)
    return func


def _model_options(func: Callable) -> Callable:
    """``--isolator`` and ``--form``, shared by the analysis commands."""
    func = click.option("--form", type=click.Choice(FORMS), default="exact", show_default=True,
                        help="BIQS model: exact Eqs. (13)-(14) or a Taylor form.")(func)
    return click.option("--isolator", type=click.Choice(["biqs", "smd"]), default="biqs",
                        show_default=True, help="The BIQS or its equivalent SMD.")(func)


def _output_options(json_help: str, csv_help: str, plot_help: str) -> Callable:
    """``--json``, ``--csv FILE`` and ``--plot FILE`` with command-specific help."""
    def decorate(func: Callable) -> Callable:
        func = click.option("--plot", "plot_path", type=click.Path(dir_okay=False),
                            help=plot_help)(func)
        func = click.option("--csv", "csv_path", type=click.Path(dir_okay=False),
                            help=csv_help)(func)
        return click.option("--json", "as_json", is_flag=True, help=json_help)(func)
    return decorate


def _write_columns(csv_path: str, columns: dict[str, np.ndarray]) -> None:
    """A CSV with one named column per array."""
    path = Path(csv_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(list(columns))
        writer.writerows(np.column_stack([np.asarray(v, dtype=float) for v in columns.values()]).tolist())


def _theta0(value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise CliError(f"theta0-deg must be a finite number, got {value!r}")
    if not 0.0 < value < 90.0:
        raise CliError(f"theta0-deg must satisfy 0 < theta0-deg < 90, got {value!r}")
    return math.radians(value)


def build_params(config: str | None, **flags: Any) -> Params:
    """Params from the reference values, then a TOML config, then the flags."""
    values: dict[str, Any] = {}
    if config is not None:
        try:
            data = tomllib.loads(Path(config).read_text())
        except OSError as exc:
            raise CliError(f"cannot read config file {config}: {exc.strerror}") from None
        except tomllib.TOMLDecodeError as exc:
            raise CliError(f"config file {config} is not valid TOML: {exc}") from None
        unknown = sorted(set(data) - set(PARAM_KEYS))
        if unknown:
            raise CliError(f"unknown key(s) {', '.join(unknown)} in config file {config}; "
                           f"known keys: {', '.join(PARAM_KEYS)}")
        values.update(data)
    values.update({k: v for k, v in flags.items() if v is not None})
    fields = {}
    for key, value in values.items():
        fields[PARAM_KEYS[key]] = _theta0(value) if key == "theta0_deg" else value
    return Params().replace(**fields)


def _model(params: Params, isolator: str, form: str) -> Isolator:
    return SMD.equivalent(params) if isolator == "smd" else BIQS(params, form=form)


def _fmt(x: float) -> str:
    return f"{x:.6g}"


def _handle_errors(func: Callable) -> Callable:
    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except BiqsError as exc:
            raise CliError(str(exc)) from None
    return wrapper


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="biqs")
def cli() -> None:
    """Nonlinear dynamics of BIQS spacecraft vibration isolators."""


@cli.command()
@_params_options
@click.option("--json", "as_json", is_flag=True, help="Print JSON.")
@_handle_errors
def info(config: str | None, as_json: bool, **flags: Any) -> None:
    """Taylor coefficients, natural frequencies and the valid range of u."""
    p = build_params(config, **flags)
    iso = BIQS(p)
    om1, om2 = natural_frequencies(iso)
    data = {
        "params": p.as_dict() | {"theta0_deg": p.theta0_deg},
        "gammas": [float(g) for g in iso.gammas],
        "alphas": [float(a) for a in iso.alphas],
        "alpha4_exact": float(true_alpha4(p.n, p.theta0, p.l, p.k)),
        "natural_frequencies": [om1, om2],
        "u_range": [float(iso.u_min), float(iso.u_max)],
        "smd_equivalent": {"k": float(iso.alphas[0]), "Cd": float(iso.gammas[0])},
    }
    if as_json:
        click.echo(json.dumps(data, indent=2))
        return
    click.echo("BIQS design: " + ", ".join(f"{k}={_fmt(v)}" for k, v in p.as_dict().items())
               + f" (theta0 = {_fmt(p.theta0_deg)} deg)")
    click.echo("damping  g0..g3 (Eq. 24): " + "  ".join(_fmt(g) for g in data["gammas"]))
    click.echo("stiffness a1..a4 (Eq. 20): " + "  ".join(_fmt(a) for a in data["alphas"])
               + f"   (exact a4 = {_fmt(data['alpha4_exact'])})")
    click.echo(f"natural frequencies (Eq. 22): Omega1 = {_fmt(om1)}, Omega2 = {_fmt(om2)} rad/s")
    click.echo(f"valid range of u = y1 - y2: {_fmt(iso.u_min)} < u < {_fmt(iso.u_max)} m")
    click.echo(f"equivalent SMD: k = {_fmt(iso.alphas[0])}, Cd = {_fmt(iso.gammas[0])}")


@cli.command()
@_params_options
@_model_options
@click.option("--impulse", type=float, default=0.6, show_default=True, help="Impulse on m1 (N s).")
@click.option("--impulse-m2", "impulse_m2", type=float, default=0.0, show_default=True,
              help="Impulse on the platform m2 (N s).")
@click.option("--t-end", "t_end", type=float, default=10.0, show_default=True)
@click.option("--dt", type=float, default=0.01, show_default=True)
@click.option("--method", type=click.Choice(["rk4", "dop853"]), default="rk4", show_default=True)
@_output_options("Print the metrics as JSON.", "Write the time series.",
                 "Write a PNG of the six panels of Fig. 20.")
@_handle_errors
def impulse(config: str | None, isolator: str, form: str, impulse: float, impulse_m2: float,
            t_end: float, dt: float, method: str, as_json: bool, csv_path: str | None,
            plot_path: str | None, **flags: Any) -> None:
    """Response to an impulse on the capture mechanism (Section 4.6)."""
    from .analysis.impulse import impulse_response

    p = build_params(config, **flags)
    model = _model(p, isolator, form)
    r = impulse_response(model, impulse=impulse, t_end=t_end, dt=dt, method=method,
                         impulse_m2=impulse_m2)
    metrics = r.metrics.as_dict()
    if csv_path:
        names = ["t", "y1", "y2", "v1", "v2", "a1", "a2", "y1_vibration", "y2_vibration"]
        _write_columns(csv_path, {name: getattr(r, name) for name in names})
    if plot_path:
        from . import plotting

        with plotting.style():
            axes = plotting.impulse_panels(
                r, title=f"{isolator.upper()} ({model.form}), impulse I = {impulse:g}")
            plotting.save(axes.flat[0].figure, plot_path)
    if as_json:
        click.echo(json.dumps({"isolator": isolator, "form": model.form, "impulse": impulse,
                               "impulse_m2": impulse_m2,
                               "t_end": t_end, "dt": dt, "method": method,
                               "params": p.as_dict(), "metrics": metrics}, indent=2))
        return
    for name, value in metrics.items():
        click.echo(f"{name:16s} {_fmt(value)}")


def _omega_grid(text: str) -> np.ndarray:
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
        raise CliError(f"--omega must be START:STOP:COUNT or a comma-separated list, got {text!r}") from None


@cli.command()
@_params_options
@_model_options
@click.option("--omega", "omega_text", default="0.3:30:1000", show_default=True,
              help="Frequencies: START:STOP:COUNT or a list (rad/s).")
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
@_output_options("Print a JSON summary (peaks, folds).", "Write every point.",
                 "Write a PNG of A_y1, A_y2 and T_d against omega.")
@_handle_errors
def frf(config: str | None, isolator: str, form: str, omega_text: str, force: float,
        harmonics: int, method: str, solver: str, compare_smd: bool, rk4_points: int,
        as_json: bool, csv_path: str | None, plot_path: str | None, **flags: Any) -> None:
    """Frequency response to F = A cos(omega t) by harmonic balance (Sections 3.2, 4.1-4.5)."""
    from .analysis.frequency_response import frequency_response

    p = build_params(config, **flags)
    omega = _omega_grid(omega_text)
    model = _model(p, isolator, form)
    curves = {isolator: frequency_response(model, omega, force, harmonics, method, solver)}
    if compare_smd and isolator != "smd":
        # on the same points as the BIQS (the continuation path, if that was asked for)
        curves["smd"] = frequency_response(SMD.equivalent(p), curves[isolator].omega, force,
                                           harmonics, "sweep")
    steady = None
    if rk4_points < 0:
        raise CliError(f"--rk4-points must be >= 0, got {rk4_points}")
    if rk4_points:
        from .analysis.frequency_response import steady_state_amplitudes

        w = curves[isolator].omega
        steady = steady_state_amplitudes(model, np.linspace(w.min(), w.max(), rk4_points), force)
    if csv_path:
        if steady is not None:
            _write_columns(str(Path(csv_path).with_name(Path(csv_path).stem + "_rk4.csv")),
                           {"omega": steady.omega, "amplitude_y1": steady.amplitude_y1,
                            "amplitude_y2": steady.amplitude_y2})
        cols: dict[str, np.ndarray] = {}
        for name, f in curves.items():
            prefix = "" if name == isolator else f"{name}_"
            cols.update({prefix + k: v for k, v in f.as_columns().items()
                         if not prefix or k in ("amplitude_y1", "amplitude_y2", "transmissibility")})
        _write_columns(csv_path, cols)
    if plot_path:
        from . import plotting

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
            plotting.save(axes[0].figure, plot_path)
    summary = {}
    for name, f in curves.items():
        td = f.transmissibility
        k = int(np.nanargmax(td))
        summary[name] = {
            "peaks_y1": _curve_peaks(f.omega, f.amplitude_y1),
            "peaks_y2": _curve_peaks(f.omega, f.amplitude_y2),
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
    if as_json:
        click.echo(json.dumps({"force": force, "params": p.as_dict(), "curves": summary,
                               "rk4_check": check}, indent=2))
        return
    if check is not None:
        click.echo(f"RK4 check at {check['points']} frequencies: A_y1 within "
                   f"{100 * check['max_relative_difference_y1']:.3g} % of the HB curve")
    for name, item in summary.items():
        click.echo(f"{name.upper()}: {item['points']} points, HB{item['harmonics']}, "
                   f"max residual {item['max_residual']:.2e}, {item['message']}")
        for pk in item["peaks_y1"]:
            click.echo(f"  peak of A_y1: {_fmt(pk['amplitude'])} at omega = {_fmt(pk['omega'])}")
        mt = item["max_transmissibility"]
        click.echo(f"  max T_d: {_fmt(mt['value'])} at omega = {_fmt(mt['omega'])}")
        for fd in item["folds"]:
            click.echo(f"  fold ({fd['kind']}) at omega = {_fmt(fd['omega'])}")


def _curve_peaks(omega: np.ndarray, values: np.ndarray) -> list[dict[str, float]]:
    """Local maxima of a monotone sweep; on a path that turns back, its highest point."""
    from .analysis.frequency_response import peaks

    steps = np.diff(omega)
    if np.all(steps > 0) or np.all(steps < 0):
        return [{"omega": w, "amplitude": a} for w, a in peaks(omega, values)]
    k = int(np.argmax(values))
    return [{"omega": float(omega[k]), "amplitude": float(values[k])}]


def _figure_list(text: str | None) -> list[int] | None:
    if text is None:
        return None
    numbers = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part:
                lo, hi = (int(x) for x in part.split("-"))
                numbers += list(range(lo, hi + 1))
            elif part:
                numbers.append(int(part))
        except ValueError:
            raise CliError(f"--figures must be numbers or ranges like 5,8,19-29, got {text!r}") from None
    return numbers


@cli.command()
@click.option("--out", "out", type=click.Path(file_okay=False), default="results", show_default=True,
              help="Folder for figNN.png, data/ and the claims report.")
@click.option("--figures", "figures", help="Figures to make, e.g. 5,8,19-29 (default: all).")
@click.option("--quick", is_flag=True, help="Low resolution (for a fast look; not the paper's).")
@click.option("--no-progress", is_flag=True, help="Do not show a progress bar.")
@click.option("--claims/--no-claims", default=None,
              help="Write the claims report (default: when all figures are made).")
@_handle_errors
def reproduce(out: str, figures: str | None, quick: bool, no_progress: bool,
              claims: bool | None) -> None:
    """Reproduce the paper's figures (PNG + CSV) and the claims report under OUT."""
    from .paper import reproduce as run

    summary = run(out, _figure_list(figures), quick=quick, progress=not no_progress, claims=claims)
    total = sum(item["seconds"] for item in summary.values())
    for number, item in summary.items():
        name = "claims " if number == 0 else f"Fig. {number:2d}"
        click.echo(f"{name}  {item['seconds']:6.2f} s  {item['png']}")
    count = sum(1 for number in summary if number)
    click.echo(f"{count} figures in {total:.1f} s; data in {Path(out) / 'data'}")


def main(argv: list[str] | None = None) -> int:
    """Entry point: run the command line, turning every error into one stderr line."""
    args = sys.argv[1:] if argv is None else list(argv)
    if not args:
        with click.Context(cli, info_name="biqs") as ctx:
            click.echo(cli.get_help(ctx))
        return 0
    try:
        cli.main(args=args, prog_name="biqs", standalone_mode=False)
    except click.exceptions.Exit as exc:
        return int(exc.exit_code)
    except click.exceptions.Abort:
        click.echo("biqs: error: aborted", err=True)
        return 1
    except click.ClickException as exc:
        click.echo(f"biqs: error: {exc.format_message()}", err=True)
        return 2
    except (BiqsError, ValueError) as exc:
        click.echo(f"biqs: error: {exc}", err=True)
        return 2
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
