"""The lanes the vectorised kernel runs, from their experiments to their outcomes.

Covered: the evolution law and the elastic-tendon Hill model (model.md §5, §9) under a constant,
step or ramp activation in the isometric and isotonic experiments and the quick release (its two
phases as two sets of jobs, the second from where the first ended: in one run of the kernel, the
load switched on at the release). Each lane goes through
what :func:`musclelab.simulate` does with it: the experiment's checks against the parameter
set's input limits, the start checked against the formulation's domain (a lane the lanes' test
flags is checked by the formulation itself, in its words), the phases integrated
(:func:`.kernel.integrate_lanes`), the message, the steady state and the first time the speed
reaches -vmax on the run's samples. Where the speed comes near -vmax, or a run stops early, the
lane's steps become a :class:`~musclelab.trajectory.DenseTrajectory` and its events and last
sample are found by :mod:`musclelab.simulation`'s own code. A lane whose second phase cannot
start runs through :func:`musclelab.simulate` (what it keeps then depends on the samples).
"""

from __future__ import annotations

from numbers import Real

import numpy as np

from ..curves import MAX_EXPONENT, curves_for
from ..domain import MIN_ACTIVE_FRACTION, ModelDomainError, force_limit, input_limits
from ..experiments import Isometric, Isotonic, QuickRelease
from ..formulations import ElasticHill, EvolutionLaw, get_formulation
from ..integrator.driver import DOMAIN_ERRORS
from ..loading import phase_spans
from ..profiles import ConstantActivation, RampActivation
from ..simulation import (
    STEADY_SPEED_FRACTION,
    TOUCH_FRACTION,
    SolvedPhase,
    slope_near_vmax,
    speed_at_phases,
    speed_events,
    summary_message,
)
from ..trajectory import DenseTrajectory, StopReason, dense_samples, steps_reaching
from .kernel import COMPLETED, DOMAIN, MAX, REFUSED, STOPPED, TAIL, LaneEnd, integrate_lanes
from .model import LaneModel
from .outcomes import Deferred
from .run import run_one, write_measure

#: The formulations the kernel integrates, and whether Hill's ``a`` is scaled (elastic Hill).
SCALED = {"evolution": False, "elastic_hill": True}
_CLASSES = {EvolutionLaw: "evolution", ElasticHill: "elastic_hill"}
#: The experiments it covers (their exact classes), by code.
ISOMETRIC, ISOTONIC, QUICK_RELEASE = 0, 1, 2
KINDS = {Isometric: ISOMETRIC, Isotonic: ISOTONIC, QuickRelease: QUICK_RELEASE}
#: The stops of a lane, in the order of the model's ``stops`` columns.
STOP_REASONS = (StopReason.ZERO_MUSCLE_LENGTH, StopReason.FORCE_LIMIT)
#: A lane's speed events are looked for on its samples where a stage of one of its steps
#: comes this close to -vmax, in vmax (the samples' own test is TOUCH_FRACTION).
NEAR_VMAX = 2.0 * TOUCH_FRACTION
#: The columns of a formulation's row of constants (:func:`_formulation_row`).
ROW = ("slack", "ft_scale", "ft_rate", "L0M", "inv_L0M", "k_pe", "c2", "mu", "inv_two_var",
       "a", "b", "A", "least", "F0M", "scaled", "stretched", "limit", "vmax", "max_L",
       "max_load", "max_LM0", "search_margin")


def model_name(model) -> str | None:
    """The kernel's name of ``model`` (None where the kernel does not integrate it)."""
    if isinstance(model, str):
        return model if model in SCALED else None
    return _CLASSES.get(model)


def _ramp(activation) -> tuple | None:
    """``(phi0, phi1, ts, te)`` of an activation the kernel takes (a number, a
    ConstantActivation: ``ts = te = inf``; a step or a ramp, RampActivation), else None."""
    if isinstance(activation, RampActivation):
        return activation.initial, activation.level, activation.start, activation.end
    if isinstance(activation, ConstantActivation):
        level = activation.level
    elif isinstance(activation, Real) and not isinstance(activation, bool):
        level = float(activation)
    else:
        return None
    return level, level, np.inf, np.inf


