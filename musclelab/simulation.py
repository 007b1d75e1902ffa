"""``simulate``: one experiment, one parameter set, one formulation, sampled trajectory.

The experiment's loading is run phase by phase (most experiments have one; the quick release
two): the formulation's solver for each phase's loading (:meth:`~musclelab.formulations.base.
Formulation.for_loading`) continues from where the last one ended. The trajectories, their
samples and the events in words become one :class:`~musclelab.result.Result`.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from numbers import Integral
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from .domain import ModelDomainError, StateOutOfDomain
from .experiments import Experiment, check_experiment
from .formulations import get_formulation
from .loading import phase_spans
from .parameters import MuscleParameters, check_parameters
from .result import COLUMNS, Event, PhaseChange, Result
from .roots import NoBracket, brentq, golden_minimum
from .trajectory import DenseTrajectory, PiecewiseTrajectory, StopReason
from .validation import check_range

#: |dLM/dt| below this fraction of vmax counts as "steady state reached".
STEADY_SPEED_FRACTION = 1e-3
#: A local minimum of v + vmax below TOUCH_FRACTION vmax on the samples is refined; it counts as
#: reaching the speed limit if it is within TOUCH_TOLERANCE vmax of it (the dense output's
#: accuracy is far better than 1e-7 vmax = 0.04 mm/s).
TOUCH_FRACTION, TOUCH_TOLERANCE = 1e-2, 1e-7
#: Where the speed is needed only for its events (a sweep's lanes), it is computed at the
#: samples of the steps whose dense output's slope may come within this of -vmax, in vmax
#: (:func:`~musclelab.trajectory.steps_reaching`); the others are too far from -vmax to
#: matter. That slope is within 0.5 % of vmax of the right-hand side on the 2.7 million
#: samples of bench_sweep.py's slow lanes (three seeds): the window is 20 TOUCH_FRACTION.
SPEED_WINDOW = 20.0 * TOUCH_FRACTION


def slope_near_vmax(vmax: float, window: float = SPEED_WINDOW) -> float:
    """The speed ``window`` vmax from -vmax: a step whose dense output's slope may come
    below it may come that near (the ``bound`` of
    :func:`~musclelab.trajectory.steps_reaching`)."""
    return (window - 1.0) * vmax
MAX_DURATION = 1e4  # s; a bound against typos (a day of muscle time is not a teaching case)
#: Most output samples of one run (13 columns of 8 bytes: about 100 MB).
MAX_SAMPLES = 1_000_000
#: What refining an event on the dense output may meet: no clean sign change at its
#: resolution, or a state between two samples just outside the formulation's domain (where
#: the run ends at the domain's edge): the event is then placed at a sample.
REFINE_ERRORS = (NoBracket, StateOutOfDomain, ArithmeticError)
#: A solver that starts farther than this from the initial muscle length asked for [m] says
#: so in the run's message (the rigid-tendon model starts in balance).
MOVED_START = 1e-9


@dataclass
class SolvedPhase:
    """One phase of a run: from ``start`` to ``end`` [s] under ``loading``, solved by
    ``solver`` into ``trajectory`` (what an experiment's ``measures`` read; ``speed(t)`` is
    the contraction speed in the phase)."""

    start: float
    end: float
    loading: object
    solver: object
    trajectory: object
    activation: object
    _speed: object = field(default=None, repr=False)

    @property
    def speed(self):
        """The contraction speed [m/s] at one time in this phase (its start included): a
        function of the time."""
        if self._speed is None:
            self._speed = self.solver.speed_function(self.loading, self.activation,
                                                     self.trajectory)
        return self._speed


def simulate(experiment: Experiment, parameters: MuscleParameters, duration: float = 1.0,
             samples: int = 1001, *, model="evolution") -> Result:
    """Simulate ``experiment`` for ``duration`` seconds, sampled at ``samples`` equal steps.

    Parameters
    ----------
    experiment : Isometric, Isotonic, Generic or another experiment of ``ml.EXPERIMENTS``
        What is held or prescribed (model.md §6).
    parameters : MuscleParameters
        The muscle–tendon unit, e.g. ``ml.soleus()``.
    duration : float
        Simulated time in s, ``0 < duration <= 1e4``.
    samples : int
        Number of equally spaced output times from 0 to ``duration``, both included
        (``2 <= samples <= 1e6``).
    model : str or class, optional
        The formulation (:mod:`musclelab.formulations`): ``"evolution"`` (the evolution law,
        model.md §5, the default), ``"elastic_hill"`` or ``"rigid_hill"`` (the classic Hill
        models of model.md §9), or a class implementing
        :class:`~musclelab.formulations.base.Formulation`.

    Returns
    -------
    Result
        Every output array at the sample times, ``ok``/``message`` and the ``events``.
        A run that leaves the formulation's domain mid-way (the singular region, the tendon
        force limit of 10 F0M, ...) returns ``ok=False``, the samples up to that point and the
        reason in ``message``.

    Raises
    ------
    ModelDomainError
        The start lies outside the formulation's domain (the singular region of the law,
        ``tau + a <= 0``, model.md §5; a tendon force beyond 10 F0M).
    ValueError
        Any input out of range; the message names the quantity, its value and the range.

    Examples
    --------
    >>> import musclelab as ml
    >>> res = ml.simulate(ml.Isotonic(load=1300.0, initial_muscle_length=0.025), ml.soleus())
    >>> res.ok, round(float(res.muscle_length[-1]), 4)
    (True, 0.0318)
    """
    run = _Run(experiment, parameters, duration, samples, model)
    formulation, loading, activation, phases = run.formulation, run.loading, run.activation, \
        run.phases
    traj, ok, end, kept = run.trajectory, run.ok, run.end, run.kept
    columns = _columns(phases, kept, activation)
    events = _kink_events(traj) + _phase_events(loading, end)
    events += speed_events(kept, columns["contraction_speed"], formulation.vmax,
                           speed_at_phases(phases), ok)
    message = run.message(lambda: _summary(columns, events))
    if not ok:
        name = "force_limit_reached" if traj.reason is StopReason.FORCE_LIMIT and \
            run.refused is None else "domain_reached"
        events.append(Event(name, end, message))
    events.sort(key=lambda e: e.time)
    return Result(**columns, t=kept, ok=ok, message=message, events=tuple(events),
                  experiment=experiment, parameters=parameters, model=formulation.name,
                  stats={"steps": traj.steps, "rhs_evaluations": traj.n_rhs,
                         "stiff_steps": traj.stiff_steps},
                  measures=MappingProxyType(experiment.measures(phases)),
                  phase_changes=_phase_changes(phases, activation))


class _Run:
    """A run of :func:`simulate` solved, not yet sampled: the inputs checked, the phases
    solved (``phases``; ``refused``: why a phase after the first could not start, else
    None), how it ended (``ok``, ``end``) and the samples it keeps (``kept``: all of them,
    those up to the stop, or those before a phase refused)."""

    def __init__(self, experiment, parameters, duration, samples, model):
        check_parameters(parameters)
        check_experiment(experiment)
        duration, samples = check_time_grid(duration, samples)
        experiment.check_duration(duration)
        self.formulation = get_formulation(model, parameters)
        self.loading = experiment.loading(parameters)
        self.LM0 = experiment.initial_muscle_length_for(parameters)
        self.activation = experiment.activation_profile
        t = np.linspace(0.0, duration, samples)
        self.phases, self.refused = _solve(self.formulation, self.loading, self.activation,
                                           self.LM0, t, duration)
        self.trajectory = traj = PiecewiseTrajectory([p.trajectory for p in self.phases])
        self.ok = traj.ok and self.refused is None
        self.end = end = traj.t_end if self.refused is None else self.phases[-1].end
        self.kept = t if self.ok else t[t <= end] if self.refused is None else t[t < end]

    def message(self, summary) -> str:
        """The run's message: why a phase could not start, why it stopped, or ``summary()``
        (how a run that reached its end ended), and its notes."""
        if self.refused is not None:
            words = self.refused
        elif not self.trajectory.ok:
            last = self.phases[-1]
            words = last.solver.stop_message(last.loading, self.activation, last.trajectory)
        else:
            words = summary()
        return words + _notes(self.formulation, self.phases, self.LM0, self.activation)


class RunEnd(NamedTuple):
    """How a run of :func:`simulate` ends (:func:`run_end`): ``ok``, ``message`` and
    ``steady`` as its Result says, the last sample's time, muscle length and tendon force,
    the first time the speed reaches -vmax (NaN: never) and the experiment's measures."""

    ok: bool
    message: str
    steady: bool
    final_time: float
    final_muscle_length: float
    final_tendon_force: float
    time_at_vmax: float
    measures: Mapping


