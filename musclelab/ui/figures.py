"""The three bqplot figures of a lab, each built once and updated in place.

* :class:`ForceLengthFigure` (``ml-fig-force-length``): passive, active and zero-speed muscle
  curves, the load line, the equilibria A, B, C, the landmarks LM_min, LM_opt, L0M, LM_max, the
  dotted trajectory and the moving state point.
* :class:`TimeFigure` (``ml-fig-time``): forces (left axis) and lengths (right axis) against
  time, with the events marked.
* :class:`SpeedFigure` (``ml-fig-speed``): contraction and tendon speed, the -vmax line and
  where the contractile force is zero.

Every figure has ``draw(snapshot)`` (a new run) and ``show_state(snapshot, index)`` (the
scrubber). Arrays reach a mark only through :func:`set_xy`, which sends nothing that has not
changed; other traits go through :func:`set_attrs`.

A slider move changes two or three marks per figure, no more. bqplot redraws a mark's new
data at the browser's next animation frame, and ipywidgets sends each changed widget as a
message of its own; the labs send what a move changes as one message per group of figures
(:mod:`.batch`), so that a figure is drawn in one frame. Per figure there is one multi-line
Lines mark (:class:`LineSet`), one Scatter for the points with their labels (:class:`PointSet`:
equilibria, state, event pins) and one Lines mark of vertical lines (events, the time cursor,
the shaded stretch); the force-length plane has its load line and its dotted trajectory besides.
What only a parameter or the activation changes (the muscle curves, landmarks, -vmax) has marks
of its own. bqplot would rebuild a figure's legend on every mark update, so each figure's
legend is HTML above it (``fig.legend``, see :mod:`.legend`), drawn from its marks.
"""

from __future__ import annotations

import bqplot as bq
import ipywidgets as widgets
import numpy as np

from .legend import Legend

BLUE, ORANGE, GREEN, RED = "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"
BLACK, GREY, LIGHT_GREY, DARK = "#111111", "#9e9e9e", "#c8c8c8", "#333333"
PURPLE = "#9467bd"
EVENT_COLOURS = {"tendon_taut": RED, "tendon_slack": "#8c564b",
                 "speed_limit_reached": PURPLE, "domain_reached": BLACK}
MARGIN = {"top": 40, "bottom": 56, "left": 64, "right": 24}
#: Fraction of the data's span left empty above it in the time and speed plots (the event
#: labels, and bqplot's legend in an export).
LEGEND_ROOM = 0.55
#: The trajectory on the force-length plane is drawn from the samples that start each stretch
#: of this fraction of the axes' spans along it (see thinned_path).
PATH_SPACING = 0.004


