"""``simulate_joint``: a run of the ankle (model.md §12), sampled, with its events in words."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from numbers import Integral

import numpy as np

from ..domain import ModelDomainError
from ..integrator.vector import integrate_vector
from ..profiles import as_activation
from ..result import Event
from ..simulation import speed_events
from ..statics import passive_equilibrium
from ..trajectory import StopReason
from ..validation import check_range
from .ankle import Ankle
from .dynamics import JointDynamics

#: Tolerances: the angle within 1e-6 rad and the muscle lengths within 2e-6 m of a tight solve
#: (tests/test_joint.py); atol per component (theta, omega, LM_sol, LM_ta). The angular
#: velocity's sets most steps (the foot rings at ~40 Hz). It also sets how well a run
#: inverts (:func:`~musclelab.joint.movement.movement_activation` differentiates the angle
#: twice, then the soleus's length): 1e-7 rad/s gives the soleus's activation back within
#: 1.2e-3 (150 random ramps); 1e-6, with 30 % fewer steps, only within 2.6e-3.
RTOL, ATOL = 1e-7, (1e-8, 1e-7, 1e-10, 1e-10)
MAX_DURATION, MAX_SAMPLES = 1e3, 1_000_000
MAX_ANGULAR_VELOCITY = 100.0  # rad/s; a foot does not turn 16 times a second


@dataclass(frozen=True)
class MuscleHistory:
    """One muscle of a joint run, sampled (SI units; model.md §5 names).

    Parameters
    ----------
    name : str
        "soleus" or "tibialis anterior".
    muscle_length, tendon_length, total_length : numpy.ndarray
        LM, LT, L [m].
    tendon_force : numpy.ndarray
        FT [N].
    contraction_speed : numpy.ndarray
        v = dLM/dt [m/s].
    activation : numpy.ndarray
        phi [1].
    torque : numpy.ndarray
        ``r(theta) FT`` about the joint [N m], the dorsiflexor's negative.
    """

    name: str
    muscle_length: np.ndarray
    tendon_length: np.ndarray
    total_length: np.ndarray
    tendon_force: np.ndarray
    contraction_speed: np.ndarray
    activation: np.ndarray
    torque: np.ndarray


@dataclass(frozen=True)
class JointResult:
    """A run of the ankle (model.md §12): the joint's samples, each muscle's, the events.

    Parameters
    ----------
    t, angle, angular_velocity : numpy.ndarray
        Samples [s], theta [rad, plantarflexion positive], omega [rad/s].
    soleus, tibialis : MuscleHistory
        Each muscle's samples (lengths, tendon force, speed, activation, torque).
    passive_torque, gravity_torque, damping_torque : numpy.ndarray
        The joint's other torques [N m].
    ok : bool
        True if the run reached its end.
    message : str
        How it ended, in words.
    events : list of Event
        In time order.
    steps : int
        The integrator's accepted steps.
    ankle : Ankle
        The joint that ran.
    """

    t: np.ndarray
    angle: np.ndarray
    angular_velocity: np.ndarray
    soleus: MuscleHistory
    tibialis: MuscleHistory
    passive_torque: np.ndarray
    gravity_torque: np.ndarray
    damping_torque: np.ndarray
    ok: bool
    message: str
    events: list = field(default_factory=list)
    steps: int = 0
    ankle: Ankle | None = None

    def event_times(self, name: str) -> list[float]:
        """Times of the events called ``name``."""
        return [e.time for e in self.events if e.name == name]


def _check_ankle(ankle) -> Ankle:
    if not isinstance(ankle, Ankle):
        raise ValueError(f"ankle must be an ml.Ankle (e.g. ml.Ankle()), got "
                         f"{type(ankle).__name__}")
    return ankle


def _start(dyn, ankle, theta0, omega0, lengths):
    """The checked initial state; a start outside either muscle's domain is refused."""
    low, high = ankle.angle_span
    theta0 = check_range("initial_angle", theta0, low, high, unit="rad")
    omega0 = check_range("initial_angular_velocity", omega0, -MAX_ANGULAR_VELOCITY,
                         MAX_ANGULAR_VELOCITY, unit="rad/s")
    if lengths is None:
        lengths = [passive_equilibrium(float(m.length_of(theta0)), m.parameters)
                   for m in dyn.muscles]
    elif not isinstance(lengths, (tuple, list, np.ndarray)) or len(lengths) != 2:
        raise ValueError(f"initial_muscle_lengths must be a pair (soleus, tibialis anterior) "
                         f"in m, or None, got {lengths!r}")
    y0 = [theta0, omega0]
    for m, LM in zip(dyn.muscles, lengths):
        p = m.parameters
        LM = check_range(f"initial muscle length of the {m.words}", LM, 0.0,
                         2.0 * p.max_muscle_length, unit="m", low_inclusive=False)
        L = float(m.length_of(theta0))
        if LM >= L:
            raise ValueError(f"initial muscle length of the {m.words} ({LM * 1e3:.1f} mm) "
                             f"must be shorter than its total length at the initial angle "
                             f"({L * 1e3:.1f} mm)")
        FT, tau, _ = m.terms(0.0, L, LM)
        if FT >= m.force_limit:
            raise ModelDomainError(
                f"the {m.words}'s tendon would start at {FT:.4g} N, beyond the force limit "
                f"of {m.force_limit:.4g} N (10 F0M): shorten its muscle or change the angle")
        if not tau + m.a > 0.0:
            raise ModelDomainError(
                f"the {m.words} starts in the singular region of the model: its parallel "
                f"element pulls with {FT - tau:.4g} N while its tendon carries {FT:.4g} N, so "
                f"tau = FT - FPE is at or below -a = {-m.a:.0f} N. Start it shorter.")
        y0.append(LM)
    return y0