def run_end(experiment: Experiment, parameters: MuscleParameters, duration: float = 1.0,
            samples: int = 1001, *, model="evolution") -> RunEnd:
    """How :func:`simulate` of the same arguments ends, without its output columns at every
    sample (what a sweep keeps of a lane): the outputs at the last sample, and the speed at
    the samples whose steps may come within :data:`SPEED_WINDOW` vmax of -vmax (the speed
    events of the others are none). Raises as :func:`simulate` does."""
    run = _Run(experiment, parameters, duration, samples, model)
    kept, activation, phases = run.kept, run.activation, run.phases
    ts = float(kept[-1])
    holder = [phase for phase in phases if phase.start <= ts][-1]
    LM = holder.trajectory(kept[-1:])
    last = holder.solver.outputs(kept[-1:], LM, holder.loading, activation)
    FT, v = float(last["tendon_force"][0]), float(last["contraction_speed"][0])
    vmax = run.formulation.vmax
    steady = run.ok and abs(v) < STEADY_SPEED_FRACTION * vmax
    speeds = np.full(kept.size, np.inf)
    for k, phase in enumerate(phases):
        where = np.flatnonzero(_inside_mask(kept, phase.start, phase.end, k + 1 == len(phases)))
        traj = phase.trajectory
        if where.size and isinstance(traj, DenseTrajectory) and traj.steps:
            where = where[traj.steps_reaching(kept[where], slope_near_vmax(vmax))]
        if where.size:
            times = kept[where]
            speeds[where] = phase.solver.outputs(times, traj(times), phase.loading,
                                                 activation)["contraction_speed"]
    reached = [e.time for e in speed_events(kept, speeds, vmax, speed_at_phases(phases),
                                            run.ok) if e.name == "speed_limit_reached"]
    message = run.message(lambda: summary_message(float(LM[0]), FT, v, steady))
    return RunEnd(run.ok, message, steady, ts, float(LM[0]), FT,
                  reached[0] if reached else np.nan,
                  MappingProxyType(experiment.measures(phases)))


