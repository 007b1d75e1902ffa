"""Activation and total-length profiles (model.md §6)."""

import math

import numpy as np
import pytest

import musclelab as ml


def test_step_and_ramp():
    step = ml.step_activation(0.2, level=0.8, initial=0.1)
    np.testing.assert_array_equal(step(np.array([0.0, 0.199, 0.2, 0.5])), [0.1, 0.1, 0.8, 0.8])
    ramp = ml.ramp_activation(0.1, 0.3, level=1.0)
    np.testing.assert_allclose(ramp(np.array([0.0, 0.1, 0.2, 0.3, 1.0])), [0, 0, 0.5, 1, 1])
    assert ramp.scalar(0.2) == pytest.approx(0.5)
    assert ramp.breakpoints == (0.1, 0.3) and step.breakpoints == (0.2,)
    assert ramp.final == 1.0


def test_sampled_activation_pchip_no_overshoot_and_clipped():
    t = [0.0, 0.1, 0.2, 0.3, 0.4]
    phi = [0.0, 1.0, 1.0, 0.2, 0.2]
    prof = ml.sampled_activation(t, phi)
    tt = np.linspace(0, 0.4, 401)
    y = prof(tt)
    assert y.min() >= 0.0 and y.max() <= 1.0  # PCHIP: no overshoot past the data
    assert np.all(y[(tt >= 0.1) & (tt <= 0.2)] == pytest.approx(1.0))
    over = ml.sampled_activation([0, 1, 2], [-0.5, 0.5, 1.5], clip=True)  # clipped
    np.testing.assert_allclose(over(np.array([0.0, 2.0])), [0.0, 1.0])
    assert over.scalar(2.0) == 1.0 and over.final == 1.0
    assert prof.scalar(10.0) == pytest.approx(0.2)  # held after the last sample


