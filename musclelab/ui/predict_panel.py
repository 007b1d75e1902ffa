"""Predict, then see: the panel of a lab that asks for a prediction before it shows the run.

A lab's "Predict first" toggle (CSS class ``ml-predict-toggle``) builds, when it is first turned
on, a :class:`PredictPanel` (``ml-predict``) and the prediction's marks of the force–length
plane and the speed figure (:meth:`~.figures.force_length.ForceLengthFigure.prediction_marks`).
While it is on, every new setting hides the run (:meth:`~.view.LabView.conceal`: the state
point, the trajectory, the equilibria and their labels, the traces against time, the status
line's words, the scrubber and the exports) and asks where the muscle will settle: a click on
the force–length plane, or its muscle length and force typed in (``ml-predict-length``,
``ml-predict-force``), and whether and when it will reach −vmax (``ml-predict-vmax``,
``ml-predict-time``). "Show me" (``ml-predict-show``, disabled until a point is marked) shows
the run and plays it; the prediction stays drawn beside it (a named cross and a dashed line to
the settling point, a dash-dotted line at the time said) and ``ml-predict-feedback`` says how
far off it was (:mod:`.predict`).
"""

from __future__ import annotations

import html

import ipywidgets as widgets
import numpy as np

from .figures.marks import set_attrs, set_xy
from .predict import Prediction, judge

#: The answers of the −vmax question: (label, value).
VMAX_OPTIONS = (("it reaches −vmax", True), ("it never reaches −vmax", False))
HINT = ("<b>Predict first.</b> Where will the muscle settle? Click on the force–length plane, "
        "or type its length and force below. Then say whether the contraction speed will "
        "reach −vmax, and when; press <i>Show me</i>.")
#: Said while "it reaches −vmax" waits for its time.
WHEN = ("<div style='padding:4px 0;line-height:1.35'>When will it first reach −vmax? Type "
        "the time in s (0 for at once), then press <i>Show me</i>.</div>")
ENTRY_STYLE = {"description_width": "210px"}


def evolution_snapshot(snap):
    """The snapshot of the evolution law in ``snap`` (a comparison's ``base``, or ``snap``)."""
    return getattr(snap, "base", snap)


def _entry(description: str, css: str, tooltip: str, step: float) -> widgets.BoundedFloatText:
    entry = widgets.BoundedFloatText(value=0.0, min=0.0, max=1.0, step=step,
                                     description=description, tooltip=tooltip,
                                     style=ENTRY_STYLE, layout=widgets.Layout(width="100%"))
    entry.add_class(css)
    return entry