def check_time_grid(duration, samples) -> tuple[float, int]:
    """``duration`` [s] as a float in ``(0, MAX_DURATION]`` and ``samples`` as an int in
    ``[2, MAX_SAMPLES]``; a ValueError naming the one that is not."""
    duration = check_range("duration", duration, 0.0, MAX_DURATION, unit="s",
                           low_inclusive=False)
    if isinstance(samples, bool) or not isinstance(samples, Integral):
        raise ValueError(f"samples must be an integer >= 2, got {samples!r}")
    if not 2 <= samples <= MAX_SAMPLES:
        raise ValueError(f"samples = {samples} is out of range: allowed 2 <= samples <= "
                         f"{MAX_SAMPLES}")
    return duration, int(samples)


def _phase_changes(phases, activation) -> tuple[PhaseChange, ...]:
    """The columns on both sides of each phase's start after the first (each side from its
    own phase's solver)."""
    changes = []
    for before, after in zip(phases, phases[1:]):
        t = np.array([after.start])
        sides = [MappingProxyType({name: float(np.asarray(value).reshape(-1)[0])
                                   for name, value in phase.solver.outputs(
                                       t, phase.trajectory(t), phase.loading,
                                       activation).items()})
                 for phase in (before, after)]
        changes.append(PhaseChange(after.start, *sides, after.loading.controls))
    return tuple(changes)


def _solve(formulation, loading, activation, LM0, t, duration):
    """Solve the phases of ``loading`` one after the other: the solved phases and, if a phase
    after the first cannot start, why (else None). The first phase's start is checked too: a
    refusal there raises :class:`ModelDomainError`."""
    phases = []
    LM = LM0
    for k, (start, end, phase_loading) in enumerate(phase_spans(loading, duration)):
        solver = formulation.for_loading(phase_loading)
        try:
            solver.check_start(phase_loading, activation, LM, start)
        except ModelDomainError as err:
            if k == 0:
                raise
            return phases, str(err)
        traj = solver.solve(phase_loading, activation, LM, start, end, _inside(t, start, end,
                                                                               end == duration))
        phases.append(SolvedPhase(start, end, phase_loading, solver, traj, activation))
        if not traj.ok:
            break
        LM = traj.y_end
    return phases, None


def _inside(t, start: float, end: float, last: bool):
    """The times of ``t`` in the phase ``[start, end)`` (``[start, end]`` for the last)."""
    if start == 0.0 and last:
        return t[t <= end] if t[-1] > end else t
    return t[_inside_mask(t, start, end, last)]


def _inside_mask(t, start: float, end: float, last: bool):
    """Which times of ``t`` are in the phase ``[start, end)`` (``[start, end]`` for the
    last)."""
    return (t >= start) & ((t <= end) if last else (t < end))


def _columns(phases, t, activation) -> dict:
    """The output columns at the times ``t``, each phase's from its own solver."""
    parts = []
    for k, phase in enumerate(phases):
        inside = _inside(t, phase.start, phase.end, k + 1 == len(phases))
        parts.append(phase.solver.outputs(inside, phase.trajectory(inside), phase.loading,
                                          activation))
    if len(parts) == 1:
        return parts[0]
    return {name: np.concatenate([np.asarray(part[name], dtype=float) for part in parts])
            for name in COLUMNS if name != "t"}


