"""Progress bars: ``--progress/--no-progress`` and passing the choice to the library.

``--progress`` forces a bar, ``--no-progress`` forbids it, and by default
(``progress=None``) the library decides: a bar on a terminal for a run long
enough to need one (every long-running library function takes ``progress=``).
"""

from __future__ import annotations

import sys
from typing import Callable

import click

__all__ = ["progress_option", "progress_on_terminal"]


def progress_option(func: Callable) -> Callable:
    """``--progress/--no-progress`` (default: None, a bar on a terminal when the run is long)."""
    return click.option("--progress/--no-progress", "progress", default=None,
                        help="Always or never show a progress bar on stderr  "
                             "[default: on a terminal, for runs over about 2 s].")(func)


def progress_on_terminal(progress: bool | None) -> bool:
    """``progress``, with None resolved to whether stderr is a terminal."""
    return sys.stderr.isatty() if progress is None else progress
