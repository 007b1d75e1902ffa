"""The activation figure of the rigid-versus-elastic lab (``ml-fig-activation``).

The run's activation phi (black, solid), the activation phi3E the rigid-tendon model needs to
make the same forces (in its colour, dash-dotted) and the virtual activation FT/FM of the run
(the evolution law's colour, dashed), with the spans where phi3E leaves [0, 1] shaded; and,
the other way round, the activation the evolution law needs to follow the rigid-tendon
model's run (:func:`musclelab.required_activation`, the evolution law's colour, dotted): each
line told apart by its dash as well as its colour.
"""

from __future__ import annotations

import bqplot as bq
import numpy as np

from ..legend import Legend, line_swatch
from .comparison import HEIGHT, TOP_ROOM, ComparisonAxes, lines_mark, time_axis
from .geometry import band_outline, padded
from .marks import LineSet, set_scale, set_xy
from .style import BLACK, FORMULATION_COLOURS, LIGHT_GREY

#: The legend's words for the activation the evolution law needs for the rigid model's run.
INVERSE_LABEL = "φ the evolution law needs for the rigid model's run"


class ActivationFigure(ComparisonAxes):
    """The run's activation phi (black, solid), the activation phi3E the rigid-tendon model
    needs to make the same forces (its colour, dash-dotted: ``required``) and the virtual
    activation FT/FM of the run (the evolution law's colour, dashed); shaded where phi3E
    leaves [0, 1]."""

    CONTEXT_MARKS = ("bounds",)
    #: its lines are told apart by their dashes (each its own key), not by formulation
    TAGGED = False

    def __init__(self, height: str = HEIGHT,
                 title: str = "Activations: the run's, required (φ3E), virtual (FT/FM)"):
        st, sa = bq.LinearScale(), bq.LinearScale()
        self.scale_time, self.scale_activation = st, sa
        ta = {"x": st, "y": sa}
        verticals = self._time_marks(st, sa)
        self.bounds = bq.Lines(x=[[0, 1], [0, 1]], y=[[0, 0], [1, 1]], scales=ta,
                               colors=[LIGHT_GREY], stroke_width=1, enable_hover=False)
        self.activations = lines_mark(ta, "solid", 2.0)
        self.required = lines_mark(ta, "dash_dotted", 2.0,
                                   colors=[FORMULATION_COLOURS["rigid_hill"]])
        self.virtual = lines_mark(ta, "dashed", 1.5, colors=[FORMULATION_COLOURS["evolution"]],
                              labels=["virtual activation FT/FM"])
        self.inverse = lines_mark(ta, "dotted", 2.0, colors=[FORMULATION_COLOURS["evolution"]],
                                  labels=[INVERSE_LABEL])
        marks = [*verticals, self.bounds, self.activations, self.required, self.virtual,
                 self.inverse, self.points]
        axes = [time_axis(st), bq.Axis(scale=sa, label="activation", side="left",
                                        grid_lines="dashed", tick_format=".1f")]
        self._init("ml-fig-activation", title, marks, axes, height)
        self.legend = Legend([self.activations, self.required, self.virtual, self.inverse],
                             from_marks=False,
                             extra=self._styles())
        self._shade = None

    @staticmethod
    def _styles() -> list:
        rigid, evolution = FORMULATION_COLOURS["rigid_hill"], FORMULATION_COLOURS["evolution"]
        return [(line_swatch(BLACK, "solid", 2.0), "activation φ of the run (input)"),
                (line_swatch(rigid, "dash_dotted", 2.0),
                 "φ3E: what the rigid-tendon model needs"),
                (line_swatch(evolution, "dashed", 1.5), "virtual activation FT/FM"),
                (line_swatch(evolution, "dotted", 2.0), INVERSE_LABEL),
                (f"<rect x='1' y='1' width='24' height='10' fill='{rigid}' fill-opacity='0.25'/>",
                 "φ3E outside [0, 1] (shaded)")]

    def draw(self, snap) -> None:
        t = snap.t
        t_end = max(float(t[-1]), 1e-6)
        with self.hold_sync():
            set_scale(self.scale_time, 0.0, t_end)
            inverse = snap.evolution_activation
            shown = [] if inverse is None else [inverse]
            lo, hi = padded(snap.activation, snap.required_activation, snap.virtual_activation,
                            *shown, include=[0.0, 1.0])
            set_scale(self.scale_activation, lo, hi + TOP_ROOM * (hi - lo))
            set_xy(self.bounds, [[0.0, t_end], [0.0, t_end]], [[0.0, 0.0], [1.0, 1.0]])
            self._start_lines()
            lines = LineSet()
            lines.add(t, snap.activation, BLACK, label="activation φ of the run")
            self._dots.append((t, snap.activation, BLACK))
            lines.thin(hi - lo)
            lines.send(self.activations)
            required = LineSet()
            self._line(required, t, snap.required_activation, "rigid_hill",
                       "φ3E, required by the rigid-tendon model")
            required.thin(hi - lo)
            required.send(self.required)
            virtual = LineSet()
            virtual.add(t, snap.virtual_activation, FORMULATION_COLOURS["evolution"],
                        label="virtual activation FT/FM")
            virtual.thin(hi - lo)
            virtual.send(self.virtual)
            self._dots.append((t, snap.virtual_activation, FORMULATION_COLOURS["evolution"]))
            inverted = LineSet()
            if inverse is not None:
                inverted.add(t, inverse, FORMULATION_COLOURS["evolution"], label=INVERSE_LABEL)
                inverted.thin(hi - lo)
            inverted.send(self.inverse)
            outside = np.zeros(t.size, dtype=bool)
            for start, end in snap.outside:
                outside |= (t >= start) & (t <= end)
            self._shade = band_outline(t, outside) if outside.any() else None

    def _band(self) -> dict:
        if self._shade is None:
            return {}
        return {"band": self._shade, "band_colour": FORMULATION_COLOURS["rigid_hill"]}

    def shaded_stretches(self) -> list[tuple[float, float]]:
        """(start, end) times of the shaded spans where phi3E leaves [0, 1]."""
        x = self._shade[0] if self._shade is not None else np.zeros(0)
        return [(float(x[i]), float(x[i + 2])) for i in range(0, x.size, 4)]


