"""Exceptions raised by :mod:`biqs`.

Every error names the quantity at fault, its value and the limit it broke, so
that a user (or the command line, which prints the message as one line) can act
on it without reading a traceback.
"""

from __future__ import annotations

__all__ = [
    "BiqsError",
    "ParameterError",
    "GeometryLimitError",
    "ConvergenceError",
    "StepSizeWarning",
]


class BiqsError(Exception):
    """Base class of every exception raised on purpose by :mod:`biqs`."""


class ParameterError(BiqsError, ValueError):
    """An input value is out of its allowed range (or of the wrong kind)."""


class GeometryLimitError(BiqsError):
    """The linkage left its valid range ``u_min < u < u_max``.

    Parameters
    ----------
    message : str
        Human-readable description.
    u : float
        Relative displacement ``u = y1 - y2`` that left the range.
    bound : float
        The bound that was crossed.
    where : str
        ``"t = ..."`` or ``"omega = ..."``: where along the computation it happened.
    """

    def __init__(self, message: str, *, u: float | None = None,
                 bound: float | None = None, where: str | None = None) -> None:
        super().__init__(message)
        self.u = u
        self.bound = bound
        self.where = where


class ConvergenceError(BiqsError):
    """A nonlinear solver did not converge; ``result`` holds its diagnostics."""

    def __init__(self, message: str, result: object | None = None) -> None:
        super().__init__(message)
        self.result = result


class StepSizeWarning(RuntimeWarning):
    """A fixed time step is coarse compared with the design's natural period."""
