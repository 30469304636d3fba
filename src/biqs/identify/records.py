"""Measured records: time histories after a load and stepped-sine frequency responses.

A :class:`TimeRecord` holds sample times ``t`` (any rate, uniform or not) and
any of the channels ``a1, a2`` (m/s2), ``y1, y2, u`` (m) of the two-mass system
(``u = y1 - y2``), with its load: an ideal impulse ``I`` on ``m1`` (or ``m2``)
at the trigger time (``t = 0`` by default; samples before it are a pre-trigger
lead-in, the isolator at rest), or a measured force ``F(t)`` on the record's own
clock (a column ``F`` of the record, or a separate force file).  A
:class:`FrequencyRecord` holds forcing frequencies ``omega`` (rad/s) and any of
``amplitude_y1``, ``amplitude_y2`` (half peak-to-peak, m) and
``transmissibility`` (``A_y2 / A_y1``, Section 4.4.4) under ``F = A cos(w t)``,
measured along an up- or down-sweep (given, or inferred from the order of
``omega``).

:func:`~biqs.identify.record_files.read_record` reads either from CSV.  Every
problem is refused with a :class:`~biqs.errors.RecordError` of one line
that names the record, the column or row and the value: a cell that is not a
finite number, times that do not increase, an unknown or missing column, no
channel to fit, a load that does not match the record.

>>> r = TimeRecord(t=[0.0, 0.01, 0.02], channels={"a1": [0.0, -1.0, -0.5]}, impulse=0.6)
>>> r.kind, r.channel_names, r.samples
('time', ('a1',), 3)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np
from numpy.typing import ArrayLike

from ..errors import RecordError
from ..models.loads import MASSES, ForceHistory
from ..quantities import SERIES

__all__ = ["TimeRecord", "FrequencyRecord", "Record", "TIME_CHANNELS",
           "FREQUENCY_CHANNELS", "CHANNEL_UNITS", "DIRECTIONS"]

#: The measured outputs a time record may hold.
TIME_CHANNELS = ("a1", "a2", "y1", "y2", "u")
#: The measured outputs a frequency record may hold.
FREQUENCY_CHANNELS = ("amplitude_y1", "amplitude_y2", "transmissibility")
#: Units of every column.
CHANNEL_UNITS = {name: SERIES[name].units for name in ("t", *TIME_CHANNELS, "omega",
                                                        *FREQUENCY_CHANNELS)} | {"F": "N"}
#: Sweep directions of a frequency record.
DIRECTIONS = ("up", "down")


def _fail(record: str, message: str, **info) -> RecordError:
    return RecordError(f"record {record}: {message}", record=record, **info)


def _column(record: str, name: str, values: ArrayLike, size: int | None = None) -> np.ndarray:
    """A finite 1-D float column (read-only), or the RecordError naming its first bad sample."""
    try:
        x = np.array(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise _fail(record, f"column {name} is not numbers", field=name) from None
    if size is not None and x.size != size:
        raise _fail(record, f"column {name} has {x.size} samples, t has {size}", field=name,
                    value=x.size, limit=size)
    bad = np.flatnonzero(~np.isfinite(x))
    if bad.size:
        raise _fail(record, f"{name} = {x[bad[0]]} at sample {bad[0]} is not a finite number "
                    f"({bad.size} such sample(s))", field=name, value=float(x[bad[0]]))
    x.flags.writeable = False
    return x


def _increasing(record: str, name: str, x: np.ndarray) -> None:
    step = np.diff(x)
    if np.any(step <= 0.0):
        k = int(np.argmax(step <= 0.0)) + 1
        raise _fail(record, f"{name} must increase strictly: {name} = {x[k]:g} at sample {k} "
                    f"follows {name} = {x[k - 1]:g}", field=name, value=float(x[k]),
                    limit=float(x[k - 1]))


def _channels(record: str, given: Mapping[str, ArrayLike], known: tuple[str, ...], size: int
              ) -> dict[str, np.ndarray]:
    out = {}
    for name, values in given.items():
        if name not in known:
            raise _fail(record, f"unknown channel {name!r}; the channels are {', '.join(known)}",
                        field=name, limit=known)
        out[name] = _column(record, name, values, size)
    if not out:
        raise _fail(record, f"no channel to fit: give one of {', '.join(known)}",
                    field="channels", limit=known)
    return out


def _noise(record: str, noise: Mapping[str, float] | None, channels: Mapping) -> dict:
    out = {}
    for name, sigma in (noise or {}).items():
        if name not in channels:
            raise _fail(record, f"a noise level is given for {name!r}, which is not a channel "
                        f"of the record ({', '.join(channels)})", field="noise", value=name)
        s = float(sigma)
        if not (math.isfinite(s) and s > 0.0):
            raise _fail(record, f"the noise level of {name} must be > 0, got {sigma!r}",
                        field="noise", value=sigma, limit=0.0)
        out[name] = s
    return out


@dataclass(frozen=True)
class TimeRecord:
    """A measured time history after a load (module docstring).

    Parameters
    ----------
    t : array_like (n,)
        Sample times, s, strictly increasing (any rate; may start before the trigger).
    channels : mapping of str to array_like (n,)
        Any of :data:`TIME_CHANNELS`.
    impulse : float, optional
        An ideal impulse ``I`` (N s) at ``trigger`` (Eq. 17).
    force_t, force : array_like (m,), optional
        A measured force history on the record's clock (s, N) instead of an impulse.
    on : {"m1", "m2"}
        The mass the load acts on.
    trigger : float
        When the ideal impulse acts, s (within the record).
    noise : mapping of str to float, optional
        The noise level (standard deviation) of some channels; the others are estimated.
    name : str
        What the record is (its file), for messages.
    """

    t: np.ndarray
    channels: Mapping[str, np.ndarray]
    impulse: float | None = None
    force_t: np.ndarray | None = field(default=None, repr=False)
    force: np.ndarray | None = field(default=None, repr=False)
    on: str = "m1"
    trigger: float = 0.0
    noise: Mapping[str, float] = field(default_factory=dict)
    name: str = "time record"

    kind = "time"

    def __post_init__(self) -> None:
        name = self.name
        t = _column(name, "t", self.t)
        _increasing(name, "t", t)
        channels = _channels(name, self.channels, TIME_CHANNELS, t.size)
        if self.on not in MASSES:
            raise _fail(name, f"the load acts on m1 or m2, got {self.on!r}", field="on",
                        value=self.on, limit=MASSES)
        has_force = self.force is not None or self.force_t is not None
        if (self.impulse is None) == (not has_force):
            raise _fail(name, "give one load: an impulse (--impulse I) or a measured force "
                        "(a column F, or --force-csv F.csv)" + (", not both" if has_force
                                                                else ""), field="load")
        force_t = force = None
        if has_force:
            force_t = _column(name, "force t", self.force_t)
            force = _column(name, "F", self.force, force_t.size)
            _increasing(name, "force t", force_t)
            if force_t.size < 2:
                raise _fail(name, "the force history needs at least 2 samples", field="F")
            if force_t[0] >= t[-1] or force_t[-1] <= t[0]:
                raise _fail(name, f"the force history ({force_t[0]:g} to {force_t[-1]:g} s) does "
                            f"not overlap the record ({t[0]:g} to {t[-1]:g} s)", field="F",
                            value=(float(force_t[0]), float(force_t[-1])))
            if not np.any(force):
                raise _fail(name, "the force history is zero everywhere: nothing excites the "
                            "isolator", field="F")
        else:
            impulse = float(self.impulse)
            if not math.isfinite(impulse) or impulse == 0.0:
                raise _fail(name, f"the impulse must be a finite non-zero number (N s), got "
                            f"{self.impulse!r}", field="impulse", value=self.impulse)
            object.__setattr__(self, "impulse", impulse)
            trigger = float(self.trigger)
            if not (t[0] <= trigger < t[-1]):
                raise _fail(name, f"the impulse acts at t = {trigger:g} s, outside the record "
                            f"({t[0]:g} to {t[-1]:g} s)", field="trigger", value=trigger,
                            limit=(float(t[0]), float(t[-1])))
            object.__setattr__(self, "trigger", trigger)
        object.__setattr__(self, "t", t)
        object.__setattr__(self, "channels", channels)
        object.__setattr__(self, "force_t", force_t)
        object.__setattr__(self, "force", force)
        object.__setattr__(self, "noise", _noise(name, self.noise, channels))

    @property
    def channel_names(self) -> tuple[str, ...]:
        """The measured channels, in the record's order."""
        return tuple(self.channels)

    @property
    def samples(self) -> int:
        """Number of sample times."""
        return int(self.t.size)

    @property
    def origin(self) -> float:
        """When the model starts from rest on the record's clock: the trigger of an impulse,
        or the first time of the record or of its force history."""
        if self.force_t is None:
            return self.trigger
        return float(min(self.t[0], self.force_t[0]))

    def load_history(self) -> ForceHistory | None:
        """The measured force on the model's clock (from :attr:`origin`), None for an impulse."""
        if self.force_t is None:
            return None
        return ForceHistory(t=self.force_t - self.origin, force=self.force, on=self.on,
                            source=self.name)

    def describe_load(self) -> str:
        """The load in words, e.g. ``"impulse 0.6 N s on m1 at t = 0 s"``."""
        if self.force_t is None:
            return f"impulse {self.impulse:g} N s on {self.on} at t = {self.trigger:g} s"
        history = self.load_history()
        return (f"measured force on {self.on} ({self.force_t.size} samples, impulse "
                f"{history.impulse:.4g} N s)")


