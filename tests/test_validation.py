"""Bad input everywhere it can enter: a ValueError naming the quantity, value and range."""

import math

import numpy as np
import pytest

import musclelab as ml


@pytest.mark.parametrize("kwargs,match", [
    (dict(total_length=math.nan, initial_muscle_length=0.04), "total_length must be a finite"),
    (dict(total_length=-0.4, initial_muscle_length=0.04), "total_length = -0.4 m"),
    (dict(total_length=0.0, initial_muscle_length=0.04), "total_length = 0 m"),
    (dict(total_length=0.423, initial_muscle_length=0.5),
     r"initial_muscle_length = 0.5 m .*< 0.423"),
    (dict(total_length=0.423, initial_muscle_length=-0.01), "initial_muscle_length"),
    (dict(total_length=0.423, initial_muscle_length=math.inf), "initial_muscle_length"),
    (dict(total_length="0.4", initial_muscle_length=0.04), "total_length must be a number"),
])
def test_isometric(kwargs, match):
    with pytest.raises(ValueError, match=match):
        ml.Isometric(**kwargs)


@pytest.mark.parametrize("load,lm0,match", [
    (-1.0, 0.03, r"load = -1 N is out of range: allowed value >= 0 N"),
    (math.nan, 0.03, "load must be a finite"),
    (1300.0, 0.0, "initial_muscle_length = 0 m"),
])
def test_isotonic(load, lm0, match):
    with pytest.raises(ValueError, match=match):
        ml.Isotonic(load, lm0)


def test_generic_initial_length_checked_against_L0(p):
    with pytest.raises(ValueError, match="initial_muscle_length = 0.5 m"):
        ml.simulate(ml.Generic(ml.exponential_length(0.415, 0.405), 1.0,
                               initial_muscle_length=0.5), p)
    with pytest.raises(ValueError, match="tendon slack length"):
        ml.simulate(ml.Generic(ml.exponential_length(0.3, 0.405), 1.0), p)


@pytest.mark.parametrize("kwargs,match", [
    (dict(duration=0.0), "duration = 0 s is out of range"),
    (dict(duration=-1.0), "duration"),
    (dict(duration=math.inf), "duration must be a finite"),
    (dict(duration=1e9), "duration = 1e\\+09 s"),
    (dict(samples=1), "samples = 1 is out of range: allowed 2 <= samples"),
    (dict(samples=10.5), "samples must be an integer"),
    (dict(samples=True), "samples must be an integer"),
])
def test_simulate_arguments(p, kwargs, match):
    with pytest.raises(ValueError, match=match):
        ml.simulate(ml.Isometric(0.423, 0.048), p, **kwargs)


@pytest.mark.parametrize("exp,match", [
    (ml.Isometric(5.0, 0.1), r"total_length = 5 m is out of range: allowed value <= 0.5298"),
    (ml.Isometric(0.45, 0.2), r"initial_muscle_length = 0.2 m .* <= 0.12 m for soleus"),
    (ml.Isotonic(1e6, 0.03), r"load = 1e\+06 N is out of range: allowed value <= 28300 N"),
    (ml.Generic(ml.exponential_length(0.42, 3.0)), "final total length Linf = 3 m"),
    (ml.Generic(ml.exponential_length(3.0, 0.42)), "initial total length L0 = 3 m"),
])
def test_parameter_dependent_limits(p, exp, match):
    with pytest.raises(ValueError, match=match):
        ml.simulate(exp, p)


def test_simulate_rejects_wrong_types(p):
    with pytest.raises(ValueError, match="parameters must be a MuscleParameters"):
        ml.simulate(ml.Isometric(0.423, 0.048), {"max_isometric_force": 1})
    with pytest.raises(ValueError, match="experiment must be ml.Isometric"):
        ml.simulate("isometric", p)
    with pytest.raises(ValueError, match="experiment must be ml.Isometric"):
        ml.equilibria("isometric", p)


def test_passive_equilibrium_input(p):
    with pytest.raises(ValueError, match="total_length = 0.3 m is out of range"):
        ml.passive_equilibrium(0.3, p)
    with pytest.raises(ValueError, match="total_length must be a finite"):
        ml.passive_equilibrium(math.nan, p)


