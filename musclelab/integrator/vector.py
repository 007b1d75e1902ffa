"""``integrate_vector``: Dormand–Prince 5(4) on a small vector state, in pure Python.

The joint of model.md §12 has four states (the angle, the angular velocity and two muscle
lengths). For so few components a step on Python tuples costs less than the same step on numpy
arrays (whose per-call overhead is paid six times per step), so this is the scalar driver's
explicit method (:mod:`.steps`, the same tableau and continuous extension) written per
component: error control in the RMS norm of ``err_i / (atol_i + rtol max(|y_i|, |y_new_i|))``
as in :func:`scipy.integrate.solve_ivp`, segments at the inputs' breakpoints, no step
straddling a kink (redone to end on it, as the scalar driver does), stops located on the dense
output, and a step shrunk where the right-hand side leaves its domain.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..domain import StateOutOfDomain
from ..roots import NoBracket, brentq
from ..trajectory import Crossing, StopReason
from .crossings import peak_fraction
from .driver import KINK_PASSES, MAX_FACTOR, MAX_STEPS, MIN_FACTOR, SAFETY, _left_of
from .steps import ARITHMETIC_ERRORS, START_FRACTION
from .tableaux import A2, A3, A4, A5, A6, DENSE_P, B, C, E

DOMAIN_ERRORS = (StateOutOfDomain, *ARITHMETIC_ERRORS)


@dataclass
class VectorTrajectory:
    """The accepted steps of :func:`integrate_vector` with their dense output.

    From ``t0[i]``, of length ``h[i]``: ``y = y0[i] + h x (q0 + x (q1 + x (q2 + x q3)))`` at
    fraction ``x`` of the step (``q[i]``: four rows of coefficients, one column per
    component). ``reason`` says how it ended, ``stop`` the :class:`~musclelab.trajectory.Stop`
    that ended it (None otherwise), ``crossings`` the kinks crossed.
    """

    t0: np.ndarray
    h: np.ndarray
    y0: np.ndarray
    q: np.ndarray
    t_end: float
    y_end: tuple
    reason: StopReason
    stop: object
    crossings: list
    n_rhs: int

    @property
    def ok(self) -> bool:
        """True if the run reached its end."""
        return self.reason is StopReason.COMPLETED

    @property
    def steps(self) -> int:
        return int(self.t0.size)

    def __call__(self, t) -> np.ndarray:
        """The state at the times ``t`` (inside ``[t0[0], t_end]``): shape ``(len(t), n)``."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        if self.t0.size == 0:
            return np.tile(np.asarray(self.y_end, dtype=float), (t.size, 1))
        i = np.clip(np.searchsorted(self.t0, t, side="right") - 1, 0, self.t0.size - 1)
        h = self.h[i][:, None]
        x = ((t - self.t0[i]) / self.h[i])[:, None]
        q = self.q[i]  # (len(t), 4, n)
        return self.y0[i] + h * x * (q[:, 0] + x * (q[:, 1] + x * (q[:, 2] + x * q[:, 3])))


def _dopri(f, t, y, h, k1):
    """One Dormand–Prince step on tuples: the seven stages and the new state."""
    a2, (a31, a32), (a41, a42, a43) = A2[0], A3, A4
    a51, a52, a53, a54 = A5
    a61, a62, a63, a64, a65 = A6
    b1, _, b3, b4, b5, b6 = B
    k2 = f(t + C[1] * h, [yi + h * a2 * p for yi, p in zip(y, k1)])
    k3 = f(t + C[2] * h, [yi + h * (a31 * p + a32 * q) for yi, p, q in zip(y, k1, k2)])
    k4 = f(t + C[3] * h, [yi + h * (a41 * p + a42 * q + a43 * r)
                          for yi, p, q, r in zip(y, k1, k2, k3)])
    k5 = f(t + C[4] * h, [yi + h * (a51 * p + a52 * q + a53 * r + a54 * s)
                          for yi, p, q, r, s in zip(y, k1, k2, k3, k4)])
    k6 = f(t + h, [yi + h * (a61 * p + a62 * q + a63 * r + a64 * s + a65 * u)
                   for yi, p, q, r, s, u in zip(y, k1, k2, k3, k4, k5)])
    y_new = [yi + h * (b1 * p + b3 * r + b4 * s + b5 * u + b6 * w)
             for yi, p, r, s, u, w in zip(y, k1, k3, k4, k5, k6)]
    k7 = f(t + h, y_new)
    return (k1, k2, k3, k4, k5, k6, k7), y_new


