"""ml.required_activation (model.md §11): the activation the evolution law needs for a history.

The round trip (simulate with phi(t), invert, recover phi) from a run and from its samples,
against the independent statement of the law (tests/independent.py) and a tight solve; the
spans where phi leaves [0, 1] or is undefined, against closed forms; the refusals in words.
"""

from __future__ import annotations

import dataclasses

import independent as ind
import numpy as np
import pytest
from found import FORCE_LIMIT_TOUCHED
from hypothesis import example, given, note
from strategies import settings

import musclelab as ml

#: From a run the speed is the law's own at the run's lengths, so the inverse is algebra: phi
#: comes back to rounding, a few ulps of the numerator's terms, |tau| + |v| (tau + a) / b,
#: divided by F0M fL (RESULT_ULPS of them).
RESULT_ULPS = 64
#: From a run's samples the speed is a not-a-knot cubic spline's derivative. Its truncation
#: error on smooth stretches is about h^3 LM''''/24, and h^3 LM'''' is the third difference
#: of the run's own speeds, Delta^3 v; where the history has a corner (a ramp's end, the tendon
#: going taut) the spline's error spreads a few samples, decaying by 2 - sqrt(3) = 0.27 per
#: sample: Delta^3 v is taken as its largest within SPREAD samples. The integrator's lengths
#: differ from the exact solution by up to 2e-6 m smoothly; the derivative of that difference
#: and the dense output's mismatch with the law's speed are the floor, INTEGRATOR_SPEED vmax
#: (the median over 300 drawn settings was 1e-6 vmax). MARGIN: the worst of those settings
#: came to 4 times the sum of the two.
SPREAD, INTEGRATOR_SPEED, MARGIN = 8, 1e-5, 20.0
#: Samples within this many of an activation step are skipped: a step makes the speed jump, and
#: no derivative of samples has it there (the spline's error at the jump is of the jump's size).
STEP_SAMPLES = 12
#: The tight solve's lengths are exact to ~1e-11 m: the spline's truncation error alone, on
#: 2001 samples a second, is below 1e-5 in phi away from the corners of phi (CORNER_GAP s).
TIGHT_PHI, CORNER_GAP = 1e-5, 0.01


def _sensitivity(p, q):
    """|d phi / d v| = (tau + a) / (b F0M fL): phi is linear in v."""
    c = ml.curves.curves_for(p)
    tau = q.tendon_force - c.parallel(q.muscle_length)
    with np.errstate(divide="ignore"):  # fL = 0: phi undefined there, not compared
        return (tau + p.hill_a) / (p.hill_b * p.max_isometric_force
                                   * c.force_length(q.muscle_length))


def _rounding(p, q):
    """RESULT_ULPS ulps of the numerator's terms over F0M fL (see RESULT_ULPS)."""
    c = ml.curves.curves_for(p)
    tau = q.tendon_force - c.parallel(q.muscle_length)
    terms = np.abs(tau) + np.abs(q.contraction_speed) * np.abs(tau + p.hill_a) / p.hill_b
    with np.errstate(divide="ignore"):  # fL = 0: phi undefined there, not compared
        return RESULT_ULPS * np.finfo(float).eps * (terms + p.hill_a) / (
            p.max_isometric_force * c.force_length(q.muscle_length))


ACTIVATIONS = {
    "constant": 0.7,
    "step": ml.step_activation(0.2, 1.0, 0.2),
    "ramp": ml.ramp_activation(0.1, 0.4, 0.9, 0.1),
    "sampled": ml.sampled_activation([0.0, 0.2, 0.5, 1.0], [0.3, 0.9, 0.5, 0.6]),
}