@pytest.mark.parametrize("value", [2.0, -0.5, 1e300])
def test_an_activation_function_outside_0_1_is_refused_in_words(p, value):
    """One rule for every kind of activation: constants, steps and ramps outside [0, 1] are
    refused, and so is a callable, at the time it leaves [0, 1] (it was clipped in silence)."""
    with pytest.raises(ValueError, match=r"returned .* at t = .* an activation must lie in "
                                         r"\[0, 1\]"):
        ml.simulate(ml.Isometric(0.423, 0.048, activation=lambda t: value), p)
    with pytest.raises(ValueError, match="activation"):
        ml.Isometric(0.423, 0.048, activation=value)
    late = ml.Isometric(0.423, 0.048, activation=lambda t: 1.0 if t < 0.5 else value)
    with pytest.raises(ValueError, match=r"at t = 0\.5"):
        ml.simulate(late, p)


def test_sampled_activations_outside_0_1_are_refused_or_clipped_when_asked(p):
    with pytest.raises(ValueError, match=r"activation values must lie in \[0, 1\]; sample 1 "
                                         r"\(t = 0.5 s\) is 1.5 .*clip=True"):
        ml.sampled_activation([0, 0.5, 1], [0.2, 1.5, -0.1])
    with pytest.raises(ValueError, match="activation values must be numbers, got booleans"):
        ml.sampled_activation([0, 1], [True, False])
    clipped = ml.sampled_activation([0, 0.5, 1], [0.2, 1.5, -0.1], clip=True)
    res = ml.simulate(ml.Isometric(0.423, 0.048, activation=clipped), p)
    assert res.activation.max() == 1.0 and res.activation.min() == 0.0
    assert "2 activation samples lay outside [0, 1] and were clipped" in res.message


# --- inputs that once got through or crashed (issue: "Inputs that get through or crash") ---

@pytest.mark.parametrize("field,value", [
    ("tendon_strain_at_max_force", 1e-16), ("fibre_twitch", 5e-324),
    ("tendon_slack_length", 5e-324), ("pe_c2", 5e-324), ("max_isometric_force", 1e-300),
])
def test_parameters_the_model_cannot_compute_are_refused(p, field, value):
    """Once these passed validation and then divided by zero in the curves."""
    import dataclasses

    with pytest.raises(ValueError, match=rf"{field} = .* is out of range: allowed"):
        dataclasses.replace(p, **{field: value})


def test_parameter_set_name_and_preset_name_are_strings(p):
    import dataclasses

    with pytest.raises(ValueError, match="name must be a string"):
        dataclasses.replace(p, name=None)
    with pytest.raises(ValueError, match=r"unknown preset \[\]"):
        ml.preset([])


def test_a_value_just_past_its_bound_is_printed_with_the_digits_that_show_it():
    with pytest.raises(ValueError, match=r"activation = 1\.0000001 is out of range"):
        ml.Isometric(0.423, 0.04, activation=1.0000001)


def boom(t):
    return 1.0 / 0.0


@pytest.mark.parametrize("experiment,match", [
    (lambda: ml.Isometric(0.423, 0.048, activation=boom),
     r"activation function boom raised ZeroDivisionError at t = 0 s"),
    (lambda: ml.Isometric(0.423, 0.048, activation=lambda t: None),
     r"activation function <lambda> returned None at t = 0 s; it must return a number"),
    (lambda: ml.Isometric(0.423, 0.048, activation=lambda t: "1"),
     r"returned '1' at t = 0 s"),
    (lambda: ml.Generic(lambda t: 0.42 if t < 0.2 else 1 / 0.0),
     r"total length function <lambda> raised ZeroDivisionError at t = 0\.2"),
    # L(t) is checked as it is evaluated, not only at its ends: a jump to 1 m at 0.3 s
    (lambda: ml.Generic(lambda t: 0.42 if t < 0.3 else 1.0),
     r"total length function <lambda> returned 1 m at t = 0\.3\d* s; allowed 0 < value <= "
     r"0\.5298\d* m for soleus"),
])
def test_a_users_function_of_time_fails_in_words(p, experiment, match):
    """Not "the singular region", not a raw exception, not a TypeError."""
    with pytest.raises(ValueError, match=match):
        ml.simulate(experiment(), p)


