"""Plots of biqs result objects (impulse and frequency responses), as the CLI draws them.

Every function takes the axes to draw on (``axes=None`` makes a new figure,
see :func:`~biqs.plotting.draw.new_figure`) and returns them; nothing is
shown.  Call inside :func:`~biqs.plotting.style` for the package look and write
with :func:`~biqs.plotting.save`.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np

from ..analysis.impulse import IMPULSE_PANELS, ImpulseResponse
from .draw import new_figure, response_curve

__all__ = ["impulse_panels", "frequency_response_panels", "steady_state_markers",
           "design_density"]

#: Above this many points, :func:`design_density` bins them (hexagons) instead of marking each.
DENSITY_POINTS = 20_000


def impulse_panels(results: ImpulseResponse | Sequence[ImpulseResponse],
                   labels: Sequence[str] | None = None, axes: np.ndarray | None = None,
                   title: str | None = None) -> np.ndarray:
    """The six panels of Fig. 20: displacements (drift removed), velocities, accelerations.

    Parameters
    ----------
    results : ImpulseResponse or sequence of them (one curve each, e.g. Figs. 22-29)
    labels : legend entries, one per result
    axes : array of 6 Axes, optional
    title : figure title (only when new axes are made)

    Returns
    -------
    ndarray of 6 Axes, shape (3, 2)
    """
    if isinstance(results, ImpulseResponse):
        results = [results]
    if axes is None:
        fig, axes = new_figure(3, 2, (7.0, 7.0), sharex=True)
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


def frequency_response_panels(responses, labels: Sequence[str] | None = None,
                              axes: np.ndarray | None = None, title: str | None = None
                              ) -> np.ndarray:
    """Amplitudes of ``y1``, ``y2`` and ``T_d`` against ω (unstable stretches dashed).

    ``responses`` is one :class:`~biqs.analysis.frequency_response.FrequencyResponse`
    or a sequence of them; returns the three Axes, shape (3,).
    """
    if not isinstance(responses, (list, tuple)):
        responses = [responses]
    if axes is None:
        fig, grid = new_figure(1, 3, (10.0, 3.2))
        axes = grid[0]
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
    """Mark RK4 steady-state amplitudes on the ``A_y1`` and ``A_y2`` panels (the Fig. 8 check).

    ``axes`` are the panels of :func:`frequency_response_panels`; ``steady`` is a
    :class:`~biqs.analysis.steady_state.SteadyState` at ``P`` frequencies.
    """
    for ax, values in zip(axes, (steady.amplitude_y1, steady.amplitude_y2)):
        ax.plot(steady.omega, values, "o", color="k", markersize=3, label="RK4 steady state")
    axes[0].legend()


def design_density(x: np.ndarray, y: np.ndarray, color: np.ndarray | None = None,
                   labels: tuple[str, str, str | None] = ("x", "y", None), axes=None,
                   title: str | None = None):
    """One point per design, readable for a million: ``y`` against ``x``, shapes (B,).

    Up to :data:`DENSITY_POINTS` designs are small markers (coloured by
    ``color`` when given); beyond, hexagonal bins coloured by the number of
    designs (log scale) or by the mean of ``color`` in the bin.  Returns the Axes.
    """
    if axes is None:
        fig, grid = new_figure(1, 1, (6.0, 4.5))
        axes = grid[0, 0]
        if title:
            fig.suptitle(title)
    xlabel, ylabel, clabel = labels
    if x.size > DENSITY_POINTS:
        art = axes.hexbin(x, y, C=color, gridsize=120, mincnt=1, cmap="viridis",
                          bins="log" if color is None else None,
                          reduce_C_function=np.mean)
        clabel = f"mean {clabel}" if color is not None else "designs per bin"
    else:
        art = axes.scatter(x, y, c=color, s=12 if x.size < 2000 else 3, linewidths=0,
                           cmap="viridis",
                           rasterized=True)
    if color is not None or x.size > DENSITY_POINTS:
        axes.figure.colorbar(art, ax=axes, label=clabel)
    axes.set_xlabel(xlabel)
    axes.set_ylabel(ylabel)
    return axes
