"""Where a step crosses a kink or reaches a stop: sign watches and location on the dense output.

A kink or a stop is a function ``g(t, y)`` (:class:`~musclelab.trajectory.Kink`,
:class:`~musclelab.trajectory.Stop`). :class:`Watch` keeps each kink function's sign and
tells which changed sign over a step and which stop functions reached zero.
:func:`locate` finds the fraction of the step where a function changes sign, on the step's
dense output (Illinois regula falsi).
"""

from __future__ import annotations

import math

from ..roots import golden_minimum
from ..trajectory import Crossing
from .steps import dense_value

#: :func:`peak_fraction`'s probes of a step (fractions), and its golden-section search around
#: the largest (to a bracket of 1e-4 of the step).
PROBES = (0.25, 0.5, 0.75)
PROBE_SPACING, PEAK_XTOL = 0.25, 1e-4


def peak_fraction(along) -> float | None:
    """A fraction of a step where ``along(x)`` (a stop's function along the step's dense
    output, smooth: the inputs' breakpoints end steps) is at or past zero, at a probe or at
    its largest inside the step; None where it stays below zero there. Three probes, then a
    golden-section search around the largest."""
    best_x, best = max(((x, along(x)) for x in PROBES), key=lambda item: item[1])
    if best >= 0.0:
        return best_x
    x, value = golden_minimum(lambda s: -along(s), best_x - PROBE_SPACING,
                              best_x + PROBE_SPACING, PEAK_XTOL)
    return x if value <= 0.0 else None


def sign(v: float) -> int:
    return (v > 0) - (v < 0)


def locate(g, t0, y0, h, q, s_old, x_hi=1.0, *, before=False):
    """Fraction x in (0, x_hi] of the step where ``g`` leaves the sign ``s_old``: the first
    fraction found past it, or with ``before`` the last one found still inside (where ``g``
    jumps there, the two differ by more than rounding)."""
    lo, hi = 0.0, x_hi
    g_lo = g(t0, y0)
    g_hi = g(t0 + hi * h, dense_value(y0, h, q, hi))
    if g_lo == 0.0:
        return 0.0
    side = 0
    for _ in range(60):
        x = (lo * g_hi - hi * g_lo) / (g_hi - g_lo) if g_hi != g_lo else 0.5 * (lo + hi)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        gx = g(t0 + x * h, dense_value(y0, h, q, x))
        if (gx > 0) == (s_old > 0) and gx != 0.0:
            lo, g_lo = x, gx
            if side == -1:
                g_hi *= 0.5
            side = -1
        else:
            hi, g_hi = x, gx
            if side == 1:
                g_lo *= 0.5
            side = 1
        if (hi - lo) * abs(h) < 1e-14 * max(1.0, abs(t0)):
            break
    return lo if before else hi


class Watch:
    """The kink functions' signs and the stop functions of a run: what a step crossed or
    reached, and the crossings so far.

    A kink function that is zero where the watch starts takes the sign it first has after a
    step (recorded as a crossing at that step's start).
    """

    def __init__(self, kinks, stops):
        self.kinks = tuple(kinks)
        self.stops = tuple(stops)
        self._kink_functions = tuple(k.function for k in self.kinks)
        self._stop_functions = tuple(s.function for s in self.stops)
        self._stop_checks = tuple((s.function, s.margin) for s in self.stops)
        # the values of the stops with a margin at the last step's end (the next one's start)
        self._last = [-math.inf] * len(self.stops)
        self.signs = [None] * len(self.kinks)
        self.crossings: list[Crossing] = []

    def start(self, t: float, y: float) -> None:
        """Take the kinks' signs at the start of a segment where they are still unknown."""
        for i, g in enumerate(self._kink_functions):
            if self.signs[i] is None:
                self.signs[i] = sign(g(t, y)) or None
        for i, (g, margin) in enumerate(self._stop_checks):
            if margin is not None:
                self._last[i] = g(t, y)

    def after(self, t: float, t_new: float, y_new: float):
        """What the step from time ``t`` to ``(t_new, y_new)`` crossed: None, or the indices of
        the kinks whose function changed sign, of the stops whose function reached zero, and
        of the stops to search inside the step (:meth:`peak`: within their margin of zero at
        either end) (three lists)."""
        changed = reached = near = None
        signs = self.signs
        for i, g in enumerate(self._kink_functions):
            v = g(t_new, y_new)
            s_new = (v > 0) - (v < 0)
            s_old = signs[i]
            if s_old is None:
                if s_new:
                    signs[i] = s_new
                    self.crossings.append(Crossing(self.kinks[i].name, t, s_new))
            elif s_new and s_new != s_old:
                changed = [*(changed or ()), i]
        last = self._last
        for i, (g, margin) in enumerate(self._stop_checks):
            v = g(t_new, y_new)
            if v >= 0.0:
                reached = [*(reached or ()), i]
            elif margin is not None:
                if v > -margin or last[i] > -margin:
                    near = [*(near or ()), i]
                last[i] = v
        if changed is None and reached is None and near is None:
            return None
        return changed or [], reached or [], near or []

    def moved(self, t: float, y: float) -> None:
        """The step just accepted was redone to end at ``(t, y)``: the stops with a margin
        take their values there (the next step's start)."""
        for i, (g, margin) in enumerate(self._stop_checks):
            if margin is not None:
                self._last[i] = g(t, y)

    def peak(self, i: int, t0, y0, h, q) -> float | None:
        """:func:`peak_fraction` of stop ``i``'s function along the step's dense output."""
        g = self._stop_functions[i]
        return peak_fraction(lambda x: g(t0 + x * h, dense_value(y0, h, q, x)))

    def locate_kink(self, i: int, t, y, h, q) -> float:
        """Fraction of the step where kink ``i`` is crossed."""
        return locate(self._kink_functions[i], t, y, h, q, self.signs[i])

    def locate_stop(self, i: int, t, y, h, q, x_hi: float = 1.0) -> float:
        """Fraction of the step where stop ``i`` is reached (the last one still inside), in
        ``(0, x_hi]`` (``x_hi``: where it is past zero)."""
        return locate(self._stop_functions[i], t, y, h, q, -1, x_hi, before=True)

    def still_past(self, i: int, t_new: float, y_new: float) -> bool:
        """True if a step ending at ``(t_new, y_new)`` still ends past kink ``i``."""
        return sign(self._kink_functions[i](t_new, y_new)) == -self.signs[i]

    def cross(self, i: int, time: float) -> None:
        """Kink ``i`` is crossed at ``time``: flip its sign and record it."""
        self.signs[i] = -self.signs[i]
        self.crossings.append(Crossing(self.kinks[i].name, time, self.signs[i]))