@pytest.mark.parametrize("preset", sorted(ml.PRESETS))
@pytest.mark.parametrize("kind", sorted(ACTIVATIONS))
def test_round_trip_from_a_run_recovers_its_activation_to_rounding(preset, kind):
    p = ml.preset(preset)
    L0 = p.optimal_muscle_length + p.tendon_length_at_max_force
    for experiment in (ml.Isometric(L0, p.optimal_muscle_length, ACTIVATIONS[kind]),
                       ml.Generic(ml.exponential_length(L0, L0 - 0.01), ACTIVATIONS[kind]),
                       ml.Isotonic(0.5 * p.max_isometric_force, p.optimal_muscle_length,
                                   ACTIVATIONS[kind])):
        res = ml.simulate(experiment, p, duration=1.0, samples=501)
        q = ml.required_activation(res)
        assert np.all(np.abs(q.activation - res.activation) <= _rounding(p, q)), experiment
        assert q.ok and q.below_zero == q.above_one == q.undefined == ()
        assert q.tolerance == 1e-6 and "own speed" in q.speed_from
        if kind == "constant":
            assert q.message.endswith("an activation between 0 and 1 (0.7 throughout).")
        np.testing.assert_array_equal(q.t, res.t)
        np.testing.assert_array_equal(q.muscle_length, res.muscle_length)
        # the formula as tests/independent.py writes it from model.md §11
        P = ind.numbers_of(p)
        np.testing.assert_allclose(
            q.activation, ind.required_activation(res.tendon_force, res.muscle_length,
                                                  res.contraction_speed, P),
            rtol=1e-5 if preset != "soleus" else 1e-9, atol=1e-9)  # asymmetric fits: 1e-5


def test_round_trip_of_a_quick_release():
    p = ml.soleus()
    res = ml.simulate(ml.QuickRelease(0.4349, 0.04, release_time=0.3, load=849.0,
                                      activation=ml.ramp_activation(0.0, 0.2, 1.0, 0.5)), p)
    q = ml.required_activation(res)
    assert np.all(np.abs(q.activation - res.activation) <= _rounding(p, q))


def _window_max(x, width):
    padded = np.pad(x, width, mode="edge")
    return np.max(np.lib.stride_tricks.sliding_window_view(padded, 2 * width + 1), axis=1)


@given(settings(names=("isometric", "generic")))
@example((FORCE_LIMIT_TOUCHED, ml.soleus(), 1.0, 401))  # found by Hypothesis
def test_round_trip_from_samples_recovers_the_activation_to_the_integrators_accuracy(setting):
    experiment, p, duration, _ = setting
    samples = int(1000 * duration) + 1  # 1 ms apart
    try:
        res = ml.simulate(experiment, p, duration=duration, samples=samples)
    except ValueError as err:  # refused in words: tests/test_properties.py checks them
        note(f"refused: {err}")
        return
    if res.t.size < 2 * STEP_SAMPLES:
        return
    # from the run itself: its own activation, to rounding, where the muscle has active force
    exact = ml.required_activation(res)
    none = ml.curves.curves_for(p).force_length(res.muscle_length) < 1e-6
    np.testing.assert_array_equal(np.isnan(exact.activation), none)
    assert np.all(np.abs(exact.activation - res.activation)[~none] <= _rounding(p, exact)[~none])
    # from its samples only: the lengths, as a user would have them
    q = ml.required_activation(p, res.t, muscle_length=res.muscle_length,
                               total_length=res.total_length)
    assert "cubic spline" in q.speed_from and q.tolerance == 1e-3
    np.testing.assert_allclose(q.tendon_force, res.tendon_force, rtol=1e-12, atol=1e-9)
    v = res.contraction_speed
    third = np.zeros(v.size)
    third[1:-2] = np.abs(np.diff(v, 3))
    third[0], third[-2:] = third[1], third[-3]
    speed_error = MARGIN * (INTEGRATOR_SPEED * p.max_contraction_speed
                            + _window_max(third, SPREAD))
    keep = ~none
    profile = experiment.activation_profile
    if getattr(profile, "start", None) is not None and profile.start == profile.end:
        keep &= np.abs(res.t - profile.start) > STEP_SAMPLES * (res.t[1] - res.t[0])
    error = np.abs(q.activation - res.activation)
    allowed = _sensitivity(p, q) * speed_error
    note(f"worst: {np.max((error / allowed)[keep]) if keep.any() else 0:.3g} of the allowed")
    assert np.all(error[keep] <= allowed[keep])


TIGHT = [
    ml.Isometric(0.423, 0.048, ml.ramp_activation(0.1, 0.3, 1.0, 0.1)),
    ml.Generic(ml.exponential_length(0.415, 0.405), 0.7),
    ml.Isometric(0.4349, 0.035, ml.sampled_activation([0, 0.2, 0.5, 1.0], [0.3, 0.9, 0.5, 0.6])),
    ml.Isotonic(1300.0, 0.035, ml.step_activation(0.3, 1.0, 0.6)),
]