def covered(lane) -> bool:
    """True if the kernel runs ``lane`` (else :func:`musclelab.simulate` does)."""
    return (model_name(lane.model) is not None and type(lane.experiment) in KINDS
            and _ramp(lane.experiment.activation) is not None)


def _formulation_row(f) -> list:
    """The constants of formulation ``f`` and its parameter set, in the order of :data:`ROW`."""
    p = f.parameters
    c = curves_for(p)
    pe, fl, tendon = c.parallel, c.force_length, c.tendon
    limit = force_limit(p)
    limits = input_limits(p)
    stretched, margin = tendon.limit_lengths(limit)
    return [tendon.slack_length, tendon._scale, tendon._rate, pe.resting_length,
            1.0 / pe.resting_length, pe._k, pe.c2, fl.mu, fl._inv_two_var, f.a, f.b,
            f.a / f.F0M, MIN_ACTIVE_FRACTION * f.F0M, f.F0M, float(SCALED[f.name]),
            stretched, limit, f.vmax, limits["total_length"],
            limits["load"], limits["initial_muscle_length"], margin]


class _Lanes:
    """The covered lanes' inputs as arrays (one entry per lane) and their formulations."""

    def __init__(self, lanes):
        self.formulations, keys = [], {}
        group, kind, L, load, release, LM0, ramps = [], [], [], [], [], [], []
        for e, p, model in lanes:
            key = (id(p), model_name(model))
            g = keys.get(key)
            if g is None:
                g = keys[key] = len(self.formulations)
                self.formulations.append(get_formulation(key[1], p))
            group.append(g)
            k = KINDS[type(e)]
            kind.append(k)
            L.append(0.0 if k == ISOTONIC else e.total_length)
            load.append(0.0 if k == ISOMETRIC else e.load)
            release.append(e.release_time if k == QUICK_RELEASE else 0.0)
            LM0.append(e.initial_muscle_length)
            ramps.append(_ramp(e.activation))
        self.group = np.array(group, dtype=np.int64)
        self.kind = np.array(kind, dtype=np.int8)
        self.L, self.load, self.release, self.LM0 = (np.array(c, dtype=float)
                                                     for c in (L, load, release, LM0))
        self.phi0, self.phi1, self.ts, self.te = (
            np.ascontiguousarray(c) for c in np.array(ramps, dtype=float).reshape(-1, 4).T)
        table = np.array([_formulation_row(f) for f in self.formulations])
        self.row = {name: table[self.group, col] for col, name in enumerate(ROW)}


def run_kernel(out: dict, indices, lanes, duration: float, samples: int,
               first: int = 0) -> None:
    """Run the covered ``lanes`` (positions ``indices`` in ``out``) together; their outcomes
    written into ``out`` (:func:`.run.empty_outcomes`; a refusal names lane ``first + i``)."""
    indices = np.asarray(indices)
    x = _Lanes(lanes)
    row = x.row
    # the experiments' checks against the parameter sets' input limits
    over = ((x.kind != ISOTONIC) & (x.L > row["max_L"])) | \
        ((x.kind != ISOMETRIC) & (x.load > row["max_load"])) | (x.LM0 > row["max_LM0"]) | \
        ((x.kind == QUICK_RELEASE) & ~(x.release < duration))
    valid = ~over
    for k in np.flatnonzero(over):
        lane = lanes[k]
        try:
            lane.experiment.loading(lane.parameters)
            lane.experiment.initial_muscle_length_for(lane.parameters)
            lane.experiment.check_duration(duration)
        except ValueError as err:
            out["refused"][indices[k]] = True
            out["message"][indices[k]] = f"Lane {first + indices[k]} refused: {err}"
        else:  # the limits tested here and the experiment's disagree by rounding
            run_one(out, indices[k], lane, duration, samples, first)
    held_first = (x.kind == ISOMETRIC) | ((x.kind == QUICK_RELEASE) & (x.release > 0.0))
    two = (x.kind == QUICK_RELEASE) & (x.release > 0.0)
    end_first = np.where(two, x.release, duration)
    ready = np.flatnonzero(valid)
    jobs1 = _Jobs(x, ready, held_first[ready], np.zeros(ready.size), end_first[ready],
                  x.LM0[ready], phase=0)
    run1, jobs2, run2 = _run_phases(x, jobs1, two, lanes, duration)
    for k, (LM0, start) in run1.refused.items():
        i = int(indices[k])
        out["refused"][i] = True
        out["message"][i] = Deferred(start_refusal, first + i, lanes[k], 0, duration, LM0,
                                     start)
    for k in run1.tail:
        run_one(out, indices[k], lanes[k], duration, samples, first)
    if run2 is not None:  # a second phase that cannot start: simulate says what it keeps
        for k in (*run2.refused, *run2.tail):
            run_one(out, indices[k], lanes[k], duration, samples, first)
    t = np.linspace(0.0, duration, samples)
    _write(out, indices, lanes, x, jobs1, run1, jobs2, run2, t, duration)
    _release_measures(out, indices, x, jobs1, run1, jobs2, run2)