def test_sampled_scalar_equals_the_interpolant_in_any_order():
    """scalar (pure Python, starting from the interval of its last call) gives the PCHIP of
    __call__ at times asked in any order, before, between, on and after the samples."""
    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.01, 0.1, 40))
    prof = ml.sampled_activation(t, rng.uniform(0.0, 1.0, 40))
    times = np.concatenate([rng.uniform(t[0] - 0.2, t[-1] + 0.2, 300), t, np.sort(
        rng.uniform(t[0], t[-1], 300)), t[::-1]])
    np.testing.assert_allclose([prof.scalar(float(s)) for s in times], prof(times),
                               rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("t,phi,match", [
    ([0.0], [1.0], "at least 2 samples"),
    ([0.0, 0.2, 0.1], [0, 1, 1], "strictly increasing"),
    ([0.0, 0.1, 0.1], [0, 1, 1], "strictly increasing"),
    ([0.0, 0.1], [0, 1, 1], "must match"),
    ([0.0, math.nan], [0, 1], "finite"),
    ([0.0, 0.1], [0, math.inf], "finite"),
    ("abc", [0, 1], "sequence of numbers"),
])
def test_sampled_activation_rejects_bad_samples(t, phi, match):
    with pytest.raises(ValueError, match=match):
        ml.sampled_activation(t, phi)


def test_exponential_length_and_derivative():
    L = ml.exponential_length(0.415, 0.405, rate=8.0)
    t = np.linspace(0, 1, 11)
    np.testing.assert_allclose(L(t), 0.01 * np.exp(-8 * t) + 0.405)
    np.testing.assert_allclose(L.derivative(t), -0.08 * np.exp(-8 * t))
    assert L.scalar(0.0) == 0.415 and L.final == 0.405


def test_sampled_length_and_callable_length():
    L = ml.sampled_length([0, 0.5, 1.0], [0.41, 0.42, 0.41])
    assert L.scalar(0.5) == pytest.approx(0.42)
    assert L(np.array([0.25]))[0] <= 0.42  # PCHIP: no overshoot
    with pytest.raises(ValueError, match="must be > 0"):
        ml.sampled_length([0, 1], [0.4, -0.1])
    with pytest.raises(ValueError, match="callable"):
        ml.Generic(total_length=0.42)  # a number is not a length profile
    with pytest.raises(ValueError, match="total length function <lambda> returned nan"):
        ml.simulate(ml.Generic(lambda t: math.nan, 1.0, initial_muscle_length=0.04), ml.soleus())


@pytest.mark.parametrize("bad", [1.5, -0.1, math.nan, "1", None])
def test_activation_level_validated(bad):
    with pytest.raises(ValueError, match="activation"):
        ml.Isometric(0.423, 0.048, activation=bad)


@pytest.mark.parametrize("maker,args,match", [
    (ml.step_activation, (-1.0,), "start time"),
    (ml.ramp_activation, (0.3, 0.1), "end time"),
    (ml.ramp_activation, (0.1, 0.3, 2.0), "level"),
    (ml.exponential_length, (0.415, 0.405, 0.0), "rate"),
    (ml.exponential_length, (-0.4, 0.405), "initial total length"),
])
def test_profile_constructors_validate(maker, args, match):
    with pytest.raises(ValueError, match=match):
        maker(*args)


def test_profiles_of_a_few_numbers_are_values():
    import musclelab as ml

    pairs = [(ml.constant_activation(0.5), ml.constant_activation(0.5)),
             (ml.step_activation(0.1), ml.step_activation(0.1)),
             (ml.ramp_activation(0.1, 0.3, 0.8), ml.ramp_activation(0.1, 0.3, 0.8)),
             (ml.exponential_length(0.415, 0.405, rate=8.0),
              ml.exponential_length(0.415, 0.405, rate=8.0))]
    for a, b in pairs:
        assert a == b and hash(a) == hash(b) and a is not b
    assert ml.exponential_length(0.415, 0.405) != ml.exponential_length(0.415, 0.406)
    assert ml.ramp_activation(0.1, 0.3, 0.8) != ml.ramp_activation(0.1, 0.3, 0.7)
    assert ml.constant_activation(0.5) != ml.ramp_activation(0.0, 0.0, 0.5)  # other kind
    # experiments built from equal profiles are equal: a run can be found by its inputs
    assert ml.Generic(total_length=pairs[3][0], activation=pairs[2][0]) == \
        ml.Generic(total_length=pairs[3][1], activation=pairs[2][1])
    # sampled profiles hold arrays: compared by identity
    s1 = ml.sampled_activation([0.0, 1.0], [0.0, 1.0])
    s2 = ml.sampled_activation([0.0, 1.0], [0.0, 1.0])
    assert s1 == s1 and s1 != s2 and len({s1, s2}) == 2


from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402


@settings(max_examples=200, deadline=None)
@given(st.lists(st.floats(0.0, 1.0), min_size=2, max_size=12),
       st.lists(st.floats(0.01, 1.0), min_size=11, max_size=11))
def test_sampled_interpolant_stays_between_each_intervals_samples(values, gaps):
    # PCHIP's cubic on an interval lies between its two samples; evaluated in floating point
    # at the interval's far end it came out a few ulps outside (-3e-14 after a last sample of 0:
    # a negative activation, and a negative contractile force, in an ok run)
    t = np.concatenate([[0.0], np.cumsum(gaps[:len(values) - 1])])
    y = np.asarray(values)
    profile = ml.sampled_activation(t, y)
    times = np.concatenate([t, np.linspace(t[0], t[-1], 97)])
    i = np.clip(np.searchsorted(t, times, side="right") - 1, 0, t.size - 2)
    low, high = np.minimum(y[i], y[i + 1]), np.maximum(y[i], y[i + 1])
    for values_at in (profile(times), np.array([profile.scalar(float(x)) for x in times])):
        assert np.all(values_at >= low) and np.all(values_at <= high)


def test_a_sampled_profile_says_its_samples():
    """Its repr (in a failing test's example, a Result's experiment) gives the samples in full,
    so that the profile can be built again from it; a long one is summarised."""
    profile = ml.sampled_activation([0.0, 0.5, 1.0], [0.2, 1.1, 0.3], clip=True)
    assert repr(profile) == "SampledProfile([0.0, 0.5, 1.0], [0.2, 1.1, 0.3], clip=(0.0, 1.0))"
    assert repr(ml.sampled_length([0.0, 1.0], [0.42, 0.1 + 0.2])) == (
        "SampledProfile([0.0, 1.0], [0.42, 0.30000000000000004])")
    long = repr(ml.sampled_activation(np.linspace(0.0, 1.0, 41), np.full(41, 0.5)))
    assert "(41 samples)" in long and len(long) < 200
