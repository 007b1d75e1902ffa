"""The shared base of the labs, :class:`Lab`: a form, a view and a scheduler, wired together.

A lab is an ``ipywidgets.VBox`` (CSS class ``ml-lab-<kind>``): on the left the experiment's
controls (its form, :mod:`..form`), the activation panel, the simulated time, the muscle
parameters, reset and export; on the right what its view shows (:mod:`..view`: status line,
scrubber, figures). Any control change calls :meth:`Lab.update`: the run of the setting (one
``ml.simulate`` + ``ml.equilibria``, :mod:`..snapshot`; the comparison lab runs three
formulations), kept by its inputs (:mod:`..cache`), drawn by the view in two blocks whose
timing is the scheduler's (:mod:`..schedule`). Every callback is guarded: an exception never
reaches the notebook, it becomes a sentence in the status line and the last valid plot stays.
"""

from __future__ import annotations

from contextlib import contextmanager

import ipywidgets as widgets

import musclelab as ml

from .. import defaults as d
from ..cache import SnapshotCache, neighbours, snapshot_key
from ..controls import ActivationControls, ParameterPanel, slider
from ..predict_panel import PredictPanel
from ..schedule import Scheduler
from ..view import LabView


class Lab(widgets.VBox):
    """Base of the labs (see the module docstring).

    A lab has a ``form`` (:class:`~..form.ExperimentForm`, the one shown), whose controls are
    also its attributes by name (``lab.total_length``); ``view`` (``lab.fig_force_length``,
    ``lab.status_line``, ... are the view's); ``scheduler``. Subclasses set ``kind``,
    ``title``, ``intro`` and ``view_class`` and implement :meth:`_make_controls`,
    :meth:`forms`, :meth:`_take` and :meth:`settings_words`.

    Parameters
    ----------
    preset : str, optional
        The muscle preset the lab starts with (a name of ``ml.PRESETS``).
    samples : int, optional
        Samples of each live run (the figures' resolution).
    defer : float or None, optional
        Seconds the redraw waits after a change (None: a short delay in a running kernel, 0
        elsewhere; 0: never deferred).
    """

    kind = ""
    title = ""
    intro = ""
    view_class = LabView

    def __init__(self, preset: str = "soleus", *, samples: int = d.LIVE_SAMPLES,
                 defer: float | None = None):
        super().__init__()
        self._quiet_depth = 0
        self.initial_preset = preset
        self.samples = int(samples)
        #: runs computed so far, by their inputs (see :mod:`..cache`)
        self.cache = SnapshotCache()
        self.parameter_panel = ParameterPanel(preset)
        self.preset = self.parameter_panel.preset
        p = self.parameter_panel.base
        self.view = self.view_class(self.kind, self.title, flush=self.flush)
        #: the controls that change the experiment, in the order shown
        self.experiment_controls = self._make_controls()
        self.activation_panel = ActivationControls()
        self.activation = self.activation_panel.level
        self.duration = slider("simulated time [s]", d.DEFAULT_DURATION, d.DURATION_RANGE,
                               css="ml-duration", fmt=".2f", tooltip="length of the run in s")
        self.reset_button = widgets.Button(description="Reset lab", icon="undo",
                                           tooltip="back to the starting setting of this lab")
        self.reset_button.add_class("ml-reset")
        #: Predict first (musclelab/ui/predict_panel.py): its panel is built when first turned on
        self.predict_toggle = widgets.ToggleButton(
            value=False, description="Predict first", icon="question",
            tooltip="Predict first: hide each new run until you have marked where the muscle "
                    "will settle, then see it beside your prediction")
        self.predict_toggle.add_class("ml-predict-toggle")
        self.predict_panel = None
        self.scheduler = Scheduler(self._update_block, self._redraw_block, self.prefetch,
                                   self.view.status_line.show_error, defer=defer)
        view = self.view
        self.status_line, self.status = view.status_line, view.status_line.widget
        self.scrubber, self.export = view.scrubber, view.export
        self.time_index, self.play = view.scrubber.index, view.scrubber.play
        self._layout()
        self.add_class(f"ml-lab-{self.kind}")
        with self._quiet():
            self._apply_preset(p)
        self._connect()
        self.update()
        self.flush()  # the first picture is complete at once

    # --- what a subclass says -------------------------------------------------------------
    def _make_controls(self) -> list:
        """Build the experiment's controls (the form, and any other); return them in order."""
        raise NotImplementedError

    def forms(self) -> tuple:
        """Every form of the lab (the one shown first)."""
        raise NotImplementedError

    def _control_rows(self) -> list:
        """The widgets above the activation panel (default: the form's controls)."""
        return [self.form.box]

    def _take(self, *inputs):
        """Compute the snapshot of ``inputs`` (see :meth:`_inputs`)."""
        raise NotImplementedError

    def settings_words(self) -> str:
        """The setting in words (the status line's first line)."""
        raise NotImplementedError

    # --- the form's controls and the view's parts as the lab's own ------------------------
    def __getattr__(self, name):
        # only for names the lab does not have: the shown form's controls by their name
        if name.startswith("_") or name == "form":
            raise AttributeError(name)
        try:
            form = self.form
        except AttributeError:  # not built yet
            form = None
        if form is not None and name in form:
            return form.control(name)
        raise AttributeError(f"{type(self).__name__!r} object has no attribute {name!r}")

    @property
    def snapshot(self):
        """The snapshot on screen (None before the first valid run)."""
        return self.view.snapshot

    @property
    def settings_text(self) -> str:
        """The setting plotted, in words, after the lab's title."""
        return self.view.settings_text

    @property
    def fig_force_length(self):
        return self.view.fig_force_length

    @property
    def fig_time(self):
        return self.view.fig_time

    @property
    def fig_speed(self):
        return self.view.fig_speed

    def figures(self) -> tuple:
        return self.view.figures()

    def secondary_figures(self) -> tuple:
        return self.view.secondary_figures()

    def named_figures(self) -> dict:
        return self.view.named_figures()

    @property
    def batch(self):
        return self.view.batch

    @property
    def batch_members(self) -> list:
        return self.view.members

    # --- layout and wiring --------------------------------------------------------------
    def _layout(self) -> None:
        header = widgets.HTML(f"<div style='font-size:13px;line-height:1.4'>{self.intro}</div>")
        # the help's text is sent when it is first opened, not with the page
        self._help_text = widgets.HTML("")
        help_box = widgets.Accordion(children=[self._help_text],
                                     titles=("How to read the figures",), selected_index=None)
        help_box.add_class("ml-help")
        help_box.observe(lambda change: change["new"] is None or self._fill_help(),
                         "selected_index")
        controls = widgets.VBox(
            [header, self.predict_toggle, *self._control_rows(), self.activation_panel.box,
             self.duration,
             self.preset, self.parameter_panel.accordion,
             widgets.HBox([self.reset_button]), widgets.HTML("<b>Export</b>"),
             self.export.box, help_box],
            layout=widgets.Layout(width="410px", min_width="340px", padding="0 12px 0 0"),
        )
        controls.add_class("ml-controls")
        self._controls_box = controls  # the prediction's panel goes under its toggle
        self.children = [widgets.HBox([controls, self.view.box],
                                      layout=widgets.Layout(width="100%", flex_flow="row wrap"))]

    def _fill_help(self) -> None:
        if not self._help_text.value:
            self._help_text.value = self.view.help_html

    def unfold(self) -> None:
        """Build what waits until it is first opened (the parameter sliders, the help's
        text): for a page without a kernel, where nothing can be built later (the HTML
        export)."""
        self.parameter_panel.sliders  # noqa: B018 - built on first use
        self._fill_help()

    @property
    def parameter_sliders(self) -> dict:
        """The muscle parameters' sliders by field name (built on first use: see
        :class:`~musclelab.ui.controls.ParameterPanel`)."""
        return self.parameter_panel.sliders

    @property
    def controls(self) -> tuple:
        """Every control that changes the run (the parameter sliders built if need be)."""
        return (*self.experiment_controls, *self.activation_panel.controls, self.duration,
                *self.parameter_sliders.values())

    def _connect(self) -> None:
        for control in (*self.experiment_controls, *self.activation_panel.controls,
                        self.duration):
            control.observe(self._on_setting, "value")
        self.parameter_panel.on_build(self._connect_parameters)
        self.preset.observe(self._on_preset, "value")
        self.reset_button.on_click(self._on_reset)
        self.predict_toggle.observe(self._on_predict_toggle, "value")
        self.time_index.observe(self._on_scrub, "value")
        self.export.csv_button.on_click(self._on_csv)
        self.export.png_button.on_click(self._on_png)
        self.export.svg_button.on_click(self._on_svg)

    @contextmanager
    def _quiet(self):
        """Change controls without triggering an update for each one."""
        self._quiet_depth += 1
        try:
            yield
        finally:
            self._quiet_depth -= 1

    def _guarded(self, action, *args) -> None:
        """Run a callback; any exception becomes a message in the status line."""
        try:
            action(*args)
        except Exception as exc:  # noqa: BLE001 - Voila hides tracebacks: show it in words
            self.status_line.show_error(exc)

    # --- callbacks ----------------------------------------------------------------------
    def _on_setting(self, change) -> None:
        if self._quiet_depth == 0:
            self._guarded(self.update)
            control = change.get("owner")
            self.scheduler.prefetch_soon(
                control if control in self.form.sliders.values() else None)

    def _connect_parameters(self, sliders) -> None:
        for control in sliders.values():
            control.observe(self._on_setting, "value")

    def _on_preset(self, change) -> None:
        if self._quiet_depth == 0:
            self._guarded(self.choose_preset, change["new"])

    def _on_reset(self, button=None) -> None:
        self._guarded(self.reset)

    def _on_predict_toggle(self, change) -> None:
        self._guarded(self._predict_first, bool(change["new"]))

    def _on_scrub(self, change) -> None:
        if self._quiet_depth == 0:
            self._guarded(self.show_time, change["new"])

    def _on_csv(self, button=None) -> None:
        self._guarded(self.export.prepare_csv)

    def _on_png(self, button=None) -> None:
        self._guarded(self.export.save_png)

    def _on_svg(self, button=None) -> None:
        self._guarded(self.export.save_svg)

    # --- actions ------------------------------------------------------------------------
    def _apply_preset(self, p) -> None:
        self.parameter_panel.load(p)
        self.parameter_panel.accordion.set_title(0, f"Muscle parameters ({p.name})")
        for form in self.forms():
            form.apply(p)

    def choose_preset(self, name: str) -> None:
        """Load preset ``name``: its parameters, ranges and default setting; then update."""
        p = ml.preset(name)
        with self._quiet():
            if self.preset.value != name:
                self.preset.value = name
            self._apply_preset(p)
        self.update()

    def reset(self) -> None:
        """Back to the starting setting of the lab (initial preset, thesis's case)."""
        with self._quiet():
            self.preset.value = self.initial_preset
            self.activation_panel.reset()
            self.duration.value = d.DEFAULT_DURATION
            self.view.follow_end()
            self._apply_preset(ml.preset(self.initial_preset))
        self.update()

    def configure(self, **values) -> None:
        """Set several controls at once (display units, by attribute name), then update once.

        ``lab.configure(total_length=423, activation=0)``; ``activation_mode="step"`` and
        ``step_time=0.1`` reach the activation panel.
        """
        panel = self.activation_panel
        aliases = {"activation_mode": panel.mode, "step_time": panel.step_time,
                   "ramp": panel.ramp}
        with self._quiet():
            for name, value in values.items():
                control = aliases.get(name) or getattr(self, name, None)
                if control is None and name in self.parameter_sliders:
                    control = self.parameter_sliders[name]
                if control is None or not hasattr(control, "value"):
                    raise ValueError(f"{type(self).__name__} has no control {name!r}")
                control.value = value
        self.update()

    def experiment(self, values=None):
        """The experiment the controls describe (SI units); raises ValueError if invalid.

        ``values`` maps sliders to values to use instead of theirs (a run computed ahead)."""
        return self.form.experiment(self.activation_panel.profile(), values)

    def update(self) -> bool:
        """Recompute the run for the current controls and redraw in place; True if the
        setting was valid. A setting outside the model leaves the last valid plot and says
        why in the status line. The figures other than the force-length plane follow at once
        or, in a kernel, a moment later (see :meth:`flush`)."""
        return self.scheduler.update()

    def flush(self) -> None:
        """Draw a redraw of the other figures that still waits, now (tests, exports)."""
        self.scheduler.flush()

    @property
    def redraw_pending(self) -> bool:
        """True while the figures other than the force-length plane wait for their redraw."""
        return self.scheduler.redraw_pending

    @property
    def defer(self):
        """Seconds the other figures wait after a change (see :class:`~..schedule.Scheduler`)."""
        return self.scheduler.defer

    @defer.setter
    def defer(self, seconds) -> None:
        self.scheduler.defer = seconds

    def defer_seconds(self) -> float:
        return self.scheduler.defer_seconds()

    def _update_block(self) -> bool:
        """The run of the setting and the first block of the view; True if valid."""
        view = self.view
        with view.held():
            try:
                snap = self.run()
                status = view.describe(snap)
            except Exception as exc:  # noqa: BLE001
                self.status_line.show_error(exc)
                return False
            try:
                with self._quiet():
                    index = view.show(snap, self.settings_words())
                    self.form.show_used(snap.result)
                    if self.predict_toggle.value and self.predict_panel is not None:
                        self.predict_panel.new_run(snap)
                self.scheduler.pending = (snap, index)
                view.show_status(status)
            except Exception as exc:  # noqa: BLE001
                self.status_line.show_error(exc)
                return False
        return True

    def _redraw_block(self, snap, index: int) -> None:
        self.view.redraw(snap, index)

    def _inputs(self, values=None) -> tuple:
        """What the run of the current setting depends on (``values``: see :meth:`experiment`):
        the arguments of ``take_snapshot``."""
        return (self.kind, self.experiment(values), self.parameter_panel.parameters(),
                float(self.duration.value), self.samples, float(self.activation.value))

    def run(self, values=None):
        """The snapshot of the current setting (``values``: see :meth:`experiment`), taken
        from the runs kept (:mod:`..cache`) or computed and kept."""
        inputs = self._inputs(values)
        key = snapshot_key(*inputs)
        snap = self.cache.get(key)
        if snap is None:
            snap = self._take(*inputs)
            self.cache.put(key, snap)
        return snap

    def prefetch(self, control) -> int:
        """Compute and keep the runs one step either side of slider ``control`` (and what the
        force-length plane sends for them), unless kept already; returns how many were
        computed. A neighbour outside the model is left out."""
        done = 0
        for value in neighbours(control):
            try:
                inputs = self._inputs({control: value})
                key = snapshot_key(*inputs)
                if key is None or key in self.cache:
                    continue
                snap = self._take(*inputs)
            except Exception:  # noqa: BLE001 - a setting outside the model: nothing to keep
                continue
            self.view.prepare(snap)
            self.cache.put(key, snap)
            done += 1
        return done

    def show_time(self, index: int) -> None:
        """Move the state point of every figure to sample ``index`` of the run shown."""
        snap = self.snapshot
        if snap is None:
            return
        index = int(min(max(index, 0), len(snap.t) - 1))
        pending = self.scheduler.pending
        if pending is not None:  # the other figures are drawn with it soon: at this index
            self.scheduler.pending = (pending[0], index)
        self.view.show_index(snap, index, secondary=pending is None)

    # --- predict, then see (musclelab/ui/predict_panel.py) -------------------------------
    @property
    def predict_first(self) -> bool:
        """True while the lab hides each new run until a prediction is made (the toggle)."""
        return bool(self.predict_toggle.value)

    @predict_first.setter
    def predict_first(self, on: bool) -> None:
        self.predict_toggle.value = bool(on)  # its observer does the rest

    def _predict_first(self, on: bool) -> None:
        if on:
            if self.predict_panel is None:
                self.predict_panel = PredictPanel(self)
            self._show_predict_panel(True)
            if self.snapshot is not None:
                self.predict_panel.ask(self.snapshot)
        elif self.predict_panel is not None:
            self._show_predict_panel(False)
            self.predict_panel.stop()
            if self.snapshot is not None:
                self.reveal(self.snapshot)

    def _show_predict_panel(self, shown: bool) -> None:
        children = [c for c in self._controls_box.children if c is not self.predict_panel.box]
        if shown:
            children.insert(children.index(self.predict_toggle) + 1, self.predict_panel.box)
        self._controls_box.children = children

    def ask(self, **values) -> None:
        """A tutorial's question: set the controls as :meth:`configure` does (none: keep the
        setting) with Predict first on, so that the run waits for the student's prediction.

        In a notebook run for a page without a kernel (the HTML export, whose kernels set
        ``musclelab.ui.app.BUILD_ALL_ENV``), nobody could press Show me: nothing changes there.

        Parameters
        ----------
        **values
            Control name -> value in display units, as for :meth:`configure`
            (``total_length=423``, ``activation=1``, ``activation_mode="step"``).
        """
        import os

        from ..app import BUILD_ALL_ENV

        if os.environ.get(BUILD_ALL_ENV, "") == "1":
            return
        self.predict_first = True
        if values:
            self.configure(**values)  # a new setting: its run is asked about
        panel = self.predict_panel
        if panel is not None and not panel.asking and self.snapshot is not None:
            panel.ask(self.snapshot)  # the same setting as before, shown already: ask again

    def reveal(self, snap) -> None:
        """Show the run ``snap`` that was hidden for a prediction: every figure redrawn, the
        status line's own words.

        Parameters
        ----------
        snap : Snapshot
            The run on screen (``lab.snapshot``; a comparison's for the comparison lab).
        """
        view = self.view
        with view.held():
            view.conceal(False)
            with self._quiet():
                index = view.show(snap, self.settings_words())
            view.show_status(view.describe(snap))
        self.scheduler.pending = (snap, index)
        self.scheduler.flush()

    def play_from_start(self) -> None:
        """Put the state point at the run's start and play the run (in the browser)."""
        self.time_index.value = 0
        self.play.value = 0
        self.play.playing = True