def _error(k, y, y_new, h, rtol, atol):
    """The RMS norm of the embedded error estimate, scaled by the tolerances."""
    e1, _, e3, e4, e5, e6, e7 = E
    k1, _, k3, k4, k5, k6, k7 = k
    total = 0.0
    for i, (yi, yn) in enumerate(zip(y, y_new)):
        err = h * (e1 * k1[i] + e3 * k3[i] + e4 * k4[i] + e5 * k5[i] + e6 * k6[i] + e7 * k7[i])
        total += (err / (atol[i] + rtol * max(abs(yi), abs(yn)))) ** 2
    return math.sqrt(total / len(y))


def _dopri4(f, t, y, h, k1):
    """:func:`_dopri` written out for four components (the joint's state: a comprehension
    per stage costs more than the stage's arithmetic at this size)."""
    y0, y1, y2, y3 = y
    p0, p1, p2, p3 = k1
    c = h * A2[0]
    k2 = q0, q1, q2, q3 = f(t + C[1] * h, (y0 + c * p0, y1 + c * p1, y2 + c * p2, y3 + c * p3))
    a, b = h * A3[0], h * A3[1]
    k3 = r0, r1, r2, r3 = f(t + C[2] * h, (y0 + a * p0 + b * q0, y1 + a * p1 + b * q1,
                                           y2 + a * p2 + b * q2, y3 + a * p3 + b * q3))
    a, b, c = h * A4[0], h * A4[1], h * A4[2]
    k4 = s0, s1, s2, s3 = f(t + C[3] * h, (
        y0 + a * p0 + b * q0 + c * r0, y1 + a * p1 + b * q1 + c * r1,
        y2 + a * p2 + b * q2 + c * r2, y3 + a * p3 + b * q3 + c * r3))
    a, b, c, d = h * A5[0], h * A5[1], h * A5[2], h * A5[3]
    k5 = u0, u1, u2, u3 = f(t + C[4] * h, (
        y0 + a * p0 + b * q0 + c * r0 + d * s0, y1 + a * p1 + b * q1 + c * r1 + d * s1,
        y2 + a * p2 + b * q2 + c * r2 + d * s2, y3 + a * p3 + b * q3 + c * r3 + d * s3))
    a, b, c, d, e = h * A6[0], h * A6[1], h * A6[2], h * A6[3], h * A6[4]
    k6 = w0, w1, w2, w3 = f(t + h, (
        y0 + a * p0 + b * q0 + c * r0 + d * s0 + e * u0,
        y1 + a * p1 + b * q1 + c * r1 + d * s1 + e * u1,
        y2 + a * p2 + b * q2 + c * r2 + d * s2 + e * u2,
        y3 + a * p3 + b * q3 + c * r3 + d * s3 + e * u3))
    a, c, d, e, g = h * B[0], h * B[2], h * B[3], h * B[4], h * B[5]
    y_new = (y0 + a * p0 + c * r0 + d * s0 + e * u0 + g * w0,
             y1 + a * p1 + c * r1 + d * s1 + e * u1 + g * w1,
             y2 + a * p2 + c * r2 + d * s2 + e * u2 + g * w2,
             y3 + a * p3 + c * r3 + d * s3 + e * u3 + g * w3)
    return (k1, k2, k3, k4, k5, k6, f(t + h, y_new)), y_new