class PredictPanel:
    """The prediction of one lab (see the module docstring): its widgets (``box``) and what
    they do to the lab's view.

    Parameters
    ----------
    lab : musclelab.ui.labs.Lab
        The lab whose runs are predicted.
    """

    def __init__(self, lab):
        self.lab = lab
        view = lab.view
        self.view = view
        self.marker, self.gap = view.fig_force_length.prediction_marks()
        self.time_marker, self.time_line = view.fig_speed.prediction_marks()
        # the new marks leave with the rest of an update (musclelab/ui/batch.py)
        view.members.extend([self.gap, self.marker, self.time_line, self.time_marker])
        self.hint = widgets.HTML(f"<div style='font-size:12.5px;line-height:1.35'>{HINT}</div>")
        self.length = _entry("settles at LM [mm]", "ml-predict-length",
                             "where the muscle will settle: its length in mm (or click the "
                             "force–length plane)", 0.1)
        self.force = _entry("with a force of [N]", "ml-predict-force",
                            "where the muscle will settle: the tendon force there in N", 1.0)
        self.reaches = widgets.RadioButtons(
            options=list(VMAX_OPTIONS), value=None, description="−vmax?",
            tooltip="will the contraction speed reach −vmax during the run?",
            style={"description_width": "initial"}, layout=widgets.Layout(width="100%"))
        self.reaches.add_class("ml-predict-vmax")
        self.time = _entry("reaches −vmax at t [s]", "ml-predict-time",
                           "when the contraction speed will first reach −vmax, in s", 0.005)
        self.time.disabled = True
        # every keystroke reaches the kernel: Show me is enabled by the time typed before the
        # Tab away from the entry would pass it by
        self.time.continuous_update = True
        self.show_button = widgets.Button(
            description="Show me", icon="eye", disabled=True,
            tooltip="show the run beside your prediction (mark a point first)")
        self.show_button.add_class("ml-predict-show")
        self.feedback = widgets.HTML("", layout=widgets.Layout(width="100%"))
        self.feedback.add_class("ml-predict-feedback")
        self.box = widgets.VBox(
            [self.hint, self.length, self.force, self.reaches, self.time, self.show_button,
             self.feedback],
            layout=widgets.Layout(width="100%", border="1px solid #c8c8c8", padding="4px 6px",
                                  margin="4px 0"))
        self.box.add_class("ml-predict")
        #: the snapshot asked about (None: nothing asked), whether a point is marked, the
        #: verdict once shown
        self.snapshot = None
        self.marked = False
        self.verdict = None
        #: a time typed since "it reaches −vmax" was asked (the entry's starting value is no
        #: answer: Show me waits for one)
        self.time_given = False
        self._quiet = False
        for entry in (self.length, self.force):
            entry.observe(self._on_entry, "value")
        self.time.observe(self._on_time, "value")
        self.reaches.observe(self._on_reaches, "value")
        self.marker.observe(self._on_click, names=["x", "y"])
        self.show_button.on_click(self._on_show)

    # --- asking ---------------------------------------------------------------------------
    @property
    def asking(self) -> bool:
        """True while a run is hidden, waiting for Show me."""
        return self.snapshot is not None and self.verdict is None

    def ask(self, snap) -> None:
        """Hide the run ``snap`` (on screen already) and ask for a prediction of it."""
        self.snapshot, self.marked, self.verdict = snap, False, None
        base = evolution_snapshot(snap)
        self._quiet = True
        try:
            lo, hi = base.x_range
            _bounds(self.length, lo, hi, float(base.muscle_length[0]))
            _bounds(self.force, 0.0, base.force_range[1], float(base.tendon_force[0]))
            # the end of the run: a time typed (0 s, at the start, included) is a change
            _bounds(self.time, 0.0, float(base.t[-1]), float(base.t[-1]))
            self.reaches.value = None
            self.time.disabled = True
            self.time_given = False
        finally:
            self._quiet = False
        view = self.view
        view.conceal(True)
        view.show_status(view.hidden_status)
        with view.held():
            set_xy(self.marker, np.zeros(0), np.zeros(0), names=np.zeros(0, dtype=str))
            set_attrs(self.marker, interactions={"click": "add"}, visible=True)
            set_attrs(self.gap, visible=False)
            set_attrs(self.time_line, visible=False)
            set_attrs(self.time_marker, visible=False)
        self.show_button.disabled = True
        self.feedback.value = ""

    def new_run(self, snap) -> None:
        """A valid update drew ``snap``: a new setting is asked about again."""
        if snap is not self.snapshot:
            self.ask(snap)

    def stop(self) -> None:
        """Predict first turned off: the prediction's marks removed (the lab then shows the run
        again, :meth:`~.labs.base.Lab.reveal`)."""
        self.snapshot, self.verdict = None, None
        with self.view.held():
            set_xy(self.marker, np.zeros(0), np.zeros(0), names=np.zeros(0, dtype=str))
            for mark in (self.marker, self.gap, self.time_line, self.time_marker):
                set_attrs(mark, visible=False, **({"interactions": {}}
                                                  if mark is self.marker else {}))
        self.feedback.value = ""

    # --- the student's answers ------------------------------------------------------------
    def mark(self, length_mm: float, force: float) -> None:
        """Mark the predicted settling point (muscle length in mm, force in N), as a click on
        the plane or the entries do."""
        if not self.asking:
            return
        self._quiet = True
        try:
            self.length.value = length_mm
            self.force.value = force
        finally:
            self._quiet = False
        self._place(self.length.value, self.force.value)

    def _place(self, length_mm: float, force: float) -> None:
        self.marked = True
        self._quiet = True
        try:
            set_xy(self.marker, [length_mm], [force], names=np.array(["your prediction"]))
        finally:
            self._quiet = False
        self._enable()

    @property
    def ready(self) -> bool:
        """A run is asked about, a point is marked, and a time typed if it reaches −vmax."""
        waiting_time = self.reaches.value is True and not self.time_given
        return self.asking and self.marked and not waiting_time

    def _enable(self) -> None:
        self.show_button.disabled = not self.ready
        if self.asking:
            self.feedback.value = WHEN if self.reaches.value is True and not self.time_given \
                else ""

    def _on_entry(self, change) -> None:
        if not self._quiet and self.asking:
            self.lab._guarded(self._place, float(self.length.value), float(self.force.value))

    def _on_click(self, change) -> None:
        if self._quiet or not self.asking:
            return
        x = np.atleast_1d(np.asarray(self.marker.x, dtype=float))
        y = np.atleast_1d(np.asarray(self.marker.y, dtype=float))
        if x.size == 0 or x.size != y.size:
            return
        # as the entries show it: 0.1 mm, 1 N
        self.lab._guarded(self.mark, round(float(x[-1]), 1), round(float(y[-1])))

    def _on_reaches(self, change) -> None:
        self.time.disabled = change["new"] is not True
        self._enable()

    def _on_time(self, change) -> None:
        if not self._quiet:
            self.time_given = True
        self._enable()

    def prediction(self) -> Prediction:
        """The prediction the controls hold."""
        reaches = self.reaches.value
        return Prediction(float(self.length.value), float(self.force.value), reaches,
                          float(self.time.value) if reaches else None)

    # --- showing --------------------------------------------------------------------------
    def _on_show(self, button=None) -> None:
        self.lab._guarded(self.show)

    def show(self) -> None:
        """Show the run beside the prediction, say how far off it was, and play the run."""
        if not self.ready:
            return
        snap = self.snapshot
        base = evolution_snapshot(snap)
        prediction = self.prediction()
        self.verdict = judge(prediction, base.result, base.equilibria)
        answer = self.verdict.answer
        self.lab.reveal(snap)
        with self.view.held():
            set_attrs(self.marker, interactions={})
            set_xy(self.gap, [prediction.muscle_length_mm, answer.muscle_length_mm],
                   [prediction.force, answer.force], visible=True)
            if prediction.reaches_vmax:
                t = prediction.vmax_time
                set_xy(self.time_line, [t, t], [0.0, 1.0], visible=True)
                set_xy(self.time_marker, [t], [-base.speed_limit],
                       names=np.array([f"you said {t:.3f} s"]), visible=True)
        self.show_button.disabled = True
        # role=status: a screen reader says the verdict when it appears
        self.feedback.value = ("<div role='status' style='padding:4px 0;line-height:1.35;"
                               "font-weight:600'>"
                               + "<br>".join(html.escape(w) for w in self.verdict.words)
                               + "</div>")
        self.lab.play_from_start()


def _bounds(entry, lo: float, hi: float, value: float) -> None:
    """New bounds and value of an entry, in an order its validation accepts."""
    lo, hi = float(lo), float(max(hi, lo))
    with entry.hold_trait_notifications():
        if lo > entry.max:
            entry.max = hi
            entry.min = lo
        else:
            entry.min = lo
            entry.max = hi
        entry.value = min(max(value, lo), hi)
