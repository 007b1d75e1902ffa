"""The figures of the rigid-versus-elastic lab: the three formulations overlaid.

Each formulation has one colour (:data:`~.marks.FORMULATION_COLOURS`) in every figure; what a
line shows is its style (solid, dashed, dotted), said by the key above each figure. Every
figure takes a :class:`~..comparison.ComparisonSnapshot`:

* :class:`ComparisonPlane` (``ml-fig-force-length``): the force–length plane of the evolution
  law (curves, load line, equilibria) with the path and the state of every formulation;
* :class:`ComparisonTimeFigure` (``ml-fig-time``): tendon force (solid) and muscle length
  (dashed), and the evolution law re-run with the rigid model's activation (dotted);
* :class:`ComparisonSpeedFigure` (``ml-fig-speed``): contraction speed (solid) and tendon speed
  (dashed), with -vmax;
* :mod:`.activation` and :mod:`.energy` (``ml-fig-activation``, ``ml-fig-energy``) on the
  shared base here, :class:`ComparisonAxes`.

Each formulation also has one marker shape (:data:`~.style.FORMULATION_MARKERS`), set a few
times along each of its lines (:func:`formulation_tags`, :func:`send_tags`: one Label mark per
figure) and in its key: no figure tells the formulations apart by colour alone.

Per figure a slider move changes one Lines mark per line style, the vertical lines (the time
cursor, a shaded stretch) and one Scatter of state dots; a new run also the markers.
"""

from __future__ import annotations

import bqplot as bq
import numpy as np

from ..comparison import FORMULATIONS, TITLES
from ..legend import Legend, dot_swatch, line_marker_swatch, line_swatch
from .factories import figure_init
from .force_length import ForceLengthFigure, equilibrium_points
from .geometry import fraction_of, padded, thinned_path, value_of
from .marks import LineSet, PointSet, set_attrs, set_scale, set_xy
from .style import (
    DARK,
    EQ_SIZE,
    FORMULATION_COLOURS,
    FORMULATION_MARKERS,
    GREY,
    RED,
    STATE_SIZE,
    TAG_SIZE,
    TAGS_PER_LINE,
    TIME_DOT_SIZE,
)
from .time import TimeAxes

#: Room above the data of the figures against time, as a fraction of its span (no event
#: labels here; the legends are HTML above the figures).
TOP_ROOM = 0.08
#: The speed axis reaches at most this multiple of vmax either side: the elastic-tendon Hill
#: model near its singular start (tau + a phi fL -> 0) moves at many m/s for a sample or two,
#: which would flatten every other line. Its peak is in the readout table.
SPEED_AXIS_CAP = 3.0
HEIGHT = "300px"


def formulation_key(snap=None, what: str = "") -> list:
    """Legend entries (swatch, label), one per formulation in its colour: "evolution law",
    ..., with "refused" or "stopped" where it did not run to the end."""
    items = []
    for name in FORMULATIONS:
        run = snap.runs.get(name) if snap is not None else None
        label = TITLES[name] + (f" {what}" if what else "")
        if run is not None and run.refused:
            label = f"{TITLES[name]}: refused (see the status line)"
        elif run is not None and run.stopped:
            label += " (stopped early)"
        items.append((line_marker_swatch(FORMULATION_COLOURS[name], FORMULATION_MARKERS[name]),
                      label))
    return items


def formulation_tags(scales) -> bq.Label:
    """The markers of every formulation, one Label mark of glyphs (its shape, in its colour),
    for :func:`send_tags`."""
    # the glyph's middle on the point: text sits on its baseline, about 0.35 em below it
    return bq.Label(x=[], y=[], text=[], scales=scales, colors=[DARK], align="middle",
                    default_size=TAG_SIZE, font_unit="px", y_offset=round(0.35 * TAG_SIZE),
                    enable_hover=False, visible=False)