def _error4(k, y, y_new, h, rtol, atol):
    """:func:`_error` written out for four components."""
    e1, _, e3, e4, e5, e6, e7 = E
    (p0, p1, p2, p3), _, (r0, r1, r2, r3), (s0, s1, s2, s3), (u0, u1, u2, u3), \
        (w0, w1, w2, w3), (z0, z1, z2, z3) = k
    y0, y1, y2, y3 = y
    n0, n1, n2, n3 = y_new
    a0, a1, a2, a3 = atol
    d0 = h * (e1 * p0 + e3 * r0 + e4 * s0 + e5 * u0 + e6 * w0 + e7 * z0) / (
        a0 + rtol * max(abs(y0), abs(n0)))
    d1 = h * (e1 * p1 + e3 * r1 + e4 * s1 + e5 * u1 + e6 * w1 + e7 * z1) / (
        a1 + rtol * max(abs(y1), abs(n1)))
    d2 = h * (e1 * p2 + e3 * r2 + e4 * s2 + e5 * u2 + e6 * w2 + e7 * z2) / (
        a2 + rtol * max(abs(y2), abs(n2)))
    d3 = h * (e1 * p3 + e3 * r3 + e4 * s3 + e5 * u3 + e6 * w3 + e7 * z3) / (
        a3 + rtol * max(abs(y3), abs(n3)))
    return math.sqrt(0.25 * (d0 * d0 + d1 * d1 + d2 * d2 + d3 * d3))


def _dense(k):
    """The continuous extension's coefficients: four rows, one entry per component."""
    rows = []
    for j in range(4):
        P = [DENSE_P[m][j] for m in range(7)]
        rows.append([sum(P[m] * k[m][i] for m in (0, 2, 3, 4, 5, 6)) for i in range(len(k[0]))])
    return rows


def _dense_value(y0, h, q, x):
    return [y0[i] + h * x * (q[0][i] + x * (q[1][i] + x * (q[2][i] + x * q[3][i])))
            for i in range(len(y0))]


def _initial_step(f, t, y, f0, span, rtol, atol):
    """Hairer's starting step (Solving ODEs I, §II.4) in the RMS norm, times START_FRACTION."""
    n = len(y)
    scale = [a + rtol * abs(v) for a, v in zip(atol, y)]
    d0 = math.sqrt(sum((v / s) ** 2 for v, s in zip(y, scale)) / n)
    d1 = math.sqrt(sum((v / s) ** 2 for v, s in zip(f0, scale)) / n)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, span)
    try:
        f1 = f(t + h0, [v + h0 * d for v, d in zip(y, f0)])
    except DOMAIN_ERRORS:
        return h0 * 0.01
    d2 = math.sqrt(sum(((a - b) / s) ** 2 for a, b, s in zip(f1, f0, scale)) / n) / h0
    h1 = max(1e-6, h0 * 1e-3) if max(d1, d2) <= 1e-15 else (0.01 / max(d1, d2)) ** 0.2
    return min(START_FRACTION * min(100 * h0, h1), span)


def _along(g, t, y, h, q):
    """``g`` along the step's dense output, as a function of the fraction of the step."""
    return lambda x: g(t + x * h, _dense_value(y, h, q, x))


def _locate(g, t, y, h, q, x_hi=1.0):
    """The fraction of the step where ``g`` along the dense output changes sign."""
    try:
        return brentq(_along(g, t, y, h, q), 0.0, x_hi, xtol=1e-14)
    except NoBracket:
        return x_hi