def _stop_words(dyn, traj) -> str:
    t = traj.t_end
    if traj.reason is StopReason.DOMAIN:
        theta = traj.y_end[0]
        margins = [m.margin(t, float(m.length_of(theta)), traj.y_end[i])
                   for i, m in enumerate(dyn.muscles, start=2)]
        m = dyn.muscles[int(np.argmin(margins))]
        return (f"Stopped at t = {t:.3f} s: the {m.words} reached the singular region of the "
                f"model (its active force tau = FT - FPE fell to -a = {-m.a:.0f} N, where the "
                f"evolution law gives no physical speed).")
    if traj.reason is StopReason.MAX_STEPS:
        return f"Stopped at t = {t:.3f} s: the solver needed too many steps."
    m = dyn.muscle_of_stop(traj.stop)
    what = {StopReason.ZERO_MUSCLE_LENGTH: "muscle length reached zero",
            StopReason.ZERO_TENDON_LENGTH: "tendon length reached zero",
            StopReason.FORCE_LIMIT: f"tendon force reached the force limit of "
                                    f"{m.force_limit:.4g} N (10 F0M)"}[traj.reason]
    return f"Stopped at t = {t:.3f} s: the {m.words}'s {what}."


def simulate_joint(ankle, soleus_activation=0.0, tibialis_activation=0.0, *, duration=1.0,
                   samples=None, initial_angle=0.0, initial_angular_velocity=0.0,
                   initial_muscle_lengths=None) -> JointResult:
    """Run the ankle of model.md §12 from rest (or a given state) under two activations.

    Parameters
    ----------
    ankle : Ankle
        The joint and its two muscles.
    soleus_activation, tibialis_activation : float, profile or callable
        Each muscle's activation in [0, 1]: a number, ``ml.step_activation(...)``,
        ``ml.ramp_activation(...)``, ``ml.sampled_activation(...)`` or a callable of t.
    duration : float
        Length of the run [s], in (0, 1000].
    samples : int, optional
        Output samples (default: 1000 per second, at least 201).
    initial_angle, initial_angular_velocity : float
        theta(0) [rad] within the range of motion and 45 deg beyond; omega(0) [rad/s].
    initial_muscle_lengths : pair of float, optional
        (LM_sol, LM_ta) at t = 0 [m]; default: each muscle at rest with its tendon
        (``ml.passive_equilibrium`` at its total length).

    Returns
    -------
    JointResult
        The samples up to the end, or up to where the run stopped (``ok`` False, ``message``
        in words).

    Raises
    ------
    ValueError
        A setting out of range, in words.
    ModelDomainError
        A start in either muscle's singular region or beyond its force limit.

    Examples
    --------
    >>> import musclelab as ml
    >>> res = ml.simulate_joint(ml.Ankle(), soleus_activation=0.2, duration=0.5)
    >>> res.ok, round(float(res.angle[-1]), 3) > 0
    (True, True)
    """
    ankle = _check_ankle(ankle)
    duration = check_range("duration", duration, 0.0, MAX_DURATION, unit="s",
                           low_inclusive=False)
    if samples is None:
        samples = max(201, int(math.ceil(1000 * duration)) + 1)
    if isinstance(samples, bool) or not isinstance(samples, Integral) or \
            not 2 <= samples <= MAX_SAMPLES:
        raise ValueError(f"samples must be a whole number from 2 to {MAX_SAMPLES}, got "
                         f"{samples!r}")
    acts = []
    for name, value in (("soleus_activation", soleus_activation),
                        ("tibialis_activation", tibialis_activation)):
        try:
            acts.append(as_activation(value))
        except ValueError as err:
            raise ValueError(f"{name}: {err}") from None
    dyn = JointDynamics(ankle, *acts)
    y0 = _start(dyn, ankle, initial_angle, initial_angular_velocity, initial_muscle_lengths)
    breakpoints = sorted({b for a in acts for b in a.breakpoints})
    corners = sorted({c for a in acts for c in a.corners})
    traj = integrate_vector(dyn.rhs(), 0.0, y0, duration, rtol=RTOL, atol=ATOL,
                            kinks=dyn.kinks(), breakpoints=breakpoints, corners=corners,
                            stops=dyn.stops())
    t = np.linspace(0.0, duration, int(samples))
    if not traj.ok:
        t = np.append(t[t < traj.t_end], traj.t_end)
    y = traj(t)
    y[-1] = traj.y_end if not traj.ok else y[-1]
    return _result(ankle, dyn, traj, t, y)


