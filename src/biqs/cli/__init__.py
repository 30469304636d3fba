"""The ``biqs`` command line: ``biqs info | impulse | srs | frf | reproduce | study``,
``biqs optimize | sensitivity | robustness``.

The commands only parse, call the library and print.  Bad input — an unknown
flag, an unknown config key, a value out of range, a geometry that breaks, a
solver that fails — prints one line on stderr and exits with status 2; there is
never a traceback.

Warnings print as one line ``biqs: warning: ...``.  Output files are checked
before the work, written whole or not at all, and never replace a file unless
``--overwrite`` is given (:mod:`~biqs.cli.output`).

Layout: :mod:`~biqs.cli.options` (shared options, config loading),
:mod:`~biqs.cli.output` (writing files), :mod:`~biqs.cli.messages` (errors,
warnings, number formatting), :mod:`~biqs.cli.progress` (progress bars) and one
module per command (:mod:`~biqs.cli.info`, :mod:`~biqs.cli.impulse`,
:mod:`~biqs.cli.srs`, :mod:`~biqs.cli.frf`, :mod:`~biqs.cli.reproduce`,
:mod:`~biqs.cli.study`, :mod:`~biqs.cli.optimize`, :mod:`~biqs.cli.sensitivity`,
:mod:`~biqs.cli.robustness`).
"""

from __future__ import annotations

import sys

import click

from .. import __version__
from ..errors import BiqsError
from . import explore, frf, impulse, info, optimize, reproduce, robustness, sensitivity, srs, study
from . import random as random_cli
from .messages import CliError, one_line, warnings_as_lines
from .options import PARAM_KEYS, build_params

__all__ = ["cli", "main", "CliError", "build_params", "PARAM_KEYS"]


@click.group(context_settings={"help_option_names": ["-h", "--help"]})
@click.version_option(__version__, prog_name="biqs")
@click.pass_context
def cli(ctx: click.Context) -> None:
    """Nonlinear dynamics of BIQS spacecraft vibration isolators."""
    ctx.with_resource(warnings_as_lines())


for _command in (info.info, impulse.impulse, srs.srs, frf.frf, reproduce.reproduce,
                 study.study, optimize.optimize_command, sensitivity.sensitivity,
                 robustness.robustness):
    cli.add_command(_command)
cli.add_command(random_cli.random_command)
cli.add_command(explore.explore)       # issue 12: the browser explorer (needs biqs[explore])
del _command        # the one click group of this module is ``cli`` (docs find it by type)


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
    except (BiqsError, ValueError, Warning) as exc:     # Warning: under python -W error
        click.echo(f"biqs: error: {one_line(exc)}", err=True)
        return 2
    except OSError as exc:      # a file the commands did not check (they all should)
        click.echo(f"biqs: error: {exc.filename or 'output'}: {one_line(exc.strerror or exc)}",
                   err=True)
        return 2
    return 0