def set_xy(mark, x, y, **extra) -> None:
    """Give ``mark`` new data in one message; points with a non-finite coordinate are dropped."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    if x.shape == y.shape and x.ndim in (1, 2):
        keep = np.isfinite(x) & np.isfinite(y)
        if keep.ndim == 2:  # several lines, one per row: drop a row with any bad point
            keep = keep.all(axis=1)
        if not keep.all():
            x, y = x[keep], y[keep]
            if "text" in extra:  # one text per point (Label marks)
                extra["text"] = np.asarray(extra["text"])[keep]
    with mark.hold_sync():
        # an unchanged array is not sent again: the front end would redraw the mark for nothing
        if not _same(mark.x, x):
            mark.x = x
        if not _same(mark.y, y):
            mark.y = y
        for name, value in extra.items():
            if not _same(getattr(mark, name), value):
                setattr(mark, name, value)


def _same(old, new) -> bool:
    if isinstance(old, np.ndarray) or isinstance(new, np.ndarray):
        old, new = np.asarray(old), np.asarray(new)
        return old.shape == new.shape and old.dtype.kind == new.dtype.kind and bool(
            np.array_equal(old, new))
    return old == new


def set_attrs(widget, **values) -> None:
    """Set traits of ``widget`` in one message, leaving out those that already have the value
    (an unchanged array would otherwise be sent again and redrawn for nothing)."""
    changed = {k: v for k, v in values.items() if not _same(getattr(widget, k), v)}
    if changed:
        with widget.hold_sync():
            for name, value in changed.items():
                setattr(widget, name, value)


#: A scale keeps its domain while the wanted one fits inside it and fills at least this share
#: of it: a drag then redraws only the marks, not the axes and every other mark of the figure.
STICKY_FILL = 0.7


def set_scale(scale, lo: float, hi: float, *, sticky: bool = True) -> None:
    """Set a scale's domain (finite, non-empty); with ``sticky``, only when it must change.

    A new domain is widened by 10 % of its span on both sides (rounded outwards), so that the
    small changes of a slider drag fit inside it and leave the axes untouched.
    """
    lo, hi = float(lo), float(hi)
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return
    if hi - lo <= 1e-12 * max(1.0, abs(lo)):
        pad = max(abs(lo) * 0.05, 1e-3)
        lo, hi = lo - pad, hi + pad
    old_lo, old_hi = scale.min, scale.max
    if sticky and old_lo is not None and old_hi is not None:
        fits = old_lo <= lo and hi <= old_hi
        if fits and (hi - lo) >= STICKY_FILL * (old_hi - old_lo):
            return
        span = hi - lo
        lo, hi = _round_out(lo - 0.1 * span, hi + 0.1 * span, lo, hi)
    with scale.hold_sync():
        scale.min = lo
        scale.max = hi


def _round_out(lo, hi, data_lo, data_hi):
    """Round ``[lo, hi]`` outwards to a step of about 1/50 of its span, never below 0 where
    the data are not negative (times, forces)."""
    step = 10 ** np.floor(np.log10((hi - lo) / 50.0))
    new_lo = np.floor(lo / step) * step
    if data_lo >= 0.0:
        new_lo = max(new_lo, 0.0)
    return float(new_lo), float(np.ceil(hi / step) * step)


def padded(*arrays, pad: float = 0.05, include=()) -> tuple[float, float]:
    """Range covering the finite values of ``arrays`` and ``include``, padded on both sides."""
    parts = [np.asarray(a, dtype=float).ravel() for a in arrays] + [np.asarray(include, float)]
    values = np.concatenate(parts) if parts else np.zeros(1)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return 0.0, 1.0
    lo, hi = float(values.min()), float(values.max())
    span = hi - lo if hi > lo else max(abs(hi), 1.0)
    return lo - pad * span, hi + pad * span



#: Where the legend-only lines lie: far outside every axis range (which the figures set).
OFF_PLOT = -1e12
#: Equilibrium markers: size, outline width, and (colour, filled, legend text) of each style.
EQ_SIZE, EQ_STROKE = 110, 2.5
#: Sizes relative to EQ_SIZE: the state point, the points where v reaches -vmax, the dots that
#: mark the state on the time and speed plots, the event pins.
STATE_SIZE, LIMIT_SIZE, TIME_DOT_SIZE, PIN_SIZE = 0.6, 0.45, 0.3, 0.08
EQUILIBRIUM_STYLES = ((GREEN, True, "equilibrium, stable (filled)"),
                      (GREEN, False, "equilibrium, unstable (hollow)"),
                      (GREY, True, "outside [LM_min, LM_max] (grey)"))



class LineSet:
    """The lines of one multi-line Lines mark, gathered in drawing order, each with its style.

    Non-finite points are dropped line by line (a line left empty is dropped with its style),
    and shorter lines are padded by repeating their last point, so that every line keeps its
    own colour, opacity and fill however the others fare."""

    def __init__(self):
        self.lines: list[tuple[np.ndarray, np.ndarray]] = []
        self.colours: list[str] = []
        self.opacities: list[float] = []
        self.fill_opacities: list[float] = []
        self.labels: list[str] = []

    def add(self, x, y, colour: str, *, label: str = "", opacity: float = 1.0,
            fill_opacity: float = 0.0) -> None:
        x = np.asarray(x, dtype=float).ravel()
        y = np.asarray(y, dtype=float).ravel()
        keep = np.isfinite(x) & np.isfinite(y)
        if not keep.any():
            return
        self.lines.append((x[keep], y[keep]))
        self.colours.append(colour)
        self.opacities.append(float(opacity))
        self.fill_opacities.append(float(fill_opacity))
        self.labels.append(label)

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(x, y), one row per line, padded to the longest line."""
        n = max(len(x) for x, _ in self.lines)
        xs = np.empty((len(self.lines), n))
        ys = np.empty((len(self.lines), n))
        for row, (x, y) in enumerate(self.lines):
            xs[row, :len(x)], xs[row, len(x):] = x, x[-1]
            ys[row, :len(y)], ys[row, len(y):] = y, y[-1]
        return xs, ys

    def send(self, mark, *, fill: bool = False) -> None:
        """Give ``mark`` these lines and their styles in one message (hidden when empty)."""
        if not self.lines:
            set_attrs(mark, visible=False)
            return
        x, y = self.arrays()
        style = {"colors": self.colours, "opacities": self.opacities}
        if fill:
            style.update(fill_colors=self.colours, fill_opacities=self.fill_opacities)
        if any(self.labels):
            style["labels"] = self.labels
        set_xy(mark, x, y, visible=True, **style)


