"""Adaptive integrator for one scalar state: Dormand–Prince 5(4), RODAS4 where it is stiff.

The formulations have a single state (the muscle length), so a pure-Python step on floats costs
a few microseconds where a general vector solver pays numpy overhead on every call.

* Non-stiff stretches: the explicit Dormand–Prince 5(4) pair and its 4th-order continuous
  extension, as in ``scipy.integrate.RK45`` (Hairer, Nørsett & Wanner, *Solving ODEs I*,
  §II.4–II.6).
* Stiff stretches (a very stiff tendon or parallel element, the state near the singular
  region): an explicit step is limited by stability, not accuracy (``h |df/dy| <= 3.3``), and
  needs thousands of steps. Where the Dormand–Prince steps show it (Hairer's estimate of
  ``h |df/dy|`` beyond 1.5, counted as in his DOPRI5) the integrator switches to RODAS4, an L-stable
  Rosenbrock method of order 4(3) with a 3rd-order dense output (Hairer & Wanner, *Solving
  ODEs II*, §IV.7, coefficients of Hairer's ``rodas.f``), which needs ``df/dy`` (the
  formulation's analytic derivative, ``jac``) and ``df/dt`` (a finite difference). It switches
  back once ``h |df/dy|`` is small again. For a scalar state every linear solve of the method
  is one division. The samples between its steps come from the cubic Hermite interpolant of
  each step (more accurate there than the method's own 3rd-order one); the step is controlled
  by the method's error estimate and by the difference of the two interpolants.

Kinks of the right-hand side (a slack tendon, a slack parallel element) are given as functions
``g(t, y)`` whose zero is the kink; a step that crosses one is redone so that it ends on it, so
no step straddles a kink. ``stops`` are functions ``g(t, y)``, negative at the start, whose
zero ends the integration (a physical limit, located on the dense output like a kink). Time
breakpoints (activation steps, ramp corners) are integration segment ends.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass, field

import numpy as np

from .domain import StateOutOfDomain

__all__ = ["Crossing", "StateOutOfDomain", "Trajectory", "integrate"]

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

# RODAS4 (Hairer & Wanner, Solving ODEs II, §IV.7, Table 7.2; rodas.f), in the form
# (1/(gamma h) - J) u_i = f(t + c_i h, y + sum_j a_ij u_j) + sum_j (C_ij / h) u_j + d_i h f_t,
# y1 = y + sum_j a_6j u_j + u_6 (stiffly accurate); the error estimate is u_6.
_R_GAMMA = 0.25
_R_A = ((1.544,),
        (0.9466785280815826, 0.2557011698983284),
        (3.314825187068521, 2.896124015972201, 0.9986419139977817),
        (1.221224509226641, 6.019134481288629, 12.53708332932087, -0.687886036105895))
_R_C = ((-5.6688,),
        (-2.430093356833875, -0.2063599157091915),
        (-0.1073529058151375, -9.594562251023355, -20.47028614809616),
        (7.496443313967647, -10.24680431464352, -33.99990352819905, 11.7089089320616),
        (8.083246795921522, -7.981132988064893, -31.52159432874371, 16.31930543123136,
         -6.058818238834054))
_R_TIME = (0.0, 0.386, 0.21, 0.63, 1.0, 1.0)
_R_D = (0.25, -0.1043, 0.1035, -0.0362)
# RODAS4's dense output y(x) = y0 + x (y1 - y0 + (1 - x) (K1 + x K2)), K = H u
_R_H = ((10.12623508344586, -7.487995877610167, -34.80091861555747, -7.992771707568823,
         1.025137723295662),
        (-0.6762803392801253, 6.087714651680015, 16.43084320892478, 24.76722511418386,
         -6.594389125716872))

SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
ROSENBROCK_MAX_FACTOR = 6.0
#: Dormand–Prince is stable for ``h |df/dy|`` up to about 3.3 on the negative real axis, and
#: its step controller settles near 2 where stability holds the step, or alternates accepted
#: steps around 4 and 1 with rejected ones around 6 (accuracy alone gives ``h |df/dy|`` well
#: below 1 at these tolerances). As in Hairer's DOPRI5, steps (accepted or rejected) beyond
#: STIFF_BOUND count as evidence, and only NONSTIFF_RESET accepted steps in a row below it
#: clear it; STIFF_STEPS of evidence switch to RODAS4.
STIFF_BOUND, STIFF_STEPS, NONSTIFF_RESET = 1.5, 5, 6
#: Back to Dormand–Prince after this many RODAS4 steps whose next step has ``h |df/dy|``
#: below NONSTIFF_BOUND (where Dormand–Prince is stable with room to spare).
NONSTIFF_BOUND, NONSTIFF_STEPS = 1.0, 5
MAX_STEPS = 200_000  # a bound so no input can make a run hang
#: A step redone up to a kink is redone again, up to this many times in all, while it still
#: ends past the kink.
KINK_PASSES = 3
#: The first step of a run, and after each breakpoint of its inputs, is this fraction of the
#: classic estimate (:func:`_initial_step`).
START_FRACTION = 0.1

_DOMAIN_ERRORS = (StateOutOfDomain, OverflowError, ZeroDivisionError)


@dataclass
class Crossing:
    """A kink function changed sign: index of the kink, time, and the sign after crossing."""

    kink: int
    time: float
    sign: int


@dataclass
class Trajectory:
    """Accepted steps with their dense-output coefficients, and how the integration ended.

    ``reason`` is "" when the integration reached its end, else "domain" (no step stays inside
    the formulation's domain), "stop" (stop function ``stop_index`` reached zero) or
    "max_steps". ``stiff_steps`` counts the RODAS4 steps.
    """

    t0: np.ndarray
    h: np.ndarray
    y0: np.ndarray
    q: np.ndarray  # (n_steps, 4) dense-output coefficients
    t_end: float
    y_end: float
    ok: bool
    reason: str
    crossings: list
    n_rhs: int
    stop_index: int | None = None
    stiff_steps: int = 0
    kink_names: tuple = field(default=(), repr=False)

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

    @property
    def steps(self) -> int:
        return int(self.t0.size)

    def __post_init__(self):
        self._t0_list = self.t0.tolist()
        self._y0_list = self.y0.tolist()
        self._q_list = self.q.tolist()


def _dense_coefficients(k):
    """Dormand–Prince ``q_j = sum_i k_i P[i][j]``, unrolled (stage 2 has zero weights)."""
    k1, _, k3, k4, k5, k6, k7 = k
    P1, P3, P4, P5, P6, P7 = (DENSE_P[i] for i in (0, 2, 3, 4, 5, 6))
    return [k1 * P1[j] + k3 * P3[j] + k4 * P4[j] + k5 * P5[j] + k6 * P6[j] + k7 * P7[j]
            for j in range(4)]


def _dense(y0, h, q, x):
    """Dense output at fraction ``x`` of a step, from its coefficients ``q``."""
    return y0 + h * x * (q[0] + x * (q[1] + x * (q[2] + x * q[3])))


def _locate(g, t0, y0, h, q, s_old, x_hi=1.0):
    """Fraction x in (0, x_hi] of the step where ``g`` crosses zero (Illinois regula falsi)."""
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


def _sign(v: float) -> int:
    return (v > 0) - (v < 0)


def integrate(f, t_start, y_start, t_stop, *, rtol=1e-7, atol=1e-10, jac=None, kinks=(),
              breakpoints=(), stops=(), max_step=math.inf, first_step=None) -> Trajectory:
    """Integrate ``dy/dt = f(t, y)`` from ``t_start`` to ``t_stop`` (scalar ``y``).

    ``f`` may raise :class:`StateOutOfDomain` (or ``OverflowError``) for a state outside the
    model's domain: the step is shrunk and retried, and if no step longer than 1e-12 s stays
    inside the domain the integration stops there with ``ok=False``. ``jac(t, y)`` is
    ``df/dy``; without it the integrator never switches to RODAS4. ``stops``: functions of
    ``(t, y)`` that end the integration where they reach zero (reason "stop").
    """
    seg_ends = sorted({b for b in breakpoints if t_start < b < t_stop} | {t_stop})
    ts, hs, ys, ks, crossings = [], [], [], [], []
    rosenbrock_q = {}  # step index -> dense coefficients of a RODAS4 step
    signs = [None] * len(kinks)
    t, y = t_start, y_start
    n_rhs = 0
    h = first_step
    reason = ""
    stop_index = None
    stiff = False
    stiff_count = 0  # RODAS4: steps that could go back; Dormand-Prince: evidence of stiffness
    calm = 0  # Dormand-Prince: accepted steps in a row without evidence
    n_stiff_steps = 0
    for seg_end in seg_ends:
        # Inside a segment, evaluate f at times nudged left of the segment end, so that a step
        # in the input at ``seg_end`` (e.g. activation switched on) acts only after it.
        if seg_end == t_stop:
            fs, js = f, jac
        else:
            t_left = seg_end - 1e-12 * max(1.0, abs(seg_end))

            def fs(tt, yy, _tl=t_left):
                return f(tt if tt < _tl else _tl, yy)

            js = None if jac is None else (
                lambda tt, yy, _tl=t_left: jac(tt if tt < _tl else _tl, yy))

        try:
            k1 = fs(t, y)
        except _DOMAIN_ERRORS:
            reason = "domain"
            break
        n_rhs += 1
        for i, g in enumerate(kinks):
            if signs[i] is None:
                signs[i] = _sign(g(t, y)) or None
        if h is None or t > t_start:  # a step carried over a breakpoint knows nothing of it
            h_start, extra = _initial_step(fs, t, y, k1, seg_end - t, rtol, atol)
            h = h_start if h is None else min(h, h_start)
            n_rhs += extra
        while t < seg_end:
            if len(ts) >= MAX_STEPS:
                reason = "max_steps"
                break
            h = min(h, max_step, seg_end - t)
            if seg_end - (t + h) < 1e-12 * max(1.0, abs(seg_end)):
                h = seg_end - t
            try:
                if stiff:
                    y_new, err, q, hj, f1 = _rosenbrock_step(fs, js, t, y, h, k1, rtol, atol)
                    n_rhs += 8
                else:
                    k, y_new, err, hl = _step(fs, t, y, h, k1, rtol, atol)
                    n_rhs += 6
                    q = None
            except _DOMAIN_ERRORS:
                n_rhs += 6
                h *= 0.25
                if h < 1e-12:
                    reason = "domain"
                    break
                continue
            if not err <= 1.0:  # also rejects a NaN error estimate
                if not stiff and hl > STIFF_BOUND:
                    stiff_count += 1
                    calm = 0
                    if js is not None and stiff_count >= STIFF_STEPS:
                        stiff, stiff_count = True, 0
                if err != err:
                    h *= MIN_FACTOR
                else:
                    h *= max(MIN_FACTOR, SAFETY * err ** (-0.25 if stiff else -0.2))
                if h < 1e-14 * max(1.0, abs(t)):
                    reason = "domain"
                    break
                continue
            # Kink locking: if a kink function changed sign, redo the step up to the kink; a
            # stop function reaching zero ends the step (and the integration) there.
            first = None
            for i, g in enumerate(kinks):
                s_old = signs[i]
                s_new = _sign(g(t + h, y_new))
                if s_old is None:
                    if s_new:
                        signs[i] = s_new
                        crossings.append(Crossing(i, t, s_new))
                    continue
                if s_new and s_new != s_old:
                    if q is None:  # the dense output of a Dormand-Prince step, when needed
                        q = _dense_coefficients(k)
                    x = _locate(g, t, y, h, q, s_old)
                    if first is None or x < first[1]:
                        first = (i, x)
            stop_at = None
            for i, g in enumerate(stops):
                if g(t + h, y_new) >= 0.0:
                    if q is None:
                        q = _dense_coefficients(k)
                    x = _locate(g, t, y, h, q, -1)
                    if stop_at is None or x < stop_at[1]:
                        stop_at = (i, x)
            if stop_at is not None and first is not None:
                if stop_at[1] <= first[1]:
                    first = None  # the stop comes first: no kink is crossed before it
                else:
                    stop_at = None  # the step now ends on the kink, before the stop
            if first is not None or stop_at is not None:
                x = first[1] if first is not None else stop_at[1]
                redo = x * h > 1e-12 * max(1.0, abs(t)) and x < 1.0
                if redo:
                    h_k = x * h
                    try:
                        for attempt in range(KINK_PASSES):
                            if stiff:
                                y_new, err, q, hj, f1 = _rosenbrock_step(fs, js, t, y, h_k, k1,
                                                                         rtol, atol)
                            else:
                                k, y_new, err, hl = _step(fs, t, y, h_k, k1, rtol, atol)
                            n_rhs += 6
                            # the straddling step's dense output was made with stages from
                            # beyond the kink: if the redone step still ends past it, locate
                            # it again on this shorter step's own
                            if first is None or attempt + 1 == KINK_PASSES or \
                                    _sign(kinks[first[0]](t + h_k, y_new)) != -signs[first[0]]:
                                break
                            if not stiff:
                                q = _dense_coefficients(k)
                            x_k = _locate(kinks[first[0]], t, y, h_k, q, signs[first[0]])
                            if not 1e-12 * max(1.0, abs(t)) < x_k * h_k < h_k:
                                break
                            h_k *= x_k
                    except _DOMAIN_ERRORS:
                        h = 0.5 * h_k
                        continue
                    h_used = h_k
                else:  # crossing at the very start or end of the step: keep the step
                    h_used = h
                if first is not None:
                    i = first[0]
                    signs[i] = -signs[i]
                    crossings.append(Crossing(i, t + h_used if redo else t + x * h, signs[i]))
            else:
                h_used = h
            if stiff:
                rosenbrock_q[len(ts)] = q
                ks.append(None)
                n_stiff_steps += 1
            else:
                ks.append(k)
            ts.append(t)
            hs.append(h_used)
            ys.append(y)
            t = t + h_used if (seg_end - (t + h_used)) > 0 else seg_end
            y = y_new
            if stop_at is not None:
                reason, stop_index = "stop", stop_at[0]
                break
            if stiff:
                k1 = f1
                factor = (ROSENBROCK_MAX_FACTOR if err == 0.0
                          else min(ROSENBROCK_MAX_FACTOR, SAFETY * err**-0.25))
                stiff_count = stiff_count + 1 if hj * max(factor, MIN_FACTOR) < NONSTIFF_BOUND \
                    else 0
                if stiff_count >= NONSTIFF_STEPS:
                    stiff, stiff_count = False, 0
            else:
                k1 = k[6]
                factor = MAX_FACTOR if err == 0.0 else min(MAX_FACTOR, SAFETY * err**-0.2)
                if hl > STIFF_BOUND:
                    stiff_count, calm = stiff_count + 1, 0
                else:
                    calm += 1
                    if calm >= NONSTIFF_RESET:
                        stiff_count = 0
                if js is not None and stiff_count >= STIFF_STEPS:
                    stiff, stiff_count, calm = True, 0, 0
            h = h * max(factor, MIN_FACTOR) if first is None else h
        if reason:
            break
    if not ts:  # stopped before any step: a single zero-length "step" at the start
        ts, hs, ys, ks = [t_start], [1.0], [y_start], [(0.0,) * 7]
    K = np.array([k if k is not None else (0.0,) * 7 for k in ks])
    q_all = K @ _DENSE_P_ARRAY
    for i, q in rosenbrock_q.items():
        q_all[i] = q
    return Trajectory(
        t0=np.array(ts), h=np.array(hs), y0=np.array(ys), q=q_all, t_end=t, y_end=y,
        ok=not reason, reason=reason, crossings=crossings, n_rhs=n_rhs, stop_index=stop_index,
        stiff_steps=n_stiff_steps,
    )


def _step(f, t, y, h, k1, rtol, atol):
    """One Dormand–Prince step: stages, new state, scaled error and Hairer's estimate of
    ``h |df/dy|`` from the last two stages (both at ``t + h``)."""
    a2, a3, a4, a5, a6 = _A2, _A3, _A4, _A5, _A6
    k2 = f(t + _C[1] * h, y + h * a2[0] * k1)
    k3 = f(t + _C[2] * h, y + h * (a3[0] * k1 + a3[1] * k2))
    k4 = f(t + _C[3] * h, y + h * (a4[0] * k1 + a4[1] * k2 + a4[2] * k3))
    k5 = f(t + _C[4] * h, y + h * (a5[0] * k1 + a5[1] * k2 + a5[2] * k3 + a5[3] * k4))
    y6 = y + h * (a6[0] * k1 + a6[1] * k2 + a6[2] * k3 + a6[3] * k4 + a6[4] * k5)
    k6 = f(t + h, y6)
    b = _B
    y_new = y + h * (b[0] * k1 + b[2] * k3 + b[3] * k4 + b[4] * k5 + b[5] * k6)
    k7 = f(t + h, y_new)
    e = _E
    err_abs = h * (e[0] * k1 + e[2] * k3 + e[3] * k4 + e[4] * k5 + e[5] * k6 + e[6] * k7)
    scale = atol + rtol * max(abs(y), abs(y_new))
    dy = y_new - y6
    h_lambda = abs(h * (k7 - k6) / dy) if dy != 0.0 else 0.0
    return (k1, k2, k3, k4, k5, k6, k7), y_new, abs(err_abs) / scale, h_lambda


def _rosenbrock_step(f, jac, t, y, h, f0, rtol, atol):
    """One RODAS4 step: new state, scaled error, dense coefficients, ``h |df/dy|`` and
    ``f(t + h, y_new)``."""
    J = jac(t, y)
    delta = math.sqrt(2.2e-16 * max(1e-5, abs(t)))
    f_t = (f(t + delta, y) - f0) / delta
    w = 1.0 / (1.0 / (_R_GAMMA * h) - J)  # the scalar (1/(gamma h) - J)^-1
    A, C, c, d = _R_A, _R_C, _R_TIME, _R_D
    u1 = w * (f0 + h * d[0] * f_t)
    u2 = w * (f(t + c[1] * h, y + A[0][0] * u1) + h * d[1] * f_t + C[0][0] / h * u1)
    u3 = w * (f(t + c[2] * h, y + A[1][0] * u1 + A[1][1] * u2) + h * d[2] * f_t
              + (C[1][0] * u1 + C[1][1] * u2) / h)
    u4 = w * (f(t + c[3] * h, y + A[2][0] * u1 + A[2][1] * u2 + A[2][2] * u3) + h * d[3] * f_t
              + (C[2][0] * u1 + C[2][1] * u2 + C[2][2] * u3) / h)
    y5 = y + A[3][0] * u1 + A[3][1] * u2 + A[3][2] * u3 + A[3][3] * u4
    u5 = w * (f(t + h, y5) + (C[3][0] * u1 + C[3][1] * u2 + C[3][2] * u3 + C[3][3] * u4) / h)
    y6 = y5 + u5
    u6 = w * (f(t + h, y6) + (C[4][0] * u1 + C[4][1] * u2 + C[4][2] * u3 + C[4][3] * u4
                              + C[4][4] * u5) / h)
    y_new = y6 + u6
    scale = atol + rtol * max(abs(y), abs(y_new))
    # Dense output: RODAS4's own 3rd-order interpolant is y + x (dy + (1 - x) (K1 + x K2)),
    # K = H u. In the moderately stiff regime (h |df/dy| of a few) it is off by ten times more
    # than the cubic Hermite interpolant through (y, f0) and (y_new, f1), which is what the
    # samples are drawn from; the two midpoints' difference estimates the interpolation error,
    # and the larger of it and u6 controls the step.
    f1 = f(t + h, y_new)
    H1, H2 = _R_H
    u = (u1, u2, u3, u4, u5)
    K1 = sum(a * b for a, b in zip(H1, u))
    K2 = sum(a * b for a, b in zip(H2, u))
    delta_y = y_new - y
    mid_rodas = y + 0.5 * (delta_y + 0.5 * (K1 + 0.5 * K2))
    # Hermite: y + h x (f0 + x (3 s - 2 f0 - f1) + x^2 (f0 + f1 - 2 s)), s = (y_new - y) / h
    slope = delta_y / h
    q = (f0, 3.0 * slope - 2.0 * f0 - f1, f0 + f1 - 2.0 * slope, 0.0)
    mid_hermite = y + 0.5 * h * (q[0] + 0.5 * (q[1] + 0.5 * q[2]))
    err = max(abs(u6), abs(mid_rodas - mid_hermite)) / scale
    return y_new, err, q, h * abs(J), f1


def _initial_step(f, t, y, f0, span, rtol, atol):
    """Starting step size (Hairer, Nørsett & Wanner, Solving ODEs I, §II.4), times
    START_FRACTION: from rest, a muscle can be at its fastest at once (the speed jumps to
    -vmax as the activation does), and over a step of Hairer's size the embedded error
    estimate can then be a thousand times too small (its asymptotic regime starts below)."""
    scale = atol + rtol * abs(y)
    d0, d1 = abs(y) / scale, abs(f0) / scale
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, span)
    try:
        f1 = f(t + h0, y + h0 * f0)
    except _DOMAIN_ERRORS:
        return h0 * 0.01, 1
    d2 = abs(f1 - f0) / scale / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.2
    return min(START_FRACTION * min(100 * h0, h1), span), 1
