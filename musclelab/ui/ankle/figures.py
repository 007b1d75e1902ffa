"""The Ankle lab's figures (model.md §12): the foot drawn at the time cursor, the angle, both
tendon forces, both muscles' speeds with their -vmax lines, the torque–angle plane with the
postures, and the activation plane with the line of pairs that hold the posture.

The soleus is blue and solid, the tibialis anterior orange and dashed, in every figure (never
colour alone); stable postures are filled green dots, unstable ones hollow.
"""

from __future__ import annotations

import math

import bqplot as bq
import numpy as np

from ..figures.factories import figure_init, legend_line
from ..figures.marks import set_legend_range, set_scale, set_xy
from ..figures.style import BLACK, BLUE, DARK, GREEN, GREY, LEGEND_ROOM, ORANGE

SOLEUS, TIBIALIS = {"colors": [BLUE], "line_style": "solid"}, \
    {"colors": [ORANGE], "line_style": "dashed"}
HEIGHT = "300px"
#: The torque-angle plane reaches this far beyond the range of motion [deg].
PLANE_MARGIN_DEG = 10.0
#: The drawing [m]: knee above the ankle, the heel behind it and the toes in front (the foot
#: horizontal at theta = 0), where each muscle's line meets the shank and the foot.
KNEE, HEEL, TOE = (0.0, 0.40), (-0.05, -0.02), (0.17, -0.03)
SOLEUS_TOP, SOLEUS_FOOT = (-0.03, 0.28), HEEL
TIBIALIS_TOP, TIBIALIS_FOOT = (0.03, 0.30), (0.07, 0.0)


def _axes(x, y, xlabel, ylabel):
    return [bq.Axis(scale=x, label=xlabel, grid_lines="none"),
            bq.Axis(scale=y, side="left", label=ylabel, grid_lines="none")]


def _time_figure(css, title, ylabel):
    x, y = bq.LinearScale(min=0.0, max=1.0), bq.LinearScale()
    fig = bq.Figure()
    return fig, {"x": x, "y": y}, _axes(x, y, "time t [s]", ylabel)


def rotate(point, theta: float):
    """A point of the foot turned by theta about the ankle (plantarflexion: toes down)."""
    x, y = point
    c, s = math.cos(theta), math.sin(theta)
    return x * c + y * s, -x * s + y * c


