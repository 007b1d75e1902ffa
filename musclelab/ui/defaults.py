"""Slider ranges and default settings of the labs (display units: mm, N, s).

These are user-interface choices, not physics: they scale with the parameter set so that every
preset opens on the same picture as the thesis's soleus (L = 407 mm, LM0 = 52 mm; 1300 N,
LM0 = 25 mm; L0 = 415 mm, L_inf = 405 mm, C = 8 1/s), and the ranges reach just past the
interesting places (the singular region beyond LM_max, a tendon stretched past L0T).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

MM_PER_M = 1000.0
#: Samples per run while a slider moves (the export recomputes with EXPORT_SAMPLES).
LIVE_SAMPLES = 401
EXPORT_SAMPLES = 1001


@dataclass(frozen=True)
class Range:
    """Slider range in display units."""

    min: float
    max: float
    step: float


def mm(length_m: float) -> float:
    """A length in m as mm, rounded to 1e-6 mm so that 0.407 m shows as 407.0."""
    return round(length_m * MM_PER_M, 6)


def m(length_mm: float) -> float:
    """A length in mm as m."""
    return length_mm / MM_PER_M


def _snap(value: float, step: float) -> float:
    return round(round(value / step) * step, 6)


def total_length_range(p) -> Range:
    """Total length L [mm]: from a tendon slack down to LM_min, up to L0T + LM_max."""
    lo = _snap(mm(p.tendon_slack_length + p.min_muscle_length), 0.1)
    hi = _snap(mm(p.tendon_length_at_max_force + p.max_muscle_length), 0.1)
    return Range(lo, hi, 0.1)


def muscle_length_range(p) -> Range:
    """Initial muscle length [mm]: 0.75 LM_min to a little beyond LM_max (the singular region)."""
    span = p.max_muscle_length - p.min_muscle_length
    lo = _snap(mm(0.75 * p.min_muscle_length), 0.1)
    hi = _snap(mm(p.max_muscle_length + 0.1 * span), 0.1)
    return Range(lo, hi, 0.1)


def load_range(p) -> Range:
    """Load F [N]: 0 to 1.25 F0M."""
    return Range(0.0, 10.0 * math.ceil(1.25 * p.max_isometric_force / 10.0), 1.0)


RATE_RANGE = Range(0.5, 40.0, 0.5)  # C of L(t) [1/s]
DURATION_RANGE = Range(0.1, 3.0, 0.05)  # simulated time [s]
ACTIVATION_RANGE = Range(0.0, 1.0, 0.01)
ACTIVATION_TIME_RANGE = Range(0.0, 2.0, 0.01)  # step time, ramp start/end [s]
DEFAULT_DURATION = 1.0


def isometric_defaults(p) -> dict:
    """The thesis's picture: L = LsT + 0.8 LM_opt (407 mm), LM0 = 1.3 LM_opt (52 mm)."""
    return {
        "total_length": _snap(mm(p.tendon_slack_length + 0.8 * p.optimal_muscle_length), 0.1),
        "initial_length": _snap(mm(1.3 * p.optimal_muscle_length), 0.1),
    }


def isotonic_defaults(p) -> dict:
    """1300 N for the soleus (scaled with F0M), LM0 = 0.625 LM_opt (25 mm)."""
    return {
        "load": float(round(1300.0 * p.max_isometric_force / 2830.0)),
        "initial_length": _snap(mm(0.625 * p.optimal_muscle_length), 0.1),
    }


def generic_defaults(p) -> dict:
    """L0 = LsT + LM_opt (415 mm), L_inf = LsT + 0.75 LM_opt (405 mm), C = 8 1/s."""
    return {
        "total_length": _snap(mm(p.tendon_slack_length + p.optimal_muscle_length), 0.1),
        "final_length": _snap(mm(p.tendon_slack_length + 0.75 * p.optimal_muscle_length), 0.1),
        "rate": 8.0,
    }
