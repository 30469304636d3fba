"""The explorer's page: Panel controls bound to the compute layer, and the views.

:func:`build_app` makes one page (one per browser session): the isolator concept
(:data:`~biqs.explorer.design.ISOLATORS`) with its options (the BIQS form, the
custom force law), a control for every design parameter of the concept
(:func:`~biqs.explorer.design.parameter_controls`, generated again when the
concept or the force law changes), the load and the HB order, each with a
message beside it; the views of :class:`~biqs.explorer.figures.Figures`; the
natural frequency, the metrics table and the valid range of ``u``; a player over
the time response that animates the linkage (the BIQS) or the concept's
schematic; the downloads and the design file's import; and, with a study (of
any concept), its scatter (:mod:`~biqs.explorer.study_panel`), whose clicked
design is loaded as a design of the study's concept.  Every change goes through
:func:`~biqs.explorer.compute.design_from_controls` and
:func:`~biqs.explorer.compute.compute_views`: invalid input shows its message
beside its control and the last valid views stay.  Nothing from the page is
executed: values reach Python as numbers, choices or TOML bytes only.
"""

from __future__ import annotations

import io
import traceback

import panel as pn

from ..design.metrics.catalogue import IMPULSE_METRICS
from ..models import FORMS
from .compute import (SETTINGS, ViewCache, ViewError, Views, compute_views,
                      design_from_controls, switch_concept)
from .design import ISOLATORS, LOADS, STRATEGIES, ExplorerDesign, ParameterControl
from .design_file import read_design_toml
from .export import frf_csv, srs_csv, time_csv, toml_bytes
from .figures import Figures
from .study_data import StudyData

__all__ = ["Explorer", "build_app", "FRAMES"]

#: Frames of the linkage animation along the time response.
FRAMES = 200
_HARMONICS = ["auto"] + [str(h) for h in range(1, 16)]
_METRIC_ROWS = ("max_abs_y1", "max_abs_y2", "max_abs_v1", "max_abs_v2", "max_abs_a1",
                "max_abs_a2", "max_abs_a1_mg", "max_abs_a2_mg", "drift_velocity", "decay_time")


