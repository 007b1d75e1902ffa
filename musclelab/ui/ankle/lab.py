"""The Ankle tab (model.md §12): controls, status line, time cursor and figures, wired.

Any control change computes the setting's snapshot (:func:`~.snapshot.take_ankle`) and draws
it; the time cursor (play, scrub) moves the foot and the state points. Every callback is
guarded: an exception becomes a sentence in the status line and the last valid picture stays.
"""

from __future__ import annotations

import ipywidgets as widgets

from ..access import front_end
from ..controls import Scrubber, slider
from ..defaults import ACTIVATION_RANGE, ACTIVATION_TIME_RANGE, DURATION_RANGE, Range
from ..status import Status, StatusLine
from .figures import AnkleFigures
from .snapshot import AnkleSetting, take_ankle

ANGLE_RANGE = Range(-20.0, 50.0, 1.0)  # initial angle [deg]: the range of motion
INTRO = ("<b>Ankle.</b> The soleus (blue, solid) lifts the heel and turns the toes down; the "
         "tibialis anterior (orange, dashed) turns them up. Set each one's activation and "
         "watch where the hanging foot comes to rest. The torque–angle plane shows the "
         "postures where the two muscles' torques balance; the last figure shows every pair "
         "of activations that holds that posture: moving along it is co-contraction.")


class MuscleActivation:
    """One muscle's activation: a level, constant or as a step from 0 at a time."""

    def __init__(self, key: str, words: str, level: float):
        self.mode = widgets.ToggleButtons(
            options=[("constant", "constant"), ("step", "step")], value="constant",
            description=f"{words}", tooltips=[f"{words}: φ constant in time",
                                               f"{words}: φ = 0, then the level from the step"],
            style={"description_width": "initial", "button_width": "86px"})
        self.mode.add_class(f"ml-{key}-mode")
        self.level = slider(f"{words} activation φ (0 to 1)", level, ACTIVATION_RANGE,
                            css=f"ml-{key}-activation", fmt=".2f",
                            tooltip=f"{words} activation: 0 = relaxed, 1 = fully active")
        self.step = slider(f"{words}: step at t [s]", 0.1, ACTIVATION_TIME_RANGE,
                           css=f"ml-{key}-step", fmt=".2f",
                           tooltip=f"when the {words} is switched on")
        self.box = widgets.VBox([self.mode, self.level, self.step])
        self.mode.observe(self._show, "value")
        self._show()

    @property
    def controls(self) -> tuple:
        return (self.mode, self.level, self.step)

    def _show(self, change=None) -> None:
        self.step.layout.display = None if self.mode.value == "step" else "none"

    def step_time(self):
        return float(self.step.value) if self.mode.value == "step" else None


