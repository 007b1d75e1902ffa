"""The force–velocity figure (``ml-fig-force-velocity``): quick releases against Hill's curve.

The shortening speed ``v = -dLM/dt`` just after each release of a
:class:`musclelab.ForceVelocity` against its load: the evolution law's releases (its colour,
solid, a dot per release), Hill's hyperbola ``(F + a)(v + b) = (F0M + a) b`` (black, dashed),
the elastic-Hill model's releases (its colour, dash-dotted) and the current setting's load
(a large green dot). Each told apart by its dash or marker as well as its colour.
"""

from __future__ import annotations

import bqplot as bq
import numpy as np

from ..legend import Legend
from .factories import figure_init, legend_dot
from .geometry import padded
from .marks import set_scale, set_xy
from .style import BLACK, EQ_SIZE, FORMULATION_COLOURS, GREEN, LEGEND_ROOM

#: Points of Hill's hyperbola between the smallest and the largest load.
CURVE_POINTS = 160
#: The current setting's dot, relative to the equilibria's size.
SETTING_SIZE = 0.9
TITLE = "Force–velocity: quick releases and Hill's hyperbola"


class ForceVelocityFigure(bq.Figure):
    """Shortening speed [m/s] just after release against the load [N] (see the module)."""

    def __init__(self, height: str = "360px", title: str = TITLE):
        sf, sv = bq.LinearScale(), bq.LinearScale()
        self.scale_load, self.scale_speed = sf, sv
        fv = {"x": sf, "y": sv}
        self.zero = bq.Lines(x=[0, 1], y=[0, 0], scales=fv, colors=["#c8c8c8"],
                             stroke_width=1, enable_hover=False)
        self.law = bq.Lines(x=[0, 1], y=[0, 0], scales=fv,
                            colors=[FORMULATION_COLOURS["evolution"]], stroke_width=2,
                            marker="circle", marker_size=14,
                            labels=["the law's quick releases (dots)"])
        self.hill = bq.Lines(x=[0, 1], y=[0, 0], scales=fv, colors=[BLACK], stroke_width=1.5,
                             line_style="dashed",
                             labels=["Hill's hyperbola (F + a)(v + b) = (F0M + a) b"])
        self.elastic = bq.Lines(x=[0, 1], y=[0, 0], scales=fv,
                                colors=[FORMULATION_COLOURS["elastic_hill"]], stroke_width=2,
                                line_style="dash_dotted",
                                labels=["elastic-Hill model: the same releases"])
        self.setting = bq.Scatter(x=[], y=[], scales=fv, colors=[GREEN], stroke=GREEN,
                                  default_size=round(SETTING_SIZE * EQ_SIZE), stroke_width=2,
                                  enable_hover=False)
        self.setting_legend = legend_dot(fv, GREEN, "the lab's load F (this run)",
                                         size=SETTING_SIZE * EQ_SIZE)
        # the law below the others: where the curves coincide their dashes show on it
        marks = [self.zero, self.law, self.elastic, self.hill, self.setting]
        axes = [bq.Axis(scale=sf, label="load F [N]", grid_lines="none", label_offset="36px",
                        tick_format=".0f"),
                bq.Axis(scale=sv, label="shortening speed v = −dLM/dt [m/s]", side="left",
                        grid_lines="dashed", tick_format=".2f", label_offset="48px")]
        figure_init(self, "ml-fig-force-velocity", title, marks, axes, height,
                    margin={"left": 72})
        self.legend = Legend([self.law, self.hill, self.elastic, self.setting_legend])
        #: the ForceVelocity drawn (None before the first)
        self.curves = None

    def draw(self, fv) -> None:
        """Draw the releases of ``fv`` (a :class:`musclelab.ForceVelocity`)."""
        self.curves = fv
        F = fv.load
        grid = np.linspace(float(F[0]), float(F[-1]), CURVE_POINTS)
        hill = -fv.hill_speed(grid)
        with self.hold_sync():
            lo, hi = padded(fv.shortening_speed, -fv.elastic_hill_speed, hill, include=[0.0])
            set_scale(self.scale_load, float(F[0]), float(F[-1]), sticky=False)
            set_scale(self.scale_speed, lo, hi + 0.3 * LEGEND_ROOM * (hi - lo), sticky=False)
            set_xy(self.zero, [float(F[0]), float(F[-1])], [0.0, 0.0])
            set_xy(self.law, F, fv.shortening_speed)
            set_xy(self.hill, grid, hill)
            set_xy(self.elastic, F, -fv.elastic_hill_speed)
        self.legend.refresh()

    def show_setting(self, load: float, speed: float | None) -> None:
        """Mark the lab's own run: its load ``load`` [N] and release speed ``speed`` (dLM/dt
        [m/s]; None where the run has none: no mark)."""
        if speed is None or not np.isfinite(speed):
            set_xy(self.setting, [], [])
        else:
            set_xy(self.setting, [float(load)], [-float(speed)])

    def setting_point(self) -> tuple[float, float] | None:
        """(F, v) of the lab's load on the figure (v the shortening speed), or None."""
        if len(self.setting.x) == 0:
            return None
        return float(self.setting.x[0]), float(self.setting.y[0])
