"""Writing the files a command asks for (``--csv``, ``--plot``, ``reproduce --out``).

Policy, the same for every command:

* Each output is checked *before* the computation (:func:`prepare_output`,
  :func:`prepare_folder`), so a bad path fails at once, not after minutes.
* A file is written to a temporary file in its own folder and renamed onto its
  name only when complete: a failure (disk full, interrupted) leaves no
  partial file and leaves an older file of that name intact.
* An existing file is never replaced unless the command was given
  ``--overwrite``.  Devices and pipes (``/dev/stdout``, ``/dev/null``) are
  written in place, as a shell redirection would.
* ``-`` (where allowed) is standard output, and so is ``/dev/stdout``.
* Missing folders on the way are created (at write time, not at the check).

Every failure is a :class:`~biqs.cli.messages.CliError` naming the file and
the reason: one line on stderr, exit status 2.
"""

from __future__ import annotations

import contextlib
import csv
import os
import stat
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import IO, Iterator

import numpy as np

from ..export import json_text
from .messages import CliError

__all__ = ["json_text", "Output", "prepare_output", "prepare_figure", "prepare_table_and_figure",
           "prepare_folder", "write_columns", "write_figure", "FIGURE_SUFFIXES"]

#: The name that means standard output.
STDOUT = "-"
#: Other names of standard output, written as ``-`` (through the same stream).
STDOUT_NAMES = ("/dev/stdout", "/dev/fd/1", "/proc/self/fd/1")
#: The file suffixes a figure may be written as (matplotlib's formats, named by the suffix).
FIGURE_SUFFIXES = (".png", ".pdf", ".svg", ".jpg", ".jpeg", ".eps", ".ps", ".tif", ".tiff",
                   ".webp")
#: Part of the name of a file being written (``.NAME.biqs-tmp-XXXX.SUFFIX``), ignored by git.
TEMPORARY = "biqs-tmp-"


@dataclass(frozen=True)
class Output:
    """A file a command will write, checked by :func:`prepare_output`.

    Attributes
    ----------
    path : the file, or None for standard output
    """

    path: Path | None

    @property
    def is_stdout(self) -> bool:
        """Whether this output is standard output (then it carries nothing else)."""
        return self.path is None

    def sibling(self, suffix: str) -> Path:
        """``FILE<suffix>`` beside this file, e.g. ``f.csv`` -> ``f_rk4.csv``."""
        if self.path is None:
            raise CliError("standard output has no file beside it")
        return self.path.with_name(self.path.stem + suffix)


def _is_special(path: Path) -> bool:
    """A device, pipe or socket, or a name under ``/dev`` (``/dev/stdout``): written in place.

    Such a name stands for a stream the shell set up, never for a file to
    replace; it is opened and written like a shell redirection does.
    """
    try:
        mode = path.stat().st_mode
    except OSError:
        return False
    return (not stat.S_ISREG(mode) and not stat.S_ISDIR(mode)) \
        or path.absolute().parts[1:2] == ("dev",)


def _final(path: Path) -> Path:
    """The file a write replaces: a symbolic link's target, not the link."""
    return path.resolve() if path.is_symlink() else path


def _check_folder(folder: Path, what: str) -> None:
    """Refuse unless files can be created in ``folder`` (or the folders to be made in it).

    Creating and removing a probe file is the test (permission bits do not
    stop root, while ``/proc`` or a read-only mount do).
    """
    existing = folder
    while not existing.exists() and existing != existing.parent:
        existing = existing.parent
    if not existing.is_dir():
        raise CliError(f"cannot write {what}: {existing} is not a folder")
    try:
        fd, probe = tempfile.mkstemp(dir=existing, prefix=f".{TEMPORARY}probe-")
    except OSError as exc:
        raise CliError(f"cannot write {what}: cannot create files in {existing} "
                       f"({exc.strerror or exc})") from None
    os.close(fd)
    os.unlink(probe)


def prepare_output(text: str | None, option: str, overwrite: bool, *,
                   stdout: bool = False) -> Output | None:
    """Check an output path before the work starts.

    Parameters
    ----------
    text : the path as given (None: no such output)
    option : the option's name, for messages
    overwrite : whether an existing file may be replaced
    stdout : whether ``-`` (standard output) is allowed

    Raises
    ------
    CliError
        ``-`` where not allowed, a folder, an existing file without
        ``overwrite``, or a folder where files cannot be created.
    """
    if text is None:
        return None
    if text == STDOUT or text in STDOUT_NAMES:
        if not stdout:
            raise CliError(f"{option} needs a file name; it cannot write to standard output")
        return Output(None)
    path = Path(text)
    if path.is_dir():
        raise CliError(f"cannot write {path}: it is a folder")
    if not _is_special(path):
        if path.exists() and not overwrite:
            raise CliError(f"{path} exists; pass --overwrite to replace it")
        _check_folder(_final(path).parent, str(path))
    return Output(path)