@pytest.mark.parametrize("experiment", TIGHT, ids=lambda e: e.kind)
def test_the_activation_of_a_tight_solve_comes_back(experiment, p):
    """Independent of the package's integrator: LM(t) from tests/independent.py's DOP853 at
    rtol 1e-11, inverted from its samples, gives back the activation it was solved with."""
    t = np.linspace(0.0, 1.0, 2001)
    lm = ind.solve_experiment(experiment, p, 1.0, t.size)
    if experiment.kind == "isotonic":
        q = ml.required_activation(p, t, muscle_length=lm, tendon_force=experiment.load)
    else:
        q = ml.required_activation(p, t, muscle_length=lm, total_length=experiment.total_length)
    profile = experiment.activation_profile
    away = np.ones(t.size, bool)
    for corner in (*profile.breakpoints, *profile.corners):
        away &= np.abs(t - corner) > CORNER_GAP
    phi = profile(t)
    assert np.max(np.abs(q.activation - phi)[away]) <= TIGHT_PHI
    assert q.ok or experiment.kind == "isotonic"  # the step's jump: phi > 1 beside it
    if experiment.kind == "isotonic":
        assert all(abs(start - 0.3) < 0.01 for start, _ in q.above_one + q.below_zero)


def test_an_exponential_muscle_length_uses_its_exact_derivative(p):
    """A prescribed LM(t) profile: v is its own derivative; phi checked against the formula."""
    t = np.linspace(0.0, 0.5, 51)
    LM = ml.exponential_length(0.045, 0.035, rate=5.0)
    q = ml.required_activation(p, t, muscle_length=LM, total_length=0.42)
    assert q.speed_from == "the derivative of the muscle_length profile" and q.tolerance == 1e-6
    np.testing.assert_allclose(q.contraction_speed, -5.0 * 0.01 * np.exp(-5.0 * t), rtol=1e-12)
    expected = ind.required_activation(ind.ft(0.42 - LM(t)), LM(t), q.contraction_speed)
    np.testing.assert_allclose(q.activation, expected, rtol=1e-9)


def test_a_tendon_force_history_gives_the_muscle_length_through_the_tendons_inverse(p):
    res = ml.simulate(ml.Generic(ml.exponential_length(0.425, 0.415), 0.8), p, samples=2001)
    q = ml.required_activation(p, res.t, tendon_force=res.tendon_force,
                               total_length=res.experiment.total_length)
    taut = res.tendon_force > 1.0
    np.testing.assert_allclose(q.muscle_length[taut], res.muscle_length[taut], rtol=1e-9)
    assert "minus the derivative of the cubic spline through LT(FT)" in q.speed_from
    away = res.t > 0.02  # the start's fast transient: a spline's derivative needs samples
    assert np.max(np.abs(q.activation - 0.8)[away & taut]) < 1e-3


def test_a_held_load_needs_no_derivative_of_the_force(p):
    t = np.linspace(0.0, 0.2, 21)
    L = ml.exponential_length(0.43, 0.42, rate=10.0)
    q = ml.required_activation(p, t, tendon_force=1000.0, total_length=L)
    np.testing.assert_allclose(q.contraction_speed, L.derivative(t), rtol=1e-12)


def test_a_rigid_tendon_run_is_inverted_from_its_muscle_length_samples(p):
    # its contraction_speed is dL/dt; the muscle's own rate differs where the tendon stretches
    res = ml.simulate(ml.Generic(ml.exponential_length(0.425, 0.415), 1.0), p,
                      model="rigid_hill")
    q = ml.required_activation(res)
    assert "cubic spline" in q.speed_from and "rigid_hill" in q.speed_from
    rate = np.gradient(res.muscle_length, res.t)
    inner = slice(5, -5)
    np.testing.assert_allclose(q.contraction_speed[inner], rate[inner], atol=1e-4)
    assert np.max(np.abs(res.contraction_speed - rate)[inner]) > 1e-3


# --- spans and words ------------------------------------------------------------------------