class PointSet:
    """The points of one Scatter, gathered in drawing order (later points on top), each with
    its colour, relative size (0..1 of the mark's ``default_size``), name and outline style.

    Hollow points are the Scatter's selection, which its ``selected_style`` paints white
    inside; a point with a non-finite coordinate is left out."""

    def __init__(self):
        self.x: list[float] = []
        self.y: list[float] = []
        self.colours: list[str] = []
        self.sizes: list[float] = []
        self.names: list[str] = []
        self.hollow: list[int] = []
        self._arrays = None

    def add(self, x, y, colour: str, size: float, name: str = "", *,
            hollow: bool = False) -> None:
        x, y = float(x), float(y)
        if not (np.isfinite(x) and np.isfinite(y)):
            return
        if hollow:
            self.hollow.append(len(self.x))
        self.x.append(x)
        self.y.append(y)
        self.colours.append(colour)
        self.sizes.append(float(size))
        self.names.append(name)

    def freeze(self) -> None:
        """Turn the lists into the arrays :meth:`send` gives the mark (done once)."""
        self._arrays = dict(
            x=np.asarray(self.x, dtype=float), y=np.asarray(self.y, dtype=float),
            colors=self.colours or [DARK], size=np.asarray(self.sizes, dtype=float),
            names=np.asarray(self.names, dtype=str),
            selected=np.asarray(self.hollow, dtype=np.int32) if self.hollow else None)

    def send(self, mark) -> None:
        """Give ``mark`` these points, styles and names in one message."""
        if self._arrays is None:
            self.freeze()
        a = self._arrays
        set_xy(mark, a["x"], a["y"], colors=a["colors"], size=a["size"], names=a["names"],
               selected=a["selected"])


def point_scatter(scales: dict, *, tooltip=None) -> bq.Scatter:
    """The Scatter a :class:`PointSet` is drawn into: sizes relative to ``EQ_SIZE``, each
    point filled and outlined in its own colour, names written next to the points."""
    size = bq.LinearScale(min=0.0, max=1.0, allow_padding=False)
    return bq.Scatter(x=[], y=[], scales=dict(scales, size=size), colors=[DARK], stroke=None,
                      default_size=EQ_SIZE, stroke_width=EQ_STROKE, names=[],
                      names_unique=False, display_names=True, selected_style={"fill": "white"},
                      label_display_horizontal_offset=9, label_display_vertical_offset=11,
                      enable_hover=tooltip is not None, tooltip=tooltip)