def _release_measures(out, indices, x, jobs1, run1, jobs2, run2) -> None:
    """The quick release's measures (:meth:`musclelab.QuickRelease.measures`) of the lanes
    whose loaded phase started: the step in total length ``L - LM(t_r) - LT(F)``, the tendon
    force just before the release and the speed just after it, at ``LM(t_r)``."""
    parts = []
    if run2 is not None and run2.end is not None:  # released after a held phase
        parts.append((jobs2, run2))
    at_once = (x.kind[jobs1.lane] == QUICK_RELEASE) & ~jobs1.held & run1.started
    if at_once.any():  # released at t = 0
        parts.append((jobs1, run1, at_once))
    for part in parts:
        jobs, run = part[:2]
        sel = part[2] if len(part) > 2 else run.started
        j = np.flatnonzero(sel)
        m = jobs.model.take(j)
        k = jobs.lane[j]
        LM, tr = jobs.LM0[j], jobs.start[j]
        held_tendon = x.L[k] - LM
        LT = m.slack + np.log1p(np.maximum(m.load, 0.0) / m.ft_scale) / m.ft_rate
        stretch = held_tendon - m.slack
        before = np.where(stretch > 0.0, m.ft_scale * np.expm1(np.minimum(
            m.ft_rate * np.maximum(stretch, 0.0), MAX_EXPONENT)), 0.0)
        with np.errstate(all="ignore"):
            speed, _ = m.rhs(tr, LM)
        i = indices[k]
        write_measure(out, "length_step", "m", i, held_tendon - LT)
        write_measure(out, "force_before_release", "N", i, before)
        write_measure(out, "release_speed", "m/s", i, speed)


class _Jobs:
    """One phase of some lanes: the lanes (``lane``: positions among the covered lanes), their
    loading (a held length or the load), start, end and initial muscle length."""

    def __init__(self, x, lane, held, start, end, LM0, phase):
        self.lane, self.held, self.start, self.end, self.LM0 = lane, held, start, end, LM0
        self.phase = phase
        #: the job of each covered lane (-1: none in this phase)
        self.job_of = np.full(x.kind.size, -1)
        self.job_of[lane] = np.arange(lane.size)
        self.model = _lane_model(x, lane, held)
        # the activation's breakpoints (a step's time, a ramp's start and end), once each
        ts, te = x.ts[lane], x.te[lane]
        self.breaks = np.column_stack([ts, np.where(te > ts, te, np.inf)])

    def __len__(self):
        return len(self.lane)


