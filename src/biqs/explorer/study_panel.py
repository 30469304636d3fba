"""A study on the page: a scatter of two of its columns, coloured by a third.

Clicking a point (Bokeh's tap tool) loads that design into the controls, as a
design of the study's concept with the study's load
(:meth:`~biqs.explorer.study_data.StudyData.design`); a design the explorer
refuses is one line under the scatter.  A box selection keeps the designs
inside it, listed below the scatter with their count.  The columns are the
study's coordinates (its concept's design parameters) and metrics
(:class:`~biqs.explorer.study_data.StudyData`).
"""

from __future__ import annotations

import html
from typing import Callable

import numpy as np
import panel as pn
from bokeh.models import BoxSelectTool, ColorBar, ColumnDataSource, LinearColorMapper, TapTool
from bokeh.plotting import figure

from ..errors import ParameterError
from .compute import ViewError
from .design import ExplorerDesign
from .study_data import StudyData

__all__ = ["StudyPanel", "LISTED", "DEFAULT_AXES", "default_axes", "default_colour"]

#: Designs listed below the scatter at most.
LISTED = 12


#: The scatter a designer looks at first: the stroke used against the platform's acceleration
#: (the two sides of the isolation trade-off), else the first two metrics of the study.
DEFAULT_AXES = ("max_abs_u", "max_abs_a2")


def default_axes(metrics: list[str]) -> tuple[str, str]:
    """The x and y columns the scatter starts with (:data:`DEFAULT_AXES` where the study has them)."""
    if all(name in metrics for name in DEFAULT_AXES):
        return DEFAULT_AXES
    return metrics[0], metrics[min(1, len(metrics) - 1)]


def default_colour(study: StudyData) -> str:
    """The column the points are coloured by first: the first of the concept's design
    parameters that the study varies (else its first parameter)."""
    for name in study.names:
        column = study.parameters[name]
        if column.size and np.any(column != column[0]):
            return name
    return (study.names or tuple(study.parameters))[0]


class StudyPanel:
    """The study's scatter, its choices of columns, and the designs selected.

    Parameters
    ----------
    study : StudyData
        The designs.
    load : callable
        Called with the :class:`~biqs.explorer.design.ExplorerDesign` of a clicked design.
    current : callable, optional
        The explorer's design (what a clicked design keeps of it: the settings the
        study does not set); default :class:`~biqs.explorer.design.ExplorerDesign`'s.
    """

    def __init__(self, study: StudyData, load: Callable[[ExplorerDesign], None],
                 current: Callable[[], ExplorerDesign] = ExplorerDesign) -> None:
        self.study, self._load, self._current = study, load, current
        names = list(study.columns)
        x, y = default_axes(list(study.metrics) or names)
        self.x = pn.widgets.Select(label="x", options=names, value=x, width=200)
        self.y = pn.widgets.Select(label="y", options=names, value=y, width=200)
        self.colour = pn.widgets.Select(label="colour", options=list(study.parameters),
                                        value=default_colour(study), width=200)
        self.source = ColumnDataSource({"x": [], "y": [], "c": [], "design": []})
        self.mapper = LinearColorMapper(palette="Viridis256")
        self.figure = figure(title=f"Study {html.escape(study.path)}: {study.size} "
                                   f"{html.escape(study.concept.label)} designs",
                             height=360, sizing_mode="stretch_width", name="study-scatter",
                             tools="pan,wheel_zoom,reset,save")
        self.figure.toolbar.logo = None
        self.figure.add_tools(TapTool(), BoxSelectTool())
        self.figure.scatter("x", "y", source=self.source, size=9,
                            color={"field": "c", "transform": self.mapper},
                            nonselection_alpha=0.25)
        self.figure.add_layout(ColorBar(color_mapper=self.mapper), "right")
        self.listing = pn.pane.HTML("", css_classes=["study-selection"])
        self.loaded = pn.pane.HTML("", css_classes=["study-loaded"])
        for widget in (self.x, self.y, self.colour):
            widget.param.watch(lambda e: self.redraw(), "value")
        self.source.selected.on_change("indices", self._selected)
        self.redraw()

    def _label(self, name: str) -> str:
        unit = self.study.units.get(name, "")
        return f"{name} ({unit})" if unit and unit != "1" else name

    def redraw(self) -> None:
        """Draw the chosen columns (designs that failed have NaN metrics and are not drawn)."""
        cols = self.study.columns
        x, y, c = cols[self.x.value], cols[self.y.value], cols[self.colour.value]
        self.source.data = {"x": x, "y": y, "c": c, "design": np.arange(self.study.size)}
        finite = np.isfinite(c)
        if finite.any():
            self.mapper.low, self.mapper.high = float(c[finite].min()), float(c[finite].max())
        self.figure.xaxis.axis_label = self._label(self.x.value)
        self.figure.yaxis.axis_label = self._label(self.y.value)
        self.figure.title.text = (f"Study: {self.study.size} {self.study.concept.label} "
                                  f"designs, colour "
                                  f"{self._label(self.colour.value)}")

    def _selected(self, attr: str, old: list, new: list) -> None:
        if len(new) == 1:
            self.loaded.object = self._load_design(int(new[0]))
        self.listing.object = self._listing(np.asarray(new, dtype=int))

    def _load_design(self, index: int) -> str:
        """Load design ``index`` into the explorer; the line that says so (or why not)."""
        try:
            design = self.study.design(index, self._current())
        except (ParameterError, ViewError) as exc:
            return (f"<span class='text'>⚠ Design {index} of the study cannot be shown: "
                    f"{html.escape(str(exc))}</span>")
        self._load(design)
        notes = "".join(f"; {html.escape(note)}" for note in self.study.notes())
        return (f"<span class='text'>Loaded design {index} of the study, a "
                f"{html.escape(self.study.concept.label)} design "
                f"({html.escape(self.study.status_name(index))}){notes}.</span>")

    def _listing(self, chosen: np.ndarray) -> str:
        if chosen.size == 0:
            return ""
        names = [self.x.value, self.y.value, *self.study.names]
        names = list(dict.fromkeys(names))
        cols = self.study.columns
        head = "".join(f"<th>{html.escape(n)}</th>" for n in ["design", *names])
        rows = "".join("<tr>" + f"<td>{i}</td>" + "".join(
            f"<td>{float(cols[n][i]):.4g}</td>" for n in names) + "</tr>"
            for i in chosen[:LISTED])
        more = f" (the first {LISTED} listed)" if chosen.size > LISTED else ""
        return (f"<b>{chosen.size} of {self.study.size} designs selected</b>{more}"
                f"<table><tr>{head}</tr>{rows}</table>")

    def panel(self) -> pn.viewable.Viewable:
        """The study's part of the page."""
        return pn.Column("## Study", pn.Row(self.x, self.y, self.colour),
                         pn.pane.Bokeh(self.figure, sizing_mode="stretch_width"),
                         self.loaded, self.listing, sizing_mode="stretch_width")