def thinned_path(x, y, x_span: float, y_span: float, *, spacing: float = PATH_SPACING):
    """The samples of the path ``(x, y)`` that start each stretch of ``spacing`` along it (as
    fractions of the axes' spans), and the last one: points of the path itself, from which
    it is drawn without its crowded samples (a run settling at a steady state). Every sample
    left out lies within ``spacing`` of one kept; non-finite samples are dropped."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if x.size < 3 or not (x_span > 0 and y_span > 0):
        return x, y
    step = np.hypot(np.diff(x) / x_span, np.diff(y) / y_span)
    stretch = np.floor(np.concatenate([[0.0], np.cumsum(step)]) / spacing)
    first = np.concatenate([[True], stretch[1:] != stretch[:-1]])
    first[-1] = True
    return x[first], y[first]


def _vertical_lines(xs):
    xs = np.asarray(xs, dtype=float)
    return np.column_stack([xs, xs]), np.tile([0.0, 1.0], (xs.size, 1))


def _legend_line(scales, colour, label, **style):
    """A Lines mark whose only line lies far off the plot (bqplot leaves a mark without data
    out of its legend): one legend entry, which only its visibility turns on and off."""
    return bq.Lines(x=[OFF_PLOT, OFF_PLOT], y=[OFF_PLOT, OFF_PLOT], scales=scales,
                    colors=[colour], labels=[label], enable_hover=False, **style)


def _legend_dot(scales, colour, label, *, fill=True, size=EQ_SIZE):
    """A Scatter mark without data: one legend entry, which only its visibility turns on and
    off."""
    return bq.Scatter(x=[], y=[], scales=scales, colors=[colour], fill=fill, stroke=colour,
                      default_size=round(size), stroke_width=EQ_STROKE, labels=[label],
                      enable_hover=False)


def _colour(mk) -> str:
    """Green for a point inside [LM_min, LM_max] (or a rest interval), grey outside."""
    return GREEN if mk.physical or mk.interval_mm is not None else GREY


def _hollow(mk) -> bool:
    """Unstable points are drawn hollow (a rest interval counts as stable)."""
    return mk.interval_mm is None and not mk.stable


class ForceLengthFigure(bq.Figure):
    """Force–length plane (muscle length in mm, force in N).

    A slider move changes the load line, the dotted trajectory and ``points``, one Scatter
    holding the equilibria (with their labels, "A 31.8 mm · stable") and the state point; the
    muscle curves change only with the activation or the parameters.
    """

    def __init__(self, height: str = "470px", title: str = "Force–length plane"):
        sx, sy = bq.LinearScale(), bq.LinearScale()
        s01 = bq.LinearScale(min=0.0, max=1.0, allow_padding=False)
        xy, x01 = {"x": sx, "y": sy}, {"x": sx, "y": s01}
        self.scale_length, self.scale_force = sx, sy
        self.static_title = title
        self.landmark_lines = bq.Lines(x=[[0, 0]], y=[[0, 1]], scales=x01, colors=[LIGHT_GREY],
                                       stroke_width=1, line_style="dashed", enable_hover=False)
        self.landmark_labels = bq.Label(x=[0.0], y=[1.0], text=["LM_opt"], scales=x01,
                                        colors=["#555555"], default_size=11, align="middle",
                                        font_weight="normal", enable_hover=False,
                                        y_offset=-12, apply_clip=False)
        self.passive = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[BLUE], stroke_width=1.5,
                                labels=["passive FPE(LM)"])
        self.active = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[ORANGE],
                               stroke_width=1.5, labels=["active φ·F0M·fL(LM)"])
        self.muscle = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[BLACK], stroke_width=2.5,
                               labels=["muscle at v = 0: FPE + φ·F0M·fL"])
        self.load = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[RED], stroke_width=2,
                             labels=["load line"])
        self.final_load = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[RED], stroke_width=1.5,
                                   line_style="dashed", labels=["long-run load line"],
                                   visible=False)
        self.trajectory = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[DARK],
                                   stroke_width=1.5, line_style="dotted",
                                   labels=["trajectory LM(t), FT(t)"], enable_hover=False)
        self.rest_interval = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[GREEN],
                                      stroke_width=7, opacities=[0.6], visible=False)
        self.points = point_scatter(xy, tooltip=bq.Tooltip(
            fields=["x", "y"], labels=["LM [mm]", "force [N]"], formats=[".1f", ".0f"]))
        # what the lines and markers mean, in the legend: marks without data that never change
        self.legend_only = [
            *(_legend_dot(xy, colour, label, fill=fill)
              for colour, fill, label in EQUILIBRIUM_STYLES),
            _legend_dot(xy, DARK, "state at time t", size=STATE_SIZE * EQ_SIZE),
        ]
        marks = [self.landmark_lines, self.landmark_labels, self.passive, self.active,
                 self.muscle, self.final_load, self.load, self.rest_interval,
                 self.trajectory, *self.legend_only, self.points]
        axes = [bq.Axis(scale=sx, label="muscle length LM [mm]", grid_lines="none",
                        label_offset="36px"),
                bq.Axis(scale=sy, label="force [N]", side="left",
                        grid_lines="dashed", tick_format=".0f")]
        _figure_init(self, "ml-fig-force-length", title, marks, axes, height,
                     margin={"top": 60})
        self.legend = Legend([self.passive, self.active, self.muscle, self.load,
                              self.final_load, self.trajectory, *self.legend_only])

    def draw(self, snap) -> None:
        """Show the run ``snap``; the state point is placed by :meth:`show_state`."""
        with self.hold_sync():
            set_scale(self.scale_length, *snap.x_range)
            set_scale(self.scale_force, *snap.force_range)
            names = list(snap.landmarks)
            xs = [snap.landmarks[n] for n in names]
            lx, ly = _vertical_lines(xs)
            set_xy(self.landmark_lines, lx, ly)
            set_xy(self.landmark_labels, xs, [1.0] * len(xs), text=np.array(names))
            set_xy(self.passive, snap.curve_x, snap.passive)
            set_xy(self.active, snap.curve_x, snap.active,
                   labels=[f"active φ·F0M·fL(LM), φ = {snap.level:.2f}"])
            set_xy(self.muscle, snap.curve_x, snap.muscle)
            set_attrs(self.load, labels=[snap.load_label])  # its data: show_state
            if snap.final_load_x is not None:
                set_xy(self.final_load, snap.final_load_x, snap.final_load_y,
                       labels=[snap.final_load_label], visible=True)
            else:
                set_attrs(self.final_load, visible=False)
            intervals = [mk.interval_mm for mk in snap.marks if mk.interval_mm is not None]
            if intervals:
                lo, hi = intervals[0]
                set_xy(self.rest_interval, [lo, hi], [0.0, 0.0], visible=True)
            else:
                set_attrs(self.rest_interval, visible=False)
            set_attrs(self, title=self.static_title)
        self.legend.refresh()
        self.legend.show_in_figure(False)

    @staticmethod
    def payload(snap, index: int):
        """((load x, load y), (trajectory x, y), PointSet) at sample ``index``: what
        :meth:`show_state` sends, kept in ``snap.prepared`` for the last sample (where the
        state point sits after a slider move), so that a run computed ahead (see
        :mod:`.cache`) is sent with no work left; the scrubber's other samples are computed
        when shown (the trajectory, drawn by :func:`thinned_path`, once per run)."""
        if "trajectory" not in snap.prepared:
            snap.prepared["trajectory"] = thinned_path(
                snap.muscle_length, snap.tendon_force, np.ptp(snap.x_range),
                np.ptp(snap.force_range))
        key = ("force-length", int(index))
        if key not in snap.prepared:
            points = PointSet()
            for mk in snap.marks:
                points.add(mk.length_mm, mk.force, _colour(mk), 1.0, f"{mk.text} · {mk.kind}",
                           hollow=_hollow(mk))
            points.add(snap.muscle_length[index], snap.tendon_force[index], DARK, STATE_SIZE)
            points.freeze()
            payload = (snap.load_line_at(index), snap.prepared["trajectory"], points)
            if index != len(snap.t) - 1:
                return payload
            snap.prepared[key] = payload
        return snap.prepared[key]

    def show_state(self, snap, index: int) -> None:
        """The load line, the trajectory and the points (equilibria, state at sample
        ``index``): what a slider move changes in this figure."""
        load, trajectory, points = self.payload(snap, index)
        set_xy(self.load, *load)
        set_xy(self.trajectory, *trajectory)
        points.send(self.points)

    # --- what is on screen, for tests and exports ----------------------------------------
    def _named(self):
        names = np.atleast_1d(np.asarray(self.points.names, dtype=str))
        return [i for i, n in enumerate(names) if n]

    def equilibrium_texts(self) -> list[str]:
        """The labels of the equilibria, in drawing order: "A 31.8 mm · stable", ..."""
        names = np.atleast_1d(np.asarray(self.points.names, dtype=str))
        return [str(names[i]) for i in self._named()]

    def equilibrium_points(self) -> list[tuple[float, float, str, bool]]:
        """(LM in mm, force in N, colour, hollow) of every equilibrium marker."""
        hollow = set() if self.points.selected is None else {
            int(i) for i in np.atleast_1d(self.points.selected)}
        colours = list(self.points.colors)
        return [(float(self.points.x[i]), float(self.points.y[i]),
                 colours[i % len(colours)], i in hollow) for i in self._named()]

    def state_point(self) -> tuple[float, float]:
        """(LM in mm, force in N) of the state point."""
        return float(self.points.x[-1]), float(self.points.y[-1])

    def trajectory_path(self) -> tuple[np.ndarray, np.ndarray]:
        """The dotted trajectory (LM in mm, force in N)."""
        return np.asarray(self.trajectory.x), np.asarray(self.trajectory.y)


def _figure_init(fig, css, title, marks, axes, height, **kw):
    """Initialise a Figure subclass in place with the shared look of the labs."""
    margin = dict(MARGIN, **kw.pop("margin", {}))
    bq.Figure.__init__(
        fig, marks=marks, axes=axes, title=title, fig_margin=margin,
        layout=widgets.Layout(width="100%", height=height, min_width="320px"),
        legend_location=kw.pop("legend_location", "top-left"),
        # bqplot sizes the legend box as (longest label + 2) em of the box's own font size:
        # 7px makes it fit 11.5px text (it would be twice too wide otherwise)
        legend_style={"fill": "white", "fill-opacity": 0.85, "stroke": LIGHT_GREY,
                      "font-size": "7px"},
        legend_text={"font-size": "11.5px"}, title_style={"font-size": "14px"},
        animation_duration=0, **kw)
    fig.add_class(css)


def fraction_of(scale, values) -> np.ndarray:
    """``values`` as fractions of ``scale``'s domain (0 at its min, 1 at its max): where they
    sit on a [0, 1] scale that spans the same pixels (neither scale padded)."""
    lo, hi = scale.min, scale.max
    values = np.asarray(values, dtype=float)
    if lo is None or hi is None or not hi > lo:
        return np.full(values.shape, 0.5)
    return (values - lo) / (hi - lo)


def value_of(scale, fractions) -> np.ndarray:
    """The inverse of :func:`fraction_of`: values on ``scale`` of fractions of its domain."""
    return scale.min + np.asarray(fractions, dtype=float) * (scale.max - scale.min)


#: Heights of the event pins on the time and speed plots, as fractions of the plot height,
#: taken in turn so that the labels of close events do not overlap.
PIN_HEIGHTS = (0.9, 0.82, 0.74, 0.66)


class _TimeBase(bq.Figure):
    """Shared time axis, vertical lines (events, cursor) and points of the time and speed
    figures: ``verticals`` on a [0, 1] y scale, ``points`` with the event pins' labels."""

    def _time_marks(self, st, points_y_scale=None):
        self.scale_01 = s01 = bq.LinearScale(min=0.0, max=1.0, allow_padding=False)
        self.verticals = bq.Lines(x=[[0, 0]], y=[[0, 1]], scales={"x": st, "y": s01},
                                  colors=[DARK], stroke_width=1.2, line_style="dashed",
                                  fill="bottom", fill_colors=[DARK], fill_opacities=[0.0],
                                  enable_hover=False)
        self.points = point_scatter({"x": st, "y": points_y_scale or s01})
        self._events = []
        return [self.verticals]

    def _set_events(self, snap, names=None) -> None:
        self._events = [e for e in snap.events if names is None or e[0] in names]

    def _send_verticals(self, snap, index, band=None) -> None:
        lines = LineSet()
        if band is not None:
            bx, by = band
            lines.add(bx, by, PURPLE, opacity=0.0, fill_opacity=0.18)
        for name, time, *_ in self._events:
            lines.add([time, time], [0.0, 1.0], EVENT_COLOURS.get(name, RED))
        t = float(snap.t[index])
        lines.add([t, t], [0.0, 1.0], DARK, opacity=0.6)
        lines.send(self.verticals, fill=True)

    def _add_pins(self, points, to_y) -> None:
        """One small dot per event at the top of its line, named "tendon taut 0.080 s"."""
        for i, (name, time, text, *_) in enumerate(self._events):
            points.add(time, to_y(PIN_HEIGHTS[i % len(PIN_HEIGHTS)]),
                       EVENT_COLOURS.get(name, RED), PIN_SIZE, f"{text} {time:.3f} s")

    # --- what is on screen, for tests ------------------------------------------------------
    def event_texts(self) -> list[str]:
        names = np.atleast_1d(np.asarray(self.points.names, dtype=str))
        return [str(n) for n in names if n]

    def vertical_times(self) -> list[float]:
        """The times of the vertical lines: the events, then the cursor (the last one)."""
        rows = np.atleast_2d(np.asarray(self.verticals.x, dtype=float))
        lines = [row for row in rows if np.ptp(row) == 0.0]
        return [float(row[0]) for row in lines]

    def cursor_time(self) -> float:
        return self.vertical_times()[-1]


