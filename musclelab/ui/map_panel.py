"""The outcome map of an experiment's lab: a heat map over two of its settings.

A lab's "Outcome map" toggle (CSS class ``ml-map-toggle``) builds, when it is first turned on,
a :class:`MapPanel` (``ml-map``): two selectors of the settings varied (``ml-map-x``,
``ml-map-y``: the experiment's inputs and the activation), one of what the colour shows
(``ml-map-quantity``: the outcome, the steady tendon force, the time at which −vmax is first
reached), the map (``ml-fig-map``: a bqplot GridHeatMap, the current setting a diamond), its
legend in words (``ml-map-legend``) and a caption that says what the colour means and what
the current setting does (``ml-map-status``, announced by screen readers).

Moving a slider that is not one of the two axes recomputes the map off the event loop
(:class:`~.outcome_grid.MapJobs`): coarse at once, fine once the sliders rest; until the new
map is there the old one is drawn faded and the caption says it is being computed. Moving one
of the two only moves the diamond. A click on a cell moves the two sliders there.
"""

from __future__ import annotations

import html
import math

import bqplot as bq
import ipywidgets as widgets
import numpy as np

import musclelab as ml

from .access import DESCRIBED, DESCRIBED_FIGURE, FIGURE_LABEL, LIVE
from .figures.factories import figure_init
from .figures.style import BLACK, MISSING, OUTCOME_COLOURS, SEQUENTIAL
from .legend import SWATCH_H, SWATCH_W
from .outcome_grid import (
    ACTIVATION,
    CATEGORIES,
    QUANTITIES,
    REST_S,
    ActivationSetting,
    MapJobs,
    MapRequest,
    axis_names,
    cells_from_env,
    compute,
    default_pair,
    finite_range,
    make_axis,
    outcome_words,
)

#: The map's height and its faded opacity while a newer map is computed.
HEIGHT, STALE_OPACITY = "380px", 0.35
#: What each quantity's colour bar says, and what its grey cells are.
QUANTITY_LABELS = {"force": "steady tendon force FT [N]",
                   "vmax_time": "time at which −vmax is first reached [s]"}
MISSING_WORDS = {"force": "did not settle by the end of the run, or refused",
                 "vmax_time": "never reaches −vmax, or refused"}
STYLE = {"description_width": "90px"}


def request_of(lab, x: str, y: str, cells: int, quantity: str) -> MapRequest:
    """The :class:`~.outcome_grid.MapRequest` of ``lab``'s current setting (SI)."""
    panel = lab.activation_panel
    activation = ActivationSetting(panel.mode.value, float(panel.level.value),
                                   float(panel.step_time.value),
                                   tuple(float(v) for v in panel.ramp.value))
    return MapRequest(lab.description, lab.kind, tuple(lab.form.values().items()), activation,
                      lab.parameter_panel.parameters(), float(lab.duration.value),
                      int(lab.samples), x, y, int(cells), quantity)


def _rect_swatch(colour: str) -> str:
    return (f"<rect x='1' y='1' width='{SWATCH_W - 2}' height='{SWATCH_H - 2}' "
            f"fill='{colour}' stroke='#555555' stroke-width='0.5'/>")


def _entry(swatch: str, words: str) -> str:
    return (f"<span class='ml-legend-entry' style='display:inline-flex;align-items:center;"
            f"margin:0 12px 2px 0'><svg width='{SWATCH_W}' height='{SWATCH_H}' "
            f"style='margin-right:5px' aria-hidden='true'>{swatch}</svg>"
            f"<span>{html.escape(words)}</span></span>")


MARKER_SWATCH = (f"<path d='M{SWATCH_W / 2} 0.5 L{SWATCH_W / 2 + 5.5} {SWATCH_H / 2} "
                 f"L{SWATCH_W / 2} {SWATCH_H - 0.5} L{SWATCH_W / 2 - 5.5} {SWATCH_H / 2} Z' "
                 f"fill='white' stroke='{BLACK}' stroke-width='2'/>")


