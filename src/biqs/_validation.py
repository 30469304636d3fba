"""Central input validators.

Each validator takes the argument's *name* so that the message of the
:class:`~biqs.errors.ParameterError` it raises names the quantity, the value
and the allowed range (the pattern of scipy's ``integrate/_ivp/common.py``).
"""

from __future__ import annotations

import math
import numbers

import numpy as np

from .errors import ParameterError

__all__ = [
    "as_real",
    "check_positive",
    "check_nonnegative",
    "check_open_interval",
    "check_positive_integer",
    "as_positive_array",
]


def as_real(name: str, value: object) -> float:
    """Return ``value`` as a finite Python float or raise :class:`ParameterError`."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.floating, np.integer)):
        raise ParameterError(f"{name} must be a real number, got {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ParameterError(f"{name} must be finite, got {out!r}")
    return out


def check_positive(name: str, value: object) -> float:
    """Finite and ``> 0``."""
    out = as_real(name, value)
    if out <= 0.0:
        raise ParameterError(f"{name} must be > 0, got {out!r}")
    return out


def check_nonnegative(name: str, value: object) -> float:
    """Finite and ``>= 0``."""
    out = as_real(name, value)
    if out < 0.0:
        raise ParameterError(f"{name} must be >= 0, got {out!r}")
    return out


def check_open_interval(name: str, value: object, low: float, high: float,
                        low_text: str | None = None, high_text: str | None = None) -> float:
    """Finite and ``low < value < high``."""
    out = as_real(name, value)
    if not low < out < high:
        lo = low_text or repr(low)
        hi = high_text or repr(high)
        raise ParameterError(f"{name} must satisfy {lo} < {name} < {hi}, got {out!r}")
    return out


def check_positive_integer(name: str, value: object) -> int:
    """A whole number ``>= 1`` (an integral float such as ``3.0`` is accepted)."""
    if isinstance(value, bool):
        raise ParameterError(f"{name} must be a positive integer, got {value!r}")
    if isinstance(value, (numbers.Integral, np.integer)):
        out = int(value)
    elif isinstance(value, (numbers.Real, np.floating)) and math.isfinite(float(value)) \
            and float(value).is_integer():
        out = int(value)
    else:
        raise ParameterError(f"{name} must be a positive integer, got {value!r}")
    if out < 1:
        raise ParameterError(f"{name} must be a positive integer (>= 1), got {out!r}")
    return out


def as_positive_array(name: str, value: object) -> np.ndarray:
    """A non-empty 1-D float array of finite values ``> 0``."""
    arr = np.atleast_1d(np.asarray(value, dtype=float))
    if arr.ndim != 1 or arr.size == 0:
        raise ParameterError(f"{name} must be a non-empty 1-D array, got shape {arr.shape}")
    bad = ~np.isfinite(arr) | (arr <= 0.0)
    if bad.any():
        raise ParameterError(
            f"{name} must be finite and > 0, got {arr[bad][0]!r} at index {int(np.argmax(bad))}")
    return arr
