"""The speed figure (``ml-fig-speed``): contraction and tendon speed, -vmax, FCE = 0 shaded."""

from __future__ import annotations

import bqplot as bq
import numpy as np

from ..legend import Legend
from .factories import figure_init, legend_dot, legend_line
from .geometry import band_outline, padded, value_of
from .marks import PointSet, set_attrs, set_legend_range, set_scale, set_xy
from .style import BLUE, EQ_SIZE, LIMIT_SIZE, ORANGE, PURPLE, RED, TIME_DOT_SIZE
from .time import TimeAxes


class SpeedFigure(TimeAxes):
    """Contraction speed and tendon speed [m/s] against time, with -vmax and FCE = 0 shaded."""

    CONTEXT_MARKS = ("limit_band",)

    def __init__(self, height: str = "340px",
                 title: str = "Speeds (the muscle saturates at −vmax)"):
        st, sv = bq.LinearScale(), bq.LinearScale()
        self.scale_time, self.scale_speed = st, sv
        tv = {"x": st, "y": sv}
        self.limit_band = bq.Lines(x=[0, 1], y=[-1, -1], scales=tv, colors=[RED],
                                   line_style="dashed", stroke_width=1.5, fill="bottom",
                                   fill_colors=[RED], fill_opacities=[0.08],
                                   labels=["−vmax"])
        # the contraction speed solid, the tendon speed dotted (-vmax is dashed): each told
        # from the others by its dash as well as its colour
        self.speeds = bq.Lines(x=[0, 1], y=[0, 0], scales=tv, colors=[BLUE], stroke_width=1.75,
                               labels=["contraction speed v"])
        self.tendon_speeds = bq.Lines(x=[0, 1], y=[0, 0], scales=tv, colors=[ORANGE],
                                      stroke_width=2.25, line_style="dotted",
                                      labels=["tendon speed vT"])
        verticals = self._time_marks(st, sv)
        self.band_legend = legend_line(tv, PURPLE, "FCE ≈ 0 (v at −vmax), shaded",
                                        stroke_width=6, opacities=[0.35])
        self.limit_legend = legend_dot(tv, PURPLE, "v reaches −vmax", size=LIMIT_SIZE * EQ_SIZE)
        marks = [*verticals, self.limit_band, self.band_legend, self.speeds,
                 self.tendon_speeds, self.limit_legend, self.points]
        axes = [bq.Axis(scale=st, label="time t [s]", grid_lines="none", label_offset="36px"),
                bq.Axis(scale=sv, label="speed [m/s]", side="left",
                        grid_lines="dashed", tick_format=".2f")]
        figure_init(self, "ml-fig-speed", title, marks, axes, height, legend_location="top")
        self.legend = Legend([self.limit_band, self.band_legend, self.speeds,
                              self.tendon_speeds, self.limit_legend])
        self._band = None
        self._hits = []

    def draw(self, snap) -> None:
        vmax = snap.speed_limit
        t_end = max(float(snap.t[-1]), 1e-6)
        with self.hold_sync():
            set_scale(self.scale_time, 0.0, t_end)
            lo, hi = padded(snap.contraction_speed, snap.tendon_speed,
                            include=[-1.15 * vmax, 0.15 * vmax])
            set_legend_range(self.scale_speed, lo, hi)
            set_xy(self.limit_band, [0.0, t_end], [-vmax, -vmax],
                   labels=[f"−vmax = −{vmax:.2f} m/s"])
            self._band = band_outline(snap.t, snap.at_speed_limit)
            set_attrs(self.band_legend, visible=bool(self._band[0].size))
            set_xy(self.speeds, snap.t, snap.contraction_speed)
            set_xy(self.tendon_speeds, snap.t, snap.tendon_speed)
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
