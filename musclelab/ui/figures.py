"""The three bqplot figures of a lab, each built once and updated in place.

* :class:`ForceLengthFigure` (``ml-fig-force-length``): passive, active and zero-speed muscle
  curves, the load line, the equilibria A, B, C, the landmarks LM_min, LM_opt, L0M, LM_max, the
  trajectory and the moving state point.
* :class:`TimeFigure` (``ml-fig-time``): forces (left axis) and lengths (right axis) against
  time, with the events marked.
* :class:`SpeedFigure` (``ml-fig-speed``): contraction and tendon speed, the -vmax line and
  where the contractile force is zero.

Every figure has ``draw(snapshot)`` (a new run) and ``show_state(snapshot, index)`` (the
scrubber). Arrays reach a mark only through :func:`set_xy`, which drops non-finite points and
sends nothing that has not changed; other traits go through :func:`set_attrs`.

Few marks change per update, because each changed mark costs a message from the kernel through
the server to the browser (about a millisecond each here), a redraw of the mark, and a rebuild
of the figure's whole legend: lines that share scales are one multi-line Lines mark, all the
equilibria are one Scatter, their texts one Label, and the titles are fixed.
"""

from __future__ import annotations

import bqplot as bq
import ipywidgets as widgets
import numpy as np

BLUE, ORANGE, GREEN, RED = "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"
BLACK, GREY, LIGHT_GREY, DARK = "#111111", "#9e9e9e", "#c8c8c8", "#333333"
EVENT_COLOURS = {"tendon_taut": RED, "tendon_slack": "#8c564b",
                 "speed_limit_reached": "#9467bd", "domain_reached": BLACK}
MARGIN = {"top": 40, "bottom": 56, "left": 64, "right": 24}
#: Fraction of the data's span left empty above it in the time and speed plots (their legend).
LEGEND_ROOM = 0.55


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


def _vertical_lines(xs):
    xs = np.asarray(xs, dtype=float)
    return np.column_stack([xs, xs]), np.tile([0.0, 1.0], (xs.size, 1))


