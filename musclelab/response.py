"""Measures of a response over time: rise time, the lag between two responses, integrals.

A response is a sampled history ``y(t)`` (a tendon force, say) that moves from a start value
(its first sample unless given: the formulations of a comparison share the start state, so
their responses are measured from the same value) towards its last sample. Its *level
crossing* ``t_x`` is the first time it has covered the fraction ``x`` of that change (linearly
interpolated between samples; the first sample if it starts there already). The *rise time*
is ``t_0.9 - t_0.1``; the *lag* of one response behind another is the difference of their
half-way times, ``t_0.5(y) - t_0.5(y_ref)``: the delay at half response, positive when ``y``
comes later. They are ``None`` where a response changes by less than ``MIN_RELATIVE_CHANGE``
of its size (nothing to measure). :func:`integral` is the trapezoidal rule of the work
figures; :func:`spans` the time spans where a condition holds on the samples.
"""

from __future__ import annotations

import numpy as np

#: A response that changes by less than this fraction of its largest magnitude has no rise.
MIN_RELATIVE_CHANGE = 1e-6


def crossing_time(t, y, fraction: float, start: float | None = None) -> float | None:
    """First time [s] at which ``y`` has covered ``fraction`` of its change from ``start``
    (default ``y[0]``) to ``y[-1]``; None if it hardly changes or never gets there."""
    t = np.asarray(t, dtype=float)
    y = np.asarray(y, dtype=float)
    if y.size < 2 or not np.all(np.isfinite(y)):
        return None
    y0 = float(y[0]) if start is None else float(start)
    change = y[-1] - y0
    size = max(float(np.max(np.abs(y))), abs(y0), 1e-300)
    if not abs(change) > MIN_RELATIVE_CHANGE * size:
        return None
    progress = (y - y0) / change  # 0 at the start value, 1 at the end
    reached = np.flatnonzero(progress >= fraction)
    if reached.size == 0:
        return None
    i = int(reached[0])
    if i == 0:
        return float(t[0])
    p0, p1 = progress[i - 1], progress[i]
    return float(t[i - 1] + (t[i] - t[i - 1]) * (fraction - p0) / (p1 - p0))


def rise_time(t, y, start: float | None = None, low: float = 0.1,
              high: float = 0.9) -> float | None:
    """``t_high - t_low`` [s]: how long ``y`` takes from 10 % to 90 % of its change."""
    t_low, t_high = crossing_time(t, y, low, start), crossing_time(t, y, high, start)
    if t_low is None or t_high is None:
        return None
    return t_high - t_low


def lag(t, y, y_ref, start: float | None = None) -> float | None:
    """Delay [s] of response ``y`` behind ``y_ref`` at half response (positive: ``y`` later);
    both measured from ``start`` (default: each from its first sample)."""
    a, b = crossing_time(t, y, 0.5, start), crossing_time(t, y_ref, 0.5, start)
    if a is None or b is None:
        return None
    return a - b


def integral(y, x) -> float:
    """``∫ y dx`` over the samples by the trapezoidal rule."""
    y, x = np.asarray(y, dtype=float), np.asarray(x, dtype=float)
    return float(np.sum(0.5 * (y[1:] + y[:-1]) * np.diff(x))) if x.size > 1 else 0.0


def spans(t, mask) -> tuple:
    """The ``(start, end)`` times of the runs of True in ``mask``."""
    mask = np.asarray(mask, dtype=bool)
    if not mask.any():
        return ()
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return tuple((float(t[a]), float(t[b])) for a, b in zip(starts, ends))