def speed_at_phases(phases):
    """The contraction speed at one time, from the phase that holds it."""
    if len(phases) == 1:
        return phases[0].speed
    starts = [phase.start for phase in phases]

    def speed(t):
        k = max(int(np.searchsorted(starts, t, side="right")) - 1, 0)
        return phases[k].speed(t)

    return speed


def _phase_events(loading, end: float) -> list:
    """An event at every phase's start before ``end`` that says what changes."""
    return [Event.make("load_changed", phase.start, label=phase.label, words=phase.words)
            for phase in loading.phases[1:] if phase.start <= end and phase.words]


def _notes(formulation, phases, LM0, activation) -> str:
    """What the message adds: a start moved by the solver, activation samples clipped."""
    notes = ""
    if phases and phases[0].trajectory.steps:
        start = float(phases[0].trajectory.scalar(0.0))
        if abs(start - LM0) > MOVED_START:
            notes += (f" The {formulation.title} starts at a muscle length of "
                      f"{start * 1e3:.1f} mm, not at the {LM0 * 1e3:.1f} mm asked: its muscle "
                      "is in balance with its tendon at every moment.")
    if activation.clipped_samples:
        notes += (f" {activation.clipped_samples} activation samples lay outside [0, 1] and "
                  "were clipped to it.")
    return notes


def _kink_events(traj) -> list:
    names = {("tendon", 1): "tendon_taut", ("tendon", -1): "tendon_slack",
             ("parallel", 1): "parallel_taut", ("parallel", -1): "parallel_slack"}
    return [Event.make(names[(c.name, c.sign)], c.time) for c in traj.crossings]


def speed_events(t, v, vmax, speed_at, ok) -> list:
    """Speed limit (v = -vmax) crossings and the start of the steady state, refined in time."""
    events = []
    margin = v + vmax
    # a speed that stays above TOUCH_FRACTION vmax of the limit neither crosses nor touches it
    far = margin.size == 0 or margin.min() > TOUCH_FRACTION * vmax
    for i in () if far else np.flatnonzero(np.sign(margin[:-1]) * np.sign(margin[1:]) < 0):
        try:
            tc = brentq(lambda tt: speed_at(tt) + vmax, t[i], t[i + 1], xtol=1e-12)
        except REFINE_ERRORS:
            tc = t[i]
        events.append(Event.make("speed_limit_reached" if margin[i + 1] < 0
                                 else "speed_limit_left", tc))
    # The speed can also just touch -vmax without crossing it: with tendon and parallel
    # element slack, v = -vmax fL phi reaches -vmax at LM = LM_opt, phi = 1 (model.md §5).
    inner = () if far else np.flatnonzero((margin[1:-1] > 0)
                                          & (margin[1:-1] <= TOUCH_FRACTION * vmax)
                                          & (margin[1:-1] <= margin[:-2])
                                          & (margin[1:-1] <= margin[2:])) + 1
    for i in inner:
        try:
            t_min, m_min = golden_minimum(lambda tt: speed_at(tt) + vmax, t[i - 1], t[i + 1])
        except REFINE_ERRORS:
            t_min, m_min = float(t[i]), float(margin[i])
        if m_min <= TOUCH_TOLERANCE * vmax:
            events.append(Event.make("speed_limit_reached", t_min))
    threshold = STEADY_SPEED_FRACTION * vmax
    fast = np.flatnonzero(np.abs(v) >= threshold)
    if t.size and (fast.size == 0 or fast[-1] < t.size - 1) and ok:
        if fast.size == 0:
            ts = float(t[0])
        else:  # linear interpolation between the samples is ample for this event
            i = int(fast[-1])
            s0, s1 = abs(v[i]), abs(v[i + 1])
            ts = float(t[i] + (t[i + 1] - t[i]) * (s0 - threshold) / (s0 - s1))
        events.append(Event.make("steady_state", ts, threshold=f"{threshold * 1e3:.2g}"))
    return events


def _summary(out, events) -> str:
    """One plain-words sentence about how a run that reached its end ended."""
    return summary_message(out["muscle_length"][-1], out["tendon_force"][-1],
                           out["contraction_speed"][-1],
                           any(e.name == "steady_state" for e in events))


def summary_message(LM: float, FT: float, v: float, steady: bool) -> str:
    """How a run that reached its end ended, in words: its last muscle length ``LM`` [m],
    tendon force ``FT`` [N] and speed ``v`` [m/s], steady or still moving."""
    if steady:
        return (f"Steady state: muscle length {LM * 1e3:.1f} mm, tendon force {FT:.0f} N.")
    return (f"Still moving at the end: muscle length {LM * 1e3:.1f} mm, tendon force {FT:.0f} N, "
            f"speed {v * 1e3:.2f} mm/s.")


__all__ = ["MAX_DURATION", "MAX_SAMPLES", "simulate"]