def prepare_figure(text: str | None, option: str, overwrite: bool) -> Output | None:
    """Check a figure's path before the work: :func:`prepare_output`, and a file whose
    suffix names a figure format (a device or a name without one is refused)."""
    if text is None:
        return None
    path = Path(text)
    if text == STDOUT or text in STDOUT_NAMES or _is_special(path):
        raise CliError(f"{option} {text} is not a file: a figure needs a file name such as "
                       "figure.png")
    if path.suffix.lower() not in FIGURE_SUFFIXES:
        what = f"its suffix {path.suffix!r} is not" if path.suffix else "it has no suffix, which is"
        raise CliError(f"{option} {text}: {what} the figure's format; give one of "
                       f"{', '.join(FIGURE_SUFFIXES[:4])}, ... (e.g. {path.stem or 'figure'}.png)")
    return prepare_output(text, option, overwrite)


def prepare_table_and_figure(csv_path: str | None, plot_path: str | None, overwrite: bool,
                             as_json: bool) -> tuple[Output | None, Output | None]:
    """Check ``--csv FILE|-`` and ``--plot FILE`` of a command that may also print ``--json``.

    Raises
    ------
    CliError
        As :func:`prepare_output`, or ``--csv -`` together with ``--json``
        (both would write to standard output).
    """
    table = prepare_output(csv_path, "--csv", overwrite, stdout=True)
    figure = prepare_figure(plot_path, "--plot", overwrite)
    if table is not None and table.is_stdout and as_json:
        raise CliError("--csv - and --json both write to standard output; give --csv a file name")
    return table, figure


def prepare_folder(folder: str | Path) -> Path:
    """Check an output folder (existing or to be made) before the work starts."""
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise CliError(f"cannot write to {folder}: it is not a folder")
    _check_folder(folder, f"to {folder}")
    return folder


def _file_mode() -> int:
    """The permission bits a new file gets (``0o666`` less the umask)."""
    umask = os.umask(0)
    os.umask(umask)
    return 0o666 & ~umask


@contextlib.contextmanager
def _replacing(path: Path) -> Iterator[Path]:
    """A path to write instead of ``path``; renamed onto it when the block succeeds.

    A device or pipe is yielded itself (written in place).  On any failure
    the temporary file is removed and the error becomes a :class:`CliError`.
    """
    if _is_special(path):
        try:
            yield path
        except OSError as exc:
            raise CliError(f"cannot write {path}: {exc.strerror or exc}") from None
        return
    tmp: str | None = None
    final = _final(path)
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=final.parent, prefix=f".{final.name}.{TEMPORARY}",
                                   suffix=final.suffix or ".tmp")
        os.close(fd)
        os.chmod(tmp, _file_mode())
        yield Path(tmp)
        os.replace(tmp, final)
        tmp = None
    except OSError as exc:
        raise CliError(f"cannot write {path}: {exc.strerror or exc}") from None
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)


def _write_csv(fh: IO[str], columns: dict[str, np.ndarray]) -> None:
    """One row per entry; integer and boolean columns as integers, the others as floats."""
    writer = csv.writer(fh)
    writer.writerow(list(columns))
    values = [np.asarray(v) for v in columns.values()]
    lists = [v.astype(np.int64).tolist() if v.dtype.kind in "biu" else
             v.astype(float).tolist() for v in values]
    writer.writerows(zip(*lists))


def write_columns(output: Output, columns: dict[str, np.ndarray]) -> None:
    """A CSV with one named column per array (each of shape (P,)); ``-`` is standard output."""
    if output.path is None:
        _write_csv(sys.stdout, columns)
        return
    # in place (a device, /dev/stdout): append, so as not to truncate what the shell opened
    mode = "a" if _is_special(output.path) else "w"
    with _replacing(output.path) as target, target.open(mode, newline="") as fh:
        _write_csv(fh, columns)


def write_figure(fig, output: Output) -> None:
    """A figure through :func:`biqs.plotting.save` (format from the file's suffix, e.g. PNG)."""
    from .. import plotting

    if output.path is None:
        raise CliError("a figure cannot be written to standard output")
    with _replacing(output.path) as target:
        plotting.save(fig, target)