def _band(t, mask) -> tuple[np.ndarray, np.ndarray]:
    """Outline of the stretches where ``mask`` holds, as a step line from 0 to 1 (filled
    below it, it shades them): four points per stretch."""
    mask = np.asarray(mask, dtype=bool)
    t = np.asarray(t, dtype=float)
    if not mask.any():
        return np.zeros(0), np.zeros(0)
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts = np.flatnonzero(edges == 1)
    ends = np.minimum(np.flatnonzero(edges == -1), t.size - 1)
    x = np.column_stack([t[starts], t[starts], t[ends], t[ends]]).ravel()
    y = np.tile([0.0, 1.0, 1.0, 0.0], starts.size)
    return x, y


class TimeFigure(_TimeBase):
    """Forces [N] on the left axis and lengths [mm] on the right axis, against time [s].

    ``traces`` is one Lines mark of four lines (FT, FM, LM, LT − LsT) on a [0, 1] y scale:
    each is drawn as fractions of its own axis (force or length), whose pixels it spans, so
    one mark serves both axes. ``points`` holds the four state dots and the event pins.
    """

    LABELS = ("tendon force FT", "available FM = FPE + FCE", "muscle length LM",
              "tendon stretch LT − LsT")
    COLOURS = (RED, BLACK, BLUE, ORANGE)

    def __init__(self, height: str = "340px", title: str = "Lengths and forces against time"):
        st, sf, sl = bq.LinearScale(), bq.LinearScale(), bq.LinearScale()
        self.scale_time, self.scale_force, self.scale_length = st, sf, sl
        # no mark on sf or sl: their pixel range is not padded, like that of the [0, 1] scale
        marks = self._time_marks(st)
        self.traces = bq.Lines(x=[[0, 1]] * 4, y=[[0, 0]] * 4,
                               scales={"x": st, "y": self.scale_01},
                               colors=list(self.COLOURS), labels=list(self.LABELS),
                               enable_hover=False)
        marks = [*marks, self.traces, self.points]
        axes = [bq.Axis(scale=st, label="time t [s]", grid_lines="none", label_offset="36px"),
                bq.Axis(scale=sf, label="force [N]: FT, FM", side="left",
                        grid_lines="dashed", tick_format=".0f"),
                bq.Axis(scale=sl, label="length [mm]: LM, LT − LsT", side="right",
                        grid_lines="none", label_offset="40px")]
        _figure_init(self, "ml-fig-time", title, marks, axes, height,
                     margin={"right": 60}, legend_location="top")
        self.legend = Legend([self.traces])
        self._series = None

    def draw(self, snap) -> None:
        with self.hold_sync():
            set_scale(self.scale_time, 0.0, max(float(snap.t[-1]), 1e-6))
            # room at the top for the legend
            lo, hi = padded(snap.tendon_force, snap.available_force, include=[0.0])
            set_scale(self.scale_force, min(lo, 0.0), hi + LEGEND_ROOM * (hi - min(lo, 0.0)))
            lo, hi = padded(snap.muscle_length, snap.tendon_stretch, include=[0.0])
            set_scale(self.scale_length, lo, hi + LEGEND_ROOM * (hi - lo))
            self._series = np.vstack([
                fraction_of(self.scale_force, snap.tendon_force),
                fraction_of(self.scale_force, snap.available_force),
                fraction_of(self.scale_length, snap.muscle_length),
                fraction_of(self.scale_length, snap.tendon_stretch)])
            set_xy(self.traces, np.vstack([snap.t] * 4), self._series)
            self._set_events(snap)
        self.legend.show_in_figure(False)

    def show_state(self, snap, index: int) -> None:
        self._send_verticals(snap, index)
        points = PointSet()
        self._add_pins(points, lambda h: h)
        t = float(snap.t[index])
        for row, colour in enumerate(self.COLOURS):
            points.add(t, self._series[row, index], colour, TIME_DOT_SIZE)
        points.send(self.points)

    def series(self, label: str) -> np.ndarray:
        """The plotted values of the line ``label`` (one of LABELS), in N or mm."""
        row = self.LABELS.index(label)
        scale = self.scale_force if row < 2 else self.scale_length
        return value_of(scale, np.asarray(self.traces.y)[row])