class _Run:
    """What the kernel found of one phase of some jobs (:func:`_run_phases`): ``started``
    per job, the jobs refused at their start (lane -> its ``(LM0, start)``), and for the
    started ones the kernel's :class:`~.kernel.LaneEnd` (``end``, in the order of the started
    jobs) and ``lane_reason`` (per job; -1 where it did not start)."""

    def __init__(self, started, refused, end, lane_reason, order, lanes_started):
        self.started, self.refused, self.end = started, refused, end
        self.lane_reason, self.order = lane_reason, order
        self.sorted_log = None
        #: the lanes the kernel left, to be run again from the start (TAIL: its last few,
        #: before their switch)
        self.tail = [] if end is None else \
            [int(k) for k in lanes_started[end.reason == TAIL]]


def _run_phases(x, jobs1, two, lanes, duration):
    """Check the first phase's starts (those the lanes' test flags, by the formulation
    itself) and integrate the others together, a quick release's load switched on at its
    release in the same run (:func:`.kernel.integrate_lanes`, ``switch``). Returns the
    :class:`_Run` of the first phase, the :class:`_Jobs` of the second (the lanes of ``two``
    whose first phase reached the release, from where it left them) and its run (None where
    there are none)."""
    started, refused = _starts(jobs1)
    go = np.flatnonzero(started)
    n = len(jobs1)
    order = np.full(n, -1)
    order[go] = np.arange(go.size)
    lane_reason = np.full(n, -1)
    lanes_go = jobs1.lane[go]
    # no second phase
    none = np.zeros(0, dtype=np.int64)
    no_jobs = _Jobs(x, none, np.zeros(0, bool), np.zeros(0), np.zeros(0), np.zeros(0), 1)
    if go.size == 0:
        return _Run(started, refused, None, lane_reason, order, lanes_go), no_jobs, None
    switch = np.where(two[lanes_go], jobs1.end[go], np.inf)
    end = integrate_lanes(jobs1.model.take(go), jobs1.start[go], jobs1.LM0[go],
                          np.full(go.size, duration), breaks=jobs1.breaks[go], switch=switch,
                          switched=_lane_model(x, lanes_go, np.zeros(go.size, bool)),
                          keep_log=True, near_speed=NEAR_VMAX)
    _finish_tail(end, lanes_go, switch, x, lanes, duration)
    # the log's lane, start, length, start state and four coefficients of each step
    lane, *columns = end.log if end.log else (none, *([np.zeros(0)] * 7))
    later = columns[0] >= switch[lane]  # the steps after the switch
    sw = end.switched
    first = end.first if end.first is not None else end

    def pick(after, before):
        return np.where(sw, after, before)

    end1 = LaneEnd(pick(first.t, end.t), pick(first.y, end.y), pick(first.f, end.f),
                   pick(COMPLETED, end.reason), pick(-1, end.stop), pick(first.steps, end.steps),
                   pick(first.n_rhs, end.n_rhs), pick(first.near, end.near),
                   (lane[~later], *(c[~later] for c in columns)))
    lane_reason[go] = end1.reason
    run1 = _Run(started, refused, end1, lane_reason, order, lanes_go)
    reached = np.flatnonzero(sw)
    if reached.size == 0:
        return run1, no_jobs, None
    # the second phase: the load from the release on, from where the first ended
    second = lanes_go[reached]
    jobs2 = _Jobs(x, second, np.zeros(second.size, bool), x.release[second],
                  np.full(second.size, duration), first.y[reached], phase=1)
    started2, refused2 = _starts(jobs2, refuse=end.reason[reached] == REFUSED)
    g = reached[started2]  # their positions in the run
    position = np.full(go.size, -1)
    position[g] = np.arange(g.size)
    order2 = np.full(second.size, -1)
    order2[started2] = np.arange(g.size)
    lane_reason2 = np.full(second.size, -1)
    end2 = None
    if g.size:
        end2 = LaneEnd(end.t[g], end.y[g], end.f[g], end.reason[g], end.stop[g],
                       end.steps[g], end.n_rhs[g], end.near[g],
                       (position[lane[later]], *(c[later] for c in columns)))
        lane_reason2[started2] = end2.reason
    return run1, jobs2, _Run(started2, refused2, end2, lane_reason2, order2, second[started2])


