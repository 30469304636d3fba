"""``biqs explore``: the interactive explorer in the browser (:mod:`biqs.explorer`).

Needs the optional extra ``explore`` (Panel); without it the command prints
one line saying what to install.
"""

from __future__ import annotations

import click

from .messages import CliError, handle_errors

__all__ = ["explore"]


@click.command()
@click.option("--port", type=click.IntRange(1, 65535), default=5006, show_default=True,
              help="TCP port of the local server.")
@click.option("--host", default="127.0.0.1", show_default=True,
              help="Address to listen on; anything but 127.0.0.1 is reachable from other "
                   "machines (a warning says so).")
@click.option("--no-browser", "no_browser", is_flag=True,
              help="Do not open the page in a browser (the address is printed).")
@click.option("--study", type=click.Path(exists=True, file_okay=False),
              help="A design study (STUDY.zarr from biqs study run) to show as a scatter.")
@handle_errors
def explore(port: int, host: str, no_browser: bool, study: str | None) -> None:
    """Explore a design in the browser: every view updates as the parameters move."""
    try:
        from ..explorer.server import serve
        serve(port=port, host=host, open_browser=not no_browser, study=study)
    except ImportError as exc:
        raise CliError(str(exc)) from None
