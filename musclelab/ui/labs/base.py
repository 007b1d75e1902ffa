"""The shared base of the labs, :class:`Lab`: controls, figures, status, scrubber, export.

A lab is an ``ipywidgets.VBox`` (CSS class ``ml-lab-<kind>``) holding its controls, its
figures (the force-length plane, time and speed; the comparison lab has two more), the status
line, the time scrubber and the export buttons, all reachable as attributes
(``lab.total_length``, ``lab.fig_force_length``, ``lab.status``, ...). Any control change calls
:meth:`Lab.update`: one ``ml.simulate`` + ``ml.equilibria`` (see :mod:`..snapshot`; the
comparison lab's :meth:`Lab._take` runs three formulations), then the marks are updated in
place, the force-length plane first. What the plane and the status line change leaves in one
message (:mod:`..batch`), and the other figures in a second one.
Inside a kernel that second one follows SECONDARY_DELAY_S later (one redraw with the latest run,
however many changes came meanwhile), so that the browser draws the force-length plane in its
next frame; :meth:`Lab.flush` draws them at once, and without a running event loop (headless
tests, scripts) they are drawn at once anyway. The runs one slider step either side are
computed ahead (:mod:`..cache`). Every callback is guarded, the deferred redraw too: an exception
never reaches the notebook, it becomes a sentence in the status line and the last valid plot
stays.
"""

from __future__ import annotations

import asyncio
import time
from collections import deque
from contextlib import contextmanager

import ipywidgets as widgets

import musclelab as ml

from .. import defaults as d
from ..batch import channel, widget_tree
from ..cache import SnapshotCache, neighbours, snapshot_key
from ..controls import (
    ActivationControls,
    ParameterPanel,
    Scrubber,
    set_range,
    slider,
)
from ..export import ExportPanel
from ..figures import ForceLengthFigure, SpeedFigure, TimeFigure
from ..snapshot import take_snapshot
from ..status import StatusLine, describe

HELP = """
<div style="font-size:12.5px;line-height:1.4">
<b>Force–length plane.</b> Black: what the muscle can hold at zero speed, the passive parallel
element (blue) plus the active element at the current activation (orange). Red: the load the
tendon puts on the muscle. Where they cross the muscle can rest: the points A, B, C.
A <b>filled</b> point is stable (a small push dies out), a <b>hollow</b> one unstable (the muscle
runs away from it), a <b>grey</b> one lies outside [LM_min, LM_max], where the contractile
element makes almost no force. The dotted line is the run (LM(t), FT(t)), the dark dot the
state at the time of the scrubber.<br>
<b>Time plot.</b> Tendon force and the force the muscle can deliver (left axis), muscle length
and tendon stretch (right axis). Dashed lines mark events.<br>
<b>Speeds.</b> The muscle cannot shorten faster than vmax: at −vmax the contractile element
gives no force at all (shaded).
</div>
"""


#: Inside a kernel the time and speed figures are redrawn this long after a change [s]: their
#: message then reaches the browser after the force-length plane's has been handled, so that
#: the plane is drawn in the next animation frame (bench_ui.py: 4 ms did better than 20 ms, and
#: better for the plane than one message for all three figures; README); a fast drag redraws
#: the time and speed figures about every SECONDARY_DELAY_S.
SECONDARY_DELAY_S = 0.004
#: Inside a kernel, the runs one step either side of the slider just moved are computed this
#: long after the move [s] (when the browser has drawn it), so that an arrow key finds its run
#: ready (see .cache).
PREFETCH_DELAY_S = 0.03


def _in_running_kernel() -> bool:
    """True inside an IPython kernel whose event loop is running (Voila, JupyterLab); not in
    scripts and tests, whose runs are never computed ahead."""
    try:
        from ipykernel.kernelbase import Kernel
    except ImportError:
        return False
    if not Kernel.initialized():
        return False
    try:
        asyncio.get_running_loop()
    except RuntimeError:
        return False
    return True


