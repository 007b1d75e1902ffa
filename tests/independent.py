"""An independent statement of the model (model.md §3–§6, §9) and a tight-tolerance solve of it.

Written from model.md alone, sharing no code with musclelab, so that tests compare the package
against a second implementation: scipy's DOP853 at rtol = 1e-11 on a plain numpy right-hand
side, kink to kink, and scipy's Radau at the same tolerances on a stretch where DOP853 would
take minutes (a very stiff tendon). Parameters are plain numbers (:class:`Numbers`); the
thesis soleus is the default, and :func:`numbers_of` reads any parameter set's numbers
(nothing else) from its attributes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import least_squares, root

TIGHT_RTOL, TIGHT_ATOL = 1e-11, 1e-14
#: A kink function (m) within this of zero is on its kink.
KINK_TOLERANCE = 1e-13
#: At most this many kink-to-kink segments per piece of the inputs.
MAX_KINK_SEGMENTS = 100
#: Right-hand-side evaluations DOP853 may spend on one kink-to-kink stretch before the stretch
#: is taken as stiff and solved with Radau instead (a non-stiff 1-s run takes a few thousand).
DOP853_BUDGET = 60_000
#: The edges of the force-length curve, in widths from its peak (fL = exp(-8) = 3e-4 there):
#: the solve stops at them as at a kink.
PEAK_WIDTHS = 4.0
FIELDS = ("max_isometric_force", "min_muscle_length", "optimal_muscle_length",
          "max_muscle_length", "resting_muscle_length", "tendon_slack_length",
          "tendon_strain_at_max_force", "tendon_shape", "pe_c1", "pe_c2", "fibre_twitch")


@dataclass(frozen=True)
class Numbers:
    """The eleven numbers of model.md §3 and what follows from them."""

    F0M: float
    LM_MIN: float
    LM_OPT: float
    LM_MAX: float
    L0M: float
    LST: float
    EPS0: float
    J: float
    C1: float
    C2: float
    TWITCH: float

    @property
    def VMAX(self):
        return self.TWITCH * self.LM_OPT

    @property
    def A(self):  # Hill's a [N]
        return 0.25 * self.F0M

    @property
    def B(self):  # Hill's b [m/s]
        return 0.25 * self.VMAX

    @property
    def L0T(self):
        return self.LST * (1 + self.EPS0)

    @cached_property
    def gaussian(self):
        """(mu, sigma) of the force-length Gaussian through (LM_min, 0.01), (LM_opt, 1),
        (LM_max, 0.01): closed form if symmetric, else scipy's least_squares (Levenberg-Marquardt)
        from several starting widths, the best fit kept."""
        if math.isclose(self.LM_OPT - self.LM_MIN, self.LM_MAX - self.LM_OPT, rel_tol=1e-12):
            return self.LM_OPT, (self.LM_MAX - self.LM_OPT) / np.sqrt(2 * np.log(100.0))
        x = np.array([self.LM_MIN, self.LM_OPT, self.LM_MAX])
        y = np.array([0.01, 1.0, 0.01])

        def residual(theta):
            return np.exp(-(x - theta[0]) ** 2 / (2 * theta[1] ** 2)) - y

        def jacobian(theta):
            e = np.exp(-(x - theta[0]) ** 2 / (2 * theta[1] ** 2))
            return np.column_stack([e * (x - theta[0]) / theta[1] ** 2,
                                    e * (x - theta[0]) ** 2 / theta[1] ** 3])

        def gradient(theta):  # of the cost: J^T r
            return jacobian(theta).T @ residual(theta)

        # the cost has local minima for far-apart points: start from several widths
        span = self.LM_MAX - self.LM_MIN
        best = None
        for width in np.geomspace(1e-3, 1.0, 13) * span:
            sol = least_squares(residual, [self.LM_OPT, width], jac=jacobian, method="lm",
                                xtol=1e-15, ftol=1e-15, gtol=1e-15)
            if best is None or sol.cost < best.cost:
                best = sol
        theta = best.x
        # where the cost is flat (a narrow peak between far points) its relative change
        # stops Levenberg-Marquardt short of the minimum: solve the normal equations there
        polished = root(gradient, theta, method="hybr", options={"xtol": 1e-15}).x
        if (np.linalg.norm(gradient(polished)) < np.linalg.norm(gradient(theta))
                and np.sum(residual(polished) ** 2) <= 2 * best.cost * (1 + 1e-12)):
            theta = polished
        return float(theta[0]), abs(float(theta[1]))


SOLEUS = Numbers(2830.0, 0.02, 0.04, 0.06, 0.048, 0.375, 0.053, 3.0, 15.0, 1.5, 10.0)

# The soleus, as module constants (the tests of model.md §8 read them).
F0M, LM_MIN, LM_OPT, LM_MAX, L0M = SOLEUS.F0M, SOLEUS.LM_MIN, SOLEUS.LM_OPT, SOLEUS.LM_MAX, \
    SOLEUS.L0M
LST, EPS0, J, C1, C2, TWITCH = SOLEUS.LST, SOLEUS.EPS0, SOLEUS.J, SOLEUS.C1, SOLEUS.C2, \
    SOLEUS.TWITCH
VMAX, A, B, L0T = SOLEUS.VMAX, SOLEUS.A, SOLEUS.B, SOLEUS.L0T
SIGMA = SOLEUS.gaussian[1]


def numbers_of(parameters) -> Numbers:
    """The numbers of a parameter set (read as floats by their model.md names)."""
    return Numbers(*(float(getattr(parameters, name)) for name in FIELDS))


def fl(lm, P=SOLEUS):
    mu, sigma = P.gaussian
    return np.exp(-((lm - mu) ** 2) / (2 * sigma**2))


def fpe(lm, P=SOLEUS):
    lam = lm / P.L0M
    with np.errstate(over="ignore"):
        return np.where(lm > P.L0M, 2 * P.C1 * lam / P.L0M * (lam**2 - 1)
                        * np.exp(P.C2 * (lam**2 - 1) ** 2), 0.0)


def ft(lt, P=SOLEUS):
    with np.errstate(over="ignore"):
        return np.where(lt > P.LST, P.F0M / (np.e**P.J - 1)
                        * (np.exp(P.J * (lt - P.LST) / (P.L0T - P.LST)) - 1), 0.0)


def lt_of_force(f, P=SOLEUS):
    return P.LST + (P.L0T - P.LST) / P.J * np.log(f * (np.e**P.J - 1) / P.F0M + 1)


def speed(tendon_force, lm, phi, P=SOLEUS):
    """The evolution law, model.md §5."""
    tau = tendon_force - fpe(lm, P)
    return P.B * (tau - phi * P.F0M * fl(lm, P)) / (tau + P.A)


def hill_speed(tendon_force, lm, phi, P=SOLEUS):
    """Classic Hill with an elastic tendon (model.md §9): FT = FPE + phi F0M fL fV(v) solved
    for v with fV(v) = A (vmax + v) / (A vmax - v), A = 0.25."""
    tau = tendon_force - fpe(lm, P)
    tau0 = phi * P.F0M * fl(lm, P)
    # tau (A vmax - v) = tau0 A (vmax + v)  =>  v = A vmax (tau - tau0) / (tau + A tau0)
    return 0.25 * P.VMAX * (tau - tau0) / (tau + 0.25 * tau0)


def required_activation(tendon_force, lm, v, P=SOLEUS):
    """The activation the evolution law needs for the speed v at (FT, LM), model.md §11:
    phi = (tau - v (tau + a) / b) / (F0M fL(LM)), tau = FT - FPE(LM)."""
    tau = tendon_force - fpe(lm, P)
    return (tau - v * (tau + P.A) / P.B) / (P.F0M * fl(lm, P))


class TightSolveFailed(AssertionError):
    """Neither DOP853 nor Radau reached the end at the tight tolerances (scipy's message)."""


class _TooStiff(Exception):
    """DOP853 spent its evaluation budget: the stretch is stiff."""


def _integrate(rhs, span, y0, events):
    """DOP853 at the tight tolerances; where the stretch is stiff (DOP853's step is then held
    by its stability, not its accuracy, and a run takes minutes) scipy's Radau (implicit, order
    5) at the same tolerances, with the Jacobian by finite differences. Radau also where
    DOP853 gives up: its error norm is err5^2 / sqrt(err5^2 + 0.01 err3^2), and at a speed of
    1e-160 m/s (an activation of 1e-158) the squares underflow, the divisor rounds to 0 and
    the norm is NaN, every step rejected."""
    calls = [0]

    def counted(s, y):
        calls[0] += 1
        if calls[0] > DOP853_BUDGET:
            raise _TooStiff
        return rhs(s, y)

    try:
        sol = solve_ivp(counted, span, [y0], method="DOP853", rtol=TIGHT_RTOL,
                        atol=TIGHT_ATOL, dense_output=True, events=list(events))
    except _TooStiff:
        sol = None
    if sol is None or not sol.success:
        sol = solve_ivp(rhs, span, [y0], method="Radau", rtol=TIGHT_RTOL, atol=TIGHT_ATOL,
                        dense_output=True, events=list(events))
    if not sol.success:
        raise TightSolveFailed(sol.message)
    return sol


def tight_solve(kind, value, lm0, phi=1.0, t_end=1.0, samples=1001, length=None, P=SOLEUS,
                law="evolution", breakpoints=(), t_start=0.0, times=None):
    """Muscle length at ``samples`` times for an isometric (value = L), isotonic (value = F)
    or generic (``length`` = callable L(t)) experiment; ``phi`` a number or a callable of t
    (then piecewise smooth between ``breakpoints``, integrated as separate pieces); ``law``:
    "evolution" or "elastic_hill"; ``t_start`` and ``times`` (inside [t_start, t_end]): a solve
    from t_start, sampled at those times instead."""
    activation = phi if callable(phi) else (lambda t: phi)
    rate = speed if law == "evolution" else hill_speed

    def force(t, lm):
        if kind == "isometric":
            return ft(value - lm, P)
        if kind == "isotonic":
            return value
        return ft(length(t) - lm, P)

    def total_length(t, lm):
        if kind == "isometric":
            return value
        if kind == "isotonic":
            return lm + lt_of_force(value, P)
        return length(t)

    # where the tendon goes slack and the parallel element starts, the right-hand side has a
    # kink (FT is only continuous there): each piece is integrated kink to kink, as an
    # adaptive step that straddles one loses the method's order
    kinks = [lambda s, y: total_length(s, y[0]) - y[0] - P.LST, lambda s, y: y[0] - P.L0M]
    # nor a step across the edges of the force-length curve, PEAK_WIDTHS widths from its
    # peak: where the speed is constant on both sides of a narrow curve (an inactive muscle
    # pulled towards it by its load), the error estimate is zero and the steps grow past it
    mu, sigma = P.gaussian
    kinks += [lambda s, y: y[0] - (mu - PEAK_WIDTHS * sigma),
              lambda s, y: y[0] - (mu + PEAK_WIDTHS * sigma)]

    t = np.linspace(t_start, t_end, samples) if times is None else np.asarray(times, float)
    edges = [t_start, *sorted({b for b in breakpoints if t_start < b < t_end}), t_end]
    out = np.empty_like(t)
    y0 = lm0
    for a, b in zip(edges[:-1], edges[1:]):
        # inside a piece, the inputs are those of the piece (a step acts from its time on)

        def rhs(s, y, _a=a, _b=b):
            s_in = min(max(s, _a + 1e-12 * (_b - _a)), _b - 1e-12 * (_b - _a))
            return [float(rate(force(s, y[0]), y[0], activation(s_in), P))]

        start, active, segments = a, list(kinks), 0
        while True:
            segments += 1
            if segments > MAX_KINK_SEGMENTS:  # chattering about a kink: step over them all
                active = []
            # a kink the state sits on at the start counts only once it is crossed back (so
            # the root at the start is not found again): its next crossing goes against its
            # present rate
            v = rhs(start, [y0])[0]
            h = 1e-7 * max(b - a, 1e-3)
            events = []
            for g in active:
                def event(s, y, _g=g):
                    return _g(s, y)

                event.terminal, event.direction = True, 0.0
                if abs(g(start, [y0])) <= KINK_TOLERANCE:
                    event.direction = -np.sign(g(start + h, [y0 + h * v]) - g(start, [y0]))
                events.append(event)
            sol = _integrate(rhs, (start, b), y0, events)
            end, crossed = float(sol.t[-1]), sol.status == 1
            if crossed and end <= start + 1e-12 * (b - a):
                # on a kink it does not leave (at rest there): no longer a kink to stop at
                active = [g for g, ev in zip(active, sol.t_events) if not ev.size]
                continue
            if crossed:  # the step that found the kink straddled it: again, up to it
                sol = _integrate(rhs, (start, end), y0, ())
            inside = (t >= start) & (t <= end)
            if inside.any():  # a short piece may hold no sample
                out[inside] = sol.sol(t[inside])[0]
            y0 = float(sol.y[0, -1])
            if not crossed or end >= b:
                break
            start = end
    return t, out


def passive_equilibrium(L, P=SOLEUS):
    """LM with FT(L - LM) = FPE(LM) (model.md §6); L - LsT where both vanish on an interval."""
    from scipy.optimize import brentq

    if L - P.LST <= P.L0M:
        return L - P.LST
    return brentq(lambda lm: float(ft(L - lm, P) - fpe(lm, P)), P.L0M, L - P.LST, xtol=1e-15)


def _pchip(t, y, clip=None):
    """scipy's PCHIP through the samples, held beyond the first and last one (model.md §6),
    clipped to ``clip`` if given, and the times where it is not smooth: its inner knots and
    where it crosses a clip bound."""
    from scipy.interpolate import PchipInterpolator

    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    pchip = PchipInterpolator(t, y, extrapolate=False)

    def value(s):
        v = float(pchip(min(max(s, t[0]), t[-1])))
        return v if clip is None else min(max(v, clip[0]), clip[1])

    breaks = list(t)
    if clip is not None:
        for bound in clip:
            breaks += [float(r) for r in np.atleast_1d(pchip.solve(bound, extrapolate=False))
                       if t[0] < r < t[-1]]
    return value, breaks


def _activation_of(act):
    """(phi(t), breakpoints) of a musclelab activation, read as numbers: a level, a step or a
    ramp (start, end, level, initial), samples (t, y: PCHIP; clipped to [0, 1] if any sample
    lies outside, the only way musclelab accepts such samples) or a function of time."""
    if hasattr(act, "start") and hasattr(act, "end"):  # a step or a ramp
        start, end, level, initial = act.start, act.end, act.level, act.initial

        def phi(t):
            if t < start:
                return initial
            if t >= end:
                return level
            return initial + (level - initial) * (t - start) / (end - start)

        return phi, (start, end)
    if hasattr(act, "t") and hasattr(act, "y"):  # samples
        outside = np.any((act.y < 0.0) | (act.y > 1.0))
        return _pchip(act.t, act.y, (0.0, 1.0) if outside else None)
    if hasattr(act, "level"):  # a constant profile
        return (lambda t, _level=float(act.level): _level), ()
    if hasattr(act, "func"):  # a function of time, as a profile
        return act.func, ()
    if callable(act):  # a function of time
        return act, ()
    return (lambda t, _level=float(act): _level), ()


def total_length_rate(profile, t):
    """dL/dt of a generic experiment's total length at the times ``t``, from its numbers:
    the exponential's derivative, or the derivative of scipy's PCHIP through the samples
    (zero beyond the first and last one, where the samples are held)."""
    t = np.asarray(t, dtype=float)
    if hasattr(profile, "rate"):  # L(t) = (L0 - Linf) exp(-C t) + Linf
        return -profile.rate * (profile.initial - profile.final) * np.exp(-profile.rate * t)
    from scipy.interpolate import PchipInterpolator

    knots, y = np.asarray(profile.t, dtype=float), np.asarray(profile.y, dtype=float)
    rate = PchipInterpolator(knots, y, extrapolate=False).derivative()(t)
    return np.where((t < knots[0]) | (t > knots[-1]), 0.0, rate)


def solve_experiment(experiment, parameters, t_end, samples, law="evolution"):
    """The muscle length at ``samples`` times over ``[0, t_end]`` for a musclelab experiment,
    read as numbers only (its length, load, exponential or sampled L(t), its activation: see
    _activation_of): the experiment as this module states it, solved tightly."""
    P = numbers_of(parameters)
    phi, breakpoints = _activation_of(experiment.activation)
    kind, length, value = experiment.kind, None, None
    lm0 = experiment.initial_muscle_length
    if kind == "quick_release":  # held at L until t_r, then the load F: two solves
        t = np.linspace(0.0, t_end, samples)
        tr, lm = experiment.release_time, np.empty(samples)
        before = t < tr
        if tr > 0.0:
            _, held = tight_solve("isometric", experiment.total_length, lm0, phi, t_end=tr,
                                  P=P, law=law, breakpoints=breakpoints,
                                  times=np.append(t[before], tr))
            lm[before], lm0 = held[:-1], float(held[-1])  # the muscle does not jump
        if before.all():  # every sample before the release (a run stopped by it)
            return lm
        _, lm[~before] = tight_solve("isotonic", experiment.load, lm0, phi, t_end=t_end, P=P,
                                     law=law, breakpoints=breakpoints, t_start=tr,
                                     times=t[~before])
        return lm
    if kind == "isometric":
        value = experiment.total_length
    elif kind == "isotonic":
        value = experiment.load
    else:
        profile = experiment.total_length
        if hasattr(profile, "rate"):  # L(t) = (L0 - Linf) exp(-C t) + Linf
            L0, Linf, C = profile.initial, profile.final, profile.rate

            def length(t):
                return (L0 - Linf) * math.exp(-C * t) + Linf
        else:  # samples of L(t)
            length, knots = _pchip(profile.t, profile.y)
            L0 = length(0.0)
            breakpoints = (*breakpoints, *knots)
        if lm0 is None:
            lm0 = passive_equilibrium(L0, P)
    _, lm = tight_solve(kind, value, lm0, phi, t_end=t_end, samples=samples, length=length,
                        P=P, law=law, breakpoints=breakpoints)
    return lm
