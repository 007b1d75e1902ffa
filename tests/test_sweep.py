"""ml.sweep: every lane is the run ml.simulate makes of the same scenario, refused lane by lane.

Random mixed batches (every experiment, every kind of activation, the three formulations, the
presets and moved parameter sets: tests/strategies.py) are swept and each lane compared with
its own ml.simulate: the same refusal in words, the same end (within 1e-7 m), message, steady
state, first time at -vmax and measures. The vectorised kernel's lanes are also held against
the independent tight solve of tests/independent.py (2e-6 m, docs/api.md's claim).
"""

from __future__ import annotations

import io
import math

import independent as ind
import numpy as np
import pytest
from hypothesis import given, note, settings
from hypothesis import strategies as st
from scipy.optimize import brentq
from strategies import experiments, parameter_sets
from strategies import settings as student_settings

import musclelab as ml
from musclelab.curves import curves_for
from musclelab.simulation import run_end
from musclelab.sweeps import kernel, run
from musclelab.sweeps.lanes import covered
from musclelab.sweeps.outcomes import Lane

#: A lane ends within this of its ml.simulate run [m] (the issue's bound; the kernel takes
#: the same steps, so the two agree to rounding).
SAME_RUN = 1e-7
ACCURACY = 2e-6
#: Where the speed stays within this fraction of vmax of -vmax (the elastic-Hill model with
#: a slack tendon has v = -b/A = -vmax exactly) its sign at a sample is rounding: the first
#: "crossing" is then the rounding's, and differs between any two correct integrations.
ROUNDING_PLATEAU = 1e-9


@st.composite
def batches(draw, max_lanes=6, names=None, models=ml.formulations.NAMES):
    """A batch of lanes as a student or a study could set them: experiments of every kind on
    parameter sets, with one duration and sample count for all."""
    n = draw(st.integers(1, max_lanes))
    lanes = []
    for _ in range(n):
        p = draw(parameter_sets())
        e = draw(experiments(p, names))
        lanes.append(Lane(e, p, draw(st.sampled_from(models))))
    duration = draw(st.sampled_from([0.3, 1.0, 2.0]))
    samples = draw(st.sampled_from([201, 1001]))
    return lanes, duration, samples


@pytest.fixture(autouse=True)
def every_lane_in_the_kernel(monkeypatch):
    """The kernel takes batches of KERNEL_LANES or more and leaves their last few lanes to
    ml.simulate (TAIL_LANES): here it runs all, so that small batches test the kernel."""
    monkeypatch.setattr(kernel, "TAIL_LANES", 0)
    monkeypatch.setattr(run, "KERNEL_LANES", 0)


def sweep_of(lanes, duration, samples):
    return ml.sweep([lane.experiment for lane in lanes], [lane.parameters for lane in lanes],
                    duration, samples, model=[lane.model for lane in lanes])


def plateau(res) -> bool:
    """The run's speed sits on -vmax to rounding somewhere (see ROUNDING_PLATEAU)."""
    vmax = res.parameters.max_contraction_speed
    return bool(np.any(np.abs(res.contraction_speed + vmax) < ROUNDING_PLATEAU * vmax))


def assert_lane_is_its_run(s, i, lane, duration, samples):
    try:
        res = ml.simulate(lane.experiment, lane.parameters, duration, samples, model=lane.model)
    except ValueError as err:
        assert s.refused[i] and not s.ok[i]
        assert s.message[i] == f"Lane {i} refused: {err}"
        assert math.isnan(s.final_muscle_length[i])
        return
    note(f"lane {i}: {res.message}")
    assert not s.refused[i]
    assert s.ok[i] == res.ok
    assert s.message[i] == res.message
    assert s.final_time[i] == res.t[-1]
    assert abs(s.final_muscle_length[i] - res.muscle_length[-1]) <= SAME_RUN
    assert s.final_tendon_force[i] == pytest.approx(res.tendon_force[-1], rel=1e-6, abs=1e-6)
    assert s.steady[i] == (res.ok and bool(res.event_times("steady_state")))
    reached = res.event_times("speed_limit_reached")
    if not plateau(res):
        if reached:
            assert s.time_at_vmax[i] == pytest.approx(reached[0], abs=1e-9)
        else:
            assert math.isnan(s.time_at_vmax[i])
    for name, measure in res.measures.items():  # lengths and speeds of the same state
        assert s.measures[name][i] == pytest.approx(measure.value, rel=1e-6, abs=1e-9)