def _finish_tail(end, lanes_go, switch, x, lanes, duration) -> None:
    """The lanes the kernel left (its last few, reason TAIL) run on from where it left them
    by their formulation's own solver, to the end of their phase: ``end`` (its log too) then
    holds their ends as the kernel's. A lane still before its switch keeps the reason TAIL
    (it is run again from the start: run.run_one)."""
    rows = []
    for g in np.flatnonzero(end.reason == TAIL).tolist():
        if np.isfinite(switch[g]) and not end.switched[g]:
            continue
        k = int(lanes_go[g])
        formulation = x.formulations[x.group[k]]
        _, loading, activation = _objects(lanes[k], int(end.switched[g]), duration,
                                          formulation)
        t, y = float(end.t[g]), float(end.y[g])
        traj = formulation.for_loading(loading).solve(loading, activation, y, t, duration)
        code = _CODES.get(traj.reason)
        if code is None:
            continue
        end.reason[g], end.stop[g] = code
        end.t[g], end.y[g] = traj.t_end, traj.y_end
        try:
            end.f[g] = formulation.rhs(loading, activation)(traj.t_end, traj.y_end)
        except DOMAIN_ERRORS:  # its end at the domain's edge: no speed (nor message) needs it
            end.f[g] = np.nan
        bound = slope_near_vmax(formulation.vmax, NEAR_VMAX)
        end.near[g] |= bool(traj.steps_reaching(traj.t0, bound).any())
        rows.append((np.full(traj.t0.size, g), traj.t0, traj.h, traj.y0, *traj.q.T))
    if rows:
        logged = [end.log] if end.log else []  # none where the kernel took no step
        end.log = tuple(np.concatenate(parts) for parts in zip(*logged, *rows))


#: The kernel's codes of a solver's :class:`~musclelab.trajectory.StopReason`: ``(reason,
#: stop)`` (the stop's column of the lanes' model).
_CODES = {StopReason.COMPLETED: (COMPLETED, -1), StopReason.DOMAIN: (DOMAIN, -1),
          StopReason.MAX_STEPS: (MAX, -1),
          **{reason: (STOPPED, i) for i, reason in enumerate(STOP_REASONS)}}


def _starts(jobs, refuse=False):
    """Which jobs can start (a start the lanes' test flags is the formulation's
    check_start refusing it: the same formulas; ``refuse``: those refused already), and the
    refused ones: lane -> its ``(LM0, start)`` (their words are put together only when
    read)."""
    m = jobs.model
    with np.errstate(all="ignore"):
        _, bad = m.rhs(jobs.start, jobs.LM0)
        FT0 = _tendon_force(m, jobs.LM0)
    suspect = np.flatnonzero(bad | (FT0 > m.limit) | refuse)
    started = np.ones(len(jobs), bool)
    started[suspect] = False
    refused = {int(jobs.lane[j]): (float(jobs.LM0[j]), float(jobs.start[j])) for j in suspect}
    return started, refused


def _tendon_force(m, LM):
    """The tendon force of each lane of ``m`` at ``LM``: ``FT(L - LM)`` or the load."""
    stretch = m.L - LM - m.slack
    taut = stretch > 0.0
    grown = m.ft_scale * np.expm1(np.minimum(m.ft_rate * np.where(taut, stretch, 0.0),
                                             MAX_EXPONENT))
    return np.where(m.held, np.where(taut, grown, 0.0), m.load)


