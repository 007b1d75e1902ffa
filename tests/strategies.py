"""Hypothesis strategies for settings a student can reach: parameter sets from the parameter
sliders' ranges (model.md §3 metadata), experiments from their descriptions (every input within
the range its lab's slider offers, ml.EXPERIMENTS), activations of every kind the labs and the
API take (constant, step, ramp, samples, a function of time) with the activation panel's
ranges (musclelab/ui/defaults.py, which imports no widget library)."""

from __future__ import annotations

import dataclasses
import math

from hypothesis import assume
from hypothesis import strategies as st

import musclelab as ml
from musclelab.parameters import PARAMETER_NAMES, parameter_info
from musclelab.ui import defaults as d

#: Most samples of a drawn sampled activation or length (each knot is a corner the integrator
#: and the reference solve step onto).
MAX_DRAWN_KNOTS = 20


def _between(lo, hi):
    return st.floats(min_value=lo, max_value=hi, allow_nan=False, allow_infinity=False)


@st.composite
def parameter_sets(draw, source: str = "slider"):
    """A preset, with none, some or all fields moved within their ``source`` range
    ("slider", what the dashboard offers, or "allowed", what the model accepts), as the
    parameter panel does; sets the model refuses (LM_min above LM_opt, ...) are skipped."""
    p = ml.preset(draw(st.sampled_from(list(ml.PRESETS))))
    names = draw(st.sampled_from([(), (), "some", PARAMETER_NAMES]))
    if names == "some":
        names = draw(st.lists(st.sampled_from(PARAMETER_NAMES), min_size=1, max_size=3,
                              unique=True))
    changes = {}
    for name in names:
        lo, hi = parameter_info(name)[source][:2]
        changes[name] = draw(_between(lo, hi))
    if not changes:
        return p
    try:
        return dataclasses.replace(p, name=f"{p.name} (modified)", **changes)
    except ValueError:
        assume(False)


@st.composite
def knots(draw, lo: float, hi: float, duration: float = d.ACTIVATION_TIME_RANGE.max):
    """Sample times from 0 (or later) and values in ``[lo, hi]``: at least 2, strictly
    increasing times."""
    n = draw(st.integers(2, MAX_DRAWN_KNOTS))
    gaps = draw(st.lists(_between(1e-3, 1.0), min_size=n, max_size=n))
    start = draw(st.sampled_from([0.0, 0.0, draw(_between(0.0, 0.3))]))
    scale = duration / sum(gaps)
    times, t = [], start
    for gap in gaps:
        times.append(t)
        t += gap * scale
    values = draw(st.lists(_between(lo, hi), min_size=n, max_size=n))
    return times, values


class SmoothActivation:
    """A function of time for an activation: a mean and a sine wave, inside [0, 1]."""

    def __init__(self, mean: float, amplitude: float, frequency: float):
        self.mean, self.amplitude, self.frequency = mean, amplitude, frequency

    def __call__(self, t: float) -> float:
        return self.mean + self.amplitude * math.sin(2.0 * math.pi * self.frequency * t)

    def __repr__(self):
        return f"SmoothActivation({self.mean!r}, {self.amplitude!r}, {self.frequency!r})"


@st.composite
def activations(draw, kinds=("constant", "step", "ramp", "sampled", "function")):
    """Constant, step, ramp, samples (sometimes beyond [0, 1], then clipped, as AnyBody's
    exports ask) or a smooth function of time, with the activation panel's ranges."""
    level = draw(_between(d.ACTIVATION_RANGE.min, d.ACTIVATION_RANGE.max))
    times = _between(d.ACTIVATION_TIME_RANGE.min, d.ACTIVATION_TIME_RANGE.max)
    kind = draw(st.sampled_from(kinds))
    if kind == "constant":
        return level
    if kind == "step":
        return ml.step_activation(draw(times), level)
    if kind == "ramp":
        a, b = sorted((draw(times), draw(times)))
        return ml.ramp_activation(a, b, level)
    if kind == "sampled":
        clip = draw(st.booleans())
        t, phi = draw(knots(-0.1, 1.1) if clip else knots(0.0, 1.0))
        return ml.sampled_activation(t, phi, clip=clip)
    mean = draw(_between(0.05, 0.95))
    amplitude = draw(_between(0.0, min(mean, 1.0 - mean)))
    return SmoothActivation(mean, amplitude, draw(_between(0.1, 5.0)))


@st.composite
def experiments(draw, p, names=None):
    """An experiment of ``ml.EXPERIMENTS`` (all of them, or ``names``) with every input drawn
    within the range its slider offers for ``p`` (an optional input left to its default half
    of the time; a file input, e.g. samples of L(t), drawn in the range of the inputs it
    replaces, sometimes), built by its description; settings it refuses are skipped."""
    description = ml.EXPERIMENTS[draw(st.sampled_from(list(names or ml.EXPERIMENTS)))]
    activation = draw(activations())
    values = {}
    for item in description.inputs:
        if item.optional and draw(st.booleans()):
            values[item.name] = None
            continue
        values[item.name] = draw(_between(*item.range(p)))
    for file in description.files:
        if file.reads == "length" and draw(st.booleans()):
            lo, hi = description.input(file.replaces[0]).range(p)
            t, L = draw(knots(lo, hi))
            values[file.name] = ml.sampled_length(t, L)
    try:
        return description.build(values, activation)
    except ValueError:
        assume(False)


@st.composite
def settings(draw, source: str = "slider", names=None):
    """(experiment, parameters, duration, samples) as a student can set them."""
    p = draw(parameter_sets(source))
    experiment = draw(experiments(p, names))
    duration = draw(_between(d.DURATION_RANGE.min, d.DURATION_RANGE.max))
    samples = draw(st.sampled_from([d.LIVE_SAMPLES, d.EXPORT_SAMPLES]))
    return experiment, p, duration, samples
