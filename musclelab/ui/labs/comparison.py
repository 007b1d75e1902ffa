"""The rigid-versus-elastic lab: the evolution law and the classic Hill models side by side.

One experiment (isometric, isotonic or generic, chosen with ``experiment_kind``) is run by the
three formulations of :func:`musclelab.compare` under the same sliders; the figures overlay
them (one colour per formulation), the activation figure shows what a rigid-tendon model would
need (the thesis's phi3E), the energy figure the dissipation and stored power of each, and the
status line and the readout table give the lags and the energy balance in numbers.
"""

from __future__ import annotations

import ipywidgets as widgets

import musclelab as ml

from .. import defaults as d
from ..comparison import analyse, take_comparison
from ..controls import slider
from ..figures.activation import ActivationFigure
from ..figures.comparison import ComparisonPlane, ComparisonSpeedFigure, ComparisonTimeFigure
from ..figures.energy import EnergyFigure
from ..readout import ComparisonReadout, describe_comparison
from .base import Lab, length_slider

KINDS = ("isometric", "isotonic", "generic")
#: The experiment's own sliders, by kind (the activation, duration and parameters are shared).
KIND_CONTROLS = {"isometric": ("total_length", "initial_length"),
                 "isotonic": ("load", "initial_length"),
                 "generic": ("total_length", "final_length", "rate", "initial_length")}
TOTAL_LENGTH_WORDS = {"isometric": "total length L [mm]",
                      "generic": "initial total length L0 [mm]"}

HELP = """
<div style="font-size:12.5px;line-height:1.4">
<b>Colours</b> are formulations, the same in every figure: <span style="color:#0072B2">
evolution law</span> (the tendon elastic, the muscle speed from the state),
<span style="color:#E69F00">classic Hill with an elastic tendon</span> (the speed from Hill's
force–velocity relation), <span style="color:#CC79A7">classic Hill with a rigid tendon</span>
(dLT/dt = 0: all of dL/dt goes to the muscle; AnyBody's 3-element muscle).<br>
<b>Force–length plane.</b> The curves and the points A, B, C as in the other labs, in grey;
each formulation's path (LM(t), FT(t)) and its state at the scrubber's time.<br>
<b>Time plot.</b> Tendon force (solid, left axis) and muscle length (dashed, right axis);
dotted: the evolution law re-run with φ3E, the activation the rigid model needs (the thesis's
comparison).<br>
<b>Activations.</b> φ is the input of the run; φ3E = (FT − FPE)/(F0M·fL·fV(dL/dt)) is the
activation the rigid-tendon model needs to make the same force at the same total length;
FT/FM is the virtual activation (force needed over force available). Shaded: φ3E outside
[0, 1], where the rigid model cannot follow the run.<br>
<b>Energy.</b> D = P_int − dΨ/dt, the power dissipated (the second law asks D ≥ 0), and
dΨ/dt, the power stored in tendon and parallel element. Tick <i>without the clamp</i> to see
the evolution law's D with FCE = k (v + vmax) also below −vmax (eq. 2.9 clamps it to 0).<br>
A formulation that cannot run says why in the status line; its lines are left out.
</div>
"""