class MapPanel:
    """The outcome map of one experiment's lab (see the module docstring).

    Parameters
    ----------
    lab : musclelab.ui.labs.ExperimentLab
        The lab whose settings the map varies and whose sliders a click moves.
    cells : (int, int), optional
        Cells per side of the coarse and the fine map (default: :func:`~.outcome_grid.
        cells_from_env`: 50 and 100 unless ``MUSCLELAB_MAP_CELLS`` says otherwise).
    rest_s : float, optional
        Seconds without a change before the fine map is computed.
    executor, post, later : optional
        How the maps are computed and delivered (see :class:`~.outcome_grid.MapJobs`).
    """

    def __init__(self, lab, *, cells=None, rest_s: float = REST_S, executor=None, post=None,
                 later=None):
        self.lab = lab
        self.description = lab.description
        coarse, fine = cells if cells is not None else cells_from_env()
        self.coarse, self.fine = int(coarse), int(fine)
        p = lab.parameter_panel.parameters()
        names = axis_names(self.description)
        options = [(make_axis(self.description, n, p).words, n) for n in names]
        x, y = default_pair(self.description)
        self.x_select = widgets.Dropdown(options=options, value=x, description="across (x)",
                                         style=STYLE, layout=widgets.Layout(width="100%"))
        self.y_select = widgets.Dropdown(options=options, value=y, description="up (y)",
                                         style=STYLE, layout=widgets.Layout(width="100%"))
        self.quantity = widgets.Dropdown(options=[(w, k) for k, w in QUANTITIES],
                                         value="outcome", description="colour",
                                         style=STYLE, layout=widgets.Layout(width="100%"))
        for w, css in ((self.x_select, "ml-map-x"), (self.y_select, "ml-map-y"),
                       (self.quantity, "ml-map-quantity")):
            w.add_class(css)
        self._build_figure()
        self.legend = widgets.HTML("")
        self.legend.add_class("ml-map-legend")
        self.caption = widgets.HTML("")
        self.caption.add_class("ml-map-status")
        self.caption.add_class(LIVE)
        figure_box = widgets.VBox([self.figure], layout=widgets.Layout(width="100%"))
        figure_box.add_class(DESCRIBED_FIGURE)
        self.box = widgets.VBox([self.x_select, self.y_select, self.quantity, self.caption,
                                 figure_box, self.legend],
                                layout=widgets.Layout(width="100%"))
        self.box.add_class("ml-map")
        self.box.add_class(DESCRIBED)
        #: the grid on screen (None before the first), and the request it answers
        self.grid = None
        #: the grid key + quantity of the newest map asked for
        self.asked = None
        self._current = None
        self.jobs = MapJobs(self._compute, self._show, self._error, executor=executor,
                            post=post, later=later, rest_s=rest_s)
        for w in (self.x_select, self.y_select, self.quantity):
            w.observe(self._on_choice, "value")
        self.heatmap.observe(self._on_select, "selected")
        self.heatmap.on_element_click(self._on_cell_click)

    # --- the figure -----------------------------------------------------------------------
    def _build_figure(self) -> None:
        self.x_scale = bq.LinearScale(min=0.0, max=1.0, allow_padding=False)
        self.y_scale = bq.LinearScale(min=0.0, max=1.0, allow_padding=False)
        self.colour_scale = bq.ColorScale(colors=list(OUTCOME_COLOURS.values()), min=0.0,
                                          max=float(len(CATEGORIES) - 1))
        n = self.coarse
        blank = np.full((n, n), float(len(CATEGORIES) - 1))
        self.heatmap = bq.GridHeatMap(
            row=np.linspace(0.0, 1.0, n + 1), column=np.linspace(0.0, 1.0, n + 1),
            color=blank, stroke=None, null_color=MISSING,
            scales={"row": self.y_scale, "column": self.x_scale, "color": self.colour_scale},
            # no "select": bqplot 0.13's GridHeatMap selection reads its cell from the d3
            # event (it gets no cell); without it a click sends the cell it hit
            # (element_click, with the cell's rowNum and columnNum)
            interactions={}, selected_style={}, unselected_style={},
            anchor_style={})
        self.marker = bq.Scatter(x=[0.5], y=[0.5], scales={"x": self.x_scale, "y": self.y_scale},
                                 marker="diamond", colors=["white"], stroke=BLACK,
                                 stroke_width=2.5, default_size=150, fill=True,
                                 names=["current setting"], display_names=False,
                                 enable_hover=False)
        self.x_axis = bq.Axis(scale=self.x_scale, label="", grid_lines="none", num_ticks=5)
        self.y_axis = bq.Axis(scale=self.y_scale, side="left", label="",
                              grid_lines="none", label_offset="40px")
        self.colour_axis = bq.ColorAxis(scale=self.colour_scale, side="right", label="",
                                        visible=False)
        self.figure = bq.Figure()
        figure_init(self.figure, "ml-fig-map", "", [self.heatmap, self.marker],
                    [self.x_axis, self.y_axis, self.colour_axis], HEIGHT,
                    margin={"right": 70, "top": 16, "left": 56})

    # --- what the lab calls ----------------------------------------------------------------
    def request(self, cells: int | None = None) -> MapRequest:
        """The map of the lab's current setting, ``cells`` per side (default: coarse)."""
        return request_of(self.lab, self.x_select.value, self.y_select.value,
                          self.coarse if cells is None else cells, self.quantity.value)

    def refresh(self) -> None:
        """After a change of the lab's setting: move the diamond and, unless only the two
        axes' settings changed, compute the map anew (coarse now, fine once the sliders
        rest). Never raises: a problem is said in the caption."""
        try:
            self._refresh()
        except Exception as exc:  # noqa: BLE001 - a callback: words, never a traceback
            self._error(exc)

    def _refresh(self) -> None:
        if self.x_select.value == self.y_select.value:
            self.jobs.cancel()
            self._say("<b>Choose two different settings</b> for the map's two axes.")
            return
        coarse = self.request()
        fine = coarse.with_cells(self.fine)
        key = (coarse.grid_key(), coarse.quantity)
        fine_key = (fine.grid_key(), fine.quantity)
        shown = self.grid
        self._place_marker(coarse)
        if shown is not None and shown.reusable_for(fine) and \
                (coarse.quantity != "outcome" or shown.outcome is not None):
            self._draw(shown, fine)  # the fine map of this setting: only what it shows
            return
        if self.asked in (key, fine_key):  # being computed already
            self._caption(coarse)
            return
        self.asked = key
        self.heatmap.opacity = STALE_OPACITY
        self._caption(coarse, computing=True)  # until the map is there (at once, outside a loop)
        if shown is not None and shown.reusable_for(fine):
            self.asked = fine_key
            self.jobs.request(fine)  # the outcomes of the fine map on screen
        else:
            self.jobs.request(coarse, fine if self.fine != self.coarse else None)

    def stop(self) -> None:
        """Stop computing (the panel was hidden)."""
        self.jobs.cancel()
        self.asked = None

    # --- computing and showing -----------------------------------------------------------
    def _compute(self, request, cancelled):
        return compute(request, cancelled, previous=self.grid)

    def _show(self, grid) -> None:
        """On the event loop: draw ``grid`` (the newest map asked for)."""
        request = self.request(grid.request.cells)
        if not grid.reusable_for(request):  # the setting moved on meanwhile
            return
        self.grid = grid
        if grid.request.cells == self.fine:
            self.asked = None
        self._draw(grid, request)

    def _draw(self, grid, request) -> None:
        quantity = request.quantity
        x_axis, y_axis = request.x_axis, request.y_axis
        cells = grid.request.cells
        colour = grid.colour(quantity)
        with self.figure.hold_sync():
            xe, ye = x_axis.edges(cells), y_axis.edges(cells)
            self.x_scale.min, self.x_scale.max = float(xe[0]), float(xe[-1])
            self.y_scale.min, self.y_scale.max = float(ye[0]), float(ye[-1])
            self.x_axis.label, self.y_axis.label = x_axis.words, y_axis.words
            if quantity == "outcome":
                colours, low, high = list(OUTCOME_COLOURS.values()), 0.0, len(CATEGORIES) - 1
                values = colour
                self.colour_axis.visible = False
            else:
                span = finite_range(colour) or (0.0, 1.0)
                step = (span[1] - span[0]) / (len(SEQUENTIAL) - 1)
                colours, low, high = [MISSING, *SEQUENTIAL], span[0] - step, span[1]
                values = np.where(np.isfinite(colour), colour, low)
                self.colour_axis.label = QUANTITY_LABELS[quantity]
                self.colour_axis.visible = True
            self.colour_scale.colors = colours
            self.colour_scale.min, self.colour_scale.max = float(low), float(high)
            # one message, validated once all three are set (a new size of grid)
            with self.heatmap.hold_sync(), self.heatmap.hold_trait_notifications():
                self.heatmap.column = xe
                self.heatmap.row = ye
                self.heatmap.color = np.asarray(values, float)
                self.heatmap.opacity = 1.0
        self.legend.value = self._legend_html(grid, quantity)
        self._caption(request)

    def _legend_html(self, grid, quantity) -> str:
        items = []
        if quantity == "outcome":
            present = set(np.unique(grid.code))
            for i, ((key, words), colour) in enumerate(zip(CATEGORIES,
                                                           OUTCOME_COLOURS.values())):
                if i in present or key in ("A", "refused"):
                    items.append(_entry(_rect_swatch(colour), words))
        else:
            span = finite_range(grid.colour(quantity))
            label = QUANTITY_LABELS[quantity]
            if span is not None:
                unit = "N" if quantity == "force" else "s"
                fmt = ".0f" if quantity == "force" else ".3f"
                items.append(_entry(_rect_swatch(SEQUENTIAL[0]),
                                    f"{label}: {span[0]:{fmt}} {unit} (dark purple)"))
                items.append(_entry(_rect_swatch(SEQUENTIAL[-1]),
                                    f"to {span[1]:{fmt}} {unit} (yellow)"))
            items.append(_entry(_rect_swatch(MISSING),
                                f"grey: {MISSING_WORDS[quantity]}"))
        items.append(_entry(MARKER_SWATCH, "current setting (white diamond)"))
        return ("<div style='font-size:11.5px;line-height:1.45;color:#222;display:flex;"
                "flex-wrap:wrap;padding:2px 0 0 0'>" + "".join(items) + "</div>")

    def _place_marker(self, request) -> None:
        x, y = self._value(request.x), self._value(request.y)
        with self.marker.hold_sync():
            self.marker.x, self.marker.y = [x], [y]

    def _value(self, name: str) -> float:
        """The lab's slider of setting ``name``, in the slider's unit."""
        return float(self._control(name).value)

    def _control(self, name: str):
        if name == ACTIVATION:
            return self.lab.activation
        return self.lab.form.sliders[name]

    def current_outcome(self, request) -> str:
        """What the current setting does, in words ("settles at A; steady tendon force
        1434 N"), from a one-lane sweep of it (kept for the same setting)."""
        x_axis, y_axis = request.x_axis, request.y_axis
        point = (self._value(request.x) / x_axis.factor, self._value(request.y) / y_axis.factor)
        key = (request.grid_key(), point)
        if self._current is None or self._current[0] != key:
            run = ml.sweep([request.point(*point)], request.parameters, request.duration,
                           request.samples)
            words = outcome_words(str(run.outcome[0]))
            if run.steady[0]:
                words += f"; steady tendon force {float(run.final_tendon_force[0]):.0f} N"
            t = float(run.time_at_vmax[0])
            words += ("; −vmax first reached at t = " f"{t:.3f} s" if math.isfinite(t)
                      else "; never reaches −vmax")
            self._current = (key, words)
        return self._current[1]

    def _caption(self, request, computing: bool = False) -> None:
        x_axis, y_axis = request.x_axis, request.y_axis
        what = dict(QUANTITIES)[request.quantity]
        shown = self.grid.request.cells if self.grid is not None else request.cells
        title = (f"Outcome map: the colour is the {what}, over {x_axis.words} (across) and "
                 f"{y_axis.words} (up), {shown} × {shown} runs")
        where = (f"{x_axis.symbol} = {self._value(request.x):.4g}"
                 + (f" {x_axis.unit}" if x_axis.unit else "")
                 + f", {y_axis.symbol} = {self._value(request.y):.4g}"
                 + (f" {y_axis.unit}" if y_axis.unit else ""))
        try:
            outcome = self.current_outcome(request)
        except Exception as exc:  # noqa: BLE001 - a setting the model refuses
            outcome = f"refused ({exc})"
        lines = [f"<span class='{FIGURE_LABEL}'>{html.escape(title)}.</span>",
                 f"Current setting ({html.escape(where)}, the white diamond): "
                 f"{html.escape(outcome)}."]
        if computing:
            lines.append("<i>Computing the map for this setting… the faded map is of the "
                         "previous one.</i>")
        elif self.grid is not None and self.grid.request.cells != self.fine:
            lines.append("A finer map follows when the sliders rest.")
        lines.append("Click a cell to move the two sliders there.")
        self._say("<br>".join(lines))

    def _say(self, text: str) -> None:
        self.caption.value = f"<div style='font-size:12.5px;line-height:1.4'>{text}</div>"

    def _error(self, exc) -> None:
        self.asked = None
        words = html.escape(str(exc) or type(exc).__name__)
        self._say(f"<b>The map could not be computed:</b> {words}")

    # --- callbacks ------------------------------------------------------------------------
    def _on_choice(self, change) -> None:
        self.refresh()

    def _on_select(self, change) -> None:
        selected = change["new"]
        if selected is None or len(selected) == 0:
            return
        row, column = (int(v) for v in np.asarray(selected)[-1])
        self.heatmap.selected = None
        self.lab._guarded(self.choose_cell, row, column)

    def _on_cell_click(self, mark, content) -> None:
        data = content.get("data") if isinstance(content, dict) else None
        if not isinstance(data, dict):
            return
        row, column = data.get("rowNum"), data.get("columnNum")
        if isinstance(row, (int, float)) and isinstance(column, (int, float)):
            self.lab._guarded(self.choose_cell, int(row), int(column))

    def choose_cell(self, row: int, column: int) -> None:
        """Move the two sliders to the cell at ``row`` (along y) and ``column`` (along x) of
        the map on screen."""
        grid = self.grid
        if grid is None:
            return
        request = grid.request
        values = {}
        for name, axis_values, i in ((request.x, grid.x, column), (request.y, grid.y, row)):
            axis = make_axis(self.description, name, request.parameters)
            control = self._control(name)
            value = float(axis_values[min(max(i, 0), len(axis_values) - 1)]) * axis.factor
            step = float(control.step)
            snapped = control.min + round((value - control.min) / step) * step
            values[axis.control] = min(max(round(snapped, 10), control.min), control.max)
        self.lab.configure(**values)