def integrate_vector(f, t_start, y_start, t_stop, *, rtol=1e-7, atol=1e-10, kinks=(),
                     breakpoints=(), corners=(), stops=(), max_step=math.inf
                     ) -> VectorTrajectory:
    """Integrate ``dy/dt = f(t, y)`` (``y`` a short sequence of floats) from ``t_start`` to
    ``t_stop``.

    Parameters
    ----------
    f : callable
        ``f(t, y)`` returning a sequence of the same length; it may raise
        :class:`~musclelab.domain.StateOutOfDomain` (the step is shrunk; below 1e-12 s the run
        stops with :attr:`StopReason.DOMAIN`).
    t_start, y_start, t_stop : float, sequence of float, float
        Start time and state, end time.
    rtol : float
        Relative tolerance.
    atol : float or sequence of float
        Absolute tolerance, one per component or shared.
    kinks : sequence of Kink
        Kinks of ``f`` (``function(t, y)``); no step straddles one.
    breakpoints, corners : sequence of float
        Times where an input jumps (the step size is estimated afresh) or turns a corner.
    stops : sequence of Stop
        ``function(t, y)`` negative inside; its zero ends the run with its ``reason``.
    max_step : float
        Longest step [s].

    Returns
    -------
    VectorTrajectory
        The accepted steps with their dense output and how the run ended.
    """
    y = [float(v) for v in y_start]
    n = len(y)
    atol = [float(atol)] * n if np.ndim(atol) == 0 else [float(a) for a in atol]
    restarts = {b for b in breakpoints if t_start < b < t_stop}
    seg_ends = sorted(restarts | {c for c in corners if t_start < c < t_stop} | {t_stop})
    step, error = (_dopri4, _error4) if n == 4 else (_dopri, _error)
    kink_fns = [k.function for k in kinks]
    stop_fns = [s.function for s in stops]
    margins = [s.margin for s in stops]
    # the stops with a margin: their values at the last step's end (searched inside a step
    # that ends, or starts, within the margin of zero)
    last = [g(t_start, y) if m is not None else -math.inf for g, m in zip(stop_fns, margins)]
    t0s, hs, y0s, ks, crossings = [], [], [], [], []
    t, h, n_rhs, reason, stop_hit = t_start, None, 0, StopReason.COMPLETED, None
    # 0: on the kink at the start, its side is taken from the first step (no crossing)
    kink_signs = [0.0 if g(t, y) == 0.0 else math.copysign(1.0, g(t, y)) for g in kink_fns]
    for seg_end in seg_ends:
        t_left, (nudged,) = _left_of(seg_end, t_stop, f)
        try:
            k1 = nudged(t, y)
        except DOMAIN_ERRORS:
            reason = StopReason.DOMAIN
            break
        n_rhs += 1
        if h is None or t in restarts:
            h_start = _initial_step(nudged, t, y, k1, seg_end - t, rtol, atol)
            h = h_start if h is None else min(h, h_start)
            n_rhs += 1
        while t < seg_end:
            if len(t0s) >= MAX_STEPS:
                reason = StopReason.MAX_STEPS
                break
            h = min(h, max_step, seg_end - t)
            if seg_end - (t + h) < 1e-12 * max(1.0, abs(seg_end)):
                h = seg_end - t
            # only a step that reaches t_left evaluates where the nudge changes anything
            fs = nudged if t + h >= t_left else f
            try:
                k, y_new = step(fs, t, y, h, k1)
                n_rhs += 6
            except DOMAIN_ERRORS:
                n_rhs += 6
                h *= 0.25
                if h < 1e-12:
                    reason = StopReason.DOMAIN
                    break
                continue
            err = error(k, y, y_new, h, rtol, atol)
            if not err <= 1.0:
                h *= max(MIN_FACTOR, SAFETY * err**-0.2) if err == err else MIN_FACTOR
                if h < 1e-14 * max(1.0, abs(t)):
                    reason = StopReason.DOMAIN
                    break
                continue
            # the first kink crossed: the step is redone to end on it
            q = None
            # each kink's function at the step's end, once (reused below unless the step is
            # redone)
            g_ends = [g(t + h, y_new) for g in kink_fns]
            crossed = [i for i, g_end in enumerate(g_ends)
                       if kink_signs[i] != 0.0 and g_end != 0.0
                       and math.copysign(1.0, g_end) != kink_signs[i]]
            redone_to, h_tried = None, h
            if crossed:
                q = _dense(k)
                x, first = min((_locate(kink_fns[i], t, y, h, q), i) for i in crossed)
                for _ in range(KINK_PASSES):
                    if not (1e-12 * max(1.0, abs(t)) < x * h and x < 1.0):
                        break
                    h_k = x * h
                    try:
                        k_k, y_k = step(fs, t, y, h_k, k1)
                    except DOMAIN_ERRORS:
                        break
                    n_rhs += 6
                    h, k, y_new, q, redone_to = h_k, k_k, y_k, None, first
                    g_end = kink_fns[first](t + h, y_new)
                    if math.copysign(1.0, g_end) == kink_signs[first] or g_end == 0.0:
                        break  # ends on the kink (or just before it): done
                    q = _dense(k)
                    x = _locate(kink_fns[first], t, y, h, q)
                crossed = [i for i in crossed if i == redone_to] if redone_to is not None \
                    else crossed
            # a stop reached ends the step, and the run, there: at its end, or inside it
            hit, peaks = [], {}
            for i, g in enumerate(stop_fns):
                v = g(t + h, y_new)
                if v >= 0.0:
                    hit.append(i)
                elif margins[i] is not None:
                    if v > -margins[i] or last[i] > -margins[i]:
                        q = q or _dense(k)
                        x_peak = peak_fraction(_along(g, t, y, h, q))
                        if x_peak is not None:
                            hit.append(i)
                            peaks[i] = x_peak
                    last[i] = v
            if hit:
                q = q or _dense(k)
                x, stop_hit = min((_locate(stop_fns[i], t, y, h, q, peaks.get(i, 1.0)), i)
                                  for i in hit)
                t0s.append(t)
                hs.append(h)
                y0s.append(y)
                ks.append(k)
                y = _dense_value(y, h, q, x)
                t = t + x * h
                reason = stops[stop_hit].reason
                break
            t0s.append(t)
            hs.append(h)
            y0s.append(y)
            ks.append(k)  # the dense output's coefficients are made from them at the end
            if redone_to is not None:  # the step was shortened: its end moved
                g_ends = [g(t + h, y_new) for g in kink_fns]
            t = t + h if (seg_end - (t + h)) > 0 else seg_end
            y = y_new
            for i, g_now in enumerate(g_ends):
                if i == redone_to and kink_signs[i] != 0.0:
                    sign = -kink_signs[i]  # the step ends on the kink: it is crossed here
                else:
                    sign = math.copysign(1.0, g_now) if g_now != 0.0 else kink_signs[i]
                if kink_signs[i] == 0.0:
                    kink_signs[i] = sign if g_now != 0.0 else 0.0
                elif sign != kink_signs[i]:
                    crossings.append(Crossing(kinks[i].name, t, int(sign)))
                    kink_signs[i] = sign
            k1 = k[6]
            factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**-0.2)
            # after a step cut short at a kink, the next one tries the length this one tried
            h = h * max(factor, MIN_FACTOR) if redone_to is None else h_tried
        if reason is not StopReason.COMPLETED:
            break
    # q[i, j] = sum_m k[i, m] P[m, j]: every step's continuous extension in one product
    stages = np.asarray(ks, dtype=float).reshape(len(t0s), 7, n)
    q = np.einsum("smn,mj->sjn", stages, np.asarray(DENSE_P, dtype=float))
    return VectorTrajectory(np.asarray(t0s, dtype=float), np.asarray(hs, dtype=float),
                            np.asarray(y0s, dtype=float).reshape(len(t0s), n), q, float(t),
                            tuple(y), reason, None if stop_hit is None else stops[stop_hit],
                            crossings, n_rhs)
