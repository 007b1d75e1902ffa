"""Adaptive Dormand–Prince 5(4) integrator for one scalar state, with kink locking.

The evolution law has a single state (the muscle length), so a pure-Python Runge–Kutta step on
floats costs a few microseconds where a general vector solver pays numpy overhead on every call.
The method and its 4th-order continuous extension are those of Dormand & Prince (1980) as used
by ``scipy.integrate.RK45`` (Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4–II.6).

Kinks of the right-hand side (a slack tendon, a slack parallel element) are given as functions
``g(t, y)`` whose zero is the kink; a step that crosses one is redone so that it ends on it, so
no step straddles a kink. Time breakpoints (activation steps, ramp corners, sample knots) are
integration segment ends.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

# Dormand–Prince 5(4) tableau.
_C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0)
_A2 = (1 / 5,)
_A3 = (3 / 40, 9 / 40)
_A4 = (44 / 45, -56 / 15, 32 / 9)
_A5 = (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729)
_A6 = (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656)
_B = (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84)
# Error estimate: 5th-order minus embedded 4th-order weights (stage 7 = FSAL stage).
_E = (-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40)
# Dense output: y(t0 + x h) = y0 + h * sum_j (sum_i k_i P[i][j]) x^(j+1).
DENSE_P = (
    (1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432),
    (0.0, 0.0, 0.0, 0.0),
    (0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799),
    (0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072),
    (0.0, 127303824393 / 49829197408, -318862633887 / 49829197408,
     701980252875 / 199316789632),
    (0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844),
    (0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423),
)

_DENSE_P_ARRAY = np.array(DENSE_P)

SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
MAX_STEPS = 200_000  # a bound so no input can make a run hang


class StateOutOfDomain(Exception):
    """Raised by a right-hand side whose state is outside the model's domain."""


@dataclass
class Crossing:
    """A kink function changed sign: index of the kink, time, and the sign after crossing."""

    kink: int
    time: float
    sign: int


@dataclass
class Trajectory:
    """Accepted steps with their dense-output coefficients, and how the integration ended."""

    t0: np.ndarray
    h: np.ndarray
    y0: np.ndarray
    q: np.ndarray  # (n_steps, 4) dense-output coefficients
    t_end: float
    y_end: float
    ok: bool
    reason: str  # "" when ok; "domain", "overflow" or "max_steps" otherwise
    crossings: list
    n_rhs: int

    def __call__(self, t) -> np.ndarray:
        """State at the times ``t`` (inside ``[t0[0], t_end]``), from the dense output."""
        t = np.asarray(t, dtype=float)
        i = np.clip(np.searchsorted(self.t0, t, side="right") - 1, 0, self.t0.size - 1)
        h = self.h[i]
        x = (t - self.t0[i]) / h
        q = self.q[i]
        return self.y0[i] + h * x * (q[:, 0] + x * (q[:, 1] + x * (q[:, 2] + x * q[:, 3])))

    def scalar(self, t: float) -> float:
        """State at one time, in pure Python (for root finding on the dense output)."""
        i = min(max(bisect.bisect_right(self._t0_list, t) - 1, 0), len(self._t0_list) - 1)
        h = float(self.h[i])
        x = (t - self._t0_list[i]) / h
        q0, q1, q2, q3 = self._q_list[i]
        return self._y0_list[i] + h * x * (q0 + x * (q1 + x * (q2 + x * q3)))

    def __post_init__(self):
        self._t0_list = self.t0.tolist()
        self._y0_list = self.y0.tolist()
        self._q_list = self.q.tolist()


def _dense_coefficients(k):
    """``q_j = sum_i k_i P[i][j]``, unrolled (stage 2 has zero weights)."""
    k1, _, k3, k4, k5, k6, k7 = k
    P1, P3, P4, P5, P6, P7 = (DENSE_P[i] for i in (0, 2, 3, 4, 5, 6))
    return [k1 * P1[j] + k3 * P3[j] + k4 * P4[j] + k5 * P5[j] + k6 * P6[j] + k7 * P7[j]
            for j in range(4)]