def tag_positions(x, y, order: int, spans=None) -> tuple[np.ndarray, np.ndarray]:
    """TAGS_PER_LINE points on the line ``(x, y)`` (non-finite points left out), spread
    evenly along its samples (a line against time), or along its length on the plot where
    the axes' ``spans`` are given (a path, whose samples crowd where it slows down), and
    shifted by the formulation's ``order`` (0, 1, 2), so that the markers of lines that lie
    on each other do not hide each other."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if x.size == 0:
        return x, y
    where = (np.arange(TAGS_PER_LINE) + (order + 1) / (len(FORMULATIONS) + 1)) / TAGS_PER_LINE
    if spans is None:
        at = (where * (x.size - 1)).astype(int)
        return x[at], y[at]
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(np.diff(x) / spans[0],
                                                    np.diff(y) / spans[1]))])
    if arc[-1] <= 0.0:  # a path that does not move: one point
        return x[:1], y[:1]
    return np.interp(where * arc[-1], arc, x), np.interp(where * arc[-1], arc, y)


def send_tags(tags, lines: dict, spans=None) -> None:
    """Put each formulation's markers on its lines: ``lines`` maps a formulation to its
    lines' ``(x, y)`` as drawn (none: no markers; none at all: the mark hidden); ``spans``:
    see :func:`tag_positions`."""
    xs, ys, text, colours = [], [], [], []
    for k, name in enumerate(FORMULATIONS):
        for x, y in lines.get(name, ()):
            x, y = tag_positions(x, y, k, spans)
            xs.append(x)
            ys.append(y)
            text += [FORMULATION_MARKERS[name]] * x.size
            colours += [FORMULATION_COLOURS[name]] * x.size
    if not text:
        set_attrs(tags, visible=False)
        return
    set_xy(tags, np.concatenate(xs), np.concatenate(ys), text=text, colors=colours,
           visible=True)


def style_key(*styles) -> list:
    """Legend entries for line styles, in grey: ``("dashed", "muscle length LM")``, ..."""
    return [(line_swatch(DARK, style, 1.75), label) for style, label in styles]


def lines_mark(scales, style: str = "solid", width: float = 1.75, **kw) -> bq.Lines:
    """A multi-line Lines mark of one line style, its lines and colours set by a LineSet."""
    kw.setdefault("colors", [DARK])
    return bq.Lines(x=[[0.0, 1.0]], y=[[0.0, 0.0]], scales=scales, line_style=style,
                    stroke_width=width, enable_hover=False, **kw)


def time_axis(st) -> bq.Axis:
    """The time axis of the figures against time."""
    return bq.Axis(scale=st, label="time t [s]", grid_lines="none", label_offset="36px")


class ComparisonPlane(ForceLengthFigure):
    """The force–length plane with one path (solid, ``trajectory``: a multi-line mark, with
    each formulation's markers along it, ``tags``) and one state dot per formulation; the
    muscle curves in greys, so that colour means formulation."""

    def __init__(self, height: str = "470px",
                 title: str = "Force–length plane: the three formulations"):
        super().__init__(height, title, passive_colour=GREY, active_colour=GREY)
        set_attrs(self.trajectory, line_style="solid", stroke_width=2.0,
                  colors=[FORMULATION_COLOURS[n] for n in FORMULATIONS],
                  labels=[f"path of the {TITLES[n]}" for n in FORMULATIONS])
        set_attrs(self.legend_only[-1], labels=["state at time t (in each formulation's colour)"])
        # each formulation's markers along its path, under the state dots
        self.tags = formulation_tags(self.trajectory.scales)
        marks = list(self.marks)
        marks.insert(marks.index(self.points), self.tags)
        self.marks = marks
        self.legend = Legend([self.passive, self.active, self.muscle, self.load,
                              self.final_load, *self.legend_only[:-1]],
                             extra=self._key(None))

    @staticmethod
    def _key(snap) -> list:
        return [*formulation_key(snap, "(path LM(t), FT(t))"),
                (dot_swatch(DARK, True, STATE_SIZE * EQ_SIZE),
                 "state at time t, in each formulation's colour")]

    def draw(self, snap) -> None:
        """Show the comparison ``snap``: the evolution law's plane, and the key of which
        formulation ran."""
        super().draw(snap.base)
        self.draw_tags(snap)
        self.legend.set_extra(self._key(snap))

    def draw_tags(self, snap) -> None:
        """Each formulation's markers along its path, with the plane's own update (in the
        browser they cost no measurable time there: bench_ui.py)."""
        base = snap.base
        send_tags(self.tags, {run.name: [(run.muscle_length, run.tendon_force)]
                              for run in snap.ran()},
                  spans=(np.ptp(base.x_range), np.ptp(base.force_range)))

    def answer_marks(self) -> tuple:
        """The plane's marks that give the run away, the formulations' markers among them."""
        return (*super().answer_marks(), self.tags)

    @staticmethod
    def payload(snap, index: int):
        """((load x, load y), LineSet of the paths, PointSet of the equilibria and the states
        at sample ``index``), kept in ``snap.prepared`` for the last sample (as
        :meth:`ForceLengthFigure.payload`)."""
        base = snap.base
        if "paths" not in snap.prepared:
            paths = LineSet()
            x_span, y_span = np.ptp(base.x_range), np.ptp(base.force_range)
            for run in snap.ran():
                x, y = thinned_path(run.muscle_length, run.tendon_force, x_span, y_span)
                paths.add(x, y, FORMULATION_COLOURS[run.name], label=f"path of the {run.title}")
            snap.prepared["paths"] = paths
        key = ("force-length", int(index))
        if key not in snap.prepared:
            points = equilibrium_points(base.marks)
            for run in snap.ran():
                i = min(int(index), run.t.size - 1)
                points.add(run.muscle_length[i], run.tendon_force[i],
                           FORMULATION_COLOURS[run.name], STATE_SIZE)
            points.freeze()
            payload = (base.load_line_at(index), snap.prepared["paths"], points)
            if index != len(snap.t) - 1:
                return payload
            snap.prepared[key] = payload
        return snap.prepared[key]

    def show_state(self, snap, index: int) -> None:
        """The load line, the paths and the points: what a slider move changes here."""
        load, paths, points = self.payload(snap, index)
        set_xy(self.load, *load)
        paths.send(self.trajectory)
        points.send(self.points)

    def state_points(self) -> list[tuple[float, float, str]]:
        """(LM in mm, force in N, colour) of every state dot, in formulation order."""
        names = np.atleast_1d(np.asarray(self.points.names, dtype=str))
        colours = list(self.points.colors)
        return [(float(self.points.x[i]), float(self.points.y[i]), colours[i % len(colours)])
                for i in range(len(names)) if not names[i]]

    def paths(self) -> dict:
        """Colour -> (LM in mm, FT in N) of each formulation's path, as drawn."""
        xs = np.atleast_2d(np.asarray(self.trajectory.x, dtype=float))
        ys = np.atleast_2d(np.asarray(self.trajectory.y, dtype=float))
        return {c: (x, y) for c, x, y in zip(self.trajectory.colors, xs, ys)}


class ComparisonAxes(TimeAxes):
    """A figure against time with a time cursor, no events, one state dot per line, and each
    formulation's markers along its lines (``TAGGED``)."""

    TAGGED = True

    def _init(self, css, title, marks, axes, height, **kw):
        # the markers on the state dots' scales
        self.tags = formulation_tags(marks[-1].scales) if self.TAGGED else None
        marks = [*marks[:-1], *([self.tags] if self.tags is not None else []), marks[-1]]
        figure_init(self, css, title, marks, axes, height, legend_location="top", **kw)
        self._dots = []  # (t, y-values on the points' scale, colour) per line, for show_state
        self._tagged = {}  # formulation -> its lines' (t, y), for send_tags

    def show_state(self, snap, index: int) -> None:
        self._send_verticals(snap, index, **self._band())
        points = PointSet()
        for t, y, colour in self._dots:
            i = min(int(index), t.size - 1)
            points.add(t[i], y[i], colour, TIME_DOT_SIZE)
        points.send(self.points)

    def _band(self) -> dict:
        return {}

    def _line(self, lines, run_t, y, name, label, dot=True):
        lines.add(run_t, y, FORMULATION_COLOURS[name], label=label)
        self._tagged.setdefault(name, []).append((run_t, y))
        if dot and run_t.size:
            self._dots.append((run_t, y, FORMULATION_COLOURS[name]))

    def _start_lines(self) -> None:
        """A new draw: no lines yet (state dots, markers)."""
        self._dots, self._tagged = [], {}

    def _send_tags(self) -> None:
        if self.tags is not None:
            send_tags(self.tags, self._tagged)

    def line_values(self, mark) -> dict:
        """Colour -> y of each line of ``mark`` as drawn (on its own scale)."""
        ys = np.atleast_2d(np.asarray(mark.y, dtype=float))
        return dict(zip(mark.colors, ys))


class ComparisonTimeFigure(ComparisonAxes):
    """Tendon force [N] (left axis, solid) and muscle length [mm] (right axis, dashed) of every
    formulation against time, and the evolution law re-run with phi3E (dotted).

    Like :class:`~.time.TimeFigure`, the lines are drawn on a [0, 1] scale as fractions of
    their own axis; :meth:`series` reads them back in N or mm."""

    def __init__(self, height: str = HEIGHT, title: str = "Tendon force and muscle length"):
        st, sf, sl = bq.LinearScale(), bq.LinearScale(), bq.LinearScale()
        self.scale_time, self.scale_force, self.scale_length = st, sf, sl
        verticals = self._time_marks(st)
        s01 = {"x": st, "y": self.scale_01}
        self.forces = lines_mark(s01, "solid", 2.0)
        self.lengths = lines_mark(s01, "dashed", 1.5)
        self.rerun = lines_mark(s01, "dotted", 2.25, visible=False,
                            colors=[FORMULATION_COLOURS["evolution"]],
                            labels=["FT of the evolution law re-run with φ3E"])
        marks = [*verticals, self.forces, self.lengths, self.rerun, self.points]
        axes = [time_axis(st),
                bq.Axis(scale=sf, label="tendon force FT [N]", side="left",
                        grid_lines="dashed", tick_format=".0f"),
                bq.Axis(scale=sl, label="muscle length LM [mm]", side="right",
                        grid_lines="none", label_offset="40px")]
        self._init("ml-fig-time", title, marks, axes, height, margin={"right": 60})
        self.legend = Legend([self.forces, self.lengths, self.rerun], from_marks=False,
                             extra=formulation_key() + self._styles())

    @staticmethod
    def _styles() -> list:
        return style_key(("solid", "tendon force FT (left)"),
                         ("dashed", "muscle length LM (right)"),
                         ("dotted", "FT of the evolution law re-run with φ3E"))

    def draw(self, snap) -> None:
        runs = snap.ran()
        rerun = snap.rerun_force
        with self.hold_sync():
            set_scale(self.scale_time, 0.0, max(float(snap.t[-1]), 1e-6))
            extra = [rerun] if rerun is not None else []
            lo, hi = padded(*(r.tendon_force for r in runs), *extra, include=[0.0])
            set_scale(self.scale_force, min(lo, 0.0), hi + TOP_ROOM * (hi - min(lo, 0.0)))
            lo, hi = padded(*(r.muscle_length for r in runs))
            set_scale(self.scale_length, lo, hi + TOP_ROOM * (hi - lo))
            self._start_lines()
            forces, lengths = LineSet(), LineSet()
            for r in runs:
                self._line(forces, r.t, fraction_of(self.scale_force, r.tendon_force), r.name,
                           f"FT, {r.title}")
                self._line(lengths, r.t, fraction_of(self.scale_length, r.muscle_length),
                           r.name, f"LM, {r.title}")
            for lines, mark in ((forces, self.forces), (lengths, self.lengths)):
                lines.thin(1.0)  # fractions of their axes
                lines.send(mark)
            again = LineSet()
            if rerun is not None:
                again.add(snap.t[:rerun.size], fraction_of(self.scale_force, rerun),
                          FORMULATION_COLOURS["evolution"],
                          label="FT of the evolution law re-run with φ3E")
                again.thin(1.0)
            again.send(self.rerun)
            self._send_tags()
        self.legend.set_extra(formulation_key(snap) + self._styles())

    def series(self, mark, colour: str) -> np.ndarray:
        """The plotted values [N or mm] of the line of ``colour`` in ``mark`` (``forces``,
        ``lengths`` or ``rerun``)."""
        scale = self.scale_length if mark is self.lengths else self.scale_force
        return value_of(scale, self.line_values(mark)[colour])


class ComparisonSpeedFigure(ComparisonAxes):
    """Contraction speed v (solid) and tendon speed vT (dashed) [m/s] of every formulation,
    with -vmax (the rigid-tendon model's vT is zero by assumption); the axis reaches at most
    SPEED_AXIS_CAP vmax either side."""

    CONTEXT_MARKS = ("limit",)

    def __init__(self, height: str = HEIGHT, title: str = "Speeds of muscle and tendon"):
        st, sv = bq.LinearScale(), bq.LinearScale()
        self.scale_time, self.scale_speed = st, sv
        tv = {"x": st, "y": sv}
        verticals = self._time_marks(st, sv)
        # dash-dotted: the tendon speeds are dashed
        self.limit = bq.Lines(x=[0, 1], y=[-1, -1], scales=tv, colors=[RED],
                              line_style="dash_dotted", stroke_width=1.25, labels=["−vmax"],
                              enable_hover=False)
        self.speeds = lines_mark(tv, "solid", 1.75)
        self.tendon_speeds = lines_mark(tv, "dashed", 1.5)
        marks = [*verticals, self.limit, self.speeds, self.tendon_speeds, self.points]
        axes = [time_axis(st), bq.Axis(scale=sv, label="speed [m/s]", side="left",
                                        grid_lines="dashed", tick_format=".2f")]
        self._init("ml-fig-speed", title, marks, axes, height)
        self.legend = Legend([self.limit, self.speeds, self.tendon_speeds], from_marks=False,
                             extra=formulation_key() + self._styles(0.4))

    @staticmethod
    def _styles(vmax: float) -> list:
        return [*style_key(("solid", "contraction speed v"), ("dashed", "tendon speed vT")),
                (line_swatch(RED, "dash_dotted", 1.25), f"−vmax = −{vmax:.2f} m/s")]

    def draw(self, snap) -> None:
        runs = snap.ran()
        vmax = snap.base.speed_limit
        t_end = max(float(snap.t[-1]), 1e-6)
        with self.hold_sync():
            set_scale(self.scale_time, 0.0, t_end)
            lo, hi = padded(*(r.contraction_speed for r in runs),
                            *(r.tendon_speed for r in runs), include=[-1.1 * vmax, 0.1 * vmax])
            cap = SPEED_AXIS_CAP * vmax
            lo, hi = max(lo, -cap), min(hi, cap)
            set_scale(self.scale_speed, lo, hi + TOP_ROOM * (hi - lo))
            set_xy(self.limit, [0.0, t_end], [-vmax, -vmax])
            self._start_lines()
            speeds, tendon = LineSet(), LineSet()
            for r in runs:
                self._line(speeds, r.t, r.contraction_speed, r.name, f"v, {r.title}")
                self._line(tendon, r.t, r.tendon_speed, r.name, f"vT, {r.title}", dot=False)
            for lines, mark in ((speeds, self.speeds), (tendon, self.tendon_speeds)):
                lines.thin(hi - lo)
                lines.send(mark)
            self._send_tags()
        self.legend.set_extra(formulation_key(snap) + self._styles(vmax))