def _lane_model(x, lane, held) -> LaneModel:
    """The :class:`~.model.LaneModel` of the covered lanes ``lane`` under a held length
    (``held``) or their load."""
    row = {name: value[lane] for name, value in x.row.items()}
    L = x.L[lane]
    n = lane.size
    constants = {name: row[name] for name in ROW[:13]}
    constants.update(held=held, L=L, load=x.load[lane], steady=x.phi1[lane] * row["F0M"],
                     scaled=row["scaled"] > 0.5, vmax=row["vmax"], F0M=row["F0M"],
                     phi0=x.phi0[lane], phi1=x.phi1[lane], ts=x.ts[lane], te=x.te[lane],
                     clamp=np.full(n, np.inf))
    ones = np.ones(n)
    kinks = (np.column_stack([np.where(held, L - row["slack"], 1.0), -row["L0M"]]),
             np.column_stack([np.where(held, -1.0, 0.0), ones]))
    # the force limit searched inside a step as ml.simulate's (loading.stops: its margin)
    margin = np.where(held, row["search_margin"], np.nan)
    stops = (np.column_stack([np.zeros(n), np.where(held, L - row["stretched"], -1.0)]),
             np.column_stack([-ones, np.where(held, -1.0, 0.0)]),
             np.column_stack([np.full(n, np.nan), margin]))
    model = LaneModel(constants, kinks, stops)
    model.limit = row["limit"]  # the tendon force limit (the start's check)
    return model


def start_refusal(i: int, lane, phase: int, duration: float, LM0: float, start: float) -> str:
    """Why lane ``i`` cannot start its phase ``phase`` at ``(start, LM0)``: the words of the
    formulation's own check."""
    formulation, loading, activation = _objects(lane, phase, duration)
    try:
        formulation.check_start(loading, activation, LM0, start)
    except ModelDomainError as err:
        return f"Lane {i} refused: {err}"
    # at the domain's edge, where the two tests differ by rounding
    return f"Lane {i} refused: " + formulation.domain_message(loading, activation, LM0, start,
                                                             start == 0.0)


def _objects(lane, phase: int, duration: float, formulation=None):
    """The formulation, the loading of phase ``phase`` and the activation of ``lane``, as
    :func:`musclelab.simulate` builds them."""
    experiment = lane.experiment
    if formulation is None:
        formulation = get_formulation(lane.model, lane.parameters)
    loading = phase_spans(experiment.loading(lane.parameters), duration)[phase][2]
    return formulation, loading, experiment.activation_profile


def _write(out, indices, lanes, x, jobs1, run1, jobs2, run2, t, duration):
    """Every lane's outcomes from its last phase: at once where it reached its end away
    from -vmax, from its dense trajectory where it came near -vmax or stopped."""
    n = len(lanes)
    last_run = np.full(n, -1)  # 0: its first phase ended it, 1: its second
    pos = np.full(n, -1)  # its job's position among that run's started jobs
    for phase, (jobs, run) in enumerate(((jobs1, run1), (jobs2, run2))):
        if run is None or run.end is None:
            continue
        s = np.flatnonzero(run.started)
        last_run[jobs.lane[s]] = phase
        pos[jobs.lane[s]] = run.order[s]
    # a lane run again through simulate has its outcomes already
    last_run[run1.tail] = -1
    if run2 is not None:
        last_run[[*run2.refused, *run2.tail]] = -1
    near = np.zeros(n, bool)  # some phase of the lane came near -vmax
    for jobs, run in ((jobs1, run1), (jobs2, run2)):
        if run is not None and run.end is not None:
            near[jobs.lane[run.started]] |= run.end.near
    slow = []  # the lanes written from their trajectories
    for phase, (jobs, run) in enumerate(((jobs1, run1), (jobs2, run2))):
        if run is None or run.end is None:
            continue
        end = run.end
        ks = np.flatnonzero(last_run == phase)
        if ks.size == 0:
            continue
        p = pos[ks]
        job_of = np.flatnonzero(run.started)[p]
        ok = end.reason[p] == COMPLETED
        quick = ok & ~near[ks]
        fast = ks[quick]
        if fast.size:
            sub = jobs.model.take(job_of[quick])
            LM, v = end.y[p[quick]], end.f[p[quick]]
            FT = _tendon_force(sub, LM)
            steady = np.abs(v) < STEADY_SPEED_FRACTION * sub.vmax
            i = indices[fast]
            out["ok"][i] = True
            out["steady"][i] = steady
            out["final_time"][i] = t[-1]
            out["final_muscle_length"][i] = LM
            out["final_tendon_force"][i] = FT
            for k, args in zip(i, zip(LM.tolist(), FT.tolist(), v.tolist(), steady.tolist())):
                out["message"][k] = Deferred(summary_message, *args)
        slow.append(ks[~quick])
    slow = np.concatenate(slow) if slow else np.zeros(0, dtype=np.int64)
    for jobs, run in ((jobs1, run1), (jobs2, run2)):
        if run is not None and run.end is not None:
            _index_log(run, jobs, slow)
    for k in slow.tolist():
        _write_from_trajectory(out, int(indices[k]), lanes[k], k, x, jobs1, run1, jobs2, run2,
                               t, duration, bool(near[k]))


