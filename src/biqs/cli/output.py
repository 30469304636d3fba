"""Writing the files a command asks for (``--csv``, ``--plot``)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

__all__ = ["write_columns", "write_figure"]


def write_columns(csv_path: str, columns: dict[str, np.ndarray]) -> None:
    """A CSV with one named column per array."""
    path = Path(csv_path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with path.open("w", newline="") as fh:
        writer = csv.writer(fh)
        writer.writerow(list(columns))
        writer.writerows(np.column_stack([np.asarray(v, dtype=float) for v in columns.values()]).tolist())


def write_figure(fig, plot_path: str) -> None:
    """A figure as PNG (through :func:`biqs.plotting.save`)."""
    from .. import plotting

    plotting.save(fig, plot_path)
