"""``simulate``: one experiment, one parameter set, sampled trajectory (api.md)."""

from __future__ import annotations

import functools
from numbers import Integral
from types import MappingProxyType

import numpy as np

from .equilibria import passive_equilibrium
from .evolution_law import EvolutionLaw
from .experiments import (
    Experiment,
    Isometric,
    Isotonic,
    activation_profile,
    check_experiment,
    check_parameters,
)
from .integrator import integrate
from .loading import GenericLoading, IsometricLoading, IsotonicLoading
from .parameters import MuscleParameters
from .result import Event, Result
from .validation import ModelDomainError, check_range

#: Integrator tolerances: every muscle length within 2e-6 m of an rtol=1e-11 solve
#: (tests/test_accuracy.py), with room to spare; tightening them costs speed only.
RTOL, ATOL = 1e-6, 1e-10
#: |dLM/dt| below this fraction of vmax counts as "steady state reached".
STEADY_SPEED_FRACTION = 1e-3
#: A local minimum of v + vmax below TOUCH_FRACTION vmax on the samples is refined; it counts as
#: reaching the speed limit if it is within TOUCH_TOLERANCE vmax of it (the dense output's
#: accuracy is far better than 1e-7 vmax = 0.04 mm/s).
TOUCH_FRACTION, TOUCH_TOLERANCE = 1e-2, 1e-7
MAX_FORCE_FACTOR = 10.0  # loads and tendon forces up to 10 F0M (see limits)
MAX_DURATION = 1e4  # s; a bound against typos (a day of muscle time is not a teaching case)
MAX_SAMPLES = 10_000_000


def simulate(experiment: Experiment, parameters: MuscleParameters, duration: float = 1.0,
             samples: int = 1001, *, model=EvolutionLaw) -> Result:
    """Simulate ``experiment`` for ``duration`` seconds, sampled at ``samples`` equal steps.

    Parameters
    ----------
    experiment : Isometric, Isotonic or Generic
        What is held or prescribed (model.md §6).
    parameters : MuscleParameters
        The muscle–tendon unit, e.g. ``ml.soleus()``.
    duration : float
        Simulated time in s, ``0 < duration <= 1e4``.
    samples : int
        Number of equally spaced output times from 0 to ``duration``, both included (>= 2).
    model : class, optional
        The formulation: called with ``parameters``, it provides ``rhs``, ``outputs``,
        ``kinks``, ``domain_margin`` and ``vmax`` as :class:`~musclelab.evolution_law.
        EvolutionLaw` does (the default, model.md §5); other formulations slot in here.

    Returns
    -------
    Result
        Every output array at the sample times, ``ok``/``message`` and the ``events``.
        A run that reaches the singular region mid-way returns ``ok=False``, the samples up to
        that point and the reason in ``message``.

    Raises
    ------
    ModelDomainError
        The start lies in the singular region of the law (``tau + a <= 0``, model.md §5).
    ValueError
        Any input out of range; the message names the quantity, its value and the range.

    Examples
    --------
    >>> import musclelab as ml
    >>> res = ml.simulate(ml.Isotonic(load=1300.0, initial_muscle_length=0.025), ml.soleus())
    >>> res.ok, round(float(res.muscle_length[-1]), 4)
    (True, 0.0318)
    """
    check_parameters(parameters)
    check_experiment(experiment)
    duration = check_range("duration", duration, 0.0, MAX_DURATION, unit="s",
                           low_inclusive=False)
    if isinstance(samples, bool) or not isinstance(samples, Integral):
        raise ValueError(f"samples must be an integer >= 2, got {samples!r}")
    if not 2 <= samples <= MAX_SAMPLES:
        raise ValueError(f"samples = {samples} is out of range: allowed 2 <= samples <= "
                         f"{MAX_SAMPLES}")
    law = model(parameters)
    loading, LM0 = setup(experiment, parameters)
    activation = activation_profile(experiment)
    check_start(law, loading, LM0)

    traj = integrate(
        law.rhs(loading, activation), 0.0, LM0, duration, rtol=RTOL, atol=ATOL,
        kinks=loading.kinks + law.kinks,
        breakpoints=tuple(activation.breakpoints) + tuple(loading.breakpoints),
    )
    t = np.linspace(0.0, duration, samples)
    if not traj.ok:
        t = t[t <= traj.t_end]
    out = law.outputs(t, traj(t), loading, activation)
    events = _kink_events(traj, loading.kink_names + law.kink_names)
    events += _speed_events(t, out["contraction_speed"], law, traj, loading, activation)
    message = _summary(out, events, traj, law, loading)
    if not traj.ok:
        events.append(Event("domain_reached", traj.t_end, message))
    events.sort(key=lambda e: e.time)
    return Result(**out, t=t, ok=traj.ok, message=message, events=tuple(events),
                  experiment=experiment, parameters=parameters,
                  stats={"steps": int(traj.t0.size), "rhs_evaluations": traj.n_rhs})


