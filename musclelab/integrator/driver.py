"""``integrate``: the adaptive loop that drives the steps, segment by segment.

A run is cut into segments at the breakpoints of its inputs (activation steps, ramp corners,
sampled knots). In each, steps are taken (:mod:`.steps`) by the method the stiffness switch
chooses (:mod:`.stiffness`); a rejected step is retried shorter; a step that crosses a kink is
redone so that it ends on the kink, and a step that reaches a stop ends the run there
(:mod:`.crossings`); the accepted steps become the trajectory (:mod:`.assembly`).
"""

from __future__ import annotations

import math

from ..domain import StateOutOfDomain
from ..trajectory import DenseTrajectory, StopReason
from .assembly import StepLog
from .crossings import Watch
from .radau import NoConvergence, Radau
from .steps import ARITHMETIC_ERRORS, dense_coefficients, dopri_step, initial_step
from .stiffness import StiffnessSwitch

SAFETY, MIN_FACTOR, MAX_FACTOR = 0.9, 0.2, 10.0
MAX_STEPS = 200_000  # a bound so no input can make a run hang
#: A step redone up to a kink is redone again, up to this many times in all, while it still
#: ends past the kink (the straddling step's dense output carries stages from beyond it).
KINK_PASSES = 3

DOMAIN_ERRORS = (StateOutOfDomain, *ARITHMETIC_ERRORS)


def _left_of(seg_end: float, t_stop: float, *functions):
    """``(t_left, nudged)``: the ``functions`` of ``(t, y)`` evaluated at times nudged left
    of ``seg_end`` inside a segment, so that a step in an input at ``seg_end`` (an activation
    switched on) acts only after it (None stays None), and the time ``t_left`` from which
    they differ from ``functions`` (inf in the last segment, where they are the same)."""
    if seg_end == t_stop:
        return math.inf, functions
    t_left = seg_end - 1e-12 * max(1.0, abs(seg_end))

    def nudged(g):
        return None if g is None else lambda tt, yy: g(tt if tt < t_left else t_left, yy)

    return t_left, tuple(nudged(g) for g in functions)