class Explorer:
    """One page of the explorer: its controls, views and state.

    Parameters
    ----------
    study : StudyData, optional
        A study to show as a scatter.
    design : ExplorerDesign, optional
        The first design (default: the paper's reference, harmonics "auto").
    cache : ViewCache, optional
        Results shared with other pages (the server's).
    """

    def __init__(self, study: StudyData | None = None, design: ExplorerDesign | None = None,
                 cache: ViewCache | None = None) -> None:
        design = design or ExplorerDesign()
        self.base = design
        self.cache = cache if cache is not None else ViewCache()
        self.figures = Figures()
        self.views: Views | None = None
        self._quiet = False
        self.inputs: dict[str, pn.widgets.Widget] = {}
        self.messages: dict[str, pn.pane.HTML] = {}
        self.parameter_keys: list[str] = []
        self.parameter_rows = pn.Column(css_classes=["design-parameters"])
        self._add("isolator", pn.widgets.Select(
            label="Isolator concept", options=list(ISOLATORS), value=design.isolator,
            width=190, css_classes=["input-isolator"]))
        self._add("form", pn.widgets.Select(label="BIQS form", options=list(FORMS),
                                            value=design.form, width=190,
                                            css_classes=["input-form"]))
        self._add("force", pn.widgets.TextInput(
            label="Force law Q(u, du) (N)", value=design.force, width=190,
            css_classes=["input-force"]))
        self._add("load", pn.widgets.Select(label="Load on m1", options=list(LOADS),
                                            value=design.load, width=190))
        self._add("impulse", pn.widgets.FloatInput(label="Impulse I (N s; > 0)",
                                                   value=design.impulse, step=0.1, width=190,
                                                   css_classes=["input-impulse"]))
        self._add("duration", pn.widgets.FloatInput(label="Pulse duration (s; > 0)",
                                                    value=design.duration, step=0.01,
                                                    width=190))
        self._add("force_amplitude", pn.widgets.FloatInput(
            label="Periodic force amplitude A (N; > 0)", value=design.force_amplitude, step=0.5,
            width=190))
        self._add("harmonics", pn.widgets.Select(label="HB order", options=_HARMONICS,
                                                 value=str(design.harmonics), width=190,
                                                 css_classes=["input-harmonics"]))
        self._add("strategy", pn.widgets.Select(
            label="HB strategy (continuation: unstable parts, folds)", options=list(STRATEGIES),
            value=design.strategy, width=190, css_classes=["input-strategy"]))
        self._parameters(design)
        self.status = pn.pane.HTML("", css_classes=["status"], sizing_mode="stretch_width")
        self.natural = pn.pane.HTML("", css_classes=["natural-frequency"])
        self.metrics = pn.pane.HTML("", css_classes=["metrics"])
        self.player = pn.widgets.Player(label="Time", start=0, end=FRAMES - 1, value=0,
                                        interval=60, loop_policy="once", width=420,
                                        height=110)          # room for its loop choices
        self.player.param.watch(lambda e: self._frame(e.new), "value")
        self.importer = pn.widgets.FileInput(accept=".toml", css_classes=["import-toml"])
        self.importer.param.watch(self._import, "value")
        self.downloads = [
            pn.widgets.FileDownload(callback=lambda: self._bytes(toml_bytes),
                                    filename="design.toml", label="Design (TOML)",
                                    css_classes=["download-toml"]),
            pn.widgets.FileDownload(callback=lambda: self._bytes(frf_csv), filename="frf.csv",
                                    label="Frequency response (CSV)"),
            pn.widgets.FileDownload(callback=lambda: self._bytes(time_csv),
                                    filename="response.csv", label="Time response (CSV)"),
            pn.widgets.FileDownload(callback=lambda: self._bytes(srs_csv), filename="srs.csv",
                                    label="SRS (CSV)"),
        ]
        self.study_panel = None
        if study is not None:
            from .study_panel import StudyPanel

            self.study_panel = StudyPanel(study, self.load_design, self._last)
        self.update()

    def _add(self, key: str, widget: pn.widgets.Widget) -> None:
        """A control and the message pane beside it."""
        self.inputs[key] = widget
        self.messages[key] = pn.pane.HTML("", css_classes=["message", f"message-{key}"],
                                          styles={"color": "#b00020"}, width=260)
        widget.param.watch(self._changed, "value")

    def _parameters(self, design: ExplorerDesign) -> None:
        """The controls of the design's parameters (made again for another concept or force
        law), and the concept's options shown for the concept that has them."""
        for key in self.parameter_keys:
            del self.inputs[key], self.messages[key]
        rows = []
        self.parameter_keys = []
        for c in design.controls:
            self._add(c.key, _parameter_widget(c, c.value(design.values)))
            self.parameter_keys.append(c.key)
            rows.append(pn.Row(self.inputs[c.key], self.messages[c.key]))
        self.parameter_rows.objects = rows
        self.inputs["form"].visible = self.messages["form"].visible = design.isolator == "biqs"
        self.inputs["force"].visible = self.messages["force"].visible = \
            design.isolator == "custom"

    # -- state -------------------------------------------------------------------------------
    def control_values(self) -> dict:
        """The controls' values as :func:`design_from_controls` takes them."""
        values = {key: w.value for key, w in self.inputs.items()}
        h = values["harmonics"]
        values["harmonics"] = h if h == "auto" else int(h)
        return values

    def update(self) -> bool:
        """Recompute and redraw every view; False (views kept) when the input is invalid."""
        for pane in self.messages.values():
            pane.object = ""
        try:
            design = design_from_controls(self.control_values(), self._last())
            if [c.key for c in design.controls] != self.parameter_keys:
                self._quietly(lambda: self._parameters(design))   # a new force's parameters
            views = compute_views(design, self.cache)
        except ViewError as exc:
            self._complain(exc.control, exc.message)
            return False
        except Exception as exc:        # the server keeps serving whatever goes wrong
            traceback.print_exc()
            self._complain("m1", f"unexpected error: {type(exc).__name__}: {exc}")
            return False
        self.base = design
        with pn.io.hold():          # every view changes in one message to the browser
            self._draw(views)
        return True

    def _draw(self, views: Views) -> None:
        self.views = views
        self.figures.show(views)
        self.player.value = 0
        self.natural.object = (f"<b>Natural frequency</b> Ω = <span class='omega'>"
                               f"{views.natural_frequency:.2f}</span> rad/s (Eq. 22); valid "
                               f"range {views.u_range[0]:.4g} &lt; u &lt; {views.u_range[1]:.4g}"
                               f" m; HB order {views.frf.harmonics}")
        self.metrics.object = self._metrics_table(views)
        self.status.object = ("Computed in " + ", ".join(f"{k} {v * 1e3:.0f} ms"
                                                         for k, v in views.seconds.items())
                              + " (0 ms: reused)")

    def _last(self) -> ExplorerDesign:
        """The last design drawn or loaded (what the fields without a control come from)."""
        return self.base

    def _quietly(self, change) -> None:
        self._quiet = True
        try:
            change()
        finally:
            self._quiet = False

    def load_design(self, design: ExplorerDesign) -> None:
        """Put ``design`` into the controls (its concept's, its load's and its solver's) and
        recompute once."""
        def put() -> None:
            for key in SETTINGS:
                value = getattr(design, key)
                if key == "harmonics":
                    value = str(value)
                    if value not in self.inputs[key].options:        # a study's high order
                        self.inputs[key].options = [*self.inputs[key].options, value]
                self.inputs[key].value = value
            self._parameters(design)

        self._quietly(put)
        self.base = design
        self.update()

    # -- callbacks ---------------------------------------------------------------------------
    def _changed(self, event) -> None:
        if self._quiet:
            return
        if event.obj is self.inputs["isolator"]:
            try:
                design = switch_concept(self._last(), event.new)
            except ViewError as exc:
                self._complain(exc.control, exc.message)
                return
            self._quietly(lambda: self._parameters(design))
        self.update()

    def _complain(self, control: str, message: str) -> None:
        pane = self.messages.get(control, self.messages["m1"])
        pane.object = f"<span class='text'>⚠ {pane_text(message)}</span>"
        self.status.object = "Invalid input: the views show the last valid design."

    def _frame(self, frame: int) -> None:
        if self.views is not None:
            steps = self.views.response.t.size
            self.figures.show_frame(round(frame * (steps - 1) / (FRAMES - 1)))

    def _bytes(self, render) -> io.BytesIO:
        return io.BytesIO(render(self.views) if self.views is not None else b"")

    def _import(self, event) -> None:
        if not event.new:
            return
        try:
            fields = read_design_toml(event.new, self.importer.filename or "imported.toml")
            design = self._last().replace(**fields)
        except Exception as exc:
            self.messages["isolator"].object = (f"<span class='text'>⚠ {pane_text(str(exc))}"
                                                "</span>")
            return
        self.load_design(design)

    @staticmethod
    def _metrics_table(views: Views) -> str:
        m = views.response.metrics.as_dict()
        units = {metric.name: metric.units.replace("m/s2", "m/s²") for metric in IMPULSE_METRICS}
        rows = "".join(f"<tr><td>{name}</td><td>{_metric_text(m[name])}</td>"
                       f"<td>{units.get(name, '')}</td></tr>" for name in _METRIC_ROWS
                       if name in m)
        return ("<table><tr><th>metric (Section 4.6)</th><th>value</th><th>unit</th></tr>"
                f"{rows}</table>")

    # -- layout ------------------------------------------------------------------------------
    def panel(self) -> pn.viewable.Viewable:
        """The page."""
        controls = pn.Column(
            "## Isolator", *[pn.Row(self.inputs[k], self.messages[k])
                             for k in ("isolator", "form", "force")],
            "## Design", self.parameter_rows,
            "## Load, solver",
            *[pn.Row(self.inputs[k], self.messages[k]) for k in
              ("load", "impulse", "duration", "force_amplitude", "harmonics", "strategy")],
            "## Import and export", "Import a design (TOML):", self.importer,
            *self.downloads, "Figures: the save tool of each plot writes a PNG.", width=470)
        f = self.figures
        views = pn.Column(
            self.status, self.natural,
            pn.Row(*[pn.pane.Bokeh(fig, sizing_mode="stretch_width") for fig in f.frf],
                   sizing_mode="stretch_width"),
            pn.Row(pn.pane.Bokeh(f.displacement, sizing_mode="stretch_width"),
                   pn.pane.Bokeh(f.acceleration, sizing_mode="stretch_width"),
                   sizing_mode="stretch_width"),
            pn.Row(pn.Column(pn.pane.Bokeh(f.linkage, sizing_mode="stretch_width"), self.player,
                             sizing_mode="stretch_width"),
                   pn.Column(self.metrics), sizing_mode="stretch_width"),
            pn.Row(pn.pane.Bokeh(f.damping, sizing_mode="stretch_width"),
                   pn.pane.Bokeh(f.srs, sizing_mode="stretch_width"), sizing_mode="stretch_width"),
            sizing_mode="stretch_width")
        if self.study_panel is not None:
            views.append(self.study_panel.panel())
        return pn.Row(controls, views, sizing_mode="stretch_width")


def pane_text(message: str) -> str:
    """``message`` escaped for an HTML pane (the page shows it, never runs it)."""
    import html

    return html.escape(message)


def build_app(study: StudyData | None = None, cache: ViewCache | None = None
              ) -> pn.viewable.Viewable:
    """A new page (Panel calls it once per browser session; ``cache`` shared by them)."""
    return Explorer(study, cache=cache).panel()


def _parameter_widget(control: ParameterControl, value: float) -> pn.widgets.Widget:
    """The input of one design parameter: its name, description, unit and domain."""
    unit = f" ({control.unit}; {control.domain})" if control.unit else f" ({control.domain})"
    kind = pn.widgets.IntInput if control.integer else pn.widgets.FloatInput
    step = int(control.step) if control.integer else control.step
    return kind(label=control.label + unit, value=value, step=step, width=190,
                css_classes=[f"input-{control.key}"])


def _metric_text(value) -> str:
    """A metric's cell: 4 significant digits, or why it has no value (a response that has not
    decayed by ``t_end`` has no decay time)."""
    return "not decayed by t_end" if value is None else f"{float(value):.4g}"
