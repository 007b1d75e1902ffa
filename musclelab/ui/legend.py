"""The legend of a figure as an HTML row above it, read off the figure's marks.

bqplot rebuilds the whole legend of a figure, every entry anew, whenever any of its marks gets
new data: on a slider move that cost more than the marks' own redraw. So on screen the marks
keep ``display_legend=False`` and :class:`Legend` writes what they mean into an
``ipywidgets.HTML`` (class ``ml-legend``) that changes only when a label does (the activation
written in "active φ·F0M·fL(LM), φ = 0.50", say). An exported PNG or SVG has no HTML around
it: for the export the figure turns bqplot's own legend on (:func:`show_in_figure`).

An entry is drawn from the mark itself: a Lines mark gives one entry per line (its colour,
line style, width and opacity), a Scatter one entry (a dot, filled or hollow). A mark that is
not ``visible`` has no entry.
"""

from __future__ import annotations

import html

import bqplot as bq
import ipywidgets as widgets

#: Swatch size in px and the legend's text size.
SWATCH_W, SWATCH_H = 26, 12
FONT = "11.5px"
DASHES = {"dashed": "5,3", "dotted": "1.5,2.5", "dash_dotted": "5,2,1.5,2", "solid": ""}


def line_swatch(colour: str, style: str = "solid", width: float = 2.0,
                opacity: float = 1.0) -> str:
    """SVG of a short line in ``colour``, ``style`` (solid, dashed, dotted), ``width``."""
    dash = DASHES.get(style, "")
    dash_attr = f" stroke-dasharray='{dash}'" if dash else ""
    y = SWATCH_H / 2
    return (f"<line x1='1' y1='{y}' x2='{SWATCH_W - 1}' y2='{y}' stroke='{colour}' "
            f"stroke-width='{max(width, 1.0):g}' stroke-opacity='{opacity:g}'{dash_attr}/>")


def line_marker_swatch(colour: str, marker: str, width: float = 3.0) -> str:
    """SVG of a short line in ``colour`` with its marker glyph (●, ■, ▲) in the middle: a
    formulation's key, its colour and its shape (not colour alone)."""
    return (line_swatch(colour, "solid", width)
            + f"<text x='{SWATCH_W / 2}' y='{SWATCH_H / 2}' fill='{colour}' font-size='13' "
              f"text-anchor='middle' dominant-baseline='central'>{marker}</text>")


def dot_swatch(colour: str, filled: bool = True, size: float = 60.0) -> str:
    """SVG of a dot in ``colour``, filled or hollow, of a Scatter's ``size`` (area, px²)."""
    r = min(max(size ** 0.5 / 2, 2.0), SWATCH_H / 2 - 1.5)
    fill = colour if filled else "white"
    return (f"<circle cx='{SWATCH_W / 2}' cy='{SWATCH_H / 2}' r='{r:.1f}' fill='{fill}' "
            f"stroke='{colour}' stroke-width='2'/>")


def entries(marks) -> list[tuple[str, str]]:
    """(swatch SVG, label) of every legend entry of ``marks``, in order."""
    out = []
    for mark in marks:
        if not mark.visible:
            continue
        labels = list(mark.labels or [])
        colours = list(mark.colors or ["#333333"])
        if isinstance(mark, bq.Scatter):
            if labels:
                out.append((dot_swatch(colours[0], bool(mark.fill), mark.default_size),
                            labels[0]))
            continue
        opacities = list(mark.opacities or [1.0])
        for i, label in enumerate(labels):
            out.append((line_swatch(colours[i % len(colours)], mark.line_style,
                                     float(mark.stroke_width), opacities[i % len(opacities)]),
                        label))
    return out


def legend_html(items) -> str:
    """HTML of a wrapping row of legend entries; ``items`` as returned by :func:`entries`."""
    spans = "".join(
        f"<span class='ml-legend-entry' style='display:inline-flex;align-items:center;"
        f"margin:0 14px 2px 0;white-space:nowrap'>"
        f"<svg width='{SWATCH_W}' height='{SWATCH_H}' style='margin-right:5px'>{swatch}</svg>"
        f"<span>{html.escape(label)}</span></span>"
        for swatch, label in items)
    return (f"<div style='font-size:{FONT};line-height:1.45;color:#222;"
            f"display:flex;flex-wrap:wrap;padding:2px 8px 0 64px'>{spans}</div>")


class Legend:
    """The HTML legend of one figure, drawn from ``marks`` (see :func:`entries`), followed by
    ``extra`` entries (swatch SVG, label) that no mark stands for (a colour key, say).

    With ``from_marks=False`` the HTML shows the ``extra`` entries only (a short key for
    figures whose marks have one labelled line per formulation and quantity); the marks'
    own labels still make bqplot's legend of an exported figure."""

    def __init__(self, marks, extra=(), *, from_marks: bool = True):
        self.marks = list(marks)
        self.extra = list(extra)
        self.from_marks = from_marks
        self.widget = widgets.HTML("", layout=widgets.Layout(width="100%"))
        self.widget.add_class("ml-legend")
        self.refresh()

    def labels(self) -> list[str]:
        """The texts of the entries shown."""
        return [label for _, label in self._items()]

    def _items(self) -> list:
        return (entries(self.marks) if self.from_marks else []) + self.extra

    def set_extra(self, extra) -> None:
        """New ``extra`` entries; the legend is rewritten if they differ."""
        self.extra = list(extra)
        self.refresh()

    def refresh(self) -> None:
        """Rewrite the legend from the marks; no message when nothing changed."""
        value = legend_html(self._items())
        if self.widget.value != value:
            self.widget.value = value

    def show_in_figure(self, on: bool) -> None:
        """Turn bqplot's own legend of these marks on (for an export) or off (on screen)."""
        for mark in self.marks:
            wanted = bool(on and mark.visible and mark.labels)
            if mark.display_legend != wanted:
                mark.display_legend = wanted
