"""The bqplot marks and figures every figure of the labs is built from, with the shared look
(:mod:`.style`)."""

from __future__ import annotations

import bqplot as bq
import ipywidgets as widgets

from .style import (
    DARK,
    EQ_SIZE,
    EQ_STROKE,
    LEGEND_STYLE,
    LEGEND_TEXT,
    MARGIN,
    OFF_PLOT,
    TITLE_STYLE,
)


def point_scatter(scales: dict, *, tooltip=None) -> bq.Scatter:
    """The Scatter a :class:`~.marks.PointSet` is drawn into: sizes relative to ``EQ_SIZE``,
    each point filled and outlined in its own colour, names written next to the points."""
    size = bq.LinearScale(min=0.0, max=1.0, allow_padding=False)
    return bq.Scatter(x=[], y=[], scales=dict(scales, size=size), colors=[DARK], stroke=None,
                      default_size=EQ_SIZE, stroke_width=EQ_STROKE, names=[],
                      names_unique=False, display_names=True, selected_style={"fill": "white"},
                      label_display_horizontal_offset=9, label_display_vertical_offset=11,
                      enable_hover=tooltip is not None, tooltip=tooltip)


def legend_line(scales, colour, label, **style):
    """A Lines mark whose only line lies far off the plot (bqplot leaves a mark without data
    out of its legend): one legend entry, which only its visibility turns on and off."""
    return bq.Lines(x=[OFF_PLOT, OFF_PLOT], y=[OFF_PLOT, OFF_PLOT], scales=scales,
                    colors=[colour], labels=[label], enable_hover=False, **style)


def legend_dot(scales, colour, label, *, fill=True, size=EQ_SIZE):
    """A Scatter mark without data: one legend entry, which only its visibility turns on and
    off."""
    return bq.Scatter(x=[], y=[], scales=scales, colors=[colour], fill=fill, stroke=colour,
                      default_size=round(size), stroke_width=EQ_STROKE, labels=[label],
                      enable_hover=False)


def figure_init(fig, css, title, marks, axes, height, **kw):
    """Initialise a Figure subclass in place with the shared look of the labs."""
    margin = dict(MARGIN, **kw.pop("margin", {}))
    bq.Figure.__init__(
        fig, marks=marks, axes=axes, title=title, fig_margin=margin,
        layout=widgets.Layout(width="100%", height=height, min_width="320px"),
        legend_location=kw.pop("legend_location", "top-left"),
        legend_style=dict(LEGEND_STYLE), legend_text=dict(LEGEND_TEXT),
        title_style=dict(TITLE_STYLE),
        animation_duration=0, **kw)
    fig.add_class(css)
