"""The user interface's own choices: units shown, samples per run, ranges of the shared controls.

The core speaks SI; a control shows lengths in mm and every other quantity in its SI unit
(:data:`DISPLAY_UNITS`). An experiment's inputs carry their own ranges and defaults (SI, scaled
with the parameter set: :class:`musclelab.experiments.Input`); :func:`display_range` and
:func:`display_default` turn them into a slider's, in display units, snapped to its step. What
is left here is what no experiment owns: the samples of a live run and of an export, the
simulated time, the activation panel's ranges.
"""

from __future__ import annotations

from dataclasses import dataclass

import musclelab as ml

MM_PER_M = 1000.0
#: Samples per run while a slider moves (the export recomputes with EXPORT_SAMPLES).
LIVE_SAMPLES = 401
EXPORT_SAMPLES = 1001
#: SI unit -> (unit shown, factor from SI to it).
DISPLAY_UNITS = {"m": ("mm", MM_PER_M), "N": ("N", 1.0), "s": ("s", 1.0), "1/s": ("1/s", 1.0),
                 "1": ("", 1.0), "N m": ("N·m", 1.0)}


@dataclass(frozen=True)
class Range:
    """Slider range in display units."""

    min: float
    max: float
    step: float


DURATION_RANGE = Range(0.1, 3.0, 0.05)  # simulated time [s]
ACTIVATION_RANGE = Range(0.0, 1.0, 0.01)
ACTIVATION_TIME_RANGE = Range(0.0, 2.0, 0.01)  # step time, ramp start/end [s]
DEFAULT_DURATION = 1.0


def mm(length_m: float) -> float:
    """A length in m as mm, rounded to 1e-6 mm so that 0.407 m shows as 407.0."""
    return round(length_m * MM_PER_M, 6)


def m(length_mm: float) -> float:
    """A length in mm as m."""
    return length_mm / MM_PER_M


def display_unit(unit: str) -> tuple[str, float]:
    """(unit shown, factor from SI to it) of the SI ``unit`` ("m" -> ("mm", 1000))."""
    return DISPLAY_UNITS.get(unit, (unit, 1.0))


def snap(value: float, step: float) -> float:
    """``value`` on the grid of ``step`` (rounded to 1e-6, as a slider shows it)."""
    return round(round(value / step) * step, 6)


def display_step(item) -> float:
    """The slider step of the experiment input ``item``, in display units."""
    return round(item.step * display_unit(item.unit)[1], 12)


def display_range(item, p) -> Range:
    """The slider range of the experiment input ``item`` for parameter set ``p``, in display
    units, its ends snapped to its step."""
    factor = display_unit(item.unit)[1]
    step = display_step(item)
    lo, hi = item.range(p)
    return Range(snap(lo * factor, step), snap(hi * factor, step), step)


def display_default(item, p) -> float:
    """The starting value of the experiment input ``item`` for ``p``, in display units, on
    its slider's grid and inside its range."""
    rng = display_range(item, p)
    value = snap(item.default(p) * display_unit(item.unit)[1], rng.step)
    return min(max(value, rng.min), rng.max)


def display_defaults(description, p) -> dict:
    """Control name -> starting value (display units) of every input of ``description``."""
    return {item.control: display_default(item, p) for item in description.inputs}


# --- Kept for tests/strategies.py and tests/test_properties.py, which read them; the labs
# --- read the descriptions themselves. Views of three experiments' inputs, in display units.


def total_length_range(p) -> Range:
    """Total length L [mm] a slider offers (the isometric experiment's input)."""
    return display_range(ml.Isometric.description.input("total_length"), p)


def muscle_length_range(p) -> Range:
    """Initial muscle length [mm] a slider offers."""
    return display_range(ml.Isometric.description.input("initial_muscle_length"), p)


def load_range(p) -> Range:
    """Load F [N] a slider offers (the isotonic experiment's input)."""
    return display_range(ml.Isotonic.description.input("load"), p)


#: The rate C of the generic experiment's L(t) [1/s] a slider offers.
RATE_RANGE = display_range(ml.Generic.description.input("rate"), None)


def isometric_defaults(p) -> dict:
    """The isometric lab's starting values by control name (display units)."""
    return display_defaults(ml.Isometric.description, p)


def isotonic_defaults(p) -> dict:
    """The isotonic lab's starting values by control name (display units)."""
    return display_defaults(ml.Isotonic.description, p)


def generic_defaults(p) -> dict:
    """The generic lab's starting values by control name (display units)."""
    return display_defaults(ml.Generic.description, p)
