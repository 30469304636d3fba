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

from .analysis.impulse import IMPULSE_PANELS, ImpulseResponse  # noqa: E402

__all__ = ["style", "impulse_panels", "save", "render", "draw_panel", "response_curve",
           "frequency_response_panels"]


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
        if curve.stable is not None and not np.all(curve.stable):
            response_curve(ax, curve.x, curve.y, curve.stable, curve.label or None, curve.color)
            continue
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
    for x, y, text in panel.texts:
        ax.text(x, y, text, ha="center", va="center")
    if panel.aspect_equal:
        ax.set_aspect("equal")
    if panel.axis_off:
        ax.set_axis_off()
    if panel.legend and any(c.label for c in panel.curves):
        ax.legend()
    return ax


def _stability_segments(x: np.ndarray, y: np.ndarray, stable: np.ndarray | None):
    """Runs of consecutive points with the same stability: ``(x, y, is_stable)``."""
    if stable is None:
        yield x, y, True
        return
    start = 0
    for i in range(1, len(x) + 1):
        if i == len(x) or stable[i] != stable[start]:
            end = min(i + 1, len(x))          # overlap one point so the line is continuous
            yield x[start:end], y[start:end], bool(stable[start])
            start = i


def response_curve(ax: plt.Axes, omega: np.ndarray, values: np.ndarray,
                   stable: np.ndarray | None = None, label: str | None = None,
                   color: str | None = None, zorder: float = 2.0) -> plt.Axes:
    """One curve against frequency: stable parts solid, unstable parts dashed."""
    first = True
    for xs, ys, ok in _stability_segments(omega, values, stable):
        line, = ax.plot(xs, ys, "-" if ok else "--", color=color, zorder=zorder,
                        label=label if first else None)
        color, first = line.get_color(), False
    return ax


def frequency_response_panels(responses, labels: Sequence[str] | None = None,
                              axes: np.ndarray | None = None, title: str | None = None
                              ) -> np.ndarray:
    """Amplitudes of ``y1``, ``y2`` and ``T_d`` against omega (unstable dashed).

    ``responses`` is one :class:`~biqs.analysis.frequency_response.FrequencyResponse`
    or a sequence of them; returns the three Axes.
    """
    if not isinstance(responses, (list, tuple)):
        responses = [responses]
    if axes is None:
        fig, axes = plt.subplots(1, 3, figsize=(10.0, 3.2), constrained_layout=True)
        if title:
            fig.suptitle(title)
    for i, f in enumerate(responses):
        label = labels[i] if labels else None
        for ax, values in zip(axes, (f.amplitude_y1, f.amplitude_y2, f.transmissibility)):
            response_curve(ax, f.omega, values, f.stable, label, zorder=3.0 - 0.1 * i)
    for ax, ylabel, tag in zip(axes, (r"$A_{y_1}$ (m)", r"$A_{y_2}$ (m)", r"$T_d = A_{y_2}/A_{y_1}$"),
                               ("(a)", "(b)", "(c)")):
        ax.set_xlabel(r"$\omega$ (rad/s)")
        ax.set_ylabel(ylabel)
        ax.set_yscale("log")
        ax.set_title(tag, loc="left")
    if labels:
        axes[0].legend()
    return np.asarray(axes)


def steady_state_markers(axes: Sequence, steady) -> None:
    """Mark RK4 steady-state amplitudes on the ``A_y1`` and ``A_y2`` panels (Fig. 8 check).

    ``steady`` is a :class:`~biqs.analysis.steady_state.SteadyState` at ``P`` frequencies.
    """
    for ax, values in zip(axes, (steady.amplitude_y1, steady.amplitude_y2)):
        ax.plot(steady.omega, values, "o", color="k", markersize=3, label="RK4 steady state")
    axes[0].legend()
