"""What the rigid-versus-elastic lab shows (:class:`ComparisonView`): the three formulations
overlaid in five figures, the status line's lags and the readout table.

The force-length plane, time and speed figures of :mod:`.figures.comparison`, the activation
figure (the thesis's phi3E) and the energy figure; the rigid-tendon analysis they show
(:func:`.comparison.analyse`) is computed with them, in the second block, after which the
status line adds the re-run's lag (unless a later setting's error shows by then).
"""

from __future__ import annotations

from .comparison import analyse
from .figures.activation import ActivationFigure
from .figures.comparison import ComparisonPlane, ComparisonSpeedFigure, ComparisonTimeFigure
from .figures.energy import EnergyFigure
from .figures.style import FORMULATION_COLOURS, FORMULATION_MARKERS
from .readout import ComparisonReadout, describe_comparison
from .view import LabView, pair, with_legend

#: A formulation's name in the help, underlined in its colour (text in that colour would fall
#: below WCAG AA's contrast), after its marker.
_NAMED = "<span style='color:{0}'>{2}</span> <span style='border-bottom:3px solid {0}'>{1}</span>"


def _named(name: str, words: str) -> str:
    return _NAMED.format(FORMULATION_COLOURS[name], words, FORMULATION_MARKERS[name])


HELP = """
<div style="font-size:12.5px;line-height:1.4">
<b>Colours and markers</b> are formulations, the same in every figure (the markers ●, ■, ▲
along each line): """ + _named("evolution", "evolution law") + """ (the tendon elastic, the
muscle speed from the state), """ + _named(
    "elastic_hill", "classic Hill with an elastic tendon") + """ (the
speed from Hill's force–velocity relation), """ + _named(
    "rigid_hill", "classic Hill with a rigid tendon") + """
(dLT/dt = 0: all of dL/dt goes to the muscle; AnyBody's 3-element muscle).<br>
<b>Force–length plane.</b> The curves and the points A, B, C as in the other labs, in grey;
each formulation's path (LM(t), FT(t)) and its state at the scrubber's time.<br>
<b>Time plot.</b> Tendon force (solid, left axis) and muscle length (dashed, right axis);
dotted: the evolution law re-run with φ3E, the activation the rigid model needs (the thesis's
comparison).<br>
<b>Activations.</b> φ (solid) is the input of the run; φ3E = (FT − FPE)/(F0M·fL·fV(dL/dt))
(dash-dotted) is the activation the rigid-tendon model needs to make the same force at the same
total length; FT/FM (dashed) is the virtual activation (force needed over force available);
dotted, the other way round: the activation the evolution law needs to follow the rigid
model's run. Shaded: φ3E outside [0, 1], where the rigid model cannot follow the run.<br>
<b>Energy.</b> D = P_int − dΨ/dt, the power dissipated (the second law asks D ≥ 0), and
dΨ/dt, the power stored in tendon and parallel element. Tick <i>without the clamp</i> to see
the evolution law's D with FCE = k (v + vmax) also below −vmax (eq. 2.9 clamps it to 0).<br>
A formulation that cannot run says why in the status line; its lines are left out.
</div>
"""


class ComparisonView(LabView):
    """The five figures of the three formulations, the status line and the readout table."""

    help_html = HELP
    #: (snapshot, Status) the status line was last described with (see redraw)
    _described = None

    def _make_figures(self) -> None:
        self.fig_force_length = ComparisonPlane()
        self.fig_time = ComparisonTimeFigure()
        self.fig_speed = ComparisonSpeedFigure()
        self.fig_activation = ActivationFigure()
        self.fig_energy = EnergyFigure()
        self.readout = ComparisonReadout()

    def _rows(self) -> list:
        return [with_legend(self.fig_force_length), pair(self.fig_time, self.fig_speed),
                pair(self.fig_activation, self.fig_energy), self.readout.widget]

    def secondary_figures(self) -> tuple:
        return (self.fig_time, self.fig_speed, self.fig_activation, self.fig_energy)

    def answer_widgets(self) -> tuple:
        return (self.readout.widget,)

    def named_figures(self) -> dict:
        return {**super().named_figures(), "activation": self.fig_activation,
                "energy": self.fig_energy}

    def describe(self, snap):
        self._described = (snap, describe_comparison(snap))
        return self._described[1]

    def prepare(self, snap) -> None:
        analyse(snap)  # a run computed ahead: nothing left to compute when it is shown
        super().prepare(snap)

    def _redraw(self, snap, index: int) -> None:
        analyse(snap)
        super()._redraw(snap, index)
        self.readout.show(snap, unclamped=self.fig_energy.show_unclamped)
        described = self._described
        # the status of this run still showing (not a later setting's error): now with the
        # re-run's lag and phi3E's spans
        if described is not None and described[0] is snap and \
                self.status_line.status is described[1]:
            self.status_line.show(self.describe(snap))