class SpeedFigure(_TimeBase):
    """Contraction speed and tendon speed [m/s] against time, with -vmax and FCE = 0 shaded."""

    def __init__(self, height: str = "340px",
                 title: str = "Speeds (the muscle saturates at −vmax)"):
        st, sv = bq.LinearScale(), bq.LinearScale()
        self.scale_time, self.scale_speed = st, sv
        tv = {"x": st, "y": sv}
        self.limit_band = bq.Lines(x=[0, 1], y=[-1, -1], scales=tv, colors=[RED],
                                   line_style="dashed", stroke_width=1.5, fill="bottom",
                                   fill_colors=[RED], fill_opacities=[0.08],
                                   labels=["−vmax"])
        # row 0: contraction speed v, row 1: tendon speed vT
        self.speeds = bq.Lines(x=[[0, 1], [0, 1]], y=[[0, 0], [0, 0]], scales=tv,
                               colors=[BLUE, ORANGE], stroke_width=1.75,
                               labels=["contraction speed v", "tendon speed vT"])
        verticals = self._time_marks(st, sv)
        self.band_legend = _legend_line(tv, PURPLE, "FCE ≈ 0 (v at −vmax), shaded",
                                        stroke_width=6, opacities=[0.35])
        self.limit_legend = _legend_dot(tv, PURPLE, "v reaches −vmax", size=LIMIT_SIZE * EQ_SIZE)
        marks = [*verticals, self.limit_band, self.band_legend, self.speeds, self.limit_legend,
                 self.points]
        axes = [bq.Axis(scale=st, label="time t [s]", grid_lines="none", label_offset="36px"),
                bq.Axis(scale=sv, label="speed [m/s]", side="left",
                        grid_lines="dashed", tick_format=".2f")]
        _figure_init(self, "ml-fig-speed", title, marks, axes, height, legend_location="top")
        self.legend = Legend([self.limit_band, self.band_legend, self.speeds,
                              self.limit_legend])
        self._band = None
        self._hits = []

    def draw(self, snap) -> None:
        vmax = snap.speed_limit
        t_end = max(float(snap.t[-1]), 1e-6)
        with self.hold_sync():
            set_scale(self.scale_time, 0.0, t_end)
            lo, hi = padded(snap.contraction_speed, snap.tendon_speed,
                            include=[-1.15 * vmax, 0.15 * vmax])
            set_scale(self.scale_speed, lo, hi + LEGEND_ROOM * (hi - lo))
            set_xy(self.limit_band, [0.0, t_end], [-vmax, -vmax],
                   labels=[f"−vmax = −{vmax:.2f} m/s"])
            self._band = _band(snap.t, snap.at_speed_limit)
            set_attrs(self.band_legend, visible=bool(self._band[0].size))
            set_xy(self.speeds, np.vstack([snap.t, snap.t]),
                   np.vstack([snap.contraction_speed, snap.tendon_speed]))
            self._hits = [(e[1], -vmax) for e in snap.events if e[0] == "speed_limit_reached"]
            set_attrs(self.limit_legend, visible=bool(self._hits))
            self._set_events(snap, names=("speed_limit_reached", "domain_reached"))
        self.legend.refresh()
        self.legend.show_in_figure(False)

    def show_state(self, snap, index: int) -> None:
        self._send_verticals(snap, index, band=self._band)
        points = PointSet()
        self._add_pins(points, lambda h: value_of(self.scale_speed, h))
        for t, v in self._hits:
            points.add(t, v, PURPLE, LIMIT_SIZE)
        t = float(snap.t[index])
        points.add(t, snap.contraction_speed[index], BLUE, TIME_DOT_SIZE)
        points.add(t, snap.tendon_speed[index], ORANGE, TIME_DOT_SIZE)
        points.send(self.points)

    def limit_points(self) -> list[tuple[float, float]]:
        """(t, v) of the markers where the contraction speed reaches -vmax."""
        colours = list(self.points.colors)
        sizes = np.atleast_1d(np.asarray(self.points.size, dtype=float))
        return [(float(self.points.x[i]), float(self.points.y[i]))
                for i in range(len(self.points.x))
                if colours[i % len(colours)] == PURPLE and sizes[i] == LIMIT_SIZE]

    def shaded_stretches(self) -> list[tuple[float, float]]:
        """(start, end) times of the shaded stretches where FCE is about zero."""
        x = self._band[0] if self._band is not None else np.zeros(0)
        return [(float(x[i]), float(x[i + 2])) for i in range(0, x.size, 4)]