def test_a_length_profile_is_not_an_activation():
    with pytest.raises(ValueError, match="got a total-length profile"):
        ml.Isometric(0.423, 0.048, activation=ml.exponential_length(2.0, 3.0))
    with pytest.raises(ValueError, match="got an activation profile"):
        ml.Generic(ml.step_activation(0.1))


@pytest.mark.parametrize("time,match", [
    (math.nan, "time must be a finite number"), ("x", "time must be a number"),
    (-1.0, "time = -1 s is out of range: allowed value >= 0 s"),
])
def test_equilibria_time_is_validated(p, time, match):
    with pytest.raises(ValueError, match=match):
        ml.equilibria(ml.Isometric(0.423, 0.048), p, time=time)


def test_equilibria_and_passive_equilibrium_respect_the_input_limits(p):
    with pytest.raises(ValueError, match=r"load = 1e\+300 N is out of range"):
        ml.equilibria(ml.Isotonic(1e300, 0.03), p)
    with pytest.raises(ValueError, match=r"total_length = 1e\+300 m is out of range"):
        ml.passive_equilibrium(1e300, p)
    with pytest.raises(ValueError, match="parameters must be a MuscleParameters"):
        ml.passive_equilibrium(0.42, None)


def test_sizes_a_user_will_not_meet_by_accident_are_said_in_the_error(p):
    from musclelab.profiles import MAX_KNOTS
    from musclelab.simulation import MAX_SAMPLES

    with pytest.raises(ValueError, match=rf"allowed 2 <= samples <= {MAX_SAMPLES}"):
        ml.simulate(ml.Isometric(0.423, 0.048), p, samples=MAX_SAMPLES + 1)
    n = MAX_KNOTS + 1
    with pytest.raises(ValueError, match=rf"has {n} samples; at most {MAX_KNOTS}"):
        ml.sampled_activation(range(n), [0.5] * n)


def test_a_start_beyond_the_force_limit_is_refused(p):
    # the tendon stretched to 2.4e7 N (8000 F0M) at the start
    with pytest.raises(ml.ModelDomainError, match="No real tendon survives"):
        ml.simulate(ml.Isometric(0.5, 0.04), p)


def test_a_force_limit_reached_and_left_within_one_step_stops_the_run(p):
    """Found by Hypothesis: a sampled total length that peaks at 0.79 s took the tendon to
    28,564 N (10 F0M is 28,300) and back inside one step; the run went on, ok. It stops at
    the limit now, where the independent tight solve's tendon force reaches it."""
    import independent as ind
    from found import FORCE_LIMIT_TOUCHED

    g = FORCE_LIMIT_TOUCHED
    res = ml.simulate(g, p, duration=1.0, samples=1001)
    limit = 10 * p.max_isometric_force
    assert not res.ok and "No real tendon survives" in res.message
    stop = res.events[-1]
    assert stop.name == "force_limit_reached"
    assert res.tendon_force.max() <= limit
    # the tight solve, sampled every 10 us up to the stop: below the limit before it, at the
    # limit there (a 10-us sample of the force, which rises at ~1e6 N/s)
    t = np.linspace(0.0, stop.time, int(stop.time / 1e-5) + 1)
    lm = ind.solve_experiment(g, p, float(t[-1]), t.size)
    force = ind.ft(g.total_length(t) - lm, ind.numbers_of(p))
    assert np.all(force[:-1] < limit)
    assert force[-1] == pytest.approx(limit, rel=1e-4)


def test_a_run_that_reaches_the_force_limit_stops_there(p):
    # one slider away from a preset: once 2.5 s of CPU and a tendon force of 2.9e6 N
    import dataclasses

    q = dataclasses.replace(ml.gastrocnemius_medialis(), max_muscle_length=0.1545)
    res = ml.simulate(ml.Generic(ml.exponential_length(0.5, 0.584), 0.4), q, duration=2.7,
                      samples=270001)  # a sample every 10 us: one lands just before the stop
    assert not res.ok and "No real tendon survives" in res.message
    stop = res.events[-1]
    assert stop.name == "force_limit_reached" and res.t[-1] <= stop.time < res.t[-1] + 1e-5
    limit = 10 * q.max_isometric_force
    assert res.tendon_force.max() <= limit
    assert res.tendon_force[-1] == pytest.approx(limit, rel=1e-3)  # it stopped at the limit
