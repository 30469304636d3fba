"""Reading a measured record from a CSV file: :func:`read_record`.

The file has a header row and one sample per row (``#`` starts a comment
line).  Its first column says its kind: ``t`` a time record (columns of
:data:`~biqs.identify.records.TIME_CHANNELS` and a force ``F``), ``omega`` a
frequency record (:data:`~biqs.identify.records.FREQUENCY_CHANNELS`).  The load
comes with it (``impulse``, ``force_csv``, ``force``); a cell that is not a
finite number, a row of the wrong length, an unknown column or a load of the
other kind is refused with a :class:`~biqs.errors.RecordError` that names the
file, the row and the value.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import Mapping, Sequence

import numpy as np

from ..errors import ParameterError, RecordError
from ..models.loads import ForceHistory
from .records import FREQUENCY_CHANNELS, TIME_CHANNELS, FrequencyRecord, Record, TimeRecord

__all__ = ["read_record", "read_records"]


def _fail(record: str, message: str, **info) -> RecordError:
    return RecordError(f"record {record}: {message}", record=record, **info)


def _read_table(path: str | Path) -> tuple[list[str], list[list[float]]]:
    """The header and the rows of numbers of a CSV file (a RecordError for any bad cell)."""
    name = str(path)
    try:
        text = Path(path).read_text(encoding="utf-8")
    except OSError as exc:
        raise RecordError(f"cannot read record {name}: {exc.strerror}", record=name,
                          field="record", value=name) from None
    except UnicodeDecodeError:
        raise RecordError(f"record {name} is not UTF-8 text", record=name, field="record") \
            from None
    rows = [row for row in csv.reader(line for line in text.splitlines()
                                      if line.strip() and not line.lstrip().startswith("#"))]
    if not rows:
        raise _fail(name, "the file is empty (a header row t,... or omega,... is expected)",
                    field="header")
    header = [cell.strip() for cell in rows[0]]
    if "t" not in header and "omega" not in header:
        toml = len(header) == 1 and "=" in header[0]
        raise _fail(name, ("it looks like a TOML design file, not a record: " if toml else
                           f"the header {','.join(header)!r} names neither t nor omega: ")
                    + "a record is a CSV file whose header row names its columns, t and its "
                    "channels (a time record, e.g. t,a1,u) or omega and its channels (a "
                    "frequency record, e.g. omega,amplitude_y2)", field="header", value=header)
    if len(set(header)) != len(header):
        raise _fail(name, f"a column appears twice in the header {','.join(header)}",
                    field="header", value=header)
    values: list[list[float]] = []
    for number, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise _fail(name, f"row {number} has {len(row)} values, the header has "
                        f"{len(header)}", field="row", value=number)
        numbers = []
        for column, cell in zip(header, row):
            try:
                value = float(cell)
            except ValueError:
                value = math.nan
            if not math.isfinite(value):
                raise _fail(name, f"row {number}: {column} = {cell.strip()!r} is not a finite "
                            "number", field=column, value=cell.strip())
            numbers.append(value)
        values.append(numbers)
    return header, values


def read_record(path: str | Path, *, impulse: float | None = None,
                force_csv: str | Path | None = None, force: float | None = None,
                on: str = "m1", trigger: float = 0.0, direction: str | None = None,
                noise: Mapping[str, float] | None = None) -> Record:
    """Read a record from a CSV file (header row, then one sample per row; ``#`` comments).

    Parameters
    ----------
    path : str or Path
        Columns ``t`` and any of ``a1, a2, y1, y2, u, F`` (a time record), or
        ``omega`` and any of ``amplitude_y1, amplitude_y2, transmissibility``
        (a frequency record).
    impulse : float, optional
        The ideal impulse of a time record, N s.
    force_csv : str or Path, optional
        A force history (columns ``t,F``) on the record's clock.
    force : float, optional
        The force amplitude ``A`` of a frequency record, N.
    on, trigger, direction, noise
        As :class:`TimeRecord` and :class:`FrequencyRecord`.

    Returns
    -------
    TimeRecord or FrequencyRecord

    Raises
    ------
    RecordError
        Any problem of the file or a load that does not match it (one line).
    """
    header, rows = _read_table(path)
    return _record(str(path), header, rows, impulse=impulse, force_csv=force_csv, force=force,
                   on=on, trigger=trigger, direction=direction, noise=noise)


def _record(name: str, header: list[str], rows: list[list[float]], *, impulse=None,
            force_csv=None, force=None, on="m1", trigger=0.0, direction=None,
            noise=None) -> Record:
    """The record of a table read by :func:`_read_table` (:func:`read_record`)."""
    data = np.array(rows, dtype=float).reshape(len(rows), len(header))
    columns = {column: data[:, i] for i, column in enumerate(header)}
    known = ("t", *TIME_CHANNELS, "F") if "t" in columns else ("omega", *FREQUENCY_CHANNELS)
    unknown = [c for c in header if c not in known]
    if unknown:
        raise _fail(name, f"unknown column(s) {', '.join(unknown)}; a {known[0]} record has "
                    f"the columns {', '.join(known)}", field=unknown[0], limit=known)
    if "omega" in columns:
        if impulse is not None or force_csv is not None:
            raise _fail(name, "a frequency record is forced by F = A cos(w t) (--force A), not "
                        "by an impulse or a force history", field="load")
        return FrequencyRecord(omega=columns.pop("omega"), channels=columns,
                               force_amplitude=force, direction=direction, noise=noise or {},
                               name=name)
    if force is not None:
        raise _fail(name, "--force A is the amplitude of a frequency record; a time record "
                    "takes --impulse, a column F or --force-csv", field="force", value=force)
    t = columns.pop("t")
    force_t = force_values = None
    if "F" in columns:
        if force_csv is not None:
            raise _fail(name, "the record has a force column F and a force file is given: "
                        "give one", field="load")
        force_t, force_values = t, columns.pop("F")
    elif force_csv is not None:
        history = ForceHistory.from_csv(force_csv, on=on)
        force_t, force_values = history.t, history.force
    if force_t is not None and impulse is not None:
        raise _fail(name, "an impulse and a measured force are two loads: give one",
                    field="load")
    return TimeRecord(t=t, channels=columns, impulse=impulse, force_t=force_t,
                      force=force_values, on=on, trigger=trigger, noise=noise or {}, name=name)


def _per_record(values, count: int, option: str) -> list:
    """One value per record of a kind: None, one value for all, or exactly ``count``."""
    if values is None:
        return [None] * count
    values = [values] if isinstance(values, (int, float, str, Path)) else list(values)
    if len(values) == 1:
        return values * count
    if len(values) != count:
        raise ParameterError(f"{option} gives {len(values)} values for {count} record(s) of its "
                             "kind: give one for all or one per record", field=option,
                             value=len(values), limit=count)
    return values


def read_records(paths: Sequence[str | Path], *,
                 impulse: float | Sequence[float] | None = None,
                 force_csv: str | Path | Sequence[str | Path] | None = None,
                 force: float | Sequence[float] | None = None, on: str = "m1",
                 trigger: float = 0.0, direction: str | None = None,
                 noise: Mapping[str, float] | None = None) -> list[Record]:
    """Read several records (:func:`read_record`), each file once, with their loads shared out.

    ``impulse`` and ``force_csv`` are one value for every time record or one per
    time record, in order; ``force`` likewise for the frequency records.  Each
    ``noise`` level goes to the records that hold its channel, and a channel no
    record holds is refused, naming the channels of every record.

    Returns
    -------
    list of TimeRecord or FrequencyRecord
        In the order of ``paths``.

    Raises
    ------
    RecordError, ParameterError
        A bad file, a load of the wrong kind or count, or a noise level of no channel.
    """
    names = [str(p) for p in paths]
    tables = [_read_table(p) for p in paths]
    kinds = ["time" if "t" in header else "frequency" for header, _ in tables]
    noise = dict(noise or {})
    held = [[c for c in header if c in TIME_CHANNELS + FREQUENCY_CHANNELS]
            for header, _ in tables]
    for channel, sigma in noise.items():
        if not any(channel in channels for channels in held):
            where = "; ".join(f"{n}: {', '.join(channels) or 'none'}"
                              for n, channels in zip(names, held))
            raise ParameterError(f"--noise {channel}={sigma:g}: no record has a channel "
                                 f"{channel} (the channels of the record"
                                 f"{'s' if len(names) > 1 else ''}: {where})", field="noise",
                                 value=channel)
    times = kinds.count("time")
    if force is not None and times == len(names):
        raise ParameterError("--force A is the amplitude of a frequency record; these are time "
                             "records (their load: --impulse, a column F or --force-csv)",
                             field="force", value=force)
    if (impulse is not None or force_csv) and not times:
        raise ParameterError("--impulse and --force-csv load time records; these are frequency "
                             "records (their load: --force A)", field="impulse", value=impulse)
    loads = {"time": iter(zip(_per_record(impulse, times, "--impulse"),
                              _per_record(force_csv or None, times, "--force-csv"))),
             "frequency": iter(_per_record(force, len(names) - times, "--force"))}
    records = []
    for name, (header, rows), kind in zip(names, tables, kinds):
        if kind == "time":
            one_impulse, one_file = next(loads["time"])
            options = {"impulse": one_impulse, "force_csv": one_file}
        else:
            options = {"force": next(loads["frequency"])}
        records.append(_record(name, header, rows, on=on, trigger=trigger, direction=direction,
                               noise={k: v for k, v in noise.items() if k in header}, **options))
    return records
