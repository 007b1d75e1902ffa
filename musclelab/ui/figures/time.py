"""The time figure (``ml-fig-time``) and the time axis it shares with the speed figure.

:class:`TimeAxes` holds what every figure against time has: the time scale, one Lines mark of
vertical lines (events, the time cursor, shaded stretches) on a [0, 1] y scale, and one
Scatter for the points (the state's dots, the event pins with their labels).
"""

from __future__ import annotations

import bqplot as bq
import numpy as np

from ..legend import Legend
from .factories import figure_init, point_scatter
from .geometry import fraction_of, padded, value_of
from .marks import LineSet, PointSet, set_legend_range, set_scale, set_xy
from .style import (
    BLACK,
    BLUE,
    DARK,
    EVENT_COLOURS,
    ORANGE,
    PIN_SIZE,
    PREDICTION,
    PURPLE,
    RED,
    TIME_DOT_SIZE,
)

#: Heights of the event pins on the time and speed plots, as fractions of the plot height,
#: taken in turn so that the labels of close events do not overlap.
PIN_HEIGHTS = (0.9, 0.82, 0.74, 0.66)


class TimeAxes(bq.Figure):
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

    def _send_verticals(self, snap, index, band=None, band_colour: str = PURPLE) -> None:
        lines = LineSet()
        if band is not None:
            bx, by = band
            lines.add(bx, by, band_colour, opacity=0.0, fill_opacity=0.18)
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

    # --- predict, then see (musclelab/ui/predict_panel.py) -----------------------------------
    _prediction = None
    #: marks that stay while a prediction is asked (the setting, not the run): by attribute
    CONTEXT_MARKS: tuple = ()

    def answer_marks(self) -> tuple:
        """The marks that show the run (every mark but CONTEXT_MARKS); hidden while a
        prediction is asked."""
        keep = [getattr(self, name) for name in self.CONTEXT_MARKS]
        own = self._prediction or ()
        return tuple(m for m in self.marks if not any(m is k for k in (*keep, *own)))

    def prediction_marks(self) -> tuple:
        """(marker, line): a time the student predicted, a named diamond (on the points' y
        scale) and a dash-dotted vertical line. Made and added to the figure on first call."""
        if self._prediction is None:
            line = bq.Lines(x=[0.0, 0.0], y=[0.0, 1.0],
                            scales={"x": self.scale_time, "y": self.scale_01},
                            colors=[PREDICTION], stroke_width=2, line_style="dash_dotted",
                            visible=False, enable_hover=False, labels=["the time you said"])
            marker = bq.Scatter(x=[0.0], y=[0.0], scales={"x": self.scale_time,
                                                          "y": self.points.scales["y"]},
                                marker="diamond", colors=[PREDICTION], default_size=120,
                                names=["you said"], display_names=True, names_unique=False,
                                label_display_horizontal_offset=8, visible=False,
                                enable_hover=False)
            self._prediction = (marker, line)
            self.marks = [*self.marks, line, marker]
        return self._prediction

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


class TimeFigure(TimeAxes):
    """Forces [N] on the left axis and lengths [mm] on the right axis, against time [s].

    ``traces`` are four Lines marks (FT, FM, LM, LT − LsT) on a [0, 1] y scale: each is drawn
    as fractions of its own axis (force or length), whose pixels it spans, so one scale serves
    both axes. Each has its own dash and width as well as its colour (:data:`STYLES`), so that
    none is told from another by colour alone. ``points`` holds the four state dots and the
    event pins.
    """

    LABELS = ("tendon force FT", "available FM = FPE + FCE", "muscle length LM",
              "tendon stretch LT − LsT")
    COLOURS = (RED, BLACK, BLUE, ORANGE)
    #: (line style, width) of each line
    STYLES = (("solid", 2.0), ("dash_dotted", 1.5), ("dashed", 2.0), ("dotted", 2.5))

    def __init__(self, height: str = "340px", title: str = "Lengths and forces against time"):
        st, sf, sl = bq.LinearScale(), bq.LinearScale(), bq.LinearScale()
        self.scale_time, self.scale_force, self.scale_length = st, sf, sl
        # no mark on sf or sl: their pixel range is not padded, like that of the [0, 1] scale
        marks = self._time_marks(st)
        self.traces = [bq.Lines(x=[0, 1], y=[0, 0], scales={"x": st, "y": self.scale_01},
                                colors=[colour], labels=[label], line_style=style,
                                stroke_width=width, enable_hover=False)
                       for label, colour, (style, width) in zip(self.LABELS, self.COLOURS,
                                                                self.STYLES)]
        marks = [*marks, *self.traces, self.points]
        axes = [bq.Axis(scale=st, label="time t [s]", grid_lines="none", label_offset="36px"),
                bq.Axis(scale=sf, label="force [N]: FT, FM", side="left",
                        grid_lines="dashed", tick_format=".0f"),
                bq.Axis(scale=sl, label="length [mm]: LM, LT − LsT", side="right",
                        grid_lines="none", label_offset="40px")]
        figure_init(self, "ml-fig-time", title, marks, axes, height,
                     margin={"right": 60}, legend_location="top")
        self.legend = Legend(self.traces)
        self._series = None

    def draw(self, snap) -> None:
        with self.hold_sync():
            set_scale(self.scale_time, 0.0, max(float(snap.t[-1]), 1e-6))
            # room at the top for the legend
            lo, hi = padded(snap.tendon_force, snap.available_force, include=[0.0])
            set_legend_range(self.scale_force, min(lo, 0.0), hi)
            lo, hi = padded(snap.muscle_length, snap.tendon_stretch, include=[0.0])
            set_legend_range(self.scale_length, lo, hi)
            self._series = np.vstack([
                fraction_of(self.scale_force, snap.tendon_force),
                fraction_of(self.scale_force, snap.available_force),
                fraction_of(self.scale_length, snap.muscle_length),
                fraction_of(self.scale_length, snap.tendon_stretch)])
            for mark, row in zip(self.traces, self._series):
                set_xy(mark, snap.t, row)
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
        return value_of(scale, np.asarray(self.traces[row].y))