def integrate(f, t_start, y_start, t_stop, *, rtol=1e-7, atol=1e-10, jac=None,
              f_and_jac=None, kinks=(), breakpoints=(), corners=(), stops=(),
              max_step=math.inf, first_step=None, max_change=math.inf,
              change_window=(-math.inf, math.inf)) -> DenseTrajectory:
    """Integrate ``dy/dt = f(t, y)`` from ``t_start`` to ``t_stop`` (scalar ``y``).

    Parameters
    ----------
    f : callable
        ``f(t, y)``; it may raise :class:`~musclelab.domain.StateOutOfDomain` (or
        ``OverflowError``) for a state outside the model's domain: the step is shrunk and
        retried, and if no step longer than 1e-12 s stays inside the domain the run stops
        there (:attr:`StopReason.DOMAIN`).
    t_start, y_start, t_stop : float
        Start time and state, end time.
    rtol, atol : float
        Tolerances of the error control.
    jac : callable, optional
        ``df/dy(t, y)``; without it the integrator never switches to Radau IIA.
    f_and_jac : callable, optional
        ``(f(t, y), df/dy(t, y))`` at once, for the implicit steps' Newton iterations (which
        need both at each stage); default: ``f`` and ``jac`` in turn.
    kinks : sequence of Kink
        Kinks of ``f``; no step straddles one.
    breakpoints : sequence of float
        Times where an input of ``f`` may jump: segment ends, after which the step size is
        estimated afresh.
    corners : sequence of float
        Times where an input of ``f`` is continuous but a derivative jumps (the knots of a
        sampled profile): segment ends, the step size carried over.
    stops : sequence of Stop
        Stop conditions; the run ends where one reaches zero, with its reason.
    max_step, first_step : float, optional
        Longest step; first step (default: estimated).
    max_change, change_window : float and (float, float), optional
        Largest change of ``y`` in one step whose span of ``y`` meets ``change_window``: such
        a step that changes it more is read as an error ``|dy| / max_change`` (rejected, or a
        shorter next step). The error control alone can step over a feature of ``f`` that is
        narrower than a step, where ``f`` is nearly constant on both sides of it.

    Returns
    -------
    DenseTrajectory
        The accepted steps with their dense output, the crossings and how the run ended.
    """
    restarts = {b for b in breakpoints if t_start < b < t_stop}
    seg_ends = sorted(restarts | {c for c in corners if t_start < c < t_stop} | {t_stop})
    window_lo, window_hi = change_window
    log = StepLog()
    log_explicit = log.explicit
    watch = Watch(kinks, stops)
    after = watch.after
    switch = StiffnessSwitch(jac is not None)
    radau = Radau(rtol, atol) if jac is not None else None
    if jac is not None and f_and_jac is None:
        def f_and_jac(tt, yy):
            return f(tt, yy), jac(tt, yy)
    t, y = t_start, y_start
    n_rhs = n_steps = 0
    h = first_step
    reason = StopReason.COMPLETED
    for seg_end in seg_ends:
        plain = (f, jac, f_and_jac)
        t_left, nudged = _left_of(seg_end, t_stop, *plain)
        fs, js, fjs = nudged
        try:
            k1 = fs(t, y)
        except DOMAIN_ERRORS:
            reason = StopReason.DOMAIN
            break
        n_rhs += 1
        watch.start(t, y)
        if h is None or t in restarts:  # a step carried over a breakpoint knows nothing of it
            if radau is not None:
                radau.restart()
            h_start, extra = initial_step(fs, t, y, k1, seg_end - t, rtol, atol, DOMAIN_ERRORS)
            h = h_start if h is None else min(h, h_start)
            n_rhs += extra
        close = 1e-12 * max(1.0, abs(seg_end))  # a step ending this near the end ends on it
        while t < seg_end:
            if n_steps >= MAX_STEPS:
                reason = StopReason.MAX_STEPS
                break
            if h > max_step:
                h = max_step
            if seg_end - (t + h) < close:
                h = seg_end - t
            # only a step that reaches t_left evaluates where the nudge changes anything
            fs, js, fjs = nudged if t + h >= t_left else plain
            stiff = switch.stiff
            try:
                if stiff:
                    y_new, err, q, hj, f1, calls = radau.step(fs, js, fjs, t, y, h, k1)
                    n_rhs += calls
                else:
                    k, y_new, err, hl = dopri_step(fs, t, y, h, k1, rtol, atol)
                    n_rhs += 6
                    q = None
                if abs(y_new - y) > max_change and min(y, y_new) <= window_hi and \
                        max(y, y_new) >= window_lo:  # read as an error: rejected, or shorter
                    err = max(err, abs(y_new - y) / max_change)
            except NoConvergence as failed:
                n_rhs += failed.calls
                h *= radau.rejected(None)
                if h < 1e-12:
                    reason = StopReason.DOMAIN
                    break
                continue
            except DOMAIN_ERRORS:
                n_rhs += 6
                h *= 0.25
                if h < 1e-12:
                    reason = StopReason.DOMAIN
                    break
                continue
            if not err <= 1.0:  # also rejects a NaN error estimate
                if stiff:
                    h *= radau.rejected(err) if err == err else MIN_FACTOR
                else:
                    switch.rejected(hl)
                    h *= max(MIN_FACTOR, SAFETY * err**-0.2) if err == err else MIN_FACTOR
                if h < 1e-14 * max(1.0, abs(t)):
                    reason = StopReason.DOMAIN
                    break
                continue
            # a kink crossed: redo the step up to it; a stop reached: the step (and the run)
            # ends there
            kink = stop = None
            crossed = after(t, t + h, y_new)
            if crossed is not None:
                if q is None:  # the dense output of a Dormand-Prince step, when needed
                    q = dense_coefficients(k)
                changed, reached, near = crossed
                for i in changed:
                    x = watch.locate_kink(i, t, y, h, q)
                    if kink is None or x < kink[1]:
                        kink = (i, x)
                for i in reached:
                    x = watch.locate_stop(i, t, y, h, q)
                    if stop is None or x < stop[1]:
                        stop = (i, x)
                for i in near:  # reached and left inside the step
                    x_peak = watch.peak(i, t, y, h, q)
                    if x_peak is not None:
                        x = watch.locate_stop(i, t, y, h, q, x_peak)
                        if stop is None or x < stop[1]:
                            stop = (i, x)
                if stop is not None and kink is not None:
                    if stop[1] <= kink[1]:
                        kink = None  # the stop comes first: no kink is crossed before it
                    else:
                        stop = None  # the step now ends on the kink, before the stop
            h_used = h
            if kink is not None or stop is not None:
                x = kink[1] if kink is not None else stop[1]
                redo = x * h > 1e-12 * max(1.0, abs(t)) and x < 1.0
                if redo:
                    try:
                        h_used, y_new, err, q, k, hj, hl, f1, calls = _redo_short(
                            fs, js, fjs, t, y, x * h, k1, rtol, atol, radau if stiff else None,
                            watch, None if kink is None else kink[0])
                    except (NoConvergence, *DOMAIN_ERRORS):
                        h = 0.5 * x * h
                        continue
                    n_rhs += calls
                    watch.moved(t + h_used, y_new)
                if kink is not None:
                    watch.cross(kink[0], t + h_used if redo else t + x * h)
            if stiff:
                log.implicit_step(t, h_used, y, q)
            else:
                log_explicit(t, h_used, y, k)
            n_steps += 1
            t = t + h_used if (seg_end - (t + h_used)) > 0 else seg_end
            y = y_new
            if stop is not None:
                reason = watch.stops[stop[0]].reason
                break
            if stiff:
                k1 = f1
                factor = radau.accepted(t, err)
                switch.accepted_implicit(hj * factor)
            else:
                k1 = k[6]
                factor = MAX_FACTOR if err == 0.0 else SAFETY * err**-0.2
                if factor > MAX_FACTOR:
                    factor = MAX_FACTOR
                switch.accepted_explicit(hl)
            if kink is None:
                h = h * (factor if factor > MIN_FACTOR else MIN_FACTOR)
        if reason is not StopReason.COMPLETED:
            break
    return log.trajectory(t_start, y_start, t, y, reason, watch.crossings, n_rhs)