class AnkleLab(widgets.VBox):
    """The Ankle tab: two activations on the soleus and the tibialis anterior (model.md §12).

    Parameters
    ----------
    preset : str, optional
        Not used: the ankle's two muscles are its own (``ml.Ankle()``'s presets); accepted so
        that the app builds every lab alike.
    """

    kind = "ankle"
    title = "Ankle"

    def __init__(self, preset: str | None = None):
        super().__init__()
        self.soleus = MuscleActivation("soleus", "soleus", 0.3)
        self.tibialis = MuscleActivation("tibialis", "tibialis anterior", 0.1)
        self.gravity = widgets.Checkbox(value=True, indent=False,
                                        description="gravity on the foot (seated, foot hanging)",
                                        layout=widgets.Layout(width="100%"))
        self.gravity.add_class("ml-gravity")
        self.initial_angle = slider("starting angle θ0 [deg]", 0.0, ANGLE_RANGE,
                                    css="ml-initial-angle", fmt=".0f",
                                    tooltip="the foot's angle at t = 0, plantarflexion +")
        self.duration = slider("simulated time [s]", 1.0, DURATION_RANGE, css="ml-duration",
                               fmt=".2f", tooltip="length of the run in s")
        self.reset_button = widgets.Button(description="Reset lab", icon="undo",
                                           tooltip="back to the starting setting of this lab")
        self.reset_button.add_class("ml-reset")
        self.status_line = StatusLine()
        self.status = self.status_line.widget
        self.scrubber = Scrubber()
        self.figs = AnkleFigures()
        self.access = front_end()  # names every control, announces the status line
        controls = widgets.VBox(
            [widgets.HTML(f"<div style='font-size:13px;line-height:1.4'>{INTRO}</div>"),
             self.soleus.box, self.tibialis.box, self.gravity, self.initial_angle,
             self.duration, self.reset_button],
            layout=widgets.Layout(width="360px", min_width="300px"))
        controls.add_class("ml-controls")
        # the figures in pairs that wrap below each other on a narrow page, in a column of
        # class "ml-figures" as the other labs' (the access style sheet keeps its boxes from
        # scrolling: a region a keyboard cannot reach)
        rows = []
        figs = list(self.figs.all)
        for a, b in zip(figs[::2], figs[1::2]):
            cells = [widgets.VBox([f], layout=widgets.Layout(width="auto", flex="1 1 380px"))
                     for f in (a, b)]
            rows.append(widgets.HBox(cells, layout=widgets.Layout(width="100%",
                                                                  flex_flow="row wrap")))
        right = widgets.VBox([self.status, self.scrubber.box, *rows],
                             layout=widgets.Layout(flex="1 1 600px", min_width="340px"))
        right.add_class("ml-figures")
        self.children = [widgets.HBox([controls, right],
                                      layout=widgets.Layout(flex_flow="row wrap",
                                                            width="100%"))]
        self.add_class("ml-lab-ankle")
        self.snapshot = None
        for c in (*self.soleus.controls, *self.tibialis.controls, self.gravity,
                  self.initial_angle, self.duration):
            c.observe(self._on_setting, "value")
        self.scrubber.index.observe(self._on_time, "value")
        self.reset_button.on_click(lambda _: self.reset())
        self.update()

    # --- the setting and its picture ------------------------------------------------------
    def setting(self) -> AnkleSetting:
        """The controls' setting."""
        return AnkleSetting(float(self.soleus.level.value), float(self.tibialis.level.value),
                            self.soleus.step_time(), self.tibialis.step_time(),
                            bool(self.gravity.value), float(self.initial_angle.value),
                            float(self.duration.value))

    def figures(self) -> tuple:
        """The lab's bqplot figures, in page order."""
        return self.figs.all

    def update(self) -> bool:
        """Compute and draw the current setting; False (and words) if it cannot be run."""
        try:
            snap = take_ankle(self.setting())
        except Exception as exc:  # noqa: BLE001 - a callback: never a traceback on the page
            self.status_line.show_error(exc)
            return False
        self.snapshot = snap
        self.figs.draw(snap)
        n = snap.run.t.size
        self.scrubber.set_samples(n, n - 1)
        self.figs.show_time(n - 1)
        self.scrubber.label.value = f"t = {snap.run.t[-1]:.3f} s"
        self.status_line.caption = snap.setting.describe()
        self.status_line.show(Status(*snap.status_text()))
        return True

    def _on_setting(self, change) -> None:
        self.update()

    def _on_time(self, change) -> None:
        try:
            index = int(change["new"])
            self.figs.show_time(index)
            if self.snapshot is not None:
                t = self.snapshot.run.t
                self.scrubber.label.value = f"t = {t[min(index, t.size - 1)]:.3f} s"
        except Exception as exc:  # noqa: BLE001 - a callback: never a traceback on the page
            self.status_line.show_error(exc)

    def reset(self) -> None:
        """Back to the starting setting."""
        with self.hold_trait_notifications():
            for muscle, level in ((self.soleus, 0.3), (self.tibialis, 0.1)):
                muscle.mode.value, muscle.level.value, muscle.step.value = "constant", level, 0.1
            self.gravity.value, self.initial_angle.value, self.duration.value = True, 0.0, 1.0
        self.update()

    def unfold(self) -> None:
        """Nothing is folded in this lab (the app calls it for a page without a kernel)."""
