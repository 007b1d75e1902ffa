"""The Ankle tab (model.md §12): controls, status line, time cursor and figures, wired.

Any control change runs the setting (:func:`~.snapshot.run_setting`) and draws the run at
once; its statics (:func:`~.snapshot.complete`: the postures, the plane, the holding line, the
words) follow a moment later as a block of their own (:class:`~..schedule.Scheduler`, as the
other labs' secondary figures), each block's changes one message (:mod:`..batch`). The time
cursor (play, scrub) moves the foot and the state points. Every callback is guarded: an
exception becomes a sentence in the status line and the last valid picture stays.
"""

from __future__ import annotations

import ipywidgets as widgets

from ..access import front_end
from ..batch import channel, widget_tree
from ..controls import Scrubber, slider
from ..defaults import ACTIVATION_RANGE, ACTIVATION_TIME_RANGE, DURATION_RANGE, Range
from ..schedule import Scheduler
from ..status import Status, StatusLine
from .figures import AnkleFigures
from .snapshot import AnkleSetting, complete, run_setting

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
    defer : float or None, optional
        Seconds the statics wait after a change (None: a short delay in a running kernel, 0
        elsewhere).
    """

    kind = "ankle"
    title = "Ankle"

    def __init__(self, preset: str | None = None, *, defer: float | None = None):
        super().__init__()
        self._quiet = False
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
        #: the run on screen (its statics may still be on their way: ``snapshot`` is theirs)
        self.run = None
        self.batch, self.members = channel(), widget_tree(right)
        self.scheduler = Scheduler(self._run_block, self._statics_block, lambda control: None,
                                   self.status_line.show_error, defer=defer)
        for c in (*self.soleus.controls, *self.tibialis.controls, self.gravity,
                  self.initial_angle, self.duration):
            c.observe(self._on_setting, "value")
        self.scrubber.index.observe(self._on_time, "value")
        self.reset_button.on_click(lambda _: self.reset())
        self.update()
        self.flush()  # the first picture is complete at once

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
        """Run and draw the current setting; False (and words) if it cannot be run."""
        return self.scheduler.update()

    def flush(self) -> None:
        """Draw the statics still waiting now (tests, exports)."""
        self.scheduler.flush()

    def _run_block(self) -> bool:
        setting = self.setting()
        try:
            ankle, run = run_setting(setting)
        except Exception as exc:  # noqa: BLE001 - a callback: never a traceback on the page
            self.status_line.show_error(exc)
            return False
        self.run = run
        n = run.t.size
        with self.batch.hold(self.members):
            self.figs.draw_run(ankle, run)
            self.scrubber.set_samples(n, n - 1)
            self.figs.show_time(n - 1)
            self.scrubber.label.value = f"t = {run.t[-1]:.3f} s"
        self.scheduler.pending = (setting, ankle, run)
        return True

    def _statics_block(self, setting, ankle, run) -> None:
        snap = complete(setting, ankle, run)
        self.snapshot = snap
        with self.batch.hold(self.members):
            self.figs.draw_statics(snap)
            self.figs.show_time(int(self.scrubber.index.value))
            self.status_line.caption = setting.describe()
            self.status_line.show(Status(*snap.status_text()))

    def _on_setting(self, change) -> None:
        if not self._quiet:
            self.update()

    def _on_time(self, change) -> None:
        try:
            index = int(change["new"])
            with self.batch.hold(self.members):
                self.figs.show_time(index)
                if self.run is not None:
                    t = self.run.t
                    self.scrubber.label.value = f"t = {t[min(index, t.size - 1)]:.3f} s"
        except Exception as exc:  # noqa: BLE001 - a callback: never a traceback on the page
            self.status_line.show_error(exc)

    def reset(self) -> None:
        """Back to the starting setting."""
        self.configure(soleus=0.3, tibialis=0.1, soleus_step=None, tibialis_step=None,
                       gravity=True, initial_angle=0.0, duration=1.0)

    def configure(self, *, soleus=None, tibialis=None, soleus_step=..., tibialis_step=...,
                  gravity=None, initial_angle=None, duration=None) -> None:
        """Set several controls at once and run the result once (a tutorial's cell, reset).

        ``soleus``/``tibialis``: activation levels; ``*_step``: the time of a step from 0 [s],
        or None for a constant; ``gravity``: bool; ``initial_angle`` [deg]; ``duration`` [s].
        Values out of a slider's range are refused in words."""
        changes = []
        for muscle, level, step in ((self.soleus, soleus, soleus_step),
                                    (self.tibialis, tibialis, tibialis_step)):
            if level is not None:
                changes.append((muscle.level, float(level)))
            if step is None:
                changes.append((muscle.mode, "constant"))
            elif step is not ...:
                changes += [(muscle.mode, "step"), (muscle.step, float(step))]
        for control, value in ((self.gravity, gravity), (self.initial_angle, initial_angle),
                               (self.duration, duration)):
            if value is not None:
                changes.append((control, value if control is self.gravity else float(value)))
        for control, value in changes:
            if isinstance(value, float) and not control.min <= value <= control.max:
                raise ValueError(f"{control.description} must be within {control.min:g} to "
                                 f"{control.max:g}, got {value:g}")
        self._quiet = True
        try:
            for control, value in changes:
                control.value = value
        finally:
            self._quiet = False
        self.update()
        self.flush()

    def unfold(self) -> None:
        """A page without a kernel (the HTML export): the statics drawn now."""
        self.flush()