def _redo_short(fs, js, fjs, t, y, h_k, k1, rtol, atol, radau, watch, kink):
    """The step from ``(t, y)`` redone with the length ``h_k`` up to a kink (``kink``: its
    index, or None for a stop), and again on its own dense output while it still ends past the
    kink; ``radau`` the implicit stepper for a stiff step, else None (Dormand–Prince). Returns
    the step's length, state, error, dense coefficients (Radau) or stages (Dormand–Prince),
    ``h |df/dy|`` estimates, last stage and the evaluations it took."""
    q = k = hj = hl = f1 = None
    stiff = radau is not None
    calls = 0
    for attempt in range(KINK_PASSES):
        if stiff:
            y_new, err, q, hj, f1, n = radau.step(fs, js, fjs, t, y, h_k, k1)
            calls += n
        else:
            k, y_new, err, hl = dopri_step(fs, t, y, h_k, k1, rtol, atol)
            calls += 6
        if kink is None or attempt + 1 == KINK_PASSES or \
                not watch.still_past(kink, t + h_k, y_new):
            break
        if not stiff:
            q = dense_coefficients(k)
        x_k = watch.locate_kink(kink, t, y, h_k, q)
        if not 1e-12 * max(1.0, abs(t)) < x_k * h_k < h_k:
            break
        h_k *= x_k
    return h_k, y_new, err, q, k, hj, hl, f1, calls