@given(batches())
def test_every_lane_is_the_run_simulate_makes(batch):
    lanes, duration, samples = batch
    s = sweep_of(lanes, duration, samples)
    assert len(s) == len(lanes)
    for i, lane in enumerate(lanes):
        assert_lane_is_its_run(s, i, lane, duration, samples)


@settings(max_examples=60)
@given(batches(max_lanes=8, names=("isometric", "isotonic", "quick_release"),
               models=("evolution", "elastic_hill")),
       st.sampled_from([0.0, 0.2, 0.5, 1.0]))
def test_kernel_lanes_are_the_runs_of_simulate(batch, level):
    """Lanes the vectorised kernel runs (a constant activation), many of them at once."""
    lanes, duration, samples = batch
    lanes = [Lane(_with_activation(lane.experiment, level), lane.parameters, lane.model)
             for lane in lanes]
    assert all(covered(lane) for lane in lanes)
    s = sweep_of(lanes, duration, samples)
    for i, lane in enumerate(lanes):
        assert_lane_is_its_run(s, i, lane, duration, samples)
        if s.steady[i]:  # the label ml.equilibria gives the equilibrium it sits at
            found = [e for e in ml.equilibria(lane.experiment, lane.parameters, time=duration)
                     if e.kind != "unstable"]
            LM = s.final_muscle_length[i]
            nearest = min(found, key=lambda e: _distance(e, LM)).label if found else ""
            assert s.equilibrium[i] == nearest
            assert s.outcome[i] == (nearest or "moving")


@settings(max_examples=40)
@given(batches(max_lanes=8, names=("isometric", "isotonic", "quick_release"),
               models=("evolution", "elastic_hill")),
       st.integers(1, 8))
def test_the_lanes_the_kernel_leaves_are_run_on_to_the_runs_of_simulate(batch, tail):
    """The kernel leaves its last few lanes (kernel.TAIL_LANES) to their formulation's own
    solver, from where it left them (one still before its switch: to simulate): each is
    still the run simulate makes."""
    lanes, duration, samples = batch
    kernel.TAIL_LANES = tail  # the fixture puts it back
    s = sweep_of(lanes, duration, samples)
    for i, lane in enumerate(lanes):
        assert_lane_is_its_run(s, i, lane, duration, samples)


@settings(max_examples=30)
@given(st.data())
def test_lanes_of_one_parameter_set_are_labelled_as_equilibria_labels_them(data):
    """A map's lanes: one parameter set (its muscle line shared on one grid), one kind of
    experiment, activations from 0 (a passive muscle rests on a whole interval) to 1."""
    p = data.draw(parameter_sets())
    name = data.draw(st.sampled_from(["isometric", "isotonic", "quick_release"]))
    n = data.draw(st.integers(2, 10))
    lanes = [Lane(_with_activation(data.draw(experiments(p, (name,))),
                                   data.draw(st.sampled_from([0.0, 0.3, 0.7, 1.0]))),
                  p, "evolution") for _ in range(n)]
    duration = 2.0
    s = sweep_of(lanes, duration, 201)
    for i, lane in enumerate(lanes):
        if s.steady[i]:
            found = [e for e in ml.equilibria(lane.experiment, p, time=duration)
                     if e.kind != "unstable"]
            LM = s.final_muscle_length[i]
            nearest = min(found, key=lambda e: _distance(e, LM)).label if found else ""
            note(f"lane {i}: {lane.experiment}, LM {LM!r}, found {found}")
            assert s.equilibrium[i] == nearest


def _distance(e, LM):
    if e.interval is not None:
        return 0.0 if e.interval[0] <= LM <= e.interval[1] else \
            min(abs(LM - e.interval[0]), abs(LM - e.interval[1]))
    return abs(e.muscle_length - LM)