class ComparisonLab(Lab):
    """The three formulations on one experiment (model.md §9, §10)."""

    kind = "comparison"
    title = "Rigid vs elastic tendon"
    intro = ("<b>Rigid vs elastic tendon.</b> The same experiment run by the evolution law and "
             "by two classic Hill models, with an elastic and with a rigid tendon. What does "
             "the rigid-tendon assumption cost? Compare their timing (the lag), the "
             "activation a rigid-tendon model needs, and where the energy goes. In the "
             "generic experiment the muscle starts at its passive equilibrium at L0.")
    help_html = HELP
    #: (snapshot, Status) the status line was last described with (see _after_secondary)
    _described = None

    def _make_controls(self, p):
        self.experiment_kind = widgets.ToggleButtons(
            options=list(KINDS), value="isometric", description="experiment",
            tooltips=["total length held fixed", "a constant load on the tendon",
                      "total length L(t) = (L0 − L∞)·exp(−C·t) + L∞"],
            style={"description_width": "initial", "button_width": "86px"})
        self.experiment_kind.add_class("ml-experiment")
        self.total_length = length_slider(
            TOTAL_LENGTH_WORDS["isometric"], "ml-total-length",
            "total length of muscle plus tendon (mm): held fixed, or L(0) of the generic run")
        self.load = slider("load F [N]", 0.0, d.Range(0.0, 1.0, 1.0), css="ml-load", fmt=".0f",
                           tooltip="constant force on the tendon (N)")
        self.final_length = length_slider(
            "final total length L∞ [mm]", "ml-final-length", "total length in the long run (mm)")
        self.rate = slider("rate C [1/s]", 8.0, d.RATE_RANGE, css="ml-rate", fmt=".1f",
                           tooltip="how fast L(t) moves from L0 to L∞ (1/s)")
        self.initial_length = length_slider(
            "initial muscle length [mm]", "ml-initial-length",
            "muscle length at t = 0 (mm); in the generic experiment the passive equilibrium")
        self.no_clamp = widgets.Checkbox(
            value=False, description="energy figure: the evolution law also without the clamp "
            "of eq. 2.9", indent=False, style={"description_width": "initial"},
            layout=widgets.Layout(width="100%"))
        self.no_clamp.add_class("ml-no-clamp")
        controls = [self.experiment_kind, self.total_length, self.load, self.final_length,
                    self.rate, self.initial_length, self.no_clamp]
        self._show_kind()
        return controls

    def _make_figures(self) -> None:
        self.fig_force_length = ComparisonPlane()
        self.fig_time = ComparisonTimeFigure()
        self.fig_speed = ComparisonSpeedFigure()
        self.fig_activation = ActivationFigure()
        self.fig_energy = EnergyFigure()
        self.readout = ComparisonReadout()

    def secondary_figures(self) -> tuple:
        return (self.fig_time, self.fig_speed, self.fig_activation, self.fig_energy)

    def named_figures(self) -> dict:
        return {**super().named_figures(), "activation": self.fig_activation,
                "energy": self.fig_energy}

    def _figure_rows(self, with_legend) -> list:
        def pair(a, b):
            return widgets.HBox([with_legend(a, "1 1 380px"), with_legend(b, "1 1 380px")],
                                layout=widgets.Layout(width="100%", flex_flow="row wrap"))

        return [with_legend(self.fig_force_length), pair(self.fig_time, self.fig_speed),
                pair(self.fig_activation, self.fig_energy), self.readout.widget]

    # --- the experiment -------------------------------------------------------------------
    def _show_kind(self) -> None:
        """Show the sliders of the chosen experiment, hide the others."""
        kind = self.experiment_kind.value
        for name in ("total_length", "load", "final_length", "rate"):
            getattr(self, name).layout.display = None if name in KIND_CONTROLS[kind] else "none"
        if kind in TOTAL_LENGTH_WORDS:
            self.total_length.description = TOTAL_LENGTH_WORDS[kind]
        self.initial_length.disabled = kind == "generic"

    def _ranges(self, p):
        rng = d.total_length_range(p)
        return {"total_length": rng, "final_length": rng, "load": d.load_range(p),
                "initial_length": d.muscle_length_range(p)}

    @staticmethod
    def _kind_defaults(kind: str, p) -> dict:
        return {"isometric": d.isometric_defaults, "isotonic": d.isotonic_defaults,
                "generic": d.generic_defaults}[kind](p)

    def _defaults(self, p):
        values = {}
        for kind in (*(k for k in KINDS if k != self.experiment_kind.value),
                     self.experiment_kind.value):  # the chosen experiment's last: it wins
            values.update(self._kind_defaults(kind, p))
        return values

    def _on_setting(self, change) -> None:
        owner = change.get("owner")
        if owner is self.experiment_kind:
            self._show_kind()
            if self._quiet_depth == 0:  # a click: the thesis's case of that experiment
                with self._quiet():
                    for name, value in self._kind_defaults(
                            self.experiment_kind.value, self.parameter_panel.base).items():
                        getattr(self, name).value = value
        elif owner is self.no_clamp:
            self.fig_energy.show_unclamped = bool(self.no_clamp.value)
        super()._on_setting(change)

    def experiment(self, values=None):
        v = self._value
        kind = self.experiment_kind.value
        activation = self.activation_panel.profile()
        if kind == "isotonic":
            return ml.Isotonic(load=float(v(self.load, values)),
                               initial_muscle_length=d.m(v(self.initial_length, values)),
                               activation=activation)
        if kind == "generic":
            length = ml.exponential_length(d.m(v(self.total_length, values)),
                                           d.m(v(self.final_length, values)),
                                           rate=float(v(self.rate, values)))
            return ml.Generic(total_length=length, activation=activation)
        return ml.Isometric(total_length=d.m(v(self.total_length, values)),
                            initial_muscle_length=d.m(v(self.initial_length, values)),
                            activation=activation)

    def settings_words(self):
        kind = self.experiment_kind.value
        lm0 = f"LM0 = {self.initial_length.value:.1f} mm"
        if kind == "isotonic":
            words = f"isotonic, F = {self.load.value:.0f} N, {lm0}"
        elif kind == "generic":
            words = (f"generic, L0 = {self.total_length.value:.1f} mm, "
                     f"L∞ = {self.final_length.value:.1f} mm, C = {self.rate.value:.1f} 1/s")
        else:
            words = f"isometric, L = {self.total_length.value:.1f} mm, {lm0}"
        return f"{words}, {self.activation_panel.describe()}"

    # --- the run and what is drawn with it -----------------------------------------------
    def _take(self, *inputs):
        return take_comparison(*inputs)  # analysed with the figures that show it

    def _prepare(self, snap) -> None:
        analyse(snap)  # a run computed ahead: nothing left to compute when it is shown
        super()._prepare(snap)

    def _before_secondary(self, snap) -> None:
        analyse(snap)

    def _describe(self, snap):
        self._described = (snap, describe_comparison(snap))
        return self._described[1]

    def _after_draw(self, snap) -> None:
        if self.experiment_kind.value == "generic":  # the passive equilibrium it started at
            with self._quiet():
                self.initial_length.value = round(float(snap.base.muscle_length[0]), 1)

    def _after_secondary(self, snap, index: int) -> None:
        self.readout.show(snap, unclamped=bool(self.no_clamp.value))
        described = self._described
        # the status of this run still showing (not a later setting's error): now with the
        # re-run's lag and phi3E's spans
        if described is not None and described[0] is snap and \
                self.status_line.status is described[1]:
            self.status_line.show(self._describe(snap))

    def reset(self) -> None:
        with self._quiet():
            self.experiment_kind.value = "isometric"
            self.no_clamp.value = False
        super().reset()
