"""How the command line talks: one-line errors (exit status 2) and number formatting.

Every error a user can cause — an unknown flag, a value out of range, a file
that cannot be written, a solver that fails — reaches the terminal as one line
``biqs: error: ...`` on stderr with exit status 2, never as a traceback.
"""

from __future__ import annotations

import functools
from typing import Any, Callable

import click

from ..errors import BiqsError

__all__ = ["CliError", "handle_errors", "fmt"]


class CliError(click.ClickException):
    """A one-line error with exit status 2."""

    exit_code = 2


def handle_errors(func: Callable) -> Callable:
    """Turn a :class:`~biqs.errors.BiqsError` raised by ``func`` into a :class:`CliError`."""
    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return func(*args, **kwargs)
        except BiqsError as exc:
            raise CliError(str(exc)) from None
    return wrapper


def fmt(x: float) -> str:
    """A number in six significant digits, as every command prints it."""
    return f"{x:.6g}"
