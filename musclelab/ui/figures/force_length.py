"""The force–length plane (``ml-fig-force-length``): muscle curves, load line, equilibria.

Passive, active and zero-speed muscle curves, the load line, the equilibria A, B, C, the
landmarks LM_min, LM_opt, L0M, LM_max, the dotted trajectory and the moving state point.
"""

from __future__ import annotations

import bqplot as bq
import numpy as np

from ..legend import Legend
from .factories import figure_init, legend_dot, point_scatter
from .geometry import thinned_path, vertical_lines
from .marks import PointSet, set_attrs, set_scale, set_xy
from .style import (
    BLACK,
    BLUE,
    DARK,
    EQ_SIZE,
    EQUILIBRIUM_STYLES,
    GREEN,
    GREY,
    LIGHT_GREY,
    ORANGE,
    PREDICTION,
    RED,
    STATE_SIZE,
)


def _colour(mk) -> str:
    """Green for a point inside [LM_min, LM_max] (or a rest interval), grey outside."""
    return GREEN if mk.physical or mk.interval_mm is not None else GREY


def _hollow(mk) -> bool:
    """Unstable points are drawn hollow (a rest interval counts as stable)."""
    return mk.interval_mm is None and not mk.stable


def equilibrium_points(marks) -> PointSet:
    """A :class:`PointSet` of the equilibria ``marks`` (:class:`~..snapshot.EquilibriumMark`),
    named "A 31.8 mm · stable": green inside [LM_min, LM_max], grey outside, hollow if
    unstable."""
    points = PointSet()
    for mk in marks:
        points.add(mk.length_mm, mk.force, _colour(mk), 1.0, f"{mk.text} · {mk.kind}",
                   hollow=_hollow(mk))
    return points


class ForceLengthFigure(bq.Figure):
    """Force–length plane (muscle length in mm, force in N).

    A slider move changes the load line, the dotted trajectory and ``points``, one Scatter
    holding the equilibria (with their labels, "A 31.8 mm · stable") and the state point; the
    muscle curves change only with the activation or the parameters.
    """

    def __init__(self, height: str = "470px", title: str = "Force–length plane", *,
                 passive_colour: str = BLUE, active_colour: str = ORANGE):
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
        # each curve its own dash or width as well as its colour: none is told by colour alone
        self.passive = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[passive_colour],
                                stroke_width=1.5, line_style="dashed", labels=["passive FPE(LM)"])
        self.active = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[active_colour],
                               stroke_width=1.5, line_style="dash_dotted",
                               labels=["active φ·F0M·fL(LM)"])
        self.muscle = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[BLACK], stroke_width=3,
                               labels=["muscle at v = 0: FPE + φ·F0M·fL"])
        self.load = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[RED], stroke_width=2,
                             labels=["load line"])
        self.final_load = bq.Lines(x=[0, 1], y=[0, 0], scales=xy, colors=[RED], stroke_width=2.5,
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
            *(legend_dot(xy, colour, label, fill=fill)
              for colour, fill, label in EQUILIBRIUM_STYLES),
            legend_dot(xy, DARK, "state at time t", size=STATE_SIZE * EQ_SIZE),
        ]
        marks = [self.landmark_lines, self.landmark_labels, self.passive, self.active,
                 self.muscle, self.final_load, self.load, self.rest_interval,
                 self.trajectory, *self.legend_only, self.points]
        axes = [bq.Axis(scale=sx, label="muscle length LM [mm]", grid_lines="none",
                        label_offset="36px"),
                bq.Axis(scale=sy, label="force [N]", side="left",
                        grid_lines="dashed", tick_format=".0f")]
        figure_init(self, "ml-fig-force-length", title, marks, axes, height,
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
            lx, ly = vertical_lines(xs)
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
            points = equilibrium_points(snap.marks)
            points.add(snap.muscle_length[index], snap.tendon_force[index], DARK, STATE_SIZE)
            points.freeze()
            payload = (snap.load_line_at(index), snap.prepared["trajectory"], points)
            if index != len(snap.t) - 1:
                return payload
            snap.prepared[key] = payload
        return snap.prepared[key]

    # --- predict, then see (musclelab/ui/predict_panel.py) -----------------------------------
    _prediction = None

    def answer_marks(self) -> tuple:
        """The marks that give the run away: the points (equilibria, state), the trajectory, the
        rest interval; hidden while a prediction is asked."""
        return (self.points, self.trajectory, self.rest_interval)

    def prediction_marks(self) -> tuple:
        """(marker, gap): the student's prediction, a named cross that a click on the plane
        moves (while its ``interactions`` are ``{"click": "add"}``), and the dashed line from
        it to the run's settling point. Made and added to the figure on first call (the labs
        without a prediction never send them)."""
        if self._prediction is None:
            xy = {"x": self.scale_length, "y": self.scale_force}
            gap = bq.Lines(x=[0.0, 1.0], y=[0.0, 0.0], scales=xy, colors=[PREDICTION],
                           stroke_width=2, line_style="dashed", visible=False,
                           enable_hover=False, labels=["your prediction to the answer"])
            marker = bq.Scatter(x=np.zeros(0), y=np.zeros(0), scales=xy, marker="cross",
                                colors=[PREDICTION], stroke="white", stroke_width=1,
                                default_size=170, names=[], display_names=True,
                                names_unique=False, label_display_horizontal_offset=10,
                                label_display_vertical_offset=-8, enable_hover=False,
                                labels=["your prediction"])
            self._prediction = (marker, gap)
            self.marks = [*self.marks, gap, marker]
        return self._prediction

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


