"""Plots of biqs result objects — the only module that imports matplotlib.

Every function takes the axes to draw on (``ax=None`` / ``axes=None`` makes new
ones), returns them, and never calls ``plt.show()``.  One package style sheet,
``biqs.mplstyle``, is applied by :func:`style`.
"""

from __future__ import annotations

import contextlib
from importlib import resources
from pathlib import Path
from typing import Iterator, Sequence

import matplotlib

matplotlib.use("Agg", force=False)
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .analysis.impulse import ImpulseResponse  # noqa: E402

__all__ = ["style", "impulse_panels", "save", "render", "draw_panel"]


@contextlib.contextmanager
def style() -> Iterator[None]:
    """Context manager that applies the package style sheet."""
    path = resources.files("biqs").joinpath("biqs.mplstyle")
    with resources.as_file(path) as p, plt.style.context(str(p)):
        yield


def save(fig: plt.Figure, path: str | Path) -> Path:
    """Write ``fig`` (PNG at print resolution), create folders, close it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    plt.close(fig)
    return path


IMPULSE_PANELS = (
    ("y1_vibration", r"$y_1 - v_d t$ (m)", "(a)"),
    ("y2_vibration", r"$y_2 - v_d t$ (m)", "(b)"),
    ("v1", r"$\dot y_1$ (m/s)", "(c)"),
    ("v2", r"$\dot y_2$ (m/s)", "(d)"),
    ("a1", r"$\ddot y_1$ (m/s$^2$)", "(e)"),
    ("a2", r"$\ddot y_2$ (m/s$^2$)", "(f)"),
)


def impulse_panels(results: ImpulseResponse | Sequence[ImpulseResponse],
                   labels: Sequence[str] | None = None, axes: np.ndarray | None = None,
                   title: str | None = None) -> np.ndarray:
    """The six panels of Fig. 20: displacements (drift removed), velocities, accelerations.

    Parameters
    ----------
    results : ImpulseResponse or sequence of them (one curve each, e.g. Figs. 22-29)
    labels : legend entries, one per result
    axes : array of 6 Axes, optional

    Returns
    -------
    ndarray of 6 Axes (3 rows, 2 columns)
    """
    if isinstance(results, ImpulseResponse):
        results = [results]
    if axes is None:
        fig, axes = plt.subplots(3, 2, figsize=(7.0, 7.0), sharex=True, constrained_layout=True)
        if title:
            fig.suptitle(title)
    flat = np.asarray(axes).reshape(-1)
    for i, r in enumerate(results):
        label = labels[i] if labels is not None else None
        for ax, (attr, ylabel, tag) in zip(flat, IMPULSE_PANELS):
            ax.plot(r.t, getattr(r, attr), label=label)
            ax.set_ylabel(ylabel)
            ax.set_title(tag, loc="left")
    for ax in flat[-2:]:
        ax.set_xlabel("t (s)")
    if labels is not None:
        flat[0].legend()
    return np.asarray(axes)


def render(spec) -> plt.Figure:
    """Draw a :class:`biqs.paper.spec.FigureSpec` (in the package style); return the Figure."""
    rows, cols = spec.shape
    with style():
        fig, axes = plt.subplots(rows, cols, figsize=spec.size, constrained_layout=True,
                                 squeeze=False)
        for ax, panel in zip(axes.ravel(), spec.panels):
            draw_panel(panel, ax)
        for ax in axes.ravel()[len(spec.panels):]:
            ax.set_visible(False)
        fig.suptitle(f"Fig. {spec.number}. {spec.caption}", fontsize=9)
    return fig


def draw_panel(panel, ax: plt.Axes | None = None) -> plt.Axes:
    """Draw one :class:`biqs.paper.spec.Panel` on ``ax``."""
    if ax is None:
        _, ax = plt.subplots()
    if panel.contour is not None:
        X, Y, Z = panel.contour
        filled = ax.contourf(X, Y, Z, levels=20, cmap="viridis")
        ax.figure.colorbar(filled, ax=ax, label=panel.contour_label)
    for curve in panel.curves:
        ax.plot(curve.x, curve.y, linestyle=curve.style or "none", marker=curve.marker or None,
                markersize=3, color=curve.color, label=curve.label or None)
    ax.set_xscale(panel.xscale)
    ax.set_yscale(panel.yscale)
    ax.set_xlabel(panel.xlabel)
    ax.set_ylabel(panel.ylabel)
    if panel.xlim:
        ax.set_xlim(*panel.xlim)
    if panel.ylim:
        ax.set_ylim(*panel.ylim)
    ax.set_title(f"{panel.tag} {panel.title}".strip(), loc="left")
    if panel.legend and any(c.label for c in panel.curves):
        ax.legend()
    return ax