class ForceLengthFigure(bq.Figure):
    """Force–length plane (muscle length in mm, force in N).

    What changes on a slider move touches few marks (every mark update makes bqplot redraw
    the mark and rebuild the figure's whole legend): the load line, the trajectory, the state
    point, one Scatter for every equilibrium and one Label for their texts. The title is
    fixed; the lab writes the setting in the status line (and in the title of an export).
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
                                labels=["passive FPE(LM)"], display_legend=True)
        self.active = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[ORANGE],
                               stroke_width=1.5, labels=["active φ·F0M·fL(LM)"],
                               display_legend=True)
        self.muscle = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[BLACK], stroke_width=2.5,
                               labels=["muscle at v = 0: FPE + φ·F0M·fL"], display_legend=True)
        self.load = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[RED], stroke_width=2,
                             labels=["load line"], display_legend=True)
        self.final_load = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[RED], stroke_width=1.5,
                                   line_style="dashed", labels=["long-run load line"],
                                   display_legend=False, visible=False)
        self.rest_interval = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[GREEN],
                                      stroke_width=7, opacities=[0.6], visible=False)
        self.trajectory = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[DARK],
                                   stroke_width=1.5, line_style="dotted",
                                   labels=["trajectory (LM(t), FT(t))"], display_legend=True)
        self.state = bq.Scatter(x=[0.0], y=[0.0], scales=xy, marker="square", colors=[DARK],
                                default_size=70, labels=["state at time t"],
                                display_legend=True)
        # Every equilibrium in one Scatter: the fill and the outline take the point's colour
        # (green inside [LM_min, LM_max], grey outside); the unstable points are "selected"
        # and the selected style paints them white inside, i.e. hollow.
        self.equilibria = bq.Scatter(
            x=[], y=[], scales=xy, colors=[GREEN], stroke=None, default_size=EQ_SIZE,
            stroke_width=EQ_STROKE, selected_style={"fill": "white"},
            tooltip=bq.Tooltip(fields=["x", "y"], labels=["LM [mm]", "force [N]"],
                               formats=[".1f", ".0f"]))
        # what the marker styles mean, in the legend: marks without data that never change
        self.equilibrium_legend = [
            bq.Scatter(x=[], y=[], scales=xy, colors=[colour], fill=fill, stroke=colour,
                       default_size=EQ_SIZE, stroke_width=EQ_STROKE, labels=[label],
                       display_legend=True, enable_hover=False)
            for colour, fill, label in EQUILIBRIUM_STYLES]
        # "A 31.8 mm · stable": the letter and the length (the prefix the tests read), then
        # the kind of the point; grey for a point outside [LM_min, LM_max]
        self.eq_labels = bq.Label(x=[], y=[], text=[], scales=xy, colors=[BLACK],
                                  default_size=12.5, align="middle", y_offset=-15,
                                  font_weight="bold", enable_hover=False)
        marks = [self.landmark_lines, self.landmark_labels, self.passive, self.active,
                 self.muscle, self.final_load, self.load, self.rest_interval, self.trajectory,
                 *self.equilibrium_legend, self.equilibria, self.state, self.eq_labels]
        axes = [bq.Axis(scale=sx, label="muscle length LM [mm]", grid_lines="none",
                        label_offset="36px"),
                bq.Axis(scale=sy, label="force [N]", side="left",
                        grid_lines="dashed", tick_format=".0f")]
        _figure_init(self, "ml-fig-force-length", title, marks, axes, height,
                     margin={"top": 84})

    def draw(self, snap) -> None:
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
            set_xy(self.load, snap.load_x, snap.load_y, labels=[snap.load_label])
            if snap.final_load_x is not None:
                set_xy(self.final_load, snap.final_load_x, snap.final_load_y,
                       labels=[snap.final_load_label], visible=True, display_legend=True)
            else:
                set_attrs(self.final_load, visible=False, display_legend=False)
            self._draw_equilibria(snap)
            set_xy(self.trajectory, snap.muscle_length, snap.tendon_force)
            set_attrs(self, title=self.static_title)

    def _draw_equilibria(self, snap) -> None:
        marks = [mk for mk in snap.marks if np.isfinite(mk.length_mm) and np.isfinite(mk.force)]
        x = [mk.length_mm for mk in marks]
        y = [mk.force for mk in marks]
        colours = [_colour(mk) for mk in marks]
        hollow = np.array([i for i, mk in enumerate(marks) if _hollow(mk)], dtype=np.int32)
        set_xy(self.equilibria, x, y, colors=colours or [GREEN],
               selected=hollow if hollow.size else None)
        text = np.array([f"{mk.text} · {mk.kind}" for mk in marks], dtype=str)
        set_xy(self.eq_labels, x, y, text=text,
               colors=[DARK if c == GREEN else LABEL_GREY for c in colours] or [BLACK],
               visible=bool(marks))
        intervals = [mk.interval_mm for mk in marks if mk.interval_mm is not None]
        if intervals:
            lo, hi = intervals[0]
            set_xy(self.rest_interval, [lo, hi], [0.0, 0.0], visible=True)
        else:
            set_attrs(self.rest_interval, visible=False)

    def show_state(self, snap, index: int) -> None:
        set_xy(self.state, [snap.muscle_length[index]], [snap.tendon_force[index]])
        if snap.total_length_at is not None:
            set_xy(self.load, *snap.load_line_at(index))


#: Equilibrium markers: size, outline width, and (colour, filled, legend text) of each style.
EQ_SIZE, EQ_STROKE = 110, 2.5
LABEL_GREY = "#757575"
EQUILIBRIUM_STYLES = ((GREEN, True, "equilibrium, stable (filled)"),
                      (GREEN, False, "equilibrium, unstable (hollow)"),
                      (GREY, True, "outside [LM_min, LM_max] (grey)"))


def _colour(mk) -> str:
    """Green for a point inside [LM_min, LM_max] (or a rest interval), grey outside."""
    return GREEN if mk.physical or mk.interval_mm is not None else GREY


def _hollow(mk) -> bool:
    """Unstable points are drawn hollow (a rest interval counts as stable)."""
    return mk.interval_mm is None and not mk.stable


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


class _TimeBase(bq.Figure):
    """Shared time axis, event lines and cursor of the time and speed figures."""

    def _time_marks(self, st):
        self.scale_01 = s01 = bq.LinearScale(min=0.0, max=1.0, allow_padding=False)
        t01 = {"x": st, "y": s01}
        self.event_lines = bq.Lines(x=[[0, 0]], y=[[0, 1]], scales=t01, colors=[RED],
                                    stroke_width=1.2, line_style="dashed", visible=False,
                                    enable_hover=False)
        self.event_labels = bq.Label(x=[0.0], y=[0.95], text=[""], scales=t01, colors=[RED],
                                     default_size=11, font_weight="normal", x_offset=4,
                                     visible=False, enable_hover=False)
        self.cursor = bq.Lines(x=[0, 0], y=[0, 1], scales=t01, colors=[DARK], stroke_width=1,
                               opacities=[0.6], enable_hover=False)
        return [self.event_lines, self.event_labels, self.cursor]

    def _draw_events(self, snap, names=None) -> None:
        events = [e for e in snap.events if names is None or e[0] in names]
        if not events:
            set_attrs(self.event_lines, visible=False)
            set_attrs(self.event_labels, visible=False)
            return
        times = [e[1] for e in events]
        colours = [EVENT_COLOURS.get(e[0], RED) for e in events]
        lx, ly = _vertical_lines(times)
        set_xy(self.event_lines, lx, ly, colors=colours, visible=True)
        heights = [0.95 - 0.075 * (i % 4) for i in range(len(events))]
        set_xy(self.event_labels, times, heights,
               text=np.array([f"{e[2]} {e[1]:.3f} s" for e in events], dtype=str),
               colors=colours, visible=True)

    def _move_cursor(self, snap, index):
        t = float(snap.t[index])
        set_xy(self.cursor, [t, t], [0.0, 1.0])
        return t


def _rows(*series):
    """Several lines of one Lines mark: a 2-D array, one row per line."""
    return np.vstack([np.asarray(s, dtype=float) for s in series])


def fraction_of(scale, values) -> np.ndarray:
    """``values`` as fractions of ``scale``'s domain (0 at its min, 1 at its max): where they
    sit on a [0, 1] scale that spans the same pixels (neither scale padded)."""
    lo, hi = scale.min, scale.max
    values = np.asarray(values, dtype=float)
    if lo is None or hi is None or not hi > lo:
        return np.full(values.shape, 0.5)
    return (values - lo) / (hi - lo)


class TimeFigure(_TimeBase):
    """Forces [N] on the left axis and lengths [mm] on the right axis, against time [s].

    Two Lines marks of two lines each (forces, lengths) and one Scatter for the four state
    dots, placed on a [0, 1] scale (as fractions of the force and length axes) so that one mark
    serves both axes.
    """

    def __init__(self, height: str = "340px", title: str = "Lengths and forces against time"):
        st, sf, sl = bq.LinearScale(), bq.LinearScale(), bq.LinearScale()
        self.scale_time, self.scale_force, self.scale_length = st, sf, sl
        # no Scatter on sf or sl: their pixel range is not padded, like that of the dots' scale
        self.forces = bq.Lines(x=[[0, 1], [0, 1]], y=[[0, 0], [0, 0]],
                               scales={"x": st, "y": sf}, colors=[RED, BLACK],
                               labels=["tendon force FT", "available FM = FPE + FCE"],
                               display_legend=True)
        self.lengths = bq.Lines(x=[[0, 1], [0, 1]], y=[[0, 0], [0, 0]],
                                scales={"x": st, "y": sl}, colors=[BLUE, ORANGE],
                                labels=["muscle length LM", "tendon stretch LT − LsT"],
                                display_legend=True)
        marks = self._time_marks(st)
        self.state_dots = bq.Scatter(x=[0.0] * 4, y=[0.0] * 4,
                                     scales={"x": st, "y": self.scale_01},
                                     colors=[RED, BLACK, BLUE, ORANGE], default_size=36,
                                     enable_hover=False)
        marks = [*marks, self.forces, self.lengths, self.state_dots]
        axes = [bq.Axis(scale=st, label="time t [s]", grid_lines="none", label_offset="36px"),
                bq.Axis(scale=sf, label="force [N]: FT, FM", side="left",
                        grid_lines="dashed", tick_format=".0f"),
                bq.Axis(scale=sl, label="length [mm]: LM, LT − LsT", side="right",
                        grid_lines="none", label_offset="40px")]
        _figure_init(self, "ml-fig-time", title, marks, axes, height,
                     margin={"right": 60}, legend_location="top")

    def draw(self, snap) -> None:
        with self.hold_sync():
            set_scale(self.scale_time, 0.0, max(float(snap.t[-1]), 1e-6))
            # room at the top for the legend
            lo, hi = padded(snap.tendon_force, snap.available_force, include=[0.0])
            set_scale(self.scale_force, min(lo, 0.0), hi + LEGEND_ROOM * (hi - min(lo, 0.0)))
            lo, hi = padded(snap.muscle_length, snap.tendon_stretch, include=[0.0])
            set_scale(self.scale_length, lo, hi + LEGEND_ROOM * (hi - lo))
            t2 = _rows(snap.t, snap.t)
            set_xy(self.forces, t2, _rows(snap.tendon_force, snap.available_force))
            set_xy(self.lengths, t2, _rows(snap.muscle_length, snap.tendon_stretch))
            self._draw_events(snap)

    def show_state(self, snap, index: int) -> None:
        t = self._move_cursor(snap, index)
        forces = fraction_of(self.scale_force,
                             [snap.tendon_force[index], snap.available_force[index]])
        lengths = fraction_of(self.scale_length,
                              [snap.muscle_length[index], snap.tendon_stretch[index]])
        set_xy(self.state_dots, [t] * 4, np.concatenate([forces, lengths]))


class SpeedFigure(_TimeBase):
    """Contraction speed and tendon speed [m/s] against time, with -vmax and FCE = 0 shaded."""

    def __init__(self, height: str = "340px",
                 title: str = "Speeds (the muscle saturates at −vmax)"):
        st, sv = bq.LinearScale(), bq.LinearScale()
        s01 = bq.LinearScale(min=0.0, max=1.0, allow_padding=False)
        self.scale_time, self.scale_speed = st, sv
        tv = {"x": st, "y": sv}
        self.limit_band = bq.Lines(x=[0, 1], y=[-1, -1], scales=tv, colors=[RED],
                                   line_style="dashed", stroke_width=1.5, fill="bottom",
                                   fill_colors=[RED], fill_opacities=[0.08],
                                   labels=["−vmax"], display_legend=True)
        self.zero_force = bq.Lines(x=[0, 1], y=[0, 0], scales={"x": st, "y": s01},
                                   colors=["#9467bd"], stroke_width=0, fill="bottom",
                                   fill_colors=["#9467bd"], fill_opacities=[0.18],
                                   interpolation="step-after",
                                   labels=["FCE ≈ 0 (v at −vmax)"],
                                   display_legend=True)
        # row 0: contraction speed v, row 1: tendon speed vT
        self.speeds = bq.Lines(x=[[0, 1], [0, 1]], y=[[0, 0], [0, 0]], scales=tv,
                               colors=[BLUE, ORANGE], stroke_width=1.75,
                               labels=["contraction speed v", "tendon speed vT"],
                               display_legend=True)
        self.limit_points = bq.Scatter(x=[], y=[], scales=tv, colors=["#9467bd"],
                                       default_size=50, labels=["v reaches −vmax"],
                                       display_legend=True)
        self.speed_dots = bq.Scatter(x=[0.0, 0.0], y=[0.0, 0.0], scales=tv,
                                     colors=[BLUE, ORANGE], default_size=36,
                                     enable_hover=False)
        marks = [self.zero_force, self.limit_band, *self._time_marks(st),
                 self.speeds, self.limit_points, self.speed_dots]
        axes = [bq.Axis(scale=st, label="time t [s]", grid_lines="none", label_offset="36px"),
                bq.Axis(scale=sv, label="speed [m/s]", side="left",
                        grid_lines="dashed", tick_format=".2f")]
        _figure_init(self, "ml-fig-speed", title, marks, axes, height, legend_location="top")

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
            shaded = bool(snap.at_speed_limit.any())
            set_xy(self.zero_force, snap.t, snap.at_speed_limit.astype(float),
                   visible=shaded, display_legend=shaded)
            set_xy(self.speeds, _rows(snap.t, snap.t),
                   _rows(snap.contraction_speed, snap.tendon_speed))
            hits = [e[1] for e in snap.events if e[0] == "speed_limit_reached"]
            set_xy(self.limit_points, hits, [-vmax] * len(hits), display_legend=bool(hits))
            self._draw_events(snap, names=("speed_limit_reached", "domain_reached"))

    def show_state(self, snap, index: int) -> None:
        t = self._move_cursor(snap, index)
        set_xy(self.speed_dots, [t, t],
               [snap.contraction_speed[index], snap.tendon_speed[index]])
