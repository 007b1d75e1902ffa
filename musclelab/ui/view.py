"""What a lab shows (:class:`LabView`): its figures, status line, time scrubber and export.

The view draws a snapshot (:mod:`.snapshot`) in two blocks of work: :meth:`LabView.show`, the
force-length plane (its load line and points first: what a slider move changes, and what a
student watches while dragging), the setting in words and the scrubber; and
:meth:`LabView.redraw`, the other figures. Each block leaves the kernel as one message
(:mod:`.batch`): the figures' column is the channel's members. The view keeps the snapshot on
screen and the time the scrubber points at (the state point keeps its time when the setting
changes). When the blocks run is the scheduler's business (:mod:`.schedule`), what to draw the
lab's.
"""

from __future__ import annotations

from contextlib import contextmanager

import ipywidgets as widgets

from .access import front_end
from .batch import channel, widget_tree
from .controls import Scrubber
from .export import ExportPanel
from .figures.force_length import ForceLengthFigure
from .figures.marks import set_attrs
from .figures.speed import SpeedFigure
from .figures.time import TimeFigure
from .status import Status, StatusLine, describe

#: The status line while a prediction is asked (Predict first): the run's own words wait.
ASK = Status("info", "Predict first: the run is hidden. Mark on the force–length plane where "
             "the muscle will settle (click the plane, or type its length and force), say "
             "whether and when it will reach −vmax, then press Show me.")

HELP = """
<div style="font-size:12.5px;line-height:1.4">
<b>Force–length plane.</b> Black, thick: what the muscle can hold at zero speed, the passive
parallel element (blue, dashed) plus the active element at the current activation (orange,
dash-dotted). Red: the load the tendon puts on the muscle. Where they cross the muscle can
rest: the points A, B, C. A <b>filled</b> point is stable (a small push dies out), a
<b>hollow</b> one unstable (the muscle runs away from it), a <b>grey</b> one (its label says
"beyond LM_max" or "below LM_min") lies outside [LM_min, LM_max], where the contractile
element makes almost no force. The dotted line is the run (LM(t), FT(t)), the dark dot the
state at the time of the scrubber.<br>
<b>Time plot.</b> Tendon force (solid) and the force the muscle can deliver (dash-dotted) on
the left axis, muscle length (dashed) and tendon stretch (dotted) on the right axis. Vertical
lines mark events, each named at its top.<br>
<b>Speeds.</b> Contraction speed solid, tendon speed dotted. The muscle cannot shorten faster
than vmax (dashed): at −vmax the contractile element gives no force at all (shaded).
</div>
"""


def with_legend(fig, flex=None) -> widgets.VBox:
    """A figure below its HTML legend (see :mod:`.legend`)."""
    return widgets.VBox([fig.legend.widget, fig],
                        layout=widgets.Layout(width="100%" if flex is None else "auto",
                                              flex=flex))


def pair(a, b) -> widgets.HBox:
    """Two figures side by side (wrapping below each other on a narrow page)."""
    return widgets.HBox([with_legend(a, "1 1 380px"), with_legend(b, "1 1 380px")],
                        layout=widgets.Layout(width="100%", flex_flow="row wrap"))


