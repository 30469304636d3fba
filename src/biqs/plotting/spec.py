"""Figure specifications: what a figure shows, as data, apart from how it is drawn.

A figure function (e.g. those of :mod:`biqs.paper`) computes a
:class:`FigureSpec` (panels of curves or a contour, axis labels and scales,
legends); :func:`biqs.plotting.render` draws it and :meth:`FigureSpec.write_csv`
writes the plotted data.  This module imports no matplotlib: computing a figure
and drawing it stay apart, and the data flow one way (``paper`` imports this
module, never the reverse).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

__all__ = ["Curve", "Panel", "FigureSpec"]


@dataclass(frozen=True)
class Curve:
    """One plotted line: ``x``, ``y``, a legend label and a line style.

    ``stable`` (optional, per point) draws unstable stretches dashed.
    """

    x: np.ndarray
    y: np.ndarray
    label: str = ""
    style: str = "-"
    marker: str = ""
    color: str | None = None
    stable: np.ndarray | None = None


@dataclass(frozen=True)
class Panel:
    """One set of axes.  ``contour`` = ``(X, Y, Z)`` draws a filled contour instead.

    ``legend_loc`` is a matplotlib legend location (``"best"``, ``"upper right"``, ...).
    """

    tag: str
    xlabel: str
    ylabel: str
    curves: tuple[Curve, ...] = ()
    xscale: str = "linear"
    yscale: str = "linear"
    title: str = ""
    contour: tuple[np.ndarray, np.ndarray, np.ndarray] | None = None
    contour_label: str = ""
    xlim: tuple[float, float] | None = None
    ylim: tuple[float, float] | None = None
    legend: bool = True
    legend_loc: str = "best"
    texts: tuple[tuple[float, float, str], ...] = ()
    axis_off: bool = False
    aspect_equal: bool = False


@dataclass(frozen=True)
class FigureSpec:
    """A whole figure: number, caption, panel grid and notes (diagnostics)."""

    number: int
    caption: str
    panels: tuple[Panel, ...]
    shape: tuple[int, int]
    size: tuple[float, float] = (7.0, 5.0)
    notes: dict = field(default_factory=dict)

    def write_csv(self, folder: str | Path) -> list[Path]:
        """Write each panel's data to ``folder/figNN<tag>.csv``; return the paths.

        Curves that share their ``x`` are written side by side (one column per
        curve); otherwise in long form (``curve, x, y``).  A contour panel is
        written as ``x, y, z`` rows.
        """
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        paths = []
        single = len(self.panels) == 1
        for panel in self.panels:
            tag = "" if single else panel.tag.strip("()")
            path = folder / f"fig{self.number:02d}{tag}.csv"
            with path.open("w", newline="") as fh:
                writer = csv.writer(fh)
                if panel.contour is not None:
                    X, Y, Z = panel.contour
                    writer.writerow([_clean(panel.xlabel), _clean(panel.ylabel),
                                     _clean(panel.contour_label) or "z"])
                    writer.writerows(np.column_stack([X.ravel(), Y.ravel(), Z.ravel()]).tolist())
                elif _shared_x(panel.curves):
                    x = panel.curves[0].x
                    writer.writerow([_clean(panel.xlabel)] +
                                    [_clean(c.label) or f"y{i}" for i, c in enumerate(panel.curves)])
                    writer.writerows(np.column_stack([x] + [c.y for c in panel.curves]).tolist())
                else:
                    writer.writerow(["curve", _clean(panel.xlabel), _clean(panel.ylabel)])
                    for i, c in enumerate(panel.curves):
                        name = _clean(c.label) or f"curve{i}"
                        writer.writerows([name, xi, yi] for xi, yi in zip(c.x.tolist(), c.y.tolist()))
            paths.append(path)
        return paths


def _shared_x(curves: tuple[Curve, ...]) -> bool:
    if not curves:
        return False
    x0 = curves[0].x
    return all(c.x.shape == x0.shape and np.array_equal(c.x, x0) for c in curves)


def _clean(text: str) -> str:
    """A LaTeX label as a plain CSV header."""
    for a, b in (("$", ""), ("\\", ""), ("{", ""), ("}", ""), ("mathrm", ""), ("dot ", "d"),
                 ("ddot ", "dd")):
        text = text.replace(a, b)
    return text.strip()