def test_shortening_faster_than_the_muscle_can_needs_more_than_full_activation(p):
    # LM falls at 0.5 m/s (> vmax = 0.4 m/s) with the tendon slack (L - LM < LsT) and the
    # parallel element slack (LM < L0M): tau = 0, so phi = -v a / (b F0M fL) = |v| / (vmax fL)
    t = np.linspace(0.0, 0.02, 201)
    LM = 0.045 - 0.5 * t
    q = ml.required_activation(p, t, muscle_length=LM, total_length=0.41)
    np.testing.assert_allclose(q.activation, 0.5 / (p.max_contraction_speed * ind.fl(LM)),
                               rtol=1e-6)
    assert q.above_one == ((0.0, 0.02),) and q.beyond_vmax == ((0.0, 0.02),)
    assert q.below_zero == q.undefined == () and not q.ok
    assert "from 0.000 to 0.020 s it needs more than full activation" in q.message
    assert "faster than vmax = 400 mm/s" in q.message and "Nothing is clipped" in q.message
    with pytest.raises(ValueError, match=r"leaves \[0, 1\] from 0.000 to 0.020 s.*clip=True"):
        q.as_profile()
    clipped = q.as_profile(clip=True)
    assert clipped.clipped_samples == t.size and clipped.scalar(0.01) == 1.0


def test_a_partial_span_is_where_the_closed_form_exceeds_one(p):
    # the same slack muscle, shortening at 0.3 m/s from its optimal length: phi = 0.75 / fL(LM)
    # > 1 once fL < 0.75, below 35 mm
    t = np.linspace(0.0, 0.04, 401)
    LM = 0.04 - 0.3 * t
    q = ml.required_activation(p, t, muscle_length=LM, total_length=0.40)
    above = 0.3 / (p.max_contraction_speed * ind.fl(LM)) > 1.0 + 1e-6
    first = t[np.argmax(above)]
    assert 0.0 < first < 0.04 and q.above_one == ((float(first), 0.04),)
    assert q.beyond_vmax == () and f"from {first:.3f} to 0.040 s" in q.message


def test_the_message_lists_the_first_spans_and_counts_the_rest(p):
    # the slack muscle oscillating at 50 Hz, 2 mm: |v| up to 0.63 m/s, both ways
    t = np.linspace(0.0, 0.1, 2001)
    q = ml.required_activation(p, t, muscle_length=0.04 + 0.002 * np.sin(100 * np.pi * t),
                               total_length=0.40)
    found = len(q.above_one) + len(q.below_zero)
    assert len(q.above_one) >= 5 and len(q.below_zero) >= 5
    assert q.message.count(" it needs ") == 4 and f"and {found - 4} more spans" in q.message
    first_above = q.above_one[0][0]
    assert t[np.argmax(q.activation > 1.0 + q.tolerance)] == first_above


def test_a_stretch_faster_than_b_needs_a_muscle_that_pushes(p):
    # lengthening at 0.2 m/s > b = 0.1 m/s: tau - v (tau + a) / b = (tau + a)(1 - v/b) - a < 0
    t = np.linspace(0.0, 0.04, 41)
    q = ml.required_activation(p, t, muscle_length=0.04 + 0.2 * t, total_length=0.43)
    assert q.below_zero == ((0.0, 0.04),) and q.above_one == () and not q.ok
    assert np.all(q.activation < 0.0)
    assert "negative activation" in q.message and "would have to push" in q.message


def test_phi_is_undefined_where_the_muscle_has_no_active_force(p):
    t = np.linspace(0.0, 0.1, 11)
    # 4 mm: fL = 3e-7, the tendon taut (tau = FT > 0)
    q = ml.required_activation(p, t, muscle_length=0.004, total_length=0.394)
    assert np.all(np.isnan(q.activation)) and q.undefined == ((0.0, 0.1),) and not q.ok
    assert "no force at that muscle length" in q.message
    with pytest.raises(ValueError, match="undefined .NaN. from 0.000 to 0.100 s"):
        q.as_profile(clip=True)


def test_phi_is_undefined_in_the_singular_region(p):
    t = np.linspace(0.0, 0.1, 11)
    q = ml.required_activation(p, t, muscle_length=0.09, total_length=0.423)  # tau + a < 0
    assert np.all(np.isnan(q.activation)) and q.undefined == ((0.0, 0.1),)
    assert "tau + a <= 0" in q.message and "model.md §5" in q.message


def test_a_slack_tendon_force_history_says_the_muscle_length_is_not_determined(p):
    t = np.linspace(0.0, 0.1, 11)
    q = ml.required_activation(p, t, tendon_force=0.0, total_length=0.41)
    np.testing.assert_allclose(q.muscle_length, 0.41 - p.tendon_slack_length)
    assert "taken just taut" in q.message and "not determined" in q.message


def test_as_profile_runs_the_law_again_to_the_same_lengths(p):
    experiment = ml.Isometric(0.423, 0.048, ml.ramp_activation(0.1, 0.3, 1.0, 0.1))
    res = ml.simulate(experiment, p)
    again = ml.simulate(dataclasses.replace(
        experiment, activation=ml.required_activation(res).as_profile()), p)
    assert np.max(np.abs(again.muscle_length - res.muscle_length)) < 1e-6