def _dense(y0, h, q, x):
    """Dense output at fraction ``x`` of a step, from its coefficients ``q``."""
    return y0 + h * x * (q[0] + x * (q[1] + x * (q[2] + x * q[3])))


def _locate(g, t0, y0, h, k, s_old, x_hi=1.0):
    """Fraction x in (0, x_hi] of the step where ``g`` crosses zero (Illinois regula falsi)."""
    q = _dense_coefficients(k)
    lo, hi = 0.0, x_hi
    g_lo = g(t0, y0)
    g_hi = g(t0 + hi * h, _dense(y0, h, q, hi))
    if g_lo == 0.0:
        return 0.0
    side = 0
    for _ in range(60):
        x = (lo * g_hi - hi * g_lo) / (g_hi - g_lo) if g_hi != g_lo else 0.5 * (lo + hi)
        if not lo < x < hi:
            x = 0.5 * (lo + hi)
        gx = g(t0 + x * h, _dense(y0, h, q, x))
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
    return hi


def integrate(f, t_start, y_start, t_stop, *, rtol=1e-7, atol=1e-10, kinks=(),
              breakpoints=(), max_step=math.inf, first_step=None) -> Trajectory:
    """Integrate ``dy/dt = f(t, y)`` from ``t_start`` to ``t_stop`` (scalar ``y``).

    ``f`` may raise :class:`StateOutOfDomain` (or ``OverflowError``) for a state outside the
    model's domain: the step is shrunk and retried, and if no step longer than 1e-12 s stays
    inside the domain the integration stops there with ``ok=False``.
    """
    seg_ends = sorted({b for b in breakpoints if t_start < b < t_stop} | {t_stop})
    ts, hs, ys, ks, crossings = [], [], [], [], []
    signs = [None] * len(kinks)
    t, y = t_start, y_start
    n_rhs = 0
    h = first_step
    reason = ""
    for seg_end in seg_ends:
        # Inside a segment, evaluate f at times nudged left of the segment end, so that a step
        # in the input at ``seg_end`` (e.g. activation switched on) acts only after it.
        if seg_end == t_stop:
            fs = f
        else:
            t_left = seg_end - 1e-12 * max(1.0, abs(seg_end))

            def fs(tt, yy, _tl=t_left):
                return f(tt if tt < _tl else _tl, yy)

        try:
            k1 = fs(t, y)
        except (StateOutOfDomain, OverflowError, ZeroDivisionError):
            reason = "domain"
            break
        n_rhs += 1
        for i, g in enumerate(kinks):
            if signs[i] is None:
                v = g(t, y)
                signs[i] = (v > 0) - (v < 0) or None
        if h is None:
            h, extra = _initial_step(fs, t, y, k1, seg_end - t, rtol, atol)
            n_rhs += extra
        while t < seg_end:
            if len(ts) >= MAX_STEPS:
                reason = "max_steps"
                break
            h = min(h, max_step, seg_end - t)
            if seg_end - (t + h) < 1e-12 * max(1.0, abs(seg_end)):
                h = seg_end - t
            try:
                k, y_new, err = _step(fs, t, y, h, k1, rtol, atol)
                n_rhs += 6
            except (StateOutOfDomain, OverflowError, ZeroDivisionError):
                n_rhs += 6
                h *= 0.25
                if h < 1e-12:
                    reason = "domain"
                    break
                continue
            if not err <= 1.0:  # also rejects a NaN error estimate
                h *= MIN_FACTOR if err != err else max(MIN_FACTOR, SAFETY * err**-0.2)
                if h < 1e-14 * max(1.0, abs(t)):
                    reason = "domain"
                    break
                continue
            # Kink locking: if a kink function changed sign, redo the step up to the kink.
            first = None
            for i, g in enumerate(kinks):
                s_old = signs[i]
                v = g(t + h, y_new)
                s_new = (v > 0) - (v < 0)
                if s_old is None:
                    if s_new:
                        signs[i] = s_new
                        crossings.append(Crossing(i, t, s_new))
                    continue
                if s_new and s_new != s_old:
                    x = _locate(g, t, y, h, k, s_old)
                    if first is None or x < first[1]:
                        first = (i, x)
            if first is not None:
                i, x = first
                if x * h > 1e-12 * max(1.0, abs(t)) and x < 1.0:
                    h_k = x * h
                    try:
                        k, y_new, err = _step(fs, t, y, h_k, k1, rtol, atol)
                        n_rhs += 6
                    except (StateOutOfDomain, OverflowError, ZeroDivisionError):
                        h = 0.5 * h_k
                        continue
                    h_used = h_k
                    t_cross = t + h_k
                else:  # crossing at the very start or end of the step: keep the step
                    h_used = h
                    t_cross = t + x * h
                signs[i] = -signs[i]
                crossings.append(Crossing(i, t_cross, signs[i]))
            else:
                h_used = h
            ts.append(t)
            hs.append(h_used)
            ys.append(y)
            ks.append(k)
            t = t + h_used if (seg_end - (t + h_used)) > 0 else seg_end
            y = y_new
            k1 = k[6]
            factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**-0.2)
            h = h * max(factor, MIN_FACTOR) if first is None else h
        if reason:
            break
    if not ts:  # stopped before any step: a single zero-length "step" at the start
        ts, hs, ys, ks = [t_start], [1.0], [y_start], [(0.0,) * 7]
    return Trajectory(
        t0=np.array(ts), h=np.array(hs), y0=np.array(ys), q=np.array(ks) @ _DENSE_P_ARRAY,
        t_end=t, y_end=y, ok=not reason, reason=reason, crossings=crossings, n_rhs=n_rhs,
    )


