"""Export of the current run: CSV through a data: link, figures as PNG or SVG.

The CSV is the run on screen recomputed at full resolution (``EXPORT_SAMPLES``), written with
``Result.to_csv`` (columns and units of ``musclelab.result.COLUMNS``). It is prepared on a click
rather than on every slider move, which would cost more than the whole update.
"""

from __future__ import annotations

import base64
import html
import io
import warnings

import ipywidgets as widgets
import numpy as np

import musclelab as ml

from .defaults import EXPORT_SAMPLES
from .figures.marks import set_attrs


def csv_text(result: ml.Result) -> str:
    """The CSV that ``result.to_csv`` writes, as a string."""
    buffer = io.StringIO()
    result.to_csv(buffer)
    return buffer.getvalue()


def data_uri(text: str, mime: str = "text/csv") -> str:
    """``data:`` URI with ``text`` base64-encoded."""
    return f"data:{mime};base64," + base64.b64encode(text.encode("utf-8")).decode("ascii")


def download_link(text: str, filename: str, label: str) -> str:
    """HTML of an ``<a download>`` link carrying ``text``."""
    return (f"<a download=\"{html.escape(filename)}\" href=\"{data_uri(text)}\" "
            f"title=\"{html.escape(filename)}\" "
            f"class=\"ml-csv-download\" style=\"font-weight:bold\">{html.escape(label)}</a>")


class ExportPanel:
    """Buttons: prepare the CSV link, save a figure as PNG or SVG.

    ``view`` is what is on screen (:class:`~.view.LabView`: its snapshot, figures, kind and
    setting in words); ``flush`` is called before a figure is saved (a redraw still waiting
    goes first)."""

    def __init__(self, view, flush=None):
        self.view = view
        self.flush = flush
        self.csv_button = widgets.Button(description="CSV of this run", icon="table",
                                         tooltip="prepare a CSV file of the run shown "
                                                 f"({EXPORT_SAMPLES} samples, SI units)")
        self.csv_button.add_class("ml-export-csv")
        self.csv_link = widgets.HTML("")
        self.csv_link.add_class("ml-csv-link")
        self.figure_choice = widgets.Dropdown(
            options=[(name.replace("-", "–"), name) for name in view.named_figures()],
            value="force-length", layout=widgets.Layout(width="130px"),
            tooltip="which figure to save")
        self.png_button = widgets.Button(description="PNG", icon="image",
                                         tooltip="save the chosen figure as PNG",
                                         layout=widgets.Layout(width="80px"))
        self.png_button.add_class("ml-save-png")
        self.svg_button = widgets.Button(description="SVG", icon="image",
                                         tooltip="save the chosen figure as SVG",
                                         layout=widgets.Layout(width="80px"))
        self.svg_button.add_class("ml-save-svg")
        self.box = widgets.VBox([
            widgets.HBox([self.csv_button, self.csv_link],
                         layout=widgets.Layout(align_items="center")),
            widgets.HBox([widgets.Label("save figure"), self.figure_choice, self.png_button,
                          self.svg_button], layout=widgets.Layout(align_items="center")),
        ])
        self._stamp = None

    @property
    def controls(self):
        return (self.csv_button, self.png_button, self.svg_button)

    def filename(self, suffix: str) -> str:
        return f"musclelab-{self.view.kind}{suffix}"

    def prepare_csv(self) -> str:
        """Recompute the run on screen at full resolution and put its CSV behind the link."""
        snap = self.view.snapshot
        if snap is None:
            raise ValueError("there is no valid run to export yet")
        with warnings.catch_warnings(), np.errstate(all="ignore"):
            warnings.simplefilter("ignore")
            res = ml.simulate(snap.experiment, snap.parameters, duration=snap.duration,
                              samples=EXPORT_SAMPLES)
        text = csv_text(res)
        name = self.filename(".csv")
        self.csv_link.value = download_link(text, name, "⤓ download the CSV file")
        self._stamp = snap
        return text

    def invalidate(self, snap) -> None:
        """A new run is on screen: an older CSV link no longer matches it."""
        if self._stamp is not None and self._stamp is not snap:
            self.csv_link.value = ""
            self._stamp = None

    def figure(self):
        return self.view.named_figures()[self.figure_choice.value]

    def titled_figure(self):
        """The chosen figure, up to date; the force-length plane gets the setting in its title
        (on screen the status line names it and the title stays fixed; the next update puts
        the fixed title back)."""
        if self.flush is not None:  # a deferred redraw of the other figures goes first
            self.flush()
        fig = self.figure()
        words = self.view.settings_text
        if fig is self.view.fig_force_length and words:
            set_attrs(fig, title=words)
        return fig

    def _save(self, kind: str) -> None:
        """Save the chosen figure as ``kind`` ("png" or "svg") in the browser. The on-screen
        legend is HTML outside the figure: bqplot's own legend is on for the saved image
        (the browser copies the figure when it gets the save message, after the legend)."""
        fig = self.titled_figure()
        fig.legend.show_in_figure(True)
        try:
            getattr(fig, f"save_{kind}")(self.filename(f"-{self.figure_choice.value}.{kind}"))
        finally:
            fig.legend.show_in_figure(False)

    def save_png(self) -> None:
        self._save("png")

    def save_svg(self) -> None:
        self._save("svg")
