"""Progress bars: ``--progress/--no-progress`` and passing the choice to the library.

``--progress`` forces a bar, ``--no-progress`` forbids it, and by default
(``progress=None``) the library decides: a bar on a terminal for a run long
enough to need one.  The library functions grow a ``progress`` keyword one at a
time, so :func:`call_with_progress` passes it only to those that declare it.
"""

from __future__ import annotations

import inspect
import sys
from typing import Any, Callable, TypeVar

import click

__all__ = ["progress_option", "call_with_progress", "progress_on_terminal"]

T = TypeVar("T")


def progress_option(func: Callable) -> Callable:
    """``--progress/--no-progress`` (default: None, a bar on a terminal when the run is long)."""
    return click.option("--progress/--no-progress", "progress", default=None,
                        help="Always or never show a progress bar on stderr  "
                             "[default: on a terminal, for runs over about 2 s].")(func)


def progress_on_terminal(progress: bool | None) -> bool:
    """``progress``, with None resolved to whether stderr is a terminal."""
    return sys.stderr.isatty() if progress is None else progress


def _declares_progress(func: Callable) -> bool:
    """Whether ``func`` names a ``progress`` parameter (a bare ``**kwargs`` does not count:
    it may pass the keyword on to a function that refuses it)."""
    try:
        parameter = inspect.signature(func).parameters.get("progress")
    except (TypeError, ValueError):
        return False
    return parameter is not None and parameter.kind in (
        inspect.Parameter.POSITIONAL_OR_KEYWORD, inspect.Parameter.KEYWORD_ONLY)


def call_with_progress(func: Callable[..., T], /, *args: Any, progress: bool | None,
                       **kwargs: Any) -> T:
    """``func(*args, **kwargs, progress=progress)``, without ``progress`` if ``func`` lacks it."""
    if _declares_progress(func):
        kwargs["progress"] = progress
    return func(*args, **kwargs)