def _index_log(run, jobs, lanes) -> None:
    """Sort the run's log of steps for reading the steps of the covered ``lanes`` (those of
    them with a started job in it) by :func:`_steps`: their entries in job order, each job's
    steps in time order (the kernel logs them pass by pass)."""
    lane, *columns = run.end.log
    j = jobs.job_of[lanes]
    j = j[j >= 0]
    wanted = np.zeros(len(run.end.t), bool)
    wanted[run.order[j[run.started[j]]]] = True
    keep = np.flatnonzero(wanted[lane])
    order = keep[np.argsort(lane[keep], kind="stable")]
    bounds = np.searchsorted(lane[order], np.arange(len(run.end.t) + 1))
    run.sorted_log = bounds, [c[order] for c in columns]


def _steps(run, p):
    """The accepted steps ``(t0, h, y0, q)`` of the run's started job ``p`` (one indexed by
    :func:`_index_log`), in time order (``q``: the four dense-output coefficients, an array
    each)."""
    bounds, (t0, h, y0, *q) = run.sorted_log
    a, b = bounds[p], bounds[p + 1]
    return t0[a:b], h[a:b], y0[a:b], tuple(c[a:b] for c in q)


def _phases_of(k, jobs1, run1, jobs2, run2):
    """Lane ``k``'s started phases: ``(phase, jobs, run, job index, started position)``."""
    out = []
    for phase, (jobs, run) in enumerate(((jobs1, run1), (jobs2, run2))):
        if run is None or run.end is None:
            continue
        j = int(jobs.job_of[k])
        if j >= 0 and run.started[j]:
            out.append((phase, jobs, run, j, int(run.order[j])))
    return out


def _write_from_trajectory(out, i, lane, k, x, jobs1, run1, jobs2, run2, t, duration, near):
    """Lane ``i``'s outcomes as :func:`musclelab.simulate` finds them on its samples: its
    last sample from the dense output of the phase that holds it and, for a lane that came
    near -vmax, the speed events from its phases as :class:`~musclelab.simulation.
    SolvedPhase` (simulate's own code)."""
    phases = _phases_of(k, jobs1, run1, jobs2, run2)
    phase, jobs, run, j, p = phases[-1]
    end = run.end
    reason = end.stop_reason(p, STOP_REASONS)
    ok = reason is StopReason.COMPLETED
    t_end, y_end = float(end.t[p]), float(end.y[p])
    kept = t if ok else t[t <= t_end]
    ts = float(kept[-1])
    held = phases[-1] if ts >= jobs.start[j] or len(phases) == 1 else phases[-2]
    _, h_jobs, h_run, hj, hp = held
    if ok:
        LM = y_end
    else:
        t0, h, y0, q = _steps(h_run, hp)
        LM = float(dense_samples(t0, h, y0, q, ts)) if t0.size else float(h_jobs.LM0[hj])
    FT = float(_tendon_force(h_jobs.model.take(np.array([hj])), np.array([LM]))[0])
    formulation = x.formulations[x.group[k]]
    if ok:
        v = float(end.f[p])
        steady = abs(v) < STEADY_SPEED_FRACTION * formulation.vmax
        out["message"][i] = Deferred(summary_message, LM, FT, v, steady)
    else:
        steady = False
        out["message"][i] = Deferred(stop_words, lane, phase, duration, t_end, y_end, reason)
    out["ok"][i] = ok
    out["steady"][i] = steady
    out["final_time"][i] = ts
    out["final_muscle_length"][i] = LM
    out["final_tendon_force"][i] = FT
    v = _sample_speeds(phases, kept, formulation.vmax) if near else None
    if near and np.min((v + formulation.vmax) / formulation.vmax) <= TOUCH_FRACTION:
        solved = []
        for phase_k, jobs_k, run_k, jk, pk in phases:
            t0, h, y0, q = _steps(run_k, pk)
            if t0.size == 0:
                t0, h, y0, q = (np.array([jobs_k.start[jk]]), np.ones(1),
                                np.array([jobs_k.LM0[jk]]), (np.zeros(1),) * 4)
            traj = DenseTrajectory(t0=t0, h=h, y0=y0, q=np.column_stack(q),
                                   t_end=float(run_k.end.t[pk]),
                                   y_end=float(run_k.end.y[pk]),
                                   reason=run_k.end.stop_reason(pk, STOP_REASONS),
                                   crossings=[], n_rhs=int(run_k.end.n_rhs[pk]))
            _, loading, activation = _objects(lane, phase_k, duration, formulation)
            solved.append(SolvedPhase(float(jobs_k.start[jk]), float(jobs_k.end[jk]), loading,
                                      formulation, traj, activation))
        out["time_at_vmax"][i] = _first_vmax(solved, kept, v, formulation.vmax, ok)