def _result(ankle, dyn, traj, t, y) -> JointResult:
    theta, omega = y[:, 0], y[:, 1]
    histories = []
    for i, m in enumerate(dyn.muscles, start=2):
        c = m.curves
        LM = y[:, i]
        L = np.asarray(m.length_of(theta), dtype=float)
        LT = L - LM
        FT = c.tendon(LT)
        tau = FT - c.parallel(LM)
        phi = np.clip(np.asarray(m.activation(t), dtype=float), 0.0, 1.0) \
            * np.ones_like(t)
        tau0 = phi * m.F0M * c.force_length(LM)
        with np.errstate(divide="ignore", invalid="ignore"):
            v = m.b * (tau - tau0) / (tau + m.a)
        sign = 1.0 if i == 2 else -1.0
        histories.append(MuscleHistory(m.words, LM, LT, L, FT, v, phi,
                                       sign * np.asarray(m.arm_of(theta)) * FT))
    message = (f"The run reached t = {traj.t_end:.6g} s." if traj.ok
               else _stop_words(dyn, traj))
    events = _events(ankle, dyn, traj, t, histories)
    return JointResult(t, theta, omega, histories[0], histories[1],
                       np.asarray(ankle.passive_torque(theta)),
                       np.asarray(ankle.gravity_torque(theta)) * np.ones_like(t),
                       -ankle.damping * omega, traj.ok, message, events, traj.steps, ankle)


def _events(ankle, dyn, traj, t, histories) -> list[Event]:
    """The events in words: tendons and parallel elements going taut or slack, the range of
    motion's ends, each muscle reaching and leaving -vmax, and the stop."""
    words = {m.key: m.words for m in dyn.muscles}
    events = []
    low, high = ankle.range_of_motion
    for c in traj.crossings:
        owner, kind = c.name.split(":")
        at = f"at t = {c.time:.3f} s"
        if kind == "tendon":
            name = "tendon_taut" if c.sign > 0 else "tendon_slack"
            state = "becomes taut and starts to carry force" if c.sign > 0 \
                else "goes slack (no force)"
            events.append(Event(name, c.time, f"{at} the {words[owner]}'s tendon {state}",
                                f"{words[owner]}: tendon {'taut' if c.sign > 0 else 'slack'}"))
        elif kind == "parallel":
            name = "parallel_taut" if c.sign > 0 else "parallel_slack"
            state = "passes its resting length: its parallel element starts to pull" \
                if c.sign > 0 else "falls below its resting length: its parallel element " \
                                   "goes slack"
            events.append(Event(name, c.time, f"{at} the {words[owner]} {state}",
                                f"{words[owner]}: parallel {'taut' if c.sign > 0 else 'slack'}"))
        else:
            end = "plantarflexion" if kind == "plantarflexion_end" else "dorsiflexion"
            limit = high if end == "plantarflexion" else low
            if c.sign > 0:
                text = (f"{at} the foot reaches the end of its {end} range "
                        f"({math.degrees(limit):.0f} deg): the joint's passive torque resists")
                events.append(Event("range_end_reached", c.time, text, f"{end} end"))
            else:
                text = f"{at} the foot comes back inside its {end} range"
                events.append(Event("range_end_left", c.time, text, f"inside {end} range"))
    f = dyn.rhs()
    for i, (m, hist) in enumerate(zip(dyn.muscles, histories), start=2):
        def speed_at(tt, i=i):
            return f(tt, [float(v) for v in traj(tt)[0]])[i]

        finite = np.isfinite(hist.contraction_speed)
        # the crossings of -vmax and its touches, as simulate finds them (model.md §5)
        for e in speed_events(t[finite], hist.contraction_speed[finite], m.vmax, speed_at,
                              traj.ok):
            if e.name not in ("speed_limit_reached", "speed_limit_left"):
                continue
            reached = e.name == "speed_limit_reached"
            text = (f"at t = {e.time:.3f} s the {m.words} shortens at its speed limit -vmax = "
                    f"{-m.vmax:.3g} m/s: its contractile element cannot provide any force"
                    if reached else
                    f"at t = {e.time:.3f} s the {m.words} shortens slower than -vmax again")
            events.append(Event(e.name, float(e.time), text,
                                f"{m.words}: v {'=' if reached else '>'} -vmax"))
    if not traj.ok:
        events.append(Event("domain_reached" if traj.reason is StopReason.DOMAIN
                            else "force_limit_reached" if traj.reason is StopReason.FORCE_LIMIT
                            else "domain_reached", traj.t_end, _stop_words(dyn, traj),
                            "run stopped"))
    events.sort(key=lambda e: e.time)
    return events