def _step(f, t, y, h, k1, rtol, atol):
    a2, a3, a4, a5, a6 = _A2, _A3, _A4, _A5, _A6
    k2 = f(t + _C[1] * h, y + h * a2[0] * k1)
    k3 = f(t + _C[2] * h, y + h * (a3[0] * k1 + a3[1] * k2))
    k4 = f(t + _C[3] * h, y + h * (a4[0] * k1 + a4[1] * k2 + a4[2] * k3))
    k5 = f(t + _C[4] * h, y + h * (a5[0] * k1 + a5[1] * k2 + a5[2] * k3 + a5[3] * k4))
    k6 = f(t + h, y + h * (a6[0] * k1 + a6[1] * k2 + a6[2] * k3 + a6[3] * k4 + a6[4] * k5))
    b = _B
    y_new = y + h * (b[0] * k1 + b[2] * k3 + b[3] * k4 + b[4] * k5 + b[5] * k6)
    k7 = f(t + h, y_new)
    e = _E
    err_abs = h * (e[0] * k1 + e[2] * k3 + e[3] * k4 + e[4] * k5 + e[5] * k6 + e[6] * k7)
    scale = atol + rtol * max(abs(y), abs(y_new))
    return (k1, k2, k3, k4, k5, k6, k7), y_new, abs(err_abs) / scale


def _initial_step(f, t, y, f0, span, rtol, atol):
    """Starting step size (Hairer, Nørsett & Wanner, Solving ODEs I, §II.4)."""
    scale = atol + rtol * abs(y)
    d0, d1 = abs(y) / scale, abs(f0) / scale
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, span)
    try:
        f1 = f(t + h0, y + h0 * f0)
    except (StateOutOfDomain, OverflowError, ZeroDivisionError):
        return h0 * 0.01, 1
    d2 = abs(f1 - f0) / scale / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.2
    return min(100 * h0, h1, span), 1