def _with_activation(experiment, level):
    import dataclasses

    return dataclasses.replace(experiment, activation=level)


@settings(max_examples=25)
@given(batches(max_lanes=4, names=("isometric", "isotonic", "quick_release"),
               models=("evolution", "elastic_hill")),
       st.floats(0.05, 1.0))
def test_kernel_lanes_end_within_2e_6_m_of_the_tight_solve(batch, level):
    """The kernel's own numbers (not a re-run) against tests/independent.py; a lane
    near an unstable equilibrium (the tight solve moved by a nudge of its start a hundred
    times as much) is as exact as its condition allows, as for ml.simulate."""
    lanes, duration, samples = batch
    lanes = [Lane(_with_activation(lane.experiment, level), lane.parameters, lane.model)
             for lane in lanes]
    s = sweep_of(lanes, duration, samples)
    for i, lane in enumerate(lanes):
        if not s.ok[i]:
            continue
        law = lane.model
        lm = ind.solve_experiment(lane.experiment, lane.parameters, duration, samples, law)
        error = abs(s.final_muscle_length[i] - lm[-1])
        note(f"lane {i}: error {error:.3g} m")
        if error > ACCURACY:
            import dataclasses

            e = lane.experiment
            nudged = dataclasses.replace(e, initial_muscle_length=e.initial_muscle_length + 1e-9)
            moved = ind.solve_experiment(nudged, lane.parameters, duration, samples, law)
            kappa = abs(moved[-1] - lm[-1]) / 1e-9
            assert kappa >= 100.0 and error <= 10.0 * kappa * (1e-7 * abs(lm[-1]) + 1e-10)


@settings(max_examples=30)
@given(st.data())
def test_lanes_at_vmax_find_the_first_time_at_it_that_simulate_finds(data):
    """Lanes that reach -vmax: a muscle let go at full activation from past its optimal
    length with tendon and parallel element slack (its speed touches -vmax as it passes the
    optimum, model.md §5), or one held at rest well past its resting length and released to
    a light load (the parallel element pulls it faster than vmax). The sweep reads their speed
    only at the samples of the steps whose dense output may come near -vmax
    (simulation.SPEED_WINDOW); each lane finds the events its ml.simulate finds, run by the
    kernel or left by it to its formulation's solver (kernel.TAIL_LANES)."""
    kernel.TAIL_LANES = data.draw(st.sampled_from([0, 8]))  # the fixture puts it back
    lanes = []
    for _ in range(data.draw(st.integers(2, 6))):
        p = data.draw(parameter_sets())
        c = curves_for(p)
        if data.draw(st.booleans()):
            LM0 = min(p.optimal_muscle_length * data.draw(st.floats(1.01, 1.1)),
                      0.999 * p.resting_muscle_length)
            on = data.draw(st.floats(0.0, 0.4))
            e = ml.Isotonic(0.0, LM0, data.draw(st.sampled_from(
                [1.0, ml.step_activation(on, 1.0), ml.ramp_activation(on, on + 0.1, 1.0)])))
        else:  # FPE - F between a F0M / (a + F0M) (v = -vmax) and a (the singular region)
            F0M, a = p.max_isometric_force, p.hill_a
            F = data.draw(st.floats(0.0, 0.02)) * F0M
            low = a * F0M / (a + F0M)
            FPE = F + low + (a - low) * data.draw(st.floats(0.2, 0.8))
            LM0 = brentq(lambda LM, c=c, FPE=FPE: c.parallel(LM) - FPE, p.resting_muscle_length,
                         3.0 * p.resting_muscle_length)
            e = ml.QuickRelease(LM0 + float(c.tendon.length(FPE)), LM0,
                                data.draw(st.floats(0.05, 0.8)), F,
                                data.draw(st.floats(0.0, 0.1)))
        lanes.append(Lane(e, p, "evolution"))
    s = sweep_of(lanes, 1.0, 1001)
    for i, lane in enumerate(lanes):
        assert_lane_is_its_run(s, i, lane, 1.0, 1001)
        assert_run_end_is_how_simulate_ends(lane.experiment, lane.parameters, 1.0, 1001,
                                            lane.model)