class LabView:
    """The figures' column of a lab: status line, scrubber, figures; and the export panel.

    ``kind`` names the exported files, ``title`` starts the setting's words; ``flush`` is
    called before an export (a redraw still waiting goes first).
    """

    help_html = HELP
    #: the status of the run on screen, shown or waiting while the run is hidden
    hidden_status = None

    def __init__(self, kind: str, title: str, flush=None):
        self.kind = kind
        self.title = title
        #: the snapshot on screen (None before the first valid run)
        self.snapshot = None
        #: the setting of the run on screen, in words: the status line's first line (the
        #: figure titles stay fixed: a title change costs the browser a relayout)
        self.settings_text = ""
        self._scrub_time = None  # None: the state point follows the end of the run
        #: True while the run is hidden for a prediction (Predict first)
        self.concealed = False
        self._make_figures()
        self.status_line = StatusLine()
        self.scrubber = Scrubber()
        self.export = ExportPanel(self, flush)
        self.box = widgets.VBox(
            [self.status_line.widget, self.scrubber.box, *self._rows()],
            layout=widgets.Layout(flex="1 1 600px", min_width="340px"))
        self.box.add_class("ml-figures")
        #: the widgets whose changes leave together, as one message per block (see .batch)
        self.batch = channel()
        #: names every control and announces the status line in the page (see .access)
        self.access = front_end()
        self.members = widget_tree(self.box)

    # --- what the figures are ---------------------------------------------------------------
    def _make_figures(self) -> None:
        self.fig_force_length = ForceLengthFigure()
        self.fig_time = TimeFigure()
        self.fig_speed = SpeedFigure()

    def _rows(self) -> list:
        return [with_legend(self.fig_force_length), pair(self.fig_time, self.fig_speed)]

    def secondary_figures(self) -> tuple:
        """The figures drawn after the force-length plane, in the second block."""
        return (self.fig_time, self.fig_speed)

    def figures(self) -> tuple:
        """Every figure, the force-length plane first."""
        return (self.fig_force_length, *self.secondary_figures())

    def named_figures(self) -> dict:
        """The figures by the names the export offers ("force-length", "time", ...)."""
        return {"force-length": self.fig_force_length, "time": self.fig_time,
                "speed": self.fig_speed}

    # --- drawing ----------------------------------------------------------------------------
    @contextmanager
    def held(self):
        """Changes to the figures' column inside this block leave as one message."""
        with self.batch.hold(self.members):
            yield

    def describe(self, snap):
        """The status line's :class:`~.status.Status` for ``snap``."""
        return describe(snap)

    def prepare(self, snap) -> None:
        """Work out ahead what the force-length plane sends for ``snap`` (a run computed ahead
        then leaves no work for its update)."""
        self.fig_force_length.payload(snap, len(snap.t) - 1)

    def show(self, snap, words: str) -> int:
        """The first block: ``snap`` on the force-length plane (its load line and points
        first), ``words`` (the setting) on the status line's first line, the scrubber; returns
        the sample the state point is at."""
        self.snapshot = snap
        index = self._index_for(snap)
        self.fig_force_length.show_state(snap, index)
        self.fig_force_length.draw(snap)
        self.settings_text = f"{self.title}: {words}"
        self.status_line.caption = self.settings_text  # sent with the status line's next show
        self.scrubber.set_samples(len(snap.t), index)
        self.scrubber.label.value = f"t = {snap.t[index]:.3f} s"
        self.export.invalidate(snap)
        if self.concealed:
            self._hide(self.fig_force_length.answer_marks())
        return index

    def redraw(self, snap, index: int) -> None:
        """The second block: the other figures, with the state at sample ``index``."""
        with self.held():
            self._redraw(snap, index)

    def _redraw(self, snap, index: int) -> None:
        for fig in self.secondary_figures():
            fig.draw(snap)
            fig.show_state(snap, index)
        if self.concealed:
            self._hide(self._secondary_answer_marks())

    def show_index(self, snap, index: int, *, secondary: bool = True) -> None:
        """Move the state point to sample ``index``: on the plane, and on the other figures
        too unless ``secondary`` is False (their redraw, still to come, places it)."""
        self._scrub_time = None if index == len(snap.t) - 1 else float(snap.t[index])
        with self.held():
            self.fig_force_length.show_state(snap, index)
            if secondary:
                for fig in self.secondary_figures():
                    fig.show_state(snap, index)
            self.scrubber.label.value = f"t = {snap.t[index]:.3f} s"
            if self.concealed:
                self._hide(self.answer_marks())

    def follow_end(self) -> None:
        """From the next run on, the state point sits at its end."""
        self._scrub_time = None

    # --- predict, then see (musclelab/ui/predict_panel.py) -----------------------------------
    def show_status(self, status) -> None:
        """Show ``status`` on the status line, or, while the run is hidden, the request for a
        prediction (the run's status waits in ``hidden_status``)."""
        self.hidden_status = status
        self.status_line.show(ASK if self.concealed else status)

    def _secondary_answer_marks(self) -> list:
        return [m for fig in self.secondary_figures() for m in fig.answer_marks()]

    def answer_marks(self) -> list:
        """Every mark that shows the run rather than the setting (see ``conceal``)."""
        return [*self.fig_force_length.answer_marks(), *self._secondary_answer_marks()]

    def answer_widgets(self) -> tuple:
        """Widgets besides the figures that give the run away (hidden with its marks)."""
        return ()

    def _hide(self, marks) -> None:
        for mark in marks:
            set_attrs(mark, visible=False)

    def conceal(self, hidden: bool = True) -> None:
        """Hide the run (``hidden``), keeping the setting: the answer marks of every figure,
        the scrubber and the exports; or show them again (the figures need a redraw then,
        which sets each mark's visibility as its run wants)."""
        self.concealed = bool(hidden)
        with self.held():
            if hidden:
                self._hide(self.answer_marks())
            else:
                for mark in self.answer_marks():
                    set_attrs(mark, visible=True)
            for widget in self.answer_widgets():
                widget.layout.visibility = "hidden" if hidden else None
            for control in (self.scrubber.index, self.scrubber.play, self.export.csv_button,
                            self.export.png_button, self.export.svg_button):
                control.disabled = bool(hidden)
            if hidden:
                self.scrubber.play.playing = False

    def _index_for(self, snap) -> int:
        n = len(snap.t)
        if self._scrub_time is None or n < 2:
            return n - 1
        dt = (snap.t[-1] - snap.t[0]) / (n - 1)
        return int(min(max(round(self._scrub_time / dt), 0), n - 1)) if dt > 0 else n - 1
