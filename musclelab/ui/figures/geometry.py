"""The pure geometry of the figures: which samples to draw, bands, ranges, domains.

Plain numpy, no widget library, so it is tested without a front end: the samples of a curve
against time worth drawing (:func:`bent_samples`) and of a path in a plane
(:func:`thinned_path`), the outline of shaded stretches (:func:`band_outline`), vertical lines
on a [0, 1] scale (:func:`vertical_lines`), a padded range (:func:`padded`), the domain a scale
keeps while a drag stays inside it (:func:`sticky_domain`), and positions as fractions of a
domain (:func:`fraction_of`, :func:`value_of`).
"""

from __future__ import annotations

import numpy as np

#: Curves against time are drawn without the samples where they are straight: a sample is
#: kept where a line bends away from the chord of its neighbours by more than THIN_TOLERANCE
#: of the axis's span, and every THIN_EVERY-th sample anyway. A curve whose samples are all
#: that straight deviates from the line drawn by at most THIN_TOLERANCE THIN_EVERY^2 / 4 of
#: the span between two kept samples (3e-3 of it: a pixel of a 300-px plot).
THIN_TOLERANCE = 2e-4
THIN_EVERY = 8
#: The trajectory on the force-length plane is drawn from the samples that start each stretch
#: of this fraction of the axes' spans along it (see thinned_path).
PATH_SPACING = 0.004
#: A scale keeps its domain while the wanted one fits inside it and fills at least this share
#: of it: a drag then redraws only the marks, not the axes and every other mark of the figure.
STICKY_FILL = 0.7


def bent_samples(ys, span: float, *, tolerance: float = THIN_TOLERANCE,
                 every: int = THIN_EVERY) -> np.ndarray:
    """Which of the samples shared by the lines ``ys`` (one per row, on evenly spaced x) to
    draw: the first and the last, every ``every``-th, and each where a line bends, i.e. lies
    farther than ``tolerance`` × ``span`` from the chord of its two neighbours."""
    ys = np.atleast_2d(np.asarray(ys, dtype=float))
    n = ys.shape[1]
    keep = np.zeros(n, dtype=bool)
    keep[::max(int(every), 1)] = True
    keep[[0, -1]] = True
    if n > 2:
        bend = np.abs(ys[:, :-2] - 2.0 * ys[:, 1:-1] + ys[:, 2:]) * 0.5
        keep[1:-1] |= (bend > tolerance * max(float(span), 1e-300)).any(axis=0)
    return keep


def thinned_path(x, y, x_span: float, y_span: float, *, spacing: float = PATH_SPACING):
    """The samples of the path ``(x, y)`` that start each stretch of ``spacing`` along it (as
    fractions of the axes' spans), and the last one: points of the path itself, from which
    it is drawn without its crowded samples (a run settling at a steady state). Every sample
    left out lies within ``spacing`` of one kept; non-finite samples are dropped."""
    x = np.asarray(x, dtype=float)
    y = np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    if x.size < 3 or not (x_span > 0 and y_span > 0):
        return x, y
    step = np.hypot(np.diff(x) / x_span, np.diff(y) / y_span)
    stretch = np.floor(np.concatenate([[0.0], np.cumsum(step)]) / spacing)
    first = np.concatenate([[True], stretch[1:] != stretch[:-1]])
    first[-1] = True
    return x[first], y[first]


def band_outline(t, mask) -> tuple[np.ndarray, np.ndarray]:
    """Outline of the stretches where ``mask`` holds, as a step line from 0 to 1 (filled
    below it, it shades them): four points per stretch."""
    mask = np.asarray(mask, dtype=bool)
    t = np.asarray(t, dtype=float)
    if not mask.any():
        return np.zeros(0), np.zeros(0)
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    starts = np.flatnonzero(edges == 1)
    ends = np.minimum(np.flatnonzero(edges == -1), t.size - 1)
    x = np.column_stack([t[starts], t[starts], t[ends], t[ends]]).ravel()
    y = np.tile([0.0, 1.0, 1.0, 0.0], starts.size)
    return x, y


def vertical_lines(xs):
    """(x, y) rows of one vertical line from 0 to 1 (a [0, 1] y scale) at each of ``xs``."""
    xs = np.asarray(xs, dtype=float)
    return np.column_stack([xs, xs]), np.tile([0.0, 1.0], (xs.size, 1))


def padded(*arrays, pad: float = 0.05, include=()) -> tuple[float, float]:
    """Range covering the finite values of ``arrays`` and ``include``, padded on both sides."""
    parts = [np.asarray(a, dtype=float).ravel() for a in arrays] + [np.asarray(include, float)]
    values = np.concatenate(parts) if parts else np.zeros(1)
    values = values[np.isfinite(values)]
    if values.size == 0:
        return 0.0, 1.0
    lo, hi = float(values.min()), float(values.max())
    span = hi - lo if hi > lo else max(abs(hi), 1.0)
    return lo - pad * span, hi + pad * span


def sticky_domain(old_lo, old_hi, lo: float, hi: float, *, sticky: bool = True):
    """The domain a scale showing ``[old_lo, old_hi]`` (None: none yet) should get to show
    ``[lo, hi]``, or None to keep its own (also for a non-finite wish).

    An empty wish is widened to a little span. With ``sticky``, a wish that fits inside the
    old domain and fills at least STICKY_FILL of it keeps the old one; otherwise the new
    domain is widened by 10 % of its span on both sides and rounded outwards, so that the
    small changes of a slider drag fit inside it."""
    lo, hi = float(lo), float(hi)
    if not (np.isfinite(lo) and np.isfinite(hi)):
        return None
    if hi - lo <= 1e-12 * max(1.0, abs(lo)):
        pad = max(abs(lo) * 0.05, 1e-3)
        lo, hi = lo - pad, hi + pad
    if sticky and old_lo is not None and old_hi is not None:
        fits = old_lo <= lo and hi <= old_hi
        if fits and (hi - lo) >= STICKY_FILL * (old_hi - old_lo):
            return None
        span = hi - lo
        lo, hi = _round_out(lo - 0.1 * span, hi + 0.1 * span, lo, hi)
    return lo, hi


def _round_out(lo, hi, data_lo, data_hi):
    """Round ``[lo, hi]`` outwards to a step of about 1/50 of its span, never below 0 where
    the data are not negative (times, forces)."""
    step = 10 ** np.floor(np.log10((hi - lo) / 50.0))
    new_lo = np.floor(lo / step) * step
    if data_lo >= 0.0:
        new_lo = max(new_lo, 0.0)
    return float(new_lo), float(np.ceil(hi / step) * step)


def fraction_of(domain, values) -> np.ndarray:
    """``values`` as fractions of ``domain`` (anything with ``min`` and ``max``, a scale: 0 at
    its min, 1 at its max): where they sit on a [0, 1] scale that spans the same pixels
    (neither scale padded); 0.5 while the domain is unset or empty."""
    lo, hi = domain.min, domain.max
    values = np.asarray(values, dtype=float)
    if lo is None or hi is None or not hi > lo:
        return np.full(values.shape, 0.5)
    return (values - lo) / (hi - lo)


def value_of(domain, fractions) -> np.ndarray:
    """The inverse of :func:`fraction_of`: values in ``domain`` of fractions of it."""
    return domain.min + np.asarray(fractions, dtype=float) * (domain.max - domain.min)