class AnkleFigures:
    """Every figure of the Ankle lab and how a snapshot and the time cursor draw on them."""

    def __init__(self):
        # --- the drawing -------------------------------------------------------------------
        sx, sy = bq.LinearScale(min=-0.22, max=0.22), bq.LinearScale(min=-0.2, max=0.44)
        sc = {"x": sx, "y": sy}
        self.shank = bq.Lines(x=[0, KNEE[0]], y=[0, KNEE[1]], scales=sc, colors=[DARK],
                              stroke_width=6, labels=["shank"])
        self.foot = bq.Lines(x=[], y=[], scales=sc, colors=[DARK], stroke_width=6,
                             fill="inside", fill_colors=[GREY], fill_opacities=[0.4],
                             labels=["foot"])
        self.soleus_line = bq.Lines(x=[], y=[], scales=sc, stroke_width=4,
                                    labels=["soleus"], display_legend=True, **SOLEUS)
        self.tibialis_line = bq.Lines(x=[], y=[], scales=sc, stroke_width=4,
                                      labels=["tibialis anterior"], display_legend=True,
                                      **TIBIALIS)
        self.joint = bq.Scatter(x=[0.0], y=[0.0], scales=sc, colors=[BLACK], default_size=60)
        self.drawing = bq.Figure()
        figure_init(self.drawing, "ml-fig-ankle-drawing", "The foot at t = 0.000 s",
                    [self.shank, self.foot, self.soleus_line, self.tibialis_line, self.joint],
                    [bq.Axis(scale=sx, visible=False),
                     bq.Axis(scale=sy, side="left", visible=False)], HEIGHT,
                    margin={"left": 10, "right": 10})
        # --- the angle ---------------------------------------------------------------------
        self.angle_fig, sc, axes = _time_figure("ml-fig-angle", "", "")
        self.angle_scales = sc
        axes[1].label = "ankle angle θ [deg] (plantarflexion +)"
        self.angle_line = bq.Lines(x=[], y=[], scales=sc, colors=[DARK], stroke_width=2.5,
                                   labels=["θ(t)"], display_legend=True)
        # two lines (its ends) and one legend entry for both
        self.range_lines = bq.Lines(x=[], y=[], scales=sc, colors=[GREY], line_style="dotted")
        self.range_legend = legend_line(sc, GREY, "range of motion", line_style="dotted",
                                        display_legend=True)
        self.angle_dot = bq.Scatter(x=[], y=[], scales=sc, colors=[BLACK], default_size=50)
        figure_init(self.angle_fig, "ml-fig-angle", "Ankle angle",
                    [self.range_lines, self.range_legend, self.angle_line, self.angle_dot],
                    axes, HEIGHT, legend_location="top")
        # --- the tendon forces -------------------------------------------------------------
        self.force_fig, sc, axes = _time_figure("ml-fig-tendon-forces", "", "")
        self.force_scales = sc
        axes[1].label = "tendon force FT [N]"
        self.force_sol = bq.Lines(x=[], y=[], scales=sc, stroke_width=2.5,
                                  labels=["soleus"], display_legend=True, **SOLEUS)
        self.force_ta = bq.Lines(x=[], y=[], scales=sc, stroke_width=2.5,
                                 labels=["tibialis anterior"], display_legend=True, **TIBIALIS)
        self.force_dots = bq.Scatter(x=[], y=[], scales=sc, colors=[BLACK], default_size=40)
        figure_init(self.force_fig, "ml-fig-tendon-forces", "Tendon forces",
                    [self.force_sol, self.force_ta, self.force_dots], axes, HEIGHT,
                    legend_location="top")
        # --- the speeds --------------------------------------------------------------------
        self.speed_fig, sc, axes = _time_figure("ml-fig-ankle-speeds", "", "")
        self.speed_scales = sc
        axes[1].label = "contraction speed v [m/s]"
        self.speed_sol = bq.Lines(x=[], y=[], scales=sc, stroke_width=2.5,
                                  labels=["soleus"], display_legend=True, **SOLEUS)
        self.speed_ta = bq.Lines(x=[], y=[], scales=sc, stroke_width=2.5,
                                 labels=["tibialis anterior"], display_legend=True, **TIBIALIS)
        # each -vmax line named where it ends (the legend keeps to the two speeds)
        self.vmax_sol = bq.Lines(x=[], y=[], scales=sc, colors=[BLUE], line_style="dotted")
        self.vmax_ta = bq.Lines(x=[], y=[], scales=sc, colors=[ORANGE],
                                line_style="dash_dotted")
        self.vmax_labels = bq.Label(x=[], y=[], text=["−vmax soleus", "−vmax tibialis"],
                                    scales=sc, colors=[DARK], default_size=11, align="end",
                                    font_weight="normal", enable_hover=False, y_offset=-7)
        self.speed_dots = bq.Scatter(x=[], y=[], scales=sc, colors=[BLACK], default_size=40)
        figure_init(self.speed_fig, "ml-fig-ankle-speeds", "Muscle speeds and −vmax",
                    [self.vmax_sol, self.vmax_ta, self.vmax_labels, self.speed_sol,
                     self.speed_ta, self.speed_dots], axes, HEIGHT,
                    legend_location="top")
        # --- the torque-angle plane --------------------------------------------------------
        x, y = bq.LinearScale(), bq.LinearScale()
        sc = {"x": x, "y": y}
        self.plane_scales = sc
        self.curve_sol = bq.Lines(x=[], y=[], scales=sc, stroke_width=2.5,
                                  labels=["soleus at rest: r FT"], display_legend=True,
                                  **SOLEUS)
        self.curve_other = bq.Lines(x=[], y=[], scales=sc, stroke_width=2.5,
                                    labels=["tibialis r FT − passive − gravity"],
                                    display_legend=True, **TIBIALIS)
        self.stable = bq.Scatter(x=[], y=[], scales=sc, colors=[GREEN], default_size=110,
                                 stroke=GREEN, stroke_width=2.5, labels=["posture, stable"],
                                 display_legend=True, names=[], display_names=True)
        self.unstable = bq.Scatter(x=[], y=[], scales=sc, colors=[GREEN], fill=False,
                                   default_size=110, stroke=GREEN, stroke_width=2.5,
                                   labels=["posture, unstable (hollow)"], display_legend=True,
                                   names=[], display_names=True)
        self.state = bq.Scatter(x=[], y=[], scales=sc, colors=[BLACK], default_size=60,
                                marker="diamond", labels=["the soleus now"],
                                display_legend=True)
        self.plane = bq.Figure()
        figure_init(self.plane, "ml-fig-torque-angle", "Torque–angle plane: postures",
                    [self.curve_other, self.curve_sol, self.stable, self.unstable, self.state],
                    _axes(x, y, "ankle angle θ [deg]", "torque [N m]"), HEIGHT,
                    legend_location="top")
        # --- the activation plane ----------------------------------------------------------
        x = bq.LinearScale(min=0.0, max=1.05)
        y = bq.LinearScale(min=0.0, max=1.05 * (1.0 + LEGEND_ROOM))
        sc = {"x": x, "y": y}
        self.hold_line = bq.Lines(x=[], y=[], scales=sc, colors=[GREEN], stroke_width=3,
                                  labels=["pairs that hold the posture"], display_legend=True)
        self.full = bq.Lines(x=[0.0, 1.0, 1.0], y=[1.0, 1.0, 0.0], scales=sc, colors=[GREY],
                             line_style="dotted", labels=["full activation (φ = 1)"],
                             display_legend=True)
        self.hold_now = bq.Scatter(x=[], y=[], scales=sc, colors=[BLACK], marker="cross",
                                   default_size=90, labels=["this setting"],
                                   display_legend=True)
        self.holding = bq.Figure()
        figure_init(self.holding, "ml-fig-holding", "The pairs of activations that hold it",
                    [self.full, self.hold_line, self.hold_now],
                    _axes(x, y, "soleus activation φ_sol", "tibialis activation φ_ta"),
                    HEIGHT, legend_location="top")
        self.snapshot = None  # the last snapshot drawn (its statics)
        self.run = None  # the run on screen

    @property
    def all(self) -> tuple:
        return (self.drawing, self.angle_fig, self.force_fig, self.speed_fig, self.plane,
                self.holding)

    # --- drawing a snapshot -----------------------------------------------------------------
    def draw(self, snap) -> None:
        """Every figure from ``snap`` (:class:`~.snapshot.AnkleSnapshot`)."""
        self.draw_run(snap.ankle, snap.run)
        self.draw_statics(snap)

    def draw_run(self, a, run) -> None:
        """The figures of the run itself: the angle, the forces, the speeds (the first
        block; the foot and the dots follow the time cursor, :meth:`show_time`)."""
        self.run = run
        t, deg = run.t, np.degrees(run.angle)
        t_end = float(t[-1]) if t[-1] > 0 else 1.0
        for scales in (self.angle_scales, self.force_scales, self.speed_scales):
            set_scale(scales["x"], 0.0, t_end, sticky=False)
        lo, hi = (math.degrees(v) for v in a.range_of_motion)
        set_xy(self.angle_line, t, deg)
        set_xy(self.range_lines, np.array([[0.0, t_end], [0.0, t_end]]),
               np.array([[lo, lo], [hi, hi]]))
        set_legend_range(self.angle_scales["y"], min(lo, float(deg.min())) - 5,
                         max(hi, float(deg.max())) + 5, sticky=False)
        set_xy(self.force_sol, t, run.soleus.tendon_force)
        set_xy(self.force_ta, t, run.tibialis.tendon_force)
        top = float(max(run.soleus.tendon_force.max(), run.tibialis.tendon_force.max(), 1.0))
        set_legend_range(self.force_scales["y"], 0.0, 1.1 * top, sticky=False)
        vs, vt = run.soleus.contraction_speed, run.tibialis.contraction_speed
        set_xy(self.speed_sol, t, vs)
        set_xy(self.speed_ta, t, vt)
        vmax_s, vmax_t = (p.max_contraction_speed for p in (a.soleus, a.tibialis))
        set_xy(self.vmax_sol, np.array([0.0, t_end]), np.array([-vmax_s, -vmax_s]))
        set_xy(self.vmax_ta, np.array([0.0, t_end]), np.array([-vmax_t, -vmax_t]))
        set_xy(self.vmax_labels, np.array([t_end, t_end]), np.array([-vmax_s, -vmax_t]))
        finite = np.concatenate([vs[np.isfinite(vs)], vt[np.isfinite(vt)]])
        low = min(float(finite.min()) if finite.size else 0.0, -max(vmax_s, vmax_t))
        high = max(float(finite.max()) if finite.size else 0.0, 0.05)
        set_legend_range(self.speed_scales["y"], 1.1 * low, 1.1 * high, sticky=False)

    def draw_statics(self, snap) -> None:
        """The torque–angle plane and the activation plane (the second block)."""
        self.snapshot = snap
        self._draw_plane(snap)
        line = snap.holding
        set_xy(self.hold_line, line.soleus_activation, line.tibialis_activation)
        phi_s, phi_t = snap.final_activations
        set_xy(self.hold_now, np.array([phi_s]), np.array([phi_t]))
        self.holding.title = (f"The pairs of activations that hold {math.degrees(line.angle):.1f}°"
                              if line.soleus_activation.size else
                              f"No pair of activations holds {math.degrees(line.angle):.1f}°")

    def _draw_plane(self, snap) -> None:
        c, a = snap.curves, snap.ankle
        span = [math.degrees(v) for v in a.angle_span]
        keep_s = np.isfinite(c.soleus_angle)
        keep_o = np.isfinite(c.other_angle)
        ds, do = np.degrees(c.soleus_angle[keep_s]), np.degrees(c.other_angle[keep_o])
        ts, to = c.soleus_torque[keep_s], c.other_torque[keep_o]
        inside_s = (ds >= span[0]) & (ds <= span[1])
        inside_o = (do >= span[0]) & (do <= span[1])
        set_xy(self.curve_sol, ds[inside_s], ts[inside_s])
        set_xy(self.curve_other, do[inside_o], to[inside_o])
        # each posture at its angle [deg] and the soleus's torque there [N m]
        at = [(math.degrees(p.angle), float(a.soleus_moment_arm_at(p.angle)) * p.soleus_force,
               p.stable) for p in snap.postures]
        for mark, stable in ((self.stable, True), (self.unstable, False)):
            x = np.array([deg for deg, _, s in at if s is stable])
            y = np.array([torque for _, torque, s in at if s is stable])
            set_xy(mark, x, y, names=[f"{v:.1f}°" for v in x])
        # the plane shows the range of motion and a margin, and the run and postures: beyond
        # the range the passive torque grows exponentially (thousands of N m at the span's
        # ends), which would flatten every curve inside it to a line
        low, high = (math.degrees(v) for v in a.range_of_motion)
        angles = np.concatenate([np.degrees(snap.run.angle), [deg for deg, _, _ in at]])
        x_lo = max(span[0], min(low - PLANE_MARGIN_DEG, float(np.nanmin(angles))))
        x_hi = min(span[1], max(high + PLANE_MARGIN_DEG, float(np.nanmax(angles))))
        within_s, within_o = (ds >= low) & (ds <= high), (do >= low) & (do <= high)
        torque = np.concatenate([snap.run.soleus.torque, ts[within_s], to[within_o],
                                 [torque for _, torque, _ in at]])
        top = float(np.nanmax(np.abs(torque))) if torque.size else 1.0
        set_scale(self.plane_scales["x"], x_lo, x_hi, sticky=False)
        set_legend_range(self.plane_scales["y"], -1.15 * top, 1.15 * top, sticky=False)

    def show_time(self, index: int) -> None:
        """The time cursor at sample ``index``: the foot, the dots, the plane's state point."""
        run = self.run
        if run is None:
            return
        i = min(max(int(index), 0), run.t.size - 1)
        theta = float(run.angle[i])
        heel, toe = rotate(HEEL, theta), rotate(TOE, theta)
        ankle_top = rotate((0.02, 0.02), theta)
        set_xy(self.foot, np.array([heel[0], ankle_top[0], toe[0], 0.0, heel[0]]),
               np.array([heel[1], ankle_top[1], toe[1], 0.0, heel[1]]))
        set_xy(self.soleus_line, np.array([SOLEUS_TOP[0], heel[0]]),
               np.array([SOLEUS_TOP[1], heel[1]]))
        ta_foot = rotate(TIBIALIS_FOOT, theta)
        set_xy(self.tibialis_line, np.array([TIBIALIS_TOP[0], ta_foot[0]]),
               np.array([TIBIALIS_TOP[1], ta_foot[1]]))
        t = float(run.t[i])
        self.drawing.title = f"The foot at t = {t:.3f} s: θ = {math.degrees(theta):.1f}°"
        set_xy(self.angle_dot, np.array([t]), np.array([math.degrees(theta)]))
        set_xy(self.force_dots, np.array([t, t]),
               np.array([run.soleus.tendon_force[i], run.tibialis.tendon_force[i]]))
        v = [run.soleus.contraction_speed[i], run.tibialis.contraction_speed[i]]
        set_xy(self.speed_dots, np.array([t, t]), np.nan_to_num(np.array(v)))
        set_xy(self.state, np.array([math.degrees(theta)]),
               np.array([float(run.soleus.torque[i])]))
