"""The bqplot figures of the labs, each built once and updated in place.

* :mod:`.geometry`: which samples are drawn, bands, ranges and sticky domains (plain numpy);
* :mod:`.style`: colours and sizes; :mod:`.factories`: the bqplot marks built with them;
* :mod:`.marks`: what reaches a mark, only what changed (:func:`set_xy`, :func:`set_attrs`,
  :func:`set_scale`, :class:`LineSet`, :class:`PointSet`);
* :mod:`.force_length`: :class:`ForceLengthFigure` (``ml-fig-force-length``);
* :mod:`.time`: :class:`TimeFigure` (``ml-fig-time``) and :class:`TimeAxes`, the time axis,
  vertical lines and points every figure against time shares;
* :mod:`.speed`: :class:`SpeedFigure` (``ml-fig-speed``);
* :mod:`.comparison`, :mod:`.activation`, :mod:`.energy`: the figures of the
  rigid-versus-elastic lab, the three formulations overlaid (``ml-fig-activation`` and
  ``ml-fig-energy`` besides the three above).

Every figure has ``draw(snapshot)`` (a new run) and ``show_state(snapshot, index)`` (the
scrubber). A slider move changes two or three marks per figure, no more. bqplot redraws a
mark's new data at the browser's next animation frame, and ipywidgets sends each changed widget
as a message of its own; the labs send what a move changes as one message per group of figures
(:mod:`..batch`), so that a figure is drawn in one frame. Per figure there is one multi-line
Lines mark (:class:`LineSet`) per line style, one Scatter for the points with their labels
(:class:`PointSet`: equilibria, state, event pins) and one Lines mark of vertical lines
(events, the time cursor, the shaded stretch); the force-length plane has its load line and its
trajectory besides. What only a parameter or the activation changes (the muscle curves,
landmarks, -vmax) has marks of its own. bqplot would rebuild a figure's legend on every mark
update, so each figure's legend is HTML above it (``fig.legend``, see :mod:`..legend`).
"""

from __future__ import annotations

import importlib

#: The names of the package and the module each comes from: a figure module is imported
#: (with bqplot) on first use of one of its names, so that the geometry and the style need
#: no widget library.
_NAMES = {
    "ForceLengthFigure": "force_length", "SpeedFigure": "speed", "TimeAxes": "time",
    "TimeFigure": "time", "LineSet": "marks", "PointSet": "marks", "set_attrs": "marks",
    "set_scale": "marks", "set_xy": "marks", "PATH_SPACING": "geometry",
    "fraction_of": "geometry", "padded": "geometry", "thinned_path": "geometry",
    "value_of": "geometry", **{colour: "style" for colour in (
        "BLACK", "BLUE", "DARK", "GREEN", "GREY", "LIGHT_GREY", "ORANGE", "PURPLE", "RED")},
}

__all__ = sorted(_NAMES)


def __getattr__(name):
    if name in _NAMES:
        value = getattr(importlib.import_module(f"{__name__}.{_NAMES[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
