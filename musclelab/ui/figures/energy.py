"""The energy figure of the rigid-versus-elastic lab (``ml-fig-energy``).

The dissipation D (solid) and the rate of the stored energy dPsi/dt (dashed) of every
formulation (:func:`musclelab.energy_audit`, thesis eqs. 2.4–2.8); with ``show_unclamped``,
the evolution law's D without the clamp of eq. 2.9 (dotted), red where it is negative.
"""

from __future__ import annotations

import bqplot as bq

from ..legend import Legend, line_swatch
from .comparison import (
    HEIGHT,
    TOP_ROOM,
    ComparisonAxes,
    formulation_key,
    lines_mark,
    style_key,
    time_axis,
)
from .geometry import band_outline, padded
from .marks import LineSet, set_scale
from .style import FORMULATION_COLOURS, RED


class EnergyFigure(ComparisonAxes):
    """The dissipation D (solid) and the rate of the stored energy dPsi/dt (dashed) [W] of
    every formulation (thesis eqs. 2.4–2.8, :func:`musclelab.energy_audit`); with
    ``show_unclamped``, the evolution law's D without the clamp of eq. 2.9 (dotted), and red
    shading where it is negative (the second law broken)."""

    def __init__(self, height: str = HEIGHT,
                 title: str = "Energy: dissipation D and stored power dΨ/dt"):
        st, sp = bq.LinearScale(), bq.LinearScale()
        self.scale_time, self.scale_power = st, sp
        tp = {"x": st, "y": sp}
        verticals = self._time_marks(st, sp)
        self.dissipation = lines_mark(tp, "solid", 1.75)
        self.stored = lines_mark(tp, "dashed", 1.5)
        self.unclamped = lines_mark(tp, "dotted", 2.25, visible=False,
                                colors=[FORMULATION_COLOURS["evolution"]],
                                labels=["D of the evolution law without the clamp"])
        marks = [*verticals, self.stored, self.dissipation, self.unclamped, self.points]
        axes = [time_axis(st), bq.Axis(scale=sp, label="power [W]", side="left",
                                        grid_lines="dashed", tick_format=".0f")]
        self._init("ml-fig-energy", title, marks, axes, height)
        #: draw the evolution law's dissipation without the clamp of eq. 2.9 too
        self.show_unclamped = False
        self.legend = Legend([self.dissipation, self.stored, self.unclamped],
                             from_marks=False, extra=formulation_key() + self._styles(False))
        self._shade = None

    @staticmethod
    def _styles(unclamped: bool) -> list:
        items = style_key(("solid", "dissipation D ≥ 0 (the second law)"),
                          ("dashed", "stored power dΨ/dt"))
        if unclamped:
            items += [(line_swatch(FORMULATION_COLOURS["evolution"], "dotted", 2.25),
                       "D of the evolution law without the clamp of eq. 2.9"),
                      (f"<rect x='1' y='1' width='24' height='10' fill='{RED}' "
                       "fill-opacity='0.25'/>", "there D < 0 (shaded)")]
        return items

    def draw(self, snap) -> None:
        runs = [r for r in snap.ran() if r.audit is not None]
        free = snap.free_audit if self.show_unclamped else None
        with self.hold_sync():
            set_scale(self.scale_time, 0.0, max(float(snap.t[-1]), 1e-6))
            arrays = [a for r in runs for a in (r.audit.dissipation, r.audit.stored_power)]
            if free is not None:
                arrays.append(free.dissipation)
            lo, hi = padded(*arrays, include=[0.0])
            set_scale(self.scale_power, lo, hi + TOP_ROOM * (hi - lo))
            self._start_lines()
            dissipation, stored = LineSet(), LineSet()
            for r in runs:
                self._line(dissipation, r.t, r.audit.dissipation, r.name, f"D, {r.title}")
                self._line(stored, r.t, r.audit.stored_power, r.name, f"dΨ/dt, {r.title}",
                           dot=False)
            unclamped = LineSet()
            self._shade = None
            if free is not None:
                unclamped.add(free.t, free.dissipation, FORMULATION_COLOURS["evolution"],
                              label="D of the evolution law without the clamp")
                if free.violated.any():
                    self._shade = band_outline(free.t, free.violated)
            for lines, mark in ((dissipation, self.dissipation), (stored, self.stored),
                                (unclamped, self.unclamped)):
                lines.thin(hi - lo)
                lines.send(mark)
            self._send_tags()
        self.legend.set_extra(formulation_key(snap) + self._styles(free is not None))

    def _band(self) -> dict:
        return {} if self._shade is None else {"band": self._shade, "band_colour": RED}