# --- refusals -------------------------------------------------------------------------------

T3 = [0.0, 0.1, 0.2]
REFUSALS = [
    (dict(t=[0.0, 0.1, 0.1], muscle_length=[0.04] * 3, total_length=0.42),
     r"t must be strictly increasing.*sample 2 is 0.1 s after 0.1 s"),
    (dict(t=0.1, muscle_length=0.04, total_length=0.42), r"t must be an array"),
    (dict(t=T3, muscle_length=[0.04, 0.04], total_length=0.42),
     r"muscle_length has 2 samples .* t has 3; they must match"),
    (dict(t=T3, muscle_length=[0.04, np.nan, 0.04], total_length=0.42),
     r"muscle_length must be finite; sample 1 \(t = 0.1 s\) is nan"),
    (dict(t=T3, muscle_length=[0.04, 0.43, 0.04], total_length=0.42),
     r"muscle_length = 0.43 m at t = 0.1 s \(sample 1\) is out of range: allowed 0 < value < "
     r"total_length = 0.42 m"),
    (dict(t=T3, muscle_length=[0.04, -0.01, 0.04], total_length=0.42),
     r"muscle_length = -0.01 m at t = 0.1 s \(sample 1\) is out of range: allowed value > 0"),
    (dict(t=T3, tendon_force=[0.0, -5.0, 0.0], total_length=0.42),
     r"tendon_force = -5 N at t = 0.1 s \(sample 1\) is out of range: allowed 0 <= value <= "
     r"28300 N"),
    (dict(t=T3, tendon_force=30000.0, total_length=0.5),
     r"tendon_force = 30000 N at t = 0 s .* allowed 0 <= value <= 28300 N"),
    (dict(t=T3, muscle_length=0.04, total_length=0.6),
     r"total_length - muscle_length = 0.56 m .* out of range: allowed value <= 0.4\d+ m"),
    (dict(t=T3, tendon_force=1000.0, total_length=0.3),
     r"total_length = 0.3 m .* out of range: allowed value > 0.38\d+ m, the tendon's length"),
    (dict(t=T3, muscle_length=0.04),
     r"exactly two of muscle_length, tendon_force, total_length.*got 1: muscle_length"),
    (dict(t=T3, muscle_length=0.04, tendon_force=10.0, total_length=0.42),
     r"exactly two .*got 3"),
    (dict(muscle_length=0.04, total_length=0.42), r"needs the sample times t"),
    (dict(t=[0.0, 0.1], muscle_length=[0.04, 0.041], total_length=0.42),
     r"t needs at least 3 samples where v = dLM/dt comes from the samples"),
    (dict(t=T3, muscle_length=[True, False, True], total_length=0.42),
     r"muscle_length must be numbers, got booleans"),
    (dict(t=T3, muscle_length=0.04, tendon_force=np.array([True, False, True])),
     r"tendon_force must be numbers, got booleans"),
    (dict(t=T3, muscle_length=ml.constant_activation(0.5), total_length=0.42),
     r"muscle_length must be a length .* got an activation profile"),
    (dict(t=T3, muscle_length=0.04, total_length=0.42, tolerance=0.5),
     r"tolerance = 0.5 is out of range: allowed 0 <= value <= 0.1"),
    (dict(t=T3, tendon_force="much", total_length=0.42),
     r"tendon_force must be a number or an array of numbers \[N\], got 'much'"),
]


@pytest.mark.parametrize("kwargs,words", REFUSALS, ids=[w[:30] for _, w in REFUSALS])
def test_bad_input_is_refused_in_words(p, kwargs, words):
    with pytest.raises(ValueError, match=words):
        ml.required_activation(p, **kwargs)


def test_a_run_is_inverted_alone_and_only_a_run_or_a_parameter_set(p):
    res = ml.simulate(ml.Isometric(0.423, 0.048, 1.0), p, duration=0.1, samples=11)
    with pytest.raises(ValueError, match="takes the run's own .* got t, muscle_length as well"):
        ml.required_activation(res, res.t, muscle_length=res.muscle_length)
    with pytest.raises(ValueError, match="needs a run .* or a parameter set .* got str"):
        ml.required_activation("soleus", T3, muscle_length=0.04, total_length=0.42)