def assert_run_end_is_how_simulate_ends(experiment, parameters, duration, samples, model):
    try:
        res = ml.simulate(experiment, parameters, duration, samples, model=model)
    except ValueError as err:
        with pytest.raises(type(err)) as raised:
            run_end(experiment, parameters, duration, samples, model=model)
        assert str(raised.value) == str(err)
        return
    end = run_end(experiment, parameters, duration, samples, model=model)
    assert (end.ok, end.message, end.final_time) == (res.ok, res.message, res.t[-1])
    assert end.final_muscle_length == res.muscle_length[-1]
    assert end.final_tendon_force == pytest.approx(res.tendon_force[-1], rel=1e-12, abs=1e-9)
    assert end.steady == (res.ok and bool(res.event_times("steady_state")))
    reached = res.event_times("speed_limit_reached")
    assert end.time_at_vmax == reached[0] if reached else math.isnan(end.time_at_vmax)
    assert {k: m.value for k, m in end.measures.items()} == \
        {k: m.value for k, m in res.measures.items()}


@given(student_settings(), st.sampled_from(ml.formulations.NAMES))
def test_run_end_is_how_simulate_ends(setting, model):
    """What a sweep keeps of a lane it runs on its own (simulation.run_end: the outputs at
    the last sample, the speed only at the samples that may come near -vmax) is what
    ml.simulate's Result says, on every experiment, activation and formulation."""
    assert_run_end_is_how_simulate_ends(*setting, model)


def test_a_bad_lane_is_refused_in_words_and_the_others_run():
    p = ml.soleus()
    s = ml.sweep([ml.Isometric(0.423, 0.048), "isometric", ml.Isometric(5.0, 0.048),
                  ml.Isotonic(1693.0, 0.0674, 0.31), ml.Isometric(0.41, 0.048)], p)
    assert list(s.refused) == [False, True, True, True, False]
    assert s.ok[0] and s.ok[4]
    assert s.message[1].startswith("Lane 1 refused: experiment must be ml.Isometric")
    assert s.message[2].startswith("Lane 2 refused: total_length = 5")
    assert "allowed" in s.message[2]
    assert s.message[3].startswith("Lane 3 refused: The start is in the singular region")
    assert list(s.outcome) == ["A", "refused", "refused", "refused", "A"]
    with pytest.raises(ValueError, match="singular region"):
        s.result(3)


def test_single_values_are_shared_and_lengths_must_agree():
    p = ml.soleus()
    s = ml.sweep(ml.Isometric(0.423, 0.048), [p, ml.tibialis_anterior()])
    assert len(s) == 2 and s.lanes[0].experiment is s.lanes[1].experiment
    s = ml.sweep([ml.Isometric(0.423, 0.048)] * 3, p, model=["evolution", "elastic_hill",
                                                               "rigid_hill"])
    assert [lane.model for lane in s.lanes] == ["evolution", "elastic_hill", "rigid_hill"]
    with pytest.raises(ValueError, match="experiments has 2, parameters has 3"):
        ml.sweep([ml.Isometric(0.423, 0.048)] * 2, [p] * 3)
    with pytest.raises(ValueError, match="at least one lane"):
        ml.sweep([], p)
    with pytest.raises(ValueError, match="duration = -1"):
        ml.sweep(ml.Isometric(0.423, 0.048), p, duration=-1.0)
    with pytest.raises(ValueError, match="samples = 1 is out of range"):
        ml.sweep(ml.Isometric(0.423, 0.048), p, samples=1)
    with pytest.raises(ValueError, match="chunk_size"):
        ml.sweep(ml.Isometric(0.423, 0.048), p, chunk_size=10)


def test_result_is_the_full_run_of_a_lane():
    p = ml.soleus()
    e = ml.QuickRelease(0.435, 0.04, 0.3, 849.0)
    s = ml.sweep([ml.Isometric(0.423, 0.048), e], p, samples=501)
    res = s.result(1)
    expected = ml.simulate(e, p, samples=501)
    np.testing.assert_array_equal(res.muscle_length, expected.muscle_length)
    assert s.result(-1).message == expected.message
    assert s.measures["release_speed"][1] == pytest.approx(
        expected.measures["release_speed"].value, rel=1e-12)
    assert math.isnan(s.measures["release_speed"][0])
    with pytest.raises(IndexError, match="lane 2 is out of range: the sweep has 2 lanes"):
        s.result(2)
    with pytest.raises(TypeError):
        s.result(1.0)