@functools.lru_cache(maxsize=64)
def limits(p: MuscleParameters) -> MappingProxyType:
    """Largest inputs the model is meant for, for parameter set ``p`` (SI units).

    ``load``: 10 F0M. ``total_length``: 2 LM_max plus the tendon length at 10 F0M.
    ``initial_muscle_length``: 2 LM_max. Beyond them the curves are far outside the range they
    were fitted for (and forces grow like exp(exp(.)) towards overflow).
    """
    from .curves import curves_for

    max_force = MAX_FORCE_FACTOR * p.max_isometric_force
    return MappingProxyType({  # cached per parameter set, so read-only
        "load": max_force,
        "total_length": 2.0 * p.max_muscle_length + float(curves_for(p).tendon.length(max_force)),
        "initial_muscle_length": 2.0 * p.max_muscle_length,
    })


def setup(experiment: Experiment, p: MuscleParameters):
    """The loading of ``experiment`` and its initial muscle length, checked against ``p``."""
    from .curves import curves_for

    check_experiment(experiment)
    tendon = curves_for(p).tendon
    top = limits(p)

    def upper(name, value, unit):
        try:
            return check_range(name, value, None, top[name], unit=unit)
        except ValueError as err:
            raise ValueError(f"{err} for {p.name} (see musclelab.simulation.limits)") from None

    if isinstance(experiment, Isometric):
        upper("total_length", experiment.total_length, "m")
        LM0 = upper("initial_muscle_length", experiment.initial_muscle_length, "m")
        return IsometricLoading(experiment.total_length, tendon), LM0
    if isinstance(experiment, Isotonic):
        upper("load", experiment.load, "N")
        LM0 = upper("initial_muscle_length", experiment.initial_muscle_length, "m")
        return IsotonicLoading(experiment.load, tendon), LM0
    loading = GenericLoading(experiment.total_length, tendon)
    L0 = upper("total_length", experiment.total_length.scalar(0.0), "m")
    if experiment.total_length.final is not None:
        upper("total_length", experiment.total_length.final, "m")
    if experiment.initial_muscle_length is None:
        LM0 = passive_equilibrium(L0, p)
    else:
        LM0 = check_range("initial_muscle_length", experiment.initial_muscle_length, 0.0,
                          min(L0, top["initial_muscle_length"]), unit="m",
                          low_inclusive=False, high_inclusive=L0 > top["initial_muscle_length"])
    return loading, LM0


def check_start(law, loading, LM0: float) -> None:
    """Raise :class:`ModelDomainError` if the start lies in the singular region."""
    if law.domain_margin(loading, 0.0, LM0) > 0.0:
        return
    raise ModelDomainError(domain_message(law, loading, LM0, 0.0, at_start=True))


def domain_message(law, loading, LM: float, t: float, at_start: bool) -> str:
    """Plain-words explanation of the singular region, with the limit and what to change."""
    p = law.parameters
    FPE = law.curves.parallel.scalar(LM)
    FT = loading.tendon_force_scalar(t, LM)
    limit = law.singular_length(loading, t)
    where = "The start" if at_start else f"At t = {t:.3f} s the state"
    text = (
        f"{where} is in the singular region of the model: at a muscle length of "
        f"{LM * 1e3:.1f} mm the parallel element pulls with {FPE:.4g} N while the tendon "
        f"carries only {FT:.4g} N, so the active force tau = FT - FPE is at or below -a = "
        f"{-p.hill_a:.0f} N and the evolution law gives no physical speed."
    )
    if limit is not None:
        text += f" Keep the muscle length below {limit * 1e3:.1f} mm"
        if at_start:
            text += (" (lower the initial muscle length, or give the tendon more load or a "
                     "longer total length).")
        else:
            text += " (give the tendon more load or a longer total length)."
    return text


_KINK_EVENTS = {
    ("tendon", 1): ("tendon_taut", "the tendon becomes taut and starts to carry force"),
    ("tendon", -1): ("tendon_slack", "the tendon goes slack (no force)"),
    ("parallel", 1): ("parallel_taut", "the muscle passes its resting length: the parallel "
                                       "element starts to pull"),
    ("parallel", -1): ("parallel_slack", "the muscle falls below its resting length: the "
                                         "parallel element goes slack"),
}


