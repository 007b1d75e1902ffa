"""The rigid-versus-elastic lab: the evolution law and the classic Hill models side by side.

One experiment, chosen with ``experiment_kind`` among those of ``ml.EXPERIMENTS`` (each with
its own form, built from its description: the chosen one is shown, and keeps its values while
another is chosen), is run by the three formulations of :func:`musclelab.compare` under the
same sliders; the view (:mod:`..comparison_view`) overlays them, one colour per formulation.
"""

from __future__ import annotations

import ipywidgets as widgets

import musclelab as ml

from ..comparison import take_comparison
from ..comparison_view import ComparisonView
from ..form import ExperimentForm
from .base import Lab


class ComparisonLab(Lab):
    """The three formulations on one experiment (model.md §9, §10).

    Parameters
    ----------
    preset : str, optional
        The muscle preset the lab starts with (a name of ``ml.PRESETS``).
    samples : int, optional
        Samples of each live run.
    defer : float or None, optional
        Seconds the redraw waits after a change (None: a short delay in a running kernel, 0
        elsewhere; 0: never deferred).
    """

    kind = "comparison"
    title = "Rigid vs elastic tendon"
    intro = ("<b>Rigid vs elastic tendon.</b> The same experiment run by the evolution law and "
             "by two classic Hill models, with an elastic and with a rigid tendon. What does "
             "the rigid-tendon assumption cost? Compare their timing (the lag), the "
             "activation a rigid-tendon model needs, and where the energy goes.")
    view_class = ComparisonView

    def _make_controls(self) -> list:
        experiments = list(ml.EXPERIMENTS.values())
        #: the form of every experiment, by name
        self.experiment_forms = {d.name: ExperimentForm(d) for d in experiments}
        self.experiment_kind = widgets.ToggleButtons(
            options=[(d.title, d.name) for d in experiments], value=experiments[0].name,
            description="experiment", tooltips=[d.summary for d in experiments],
            style={"description_width": "initial", "button_width": "86px"})
        self.experiment_kind.add_class("ml-experiment")
        self._form_box = widgets.VBox([self.form.box], layout=widgets.Layout(width="100%"))
        self.experiment_kind.observe(self._show_form, "value")
        self.no_clamp = widgets.Checkbox(
            value=False, description="energy figure: the evolution law also without the clamp "
            "of eq. 2.9", indent=False, style={"description_width": "initial"},
            layout=widgets.Layout(width="100%"))
        self.no_clamp.add_class("ml-no-clamp")
        return [self.experiment_kind,
                *(c for form in self.experiment_forms.values() for c in form.controls),
                self.no_clamp]

    @property
    def form(self) -> ExperimentForm:
        """The chosen experiment's form."""
        return self.experiment_forms[self.experiment_kind.value]

    @property
    def fig_activation(self):
        return self.view.fig_activation

    @property
    def fig_energy(self):
        return self.view.fig_energy

    @property
    def readout(self):
        return self.view.readout

    def forms(self) -> tuple:
        return (self.form, *(f for f in self.experiment_forms.values() if f is not self.form))

    def _control_rows(self) -> list:
        return [self.experiment_kind, self._form_box, self.no_clamp]

    def _show_form(self, change=None) -> None:
        """Only the chosen experiment's form on the page."""
        self._form_box.children = [self.form.box]

    def _on_setting(self, change) -> None:
        if change.get("owner") is self.no_clamp:
            self.view.fig_energy.show_unclamped = bool(self.no_clamp.value)
        super()._on_setting(change)

    def settings_words(self) -> str:
        words = (self.form.description.name, self.form.words(),
                 self.activation_panel.describe())
        return ", ".join(w for w in words if w)

    def _take(self, *inputs):
        return take_comparison(*inputs)  # analysed with the figures that show it

    def reset(self) -> None:
        with self._quiet():
            self.experiment_kind.value = self.experiment_kind.options[0][1]
            self.no_clamp.value = False
        super().reset()