def _sample_speeds(phases, kept, vmax: float) -> np.ndarray:
    """The contraction speed at the samples ``kept`` that may come within
    :data:`~musclelab.simulation.SPEED_WINDOW` vmax of -vmax, from the dense output and
    right-hand side of the phase that holds each; inf at the others (as
    :func:`~musclelab.simulation.run_end` takes them: the speed events are those of the
    speed at every sample)."""
    v = np.full(kept.size, np.inf)
    for n, (_, jobs, run, j, p) in enumerate(phases):
        inside = kept >= jobs.start[j]
        if n + 1 < len(phases):
            nxt = phases[n + 1]
            inside &= kept < nxt[1].start[nxt[3]]
        where = np.flatnonzero(inside)
        t0, h, y0, q = _steps(run, p)
        if where.size == 0:
            continue
        if t0.size == 0:
            times = kept[where]
            LM = np.full(times.size, jobs.LM0[j])
        else:
            where = where[steps_reaching(t0, q, kept[where], slope_near_vmax(vmax))]
            if where.size == 0:
                continue
            times = kept[where]
            LM = dense_samples(t0, h, y0, q, times)
        with np.errstate(all="ignore"):
            # the lane's constants (arrays of one) broadcast against its samples
            v[where], _ = jobs.model.take(np.array([j])).rhs(times, LM)
    return v


def stop_words(lane, phase: int, duration: float, t_end: float, y_end: float, reason) -> str:
    """Why ``lane`` stopped in its phase ``phase`` at ``(t_end, y_end)``: the formulation's
    words (:meth:`~musclelab.formulations.base.Solver.stop_message`)."""
    formulation, loading, activation = _objects(lane, phase, duration)
    end = DenseTrajectory(t0=np.array([t_end]), h=np.ones(1), y0=np.array([y_end]),
                          q=np.zeros((1, 4)), t_end=t_end, y_end=y_end, reason=reason,
                          crossings=[], n_rhs=0)
    return formulation.stop_message(loading, activation, end)


def _first_vmax(solved, kept, v, vmax: float, ok: bool) -> float:
    """The first time the speed (``v`` at the samples ``kept``) reaches -vmax, found as
    :func:`musclelab.simulate` finds it (:func:`musclelab.simulation.speed_events`,
    refined on the phases' dense output)."""
    events = speed_events(kept, v, vmax, speed_at_phases(solved), ok)
    reached = [e.time for e in events if e.name == "speed_limit_reached"]
    return min(reached) if reached else np.nan


__all__ = ["covered", "run_kernel"]