def _kink_events(traj, kink_names) -> list:
    events = []
    for c in traj.crossings:
        name, words = _KINK_EVENTS[(kink_names[c.kink], c.sign)]
        events.append(Event(name, c.time, f"at t = {c.time:.3f} s {words}"))
    return events


def _speed_events(t, v, law, traj, loading, activation) -> list:
    """Speed limit (v = -vmax) crossings and the start of the steady state, refined in time."""
    from scipy.optimize import brentq

    events = []
    vmax = law.vmax
    f = law.rhs(loading, activation)

    def speed_at(tt):
        return f(tt, traj.scalar(tt))

    margin = v + vmax
    for i in np.flatnonzero(np.sign(margin[:-1]) * np.sign(margin[1:]) < 0):
        try:
            tc = brentq(lambda tt: speed_at(tt) + vmax, t[i], t[i + 1], xtol=1e-12)
        except ValueError:  # not a clean sign change at the resolution of the dense output
            tc = t[i]
        if margin[i + 1] < 0:
            events.append(_speed_limit_event(tc))
        else:
            events.append(Event("speed_limit_left", tc, f"at t = {tc:.3f} s the muscle "
                                "shortens slower than -vmax again"))
    # The speed can also just touch -vmax without crossing it: with tendon and parallel
    # element slack, v = -vmax fL phi reaches -vmax at LM = LM_opt, phi = 1 (model.md §5).
    inner = np.flatnonzero((margin[1:-1] > 0) & (margin[1:-1] <= margin[:-2])
                           & (margin[1:-1] <= margin[2:])) + 1
    for i in inner:
        if margin[i] > TOUCH_FRACTION * vmax:
            continue
        t_min, m_min = _golden_minimum(lambda tt: speed_at(tt) + vmax, t[i - 1], t[i + 1])
        if m_min <= TOUCH_TOLERANCE * vmax:
            events.append(_speed_limit_event(t_min))
    threshold = STEADY_SPEED_FRACTION * vmax
    fast = np.flatnonzero(np.abs(v) >= threshold)
    if t.size and (fast.size == 0 or fast[-1] < t.size - 1) and traj.ok:
        if fast.size == 0:
            ts = float(t[0])
        else:  # linear interpolation between the samples is ample for this event
            i = int(fast[-1])
            s0, s1 = abs(v[i]), abs(v[i + 1])
            ts = float(t[i] + (t[i + 1] - t[i]) * (s0 - threshold) / (s0 - s1))
        events.append(Event("steady_state", ts, f"from t = {ts:.3f} s the muscle speed stays "
                            f"below {threshold * 1e3:.2g} mm/s: steady state"))
    return events


def _golden_minimum(fun, lo, hi, xtol=1e-8):
    """Minimum of a unimodal ``fun`` on ``[lo, hi]`` by golden-section search: (x, fun(x))."""
    r = 0.6180339887498949
    a, b = lo, hi
    c, d = b - r * (b - a), a + r * (b - a)
    fc, fd = fun(c), fun(d)
    while b - a > xtol:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - r * (b - a)
            fc = fun(c)
        else:
            a, c, fc = c, d, fd
            d = a + r * (b - a)
            fd = fun(d)
    x = 0.5 * (a + b)
    return x, fun(x)


def _speed_limit_event(tc: float) -> Event:
    return Event("speed_limit_reached", tc, f"at t = {tc:.3f} s the muscle shortens at the "
                 "speed limit -vmax: the contractile element cannot provide any force")


def _summary(out, events, traj, law, loading) -> str:
    """One plain-words sentence about how the run ended."""
    if not traj.ok:
        if traj.reason == "max_steps":
            return ("The simulation needed too many steps and was stopped at "
                    f"t = {traj.t_end:.3f} s.")
        t_probe = traj.t_end + 1e-9  # just past the last valid state
        try:
            if law.domain_margin(loading, t_probe, traj.y_end) <= 0.0:
                return "Stopped. " + domain_message(law, loading, traj.y_end, t_probe, False)
        except (ValueError, OverflowError):
            pass
        return (f"Stopped at t = {traj.t_end:.3f} s: the state reached the singular region of "
                "the model (tau + a <= 0): the parallel element pulls harder than the tendon "
                "plus Hill's constant a, and the evolution law gives no physical speed.")
    LM, FT, v = out["muscle_length"][-1], out["tendon_force"][-1], out["contraction_speed"][-1]
    steady = any(e.name == "steady_state" for e in events)
    if steady:
        return (f"Steady state: muscle length {LM * 1e3:.1f} mm, tendon force {FT:.0f} N.")
    return (f"Still moving at the end: muscle length {LM * 1e3:.1f} mm, tendon force {FT:.0f} N, "
            f"speed {v * 1e3:.2f} mm/s.")