class Lab(widgets.VBox):
    """Base of the labs: controls, figures, status, scrubber, export.

    Subclasses set ``kind``, ``title`` and ``intro`` and implement ``_make_controls``,
    ``_ranges``, ``_defaults``, ``experiment`` and ``settings_words``. A lab with other
    figures or another run (the rigid-versus-elastic lab) overrides ``_make_figures``,
    ``_figure_rows``, ``_take``, ``_describe``, ``_before_secondary`` and
    ``_after_secondary``.
    """

    kind = ""
    title = ""
    intro = ""
    help_html = HELP

    def __init__(self, preset: str = "soleus", *, samples: int = d.LIVE_SAMPLES,
                 defer: float | None = None):
        super().__init__()
        self._quiet_depth = 0
        #: seconds the time and speed figures wait after a change (see :meth:`flush`); None:
        #: SECONDARY_DELAY_S when an event loop runs (a kernel), else 0; 0: never deferred
        self.defer = defer
        self._pending = None  # (snapshot, index) the time and speed figures have yet to show
        self._timer = None
        #: runs computed so far, by their inputs (see :mod:`.cache`)
        self.cache = SnapshotCache()
        self._prefetch_timer = None
        self.initial_preset = preset
        self.samples = int(samples)
        self.snapshot = None
        #: kernel-side seconds of the most recent updates (solve + equilibria + marks)
        self.update_times: deque = deque(maxlen=2000)
        self.last_update_seconds = float("nan")
        self.secondary_times: deque = deque(maxlen=2000)
        self.last_secondary_seconds = float("nan")
        self._scrub_time = None  # None: the state point follows the end of the run

        self.parameter_panel = ParameterPanel(preset)
        self.preset = self.parameter_panel.preset
        self.parameter_sliders = self.parameter_panel.sliders
        p = self.parameter_panel.base
        self.experiment_controls = self._make_controls(p)
        self.activation_panel = ActivationControls()
        self.activation = self.activation_panel.level
        self.duration = slider("simulated time [s]", d.DEFAULT_DURATION, d.DURATION_RANGE,
                               css="ml-duration", fmt=".2f", tooltip="length of the run in s")
        self.reset_button = widgets.Button(description="Reset lab", icon="undo",
                                           tooltip="back to the starting setting of this lab")
        self.reset_button.add_class("ml-reset")

        #: the setting of the run on screen, in words; the status line shows it on its first
        #: line (the figure titles stay fixed: a title change costs the browser a relayout)
        self.settings_text = ""
        self._make_figures()
        self.status_line = StatusLine()
        self.status = self.status_line.widget
        self.scrubber = Scrubber()
        self.time_index = self.scrubber.index
        self.play = self.scrubber.play
        self.export = ExportPanel(self)

        self._layout()
        self.add_class(f"ml-lab-{self.kind}")
        #: the widgets whose changes leave together, as one message (see .batch): the figures'
        #: column (status line, scrubber, legends, figures with their marks)
        self.batch = channel()
        self.batch_members = widget_tree(self._figures_box)
        with self._quiet():
            self._apply_preset(p)
        self._connect()
        self.update()
        self.flush()  # the first picture is complete at once

    # --- subclass hooks -----------------------------------------------------------------
    def _make_controls(self, p) -> list:
        raise NotImplementedError

    def _make_figures(self) -> None:
        """The figures: ``fig_force_length`` first (the primary message), then those of
        :meth:`secondary_figures`."""
        self.fig_force_length = ForceLengthFigure()
        self.fig_time = TimeFigure()
        self.fig_speed = SpeedFigure()

    def secondary_figures(self) -> tuple:
        """The figures drawn after the force-length plane, in the second message."""
        return (self.fig_time, self.fig_speed)

    def _figure_rows(self, with_legend) -> list:
        """The figures (each ``with_legend(fig, flex)``) below the status line and scrubber."""
        return [with_legend(self.fig_force_length),
                widgets.HBox([with_legend(self.fig_time, "1 1 380px"),
                              with_legend(self.fig_speed, "1 1 380px")],
                             layout=widgets.Layout(width="100%", flex_flow="row wrap"))]

    def _take(self, *inputs):
        """Compute the snapshot of ``inputs`` (see :meth:`_inputs`)."""
        return take_snapshot(*inputs)

    def _prepare(self, snap) -> None:
        """Work out ahead what the force-length plane sends for ``snap`` (a run computed
        ahead then leaves no work for the update)."""
        self.fig_force_length.payload(snap, len(snap.t) - 1)

    def _describe(self, snap):
        """The status line's :class:`~..status.Status` for ``snap``."""
        return describe(snap)

    def _before_secondary(self, snap) -> None:
        """Hook: what the time and speed figures need beyond the run (the comparison lab's
        rigid-tendon analysis), computed as they are drawn."""

    def _after_secondary(self, snap, index: int) -> None:
        """Hook: drawn with the time and speed figures (the comparison lab's readout)."""

    def _ranges(self, p) -> dict:
        raise NotImplementedError

    def _defaults(self, p) -> dict:
        raise NotImplementedError

    def experiment(self, values=None):
        """The experiment the controls describe (SI units); raises ValueError if invalid.

        ``values`` maps controls to values to use instead of theirs (a run computed ahead)."""
        raise NotImplementedError

    @staticmethod
    def _value(control, values):
        """``control``'s value, or the one ``values`` gives it."""
        return values[control] if values and control in values else control.value

    def settings_words(self) -> str:
        raise NotImplementedError

    # --- layout and wiring --------------------------------------------------------------
    def _layout(self) -> None:
        header = widgets.HTML(f"<div style='font-size:13px;line-height:1.4'>{self.intro}</div>")
        help_box = widgets.Accordion(children=[widgets.HTML(self.help_html)],
                                     titles=("How to read the figures",), selected_index=None)
        controls = widgets.VBox(
            [header, *self.experiment_controls, self.activation_panel.box, self.duration,
             self.preset, self.parameter_panel.accordion,
             widgets.HBox([self.reset_button]), widgets.HTML("<b>Export</b>"),
             self.export.box, help_box],
            layout=widgets.Layout(width="410px", min_width="340px", padding="0 12px 0 0"),
        )
        controls.add_class("ml-controls")
        def with_legend(fig, flex=None):
            # the figure's legend is HTML above it (see .legend)
            return widgets.VBox([fig.legend.widget, fig],
                                layout=widgets.Layout(width="100%" if flex is None else "auto",
                                                      flex=flex))

        figures = widgets.VBox(
            [self.status, self.scrubber.box, *self._figure_rows(with_legend)],
            layout=widgets.Layout(flex="1 1 600px", min_width="340px"),
        )
        figures.add_class("ml-figures")
        self._figures_box = figures
        self.children = [widgets.HBox([controls, figures],
                                      layout=widgets.Layout(width="100%", flex_flow="row wrap"))]

    @property
    def controls(self) -> tuple:
        """Every control that changes the run."""
        return (*self.experiment_controls, *self.activation_panel.controls, self.duration,
                *self.parameter_sliders.values())

    def _connect(self) -> None:
        for control in self.controls:
            control.observe(self._on_setting, "value")
        self.preset.observe(self._on_preset, "value")
        self.reset_button.on_click(self._on_reset)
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
            self._schedule_prefetch(change.get("owner"))

    def _on_preset(self, change) -> None:
        if self._quiet_depth == 0:
            self._guarded(self.choose_preset, change["new"])

    def _on_reset(self, button=None) -> None:
        self._guarded(self.reset)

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
        for name, rng in self._ranges(p).items():
            set_range(getattr(self, name), rng)
        for name, value in self._defaults(p).items():
            getattr(self, name).value = value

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
            self._scrub_time = None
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

    def update(self) -> bool:
        """Recompute the run for the current controls and redraw in place.

        Returns True if the setting was valid. A setting outside the model leaves the last
        valid plot and says why in the status line. The kernel-side time is stored in
        ``last_update_seconds`` (and ``update_times``): the run and the force-length plane;
        the redraw of the other figures (deferred in a kernel, see ``defer_seconds``, a block
        of work of its own) in ``last_secondary_seconds`` (and ``secondary_times``).
        """
        start = time.perf_counter()
        ok = False
        with self.batch.hold(self.batch_members):
            try:
                snap = self.run()
                status = self._describe(snap)
            except Exception as exc:  # noqa: BLE001
                self.status_line.show_error(exc)
            else:
                try:
                    self._draw(snap)
                    self.status_line.show(status)
                    ok = True
                except Exception as exc:  # noqa: BLE001
                    self.status_line.show_error(exc)
        self.last_update_seconds = time.perf_counter() - start
        self.update_times.append(self.last_update_seconds)
        if self._pending is not None:
            self._schedule_secondary()  # the time and speed figures: a message of their own
        return ok

    def _inputs(self, values=None) -> tuple:
        """What the run of the current setting depends on (``values``: see :meth:`experiment`):
        the arguments of ``take_snapshot``."""
        return (self.kind, self.experiment(values), self.parameter_panel.parameters(),
                float(self.duration.value), self.samples, float(self.activation.value))

    def run(self, values=None):
        """The snapshot of the current setting (``values``: see :meth:`experiment`), taken
        from the runs kept (:mod:`.cache`) or computed and kept."""
        inputs = self._inputs(values)
        key = snapshot_key(*inputs)
        snap = self.cache.get(key)
        if snap is None:
            snap = self._take(*inputs)
            self.cache.put(key, snap)
        return snap

    # --- runs computed ahead --------------------------------------------------------------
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
            self._prepare(snap)
            self.cache.put(key, snap)
            done += 1
        return done

    def _schedule_prefetch(self, control) -> None:
        """Inside a running kernel, prefetch ``control``'s neighbours PREFETCH_DELAY_S from
        now (after the browser has drawn this update); a newer change reschedules it."""
        if self._prefetch_timer is not None:
            self._prefetch_timer.cancel()
            self._prefetch_timer = None
        if not isinstance(control, (widgets.FloatSlider, widgets.IntSlider)) or \
                control not in self.experiment_controls or not _in_running_kernel():
            return
        loop = asyncio.get_running_loop()
        self._prefetch_timer = loop.call_later(PREFETCH_DELAY_S, self._on_prefetch, control)

    def _on_prefetch(self, control) -> None:
        self._prefetch_timer = None
        try:
            self.prefetch(control)
        except Exception:  # noqa: BLE001 - never reaches the event loop; nothing was shown
            pass

    def _draw(self, snap) -> None:
        self.snapshot = snap
        index = self._index_for(snap)
        # The force-length plane's load line and points first: they are what the student
        # watches while dragging, and what a slider move changes (two messages, sent before
        # anything else so that the browser draws them in one frame). The rest of the plane
        # (scales, curves, legend) rarely changes.
        self.fig_force_length.show_state(snap, index)
        self.fig_force_length.draw(snap)
        self._show_settings(self.settings_words())
        with self._quiet():
            self.scrubber.set_samples(len(snap.t), index)
        self.scrubber.label.value = f"t = {snap.t[index]:.3f} s"
        self.export.invalidate(snap)
        self._after_draw(snap)
        self._pending = (snap, index)

    # --- the time and speed figures: drawn at once, or a moment later ----------------------
    def defer_seconds(self) -> float:
        """How long the time and speed figures wait after a change: ``defer`` if set, else
        SECONDARY_DELAY_S inside a running event loop (a kernel) and 0 outside one."""
        if self.defer is not None:
            return max(float(self.defer), 0.0)
        return SECONDARY_DELAY_S if _in_running_kernel() else 0.0

    def _schedule_secondary(self) -> None:
        """Redraw the time and speed figures now, or schedule one redraw with the latest run.

        While a redraw is scheduled, further changes only replace the run it will show, so a
        fast drag redraws them at most once per ``defer_seconds()`` (and never later than
        that after the last change)."""
        delay = self.defer_seconds()
        try:
            loop = asyncio.get_running_loop() if delay > 0.0 else None
        except RuntimeError:  # no event loop to wait in: draw now
            loop = None
        if loop is None:
            self.flush()
            return
        if self._timer is None:
            self._timer = loop.call_later(delay, self._on_timer)

    def _on_timer(self) -> None:
        self._timer = None
        self._guarded(self._draw_secondary)  # an exception here would reach the event loop

    @property
    def redraw_pending(self) -> bool:
        """True while the time and speed figures wait for a deferred redraw."""
        return self._pending is not None

    def flush(self) -> None:
        """Draw a deferred redraw of the time and speed figures now (tests, exports)."""
        if self._timer is not None:
            self._timer.cancel()
            self._timer = None
        self._draw_secondary()

    def _draw_secondary(self) -> None:
        if self._pending is None:
            return
        start = time.perf_counter()
        snap, index = self._pending
        self._pending = None
        with self.batch.hold(self.batch_members):
            self._before_secondary(snap)
            for fig in self.secondary_figures():
                fig.draw(snap)
                fig.show_state(snap, index)
            self._after_secondary(snap, index)
        self.last_secondary_seconds = time.perf_counter() - start
        self.secondary_times.append(self.last_secondary_seconds)

    def _show_settings(self, words: str) -> None:
        """The setting plotted, in words: first line of the status line (sent with its next
        message), and the title of an exported force-length figure."""
        self.settings_text = f"{self.title}: {words}"
        self.status_line.caption = self.settings_text

    def _after_draw(self, snap) -> None:
        """Hook for subclasses (the generic lab shows the initial length it used)."""

    def _index_for(self, snap) -> int:
        n = len(snap.t)
        if self._scrub_time is None or n < 2:
            return n - 1
        dt = (snap.t[-1] - snap.t[0]) / (n - 1)
        return int(min(max(round(self._scrub_time / dt), 0), n - 1)) if dt > 0 else n - 1

    def show_time(self, index: int) -> None:
        """Move the state point of every figure to sample ``index`` of the run shown."""
        snap = self.snapshot
        if snap is None:
            return
        index = int(min(max(index, 0), len(snap.t) - 1))
        self._scrub_time = None if index == len(snap.t) - 1 else float(snap.t[index])
        with self.batch.hold(self.batch_members):
            self._show_index(snap, index)

    def _show_index(self, snap, index: int) -> None:
        self.fig_force_length.show_state(snap, index)
        if self._pending is not None:  # the time and speed figures are drawn with it soon
            self._pending = (self._pending[0], index)
        else:
            for fig in self.secondary_figures():
                fig.show_state(snap, index)
        self.scrubber.label.value = f"t = {snap.t[index]:.3f} s"

    def time_update(self, repeats: int = 20) -> list:
        """Kernel-side seconds of ``repeats`` updates (the same setting each time)."""
        out = []
        for _ in range(repeats):
            self.update()
            out.append(self.last_update_seconds)
        return out

    def named_figures(self) -> dict:
        """The figures by the names the export offers ("force-length", "time", ...)."""
        return {"force-length": self.fig_force_length, "time": self.fig_time,
                "speed": self.fig_speed}

    def figures(self) -> tuple:
        """Every figure, the force-length plane first."""
        return (self.fig_force_length, *self.secondary_figures())


def length_slider(description, css=None, tooltip=""):
    """A length slider [mm] whose range and value the lab sets from the preset."""
    return slider(description, 0.0, d.Range(0.0, 1.0, 0.1), css=css, fmt=".1f",
                  tooltip=tooltip)
