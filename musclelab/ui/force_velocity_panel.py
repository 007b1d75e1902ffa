"""Hill's force–velocity curve recreated, in the lab of an experiment that releases to a load.

An experiment's description names the panels its lab shows besides the figures
(``ExperimentDescription.panels``); "force_velocity" is this one: a folded section under the
figures, "Force–velocity: Hill's curve from quick releases". Nothing of it is built before it
is first opened (the lab's page stays as light as the others): then its figure
(:class:`~.figures.force_velocity.ForceVelocityFigure`) and its caption are built and the
releases of the lab's setting computed (:func:`musclelab.force_velocity`: 50 loads, with the
evolution law and the elastic-Hill model, some 0.2 s). They are computed again when a control
that changes them moves (the held length, the initial muscle length, the release time, the
activation, the muscle), a moment after the last move in a running kernel, and only while the
section is open; the load and the simulated time change only the dot of the lab's own run.
"""

from __future__ import annotations

import asyncio
import html

import ipywidgets as widgets

import musclelab as ml

from .schedule import in_running_kernel

TITLE = "Force–velocity: Hill's curve from quick releases"
#: Inside a kernel the releases are computed this long after the last change [s]: a drag
#: computes them once, when it stops.
DELAY_S = 0.25
#: phi fL this close to 1 (and no parallel force) counts as Hill's own muscle.
COINCIDE = 1e-3


def release_inputs(experiment) -> tuple:
    """What the releases depend on: the hold and the activation (not the load)."""
    return (experiment.total_length, experiment.initial_muscle_length,
            experiment.release_time, experiment.activation)


def caption_html(fv) -> str:
    """The caption in words: where the curves coincide (phi fL = 1 at the release) and where,
    and how, they part."""
    p = fv.parameters
    vmax = p.max_contraction_speed
    head = (f"Each dot is one quick release from the lab's hold: the muscle's shortening speed "
            f"just after the release against the load. At the release LM = "
            f"{fv.muscle_length_at_release * 1e3:.1f} mm, φ = {fv.activation_at_release:.2f}, "
            f"fL = {fv.force_length_factor:.3f}: <b>φ·fL = {fv.phi_fl:.3f}</b>.")
    if abs(fv.phi_fl - 1.0) < COINCIDE and fv.passive_force < COINCIDE * p.max_isometric_force:
        body = ("Here φ·fL = 1 and the parallel element is slack: the law's releases lie on "
                "Hill's hyperbola, and the elastic-Hill model's coincide with both. Lower the "
                "activation, or hold the muscle away from LM_opt, to see them part.")
    else:
        body = (f"Hill's hyperbola is the curve for φ·fL = 1 only (it holds F0M = "
                f"{p.max_isometric_force:.0f} N). Both formulations' releases cross zero speed "
                f"at the isometric force FPE + φ·F0M·fL = {fv.isometric_force:.0f} N. They part at "
                f"light loads: with no load the law shortens at φ·fL·vmax = "
                f"{fv.phi_fl * vmax:.3f} m/s, while the elastic-Hill model, whose a is scaled "
                f"by φ·fL, keeps vmax = {vmax:.3f} m/s.")
        if fv.passive_force >= COINCIDE * p.max_isometric_force:
            body += (f" The parallel element holds FPE = {fv.passive_force:.0f} N of the load: "
                     "the muscle's curves start there.")
    if fv.refused:
        body += (f" {len(fv.refused)} release(s) could not run and are left out; the first: "
                 f"{html.escape(fv.refused[0])}")
    return (f"<div style='font-size:12.5px;line-height:1.4;padding:4px 8px 0 8px'>{head} "
            f"{body}</div>")


class ForceVelocityPanel:
    """The folded force–velocity section of ``lab`` (see the module docstring).

    ``box`` is its widget (an Accordion, CSS class ``ml-force-velocity``); ``figure`` and
    ``caption`` exist once it has been opened (or :meth:`build` called); ``curves`` is the
    :class:`musclelab.ForceVelocity` drawn; ``computed`` counts the computations.
    """

    def __init__(self, lab, *, delay: float | None = None):
        self.lab = lab
        self.delay = delay
        self.figure = None
        self.caption = None
        self.curves = None
        self.computed = 0
        self._key = None
        self._snap = None
        self._timer = None
        self._content = widgets.VBox([widgets.HTML(
            "<p style='color:#555'>Opening this section runs the lab's quick release to 50 "
            "loads…</p>")])
        self.box = widgets.Accordion(children=[self._content], titles=(TITLE,),
                                     selected_index=None)
        self.box.add_class("ml-force-velocity")
        self.box.observe(self._on_open, "selected_index")

    @property
    def is_open(self) -> bool:
        return self.box.selected_index == 0

    def open(self) -> None:
        """Unfold the section (built and drawn then)."""
        self.box.selected_index = 0

    def build(self) -> None:
        """Build the figure and the caption and draw the lab's setting, if not yet done."""
        if self.figure is None:
            from .figures.force_velocity import ForceVelocityFigure

            self.figure = ForceVelocityFigure()
            self.caption = widgets.HTML("")
            self.caption.add_class("ml-fv-caption")
            self._content.children = [self.figure.legend.widget, self.figure, self.caption]
        if self._snap is not None:
            self._draw(self._snap)

    def show(self, snap) -> None:
        """The lab shows ``snap``: move the dot of its run; compute the releases again if the
        section is open and the hold changed (at once, or a moment later in a kernel)."""
        self._snap = snap
        if not self.is_open or self.figure is None:
            return
        if self._key_of(snap) == self._key:
            self._mark(snap)
            return
        delay = self.delay if self.delay is not None else (
            DELAY_S if in_running_kernel() else 0.0)
        if delay <= 0.0:
            self._draw(snap)
            return
        self._mark(snap)
        if self._timer is not None:
            self._timer.cancel()
        self._timer = asyncio.get_running_loop().call_later(delay, self._on_timer)

    def _on_timer(self) -> None:
        self._timer = None
        try:
            self._draw(self._snap)
        except Exception as exc:  # noqa: BLE001 - it would reach the event loop: say it
            self.caption.value = (f"<p>The releases could not be computed: "
                                  f"{html.escape(str(exc))}</p>")

    def _on_open(self, change) -> None:
        if change["new"] == 0:
            try:
                self.build()
            except Exception as exc:  # noqa: BLE001 - a callback: never a traceback
                self._content.children = [widgets.HTML(
                    f"<p>The force–velocity curve could not be drawn: "
                    f"{html.escape(type(exc).__name__)}: {html.escape(str(exc))}</p>")]

    @staticmethod
    def _key_of(snap):
        return (snap.parameters, *release_inputs(snap.experiment))

    def _draw(self, snap) -> None:
        key = self._key_of(snap)
        if key != self._key:
            L, LM0, tr, activation = release_inputs(snap.experiment)
            try:
                fv = ml.force_velocity(snap.parameters, L, LM0, tr, activation=activation)
            except ValueError as err:
                self._key = key
                self.caption.value = (f"<div>No force–velocity curve for this hold: "
                                      f"{html.escape(str(err))}</div>")
                return
            self.computed += 1
            self._key = key
            self.curves = fv
            self.figure.draw(fv)
            self.caption.value = caption_html(fv)
        self._mark(snap)

    def _mark(self, snap) -> None:
        measure = snap.result.measures.get("release_speed")
        self.figure.show_setting(snap.experiment.load,
                                 None if measure is None else measure.value)