def test_the_outcomes_name_the_equilibrium_a_lane_settles_at():
    # the quick release to a load with three equilibria: from a short muscle it settles at A,
    # from a long one at C (model.md §7); a lane left moving says so
    p = ml.soleus()
    short = ml.QuickRelease(0.435, 0.028, 0.1, 849.0)
    long = ml.QuickRelease(0.435, 0.055, 0.1, 849.0)
    s = ml.sweep([short, long], p, duration=3.0)
    labels = {e.label: e.muscle_length for e in ml.equilibria(short, p, time=3.0)}
    assert list(s.outcome) == ["A", "C"], s.message
    assert s.final_muscle_length[0] == pytest.approx(labels["A"], abs=1e-5)
    assert s.final_muscle_length[1] == pytest.approx(labels["C"], abs=1e-5)
    moving = ml.sweep(ml.Isotonic(0.0, 0.06), p, duration=0.01)
    assert list(moving.outcome) == ["moving"] and not moving.steady[0]


def test_the_table_of_outcomes():
    p = ml.soleus()
    s = ml.sweep([ml.Isometric(0.423, 0.048), ml.QuickRelease(0.435, 0.04, 0.3, 849.0), "x"], p)
    frame = s.to_dataframe()
    assert list(frame["experiment"]) == ["Isometric", "QuickRelease", "str"]
    assert frame["final_tendon_force"][0] == pytest.approx(1434.0, abs=1.0)
    assert math.isnan(frame["release_speed"][0]) and frame["release_speed"][1] < 0.0
    out = io.StringIO()
    s.to_csv(out)
    lines = out.getvalue().splitlines()
    assert lines[0].split(",")[:6] == ["experiment", "model", "ok", "steady", "final_time [s]",
                                       "final_muscle_length [m]"]
    assert "release_speed [m/s]" in lines[0]
    assert len(lines) == 4 and lines[3].startswith('"str","evolution",false,false,,,')
    assert repr(s) == "<Sweep of 3 lanes over 1 s: 2 reached the end, 1 refused>"


@settings(max_examples=60)
@given(st.lists(st.tuples(st.floats(-1e-3, 1e-3), st.floats(0.01, 0.06), st.floats(1e-4, 0.05),
                          st.lists(st.floats(-0.5, 0.5), min_size=4, max_size=4)),
                min_size=1, max_size=8),
       st.floats(0.0, 1.0))
def test_the_lanes_search_a_step_for_a_stop_as_the_scalar_run_does(steps, lift):
    """The kernel's search inside a step (a stop reached and left within it) gives, lane by
    lane, the fraction :func:`~musclelab.integrator.crossings.peak_fraction` gives the same
    stop along the same dense output: the same probes and search, to the last bit."""
    from musclelab.integrator.crossings import peak_fraction

    c0 = np.array([s[0] for s in steps])
    y0 = np.array([s[1] for s in steps])
    h = np.array([s[2] for s in steps])
    q = tuple(np.array([s[3][j] for s in steps]) for j in range(4))
    # g = c0 + (y - y0) * -1, lifted so that some peaks pass zero and some do not
    c0 = c0 + y0 - lift * 1e-3
    x = kernel._peak(c0, -np.ones(len(steps)), y0, h, q)
    for i in range(len(steps)):
        expected = peak_fraction(_along_line(float(c0[i]), float(y0[i]), float(h[i]),
                                             [float(part[i]) for part in q]))
        assert (np.isnan(x[i]) and expected is None) or x[i] == expected, (i, x[i], expected)


def _along_line(c0, y0, h, q):
    """``g = c0 - y`` along the dense output ``(y0, h, q)``, by the scalar formula."""
    from musclelab.integrator.steps import dense_value

    return lambda x: c0 - dense_value(y0, h, q, x)