@dataclass(frozen=True)
class FrequencyRecord:
    """A measured frequency response under ``F = A cos(w t)`` (module docstring).

    Parameters
    ----------
    omega : array_like (P,)
        Forcing frequencies, rad/s, ``> 0``, distinct.
    channels : mapping of str to array_like (P,)
        Any of :data:`FREQUENCY_CHANNELS`.
    force_amplitude : float
        ``A`` in N (``--force A``).
    direction : {"up", "down"}, optional
        The sweep direction; by default inferred from the order of ``omega``
        (increasing: up, decreasing: down).
    noise : mapping of str to float, optional
        The noise level of some channels.
    name : str
        What the record is (its file).
    """

    omega: np.ndarray
    channels: Mapping[str, np.ndarray]
    force_amplitude: float
    direction: str | None = None
    noise: Mapping[str, float] = field(default_factory=dict)
    name: str = "frequency record"

    kind = "frequency"

    def __post_init__(self) -> None:
        name = self.name
        omega = _column(name, "omega", self.omega)
        if np.any(omega <= 0.0):
            k = int(np.argmax(omega <= 0.0))
            raise _fail(name, f"omega = {omega[k]:g} at sample {k} must be > 0 rad/s",
                        field="omega", value=float(omega[k]), limit=0.0)
        step = np.diff(omega)
        direction = self.direction
        if direction is None:
            if np.all(step > 0):
                direction = "up"
            elif np.all(step < 0):
                direction = "down"
            else:
                raise _fail(name, "omega neither increases nor decreases from row to row: give "
                            "the sweep direction (up or down)", field="direction")
        elif direction not in DIRECTIONS:
            raise _fail(name, f"the sweep direction is up or down, got {direction!r}",
                        field="direction", value=direction, limit=DIRECTIONS)
        if np.unique(omega).size != omega.size:
            raise _fail(name, "omega holds a frequency twice", field="omega")
        A = float(self.force_amplitude) if self.force_amplitude is not None else math.nan
        if not (math.isfinite(A) and A != 0.0):
            raise _fail(name, f"a frequency record needs its force amplitude A != 0 (--force A), "
                        f"got {self.force_amplitude!r}", field="force_amplitude",
                        value=self.force_amplitude)
        channels = _channels(name, self.channels, FREQUENCY_CHANNELS, omega.size)
        object.__setattr__(self, "omega", omega)
        object.__setattr__(self, "channels", channels)
        object.__setattr__(self, "force_amplitude", A)
        object.__setattr__(self, "direction", direction)
        object.__setattr__(self, "noise", _noise(name, self.noise, channels))

    @property
    def channel_names(self) -> tuple[str, ...]:
        """The measured channels, in the record's order."""
        return tuple(self.channels)

    @property
    def samples(self) -> int:
        """Number of frequencies."""
        return int(self.omega.size)

    @property
    def sweep_order(self) -> np.ndarray:
        """Indices of ``omega`` in the order of the sweep (increasing for an up-sweep)."""
        order = np.argsort(self.omega, kind="stable")
        return order if self.direction == "up" else order[::-1]

    def describe_load(self) -> str:
        """The forcing in words."""
        return f"F = {self.force_amplitude:g} cos(w t) N, {self.direction}-sweep"


#: A measured record of either kind.
Record = TimeRecord | FrequencyRecord
