"""Every reference result of model.md §8, to the digits shown there."""

import numpy as np
import pytest

import musclelab as ml

# model.md §8 quotes forces to the newton and lengths to 0.1 mm (0.0001 m): a result "to the
# digits shown" rounds to the quoted value.
FORCE_DIGITS, LENGTH_DIGITS = 0, 4
# "Settled": the speed at the end of a run is below this (m/s), i.e. under 0.1 mm/s.
SETTLED_SPEED = 1e-4


def final(res):
    return res.muscle_length[-1], res.tendon_force[-1], res.contraction_speed[-1]


def test_isometric_0423_active(p):
    lm, f, v = final(ml.simulate(ml.Isometric(0.423, 0.048, 1.0), p, duration=1.0))
    assert round(f, FORCE_DIGITS) == 1434
    assert round(lm, LENGTH_DIGITS) == 0.0323
    assert abs(v) < SETTLED_SPEED


@pytest.mark.parametrize("lm0", [0.048, 0.035, 0.054])
def test_isometric_0423_passive_goes_to_rest_length_slowly(p, lm0):
    res = ml.simulate(ml.Isometric(0.423, lm0, 0.0), p, duration=1.0)
    eq = ml.equilibria(ml.Isometric(0.423, lm0, 0.0), p)
    assert [(round(e.muscle_length, LENGTH_DIGITS), round(e.force, FORCE_DIGITS)) for e in eq] \
        == [(0.048, 0)]
    lm, f, v = final(res)
    if lm0 == 0.048:  # already at rest: stays there
        assert lm == pytest.approx(0.048, abs=1e-12) and f == 0.0
    else:  # moving towards 0.048 from its side, and not settled at t = 1 s
        assert (lm - lm0) * (0.048 - lm0) > 0 and abs(lm - 0.048) < abs(lm0 - 0.048)
        assert abs(v) > SETTLED_SPEED / 10
        long = ml.simulate(ml.Isometric(0.423, lm0, 0.0), p, duration=60.0)
        assert long.muscle_length[-1] == pytest.approx(0.048, abs=2e-4)
        assert long.tendon_force[-1] < 5.0


@pytest.mark.parametrize("L", [0.4349, 0.434875])
def test_isometric_4349_active(p, L):
    lm, f, v = final(ml.simulate(ml.Isometric(L, 0.03, 1.0), p, duration=1.0))
    assert round(f, FORCE_DIGITS) == 2830 if L == 0.434875 else abs(f - 2830) < 2.0
    assert round(lm, LENGTH_DIGITS) == 0.0400


def test_isometric_0407_passive_interval(p):
    eq = ml.equilibria(ml.Isometric(0.407, 0.040, 0.0), p)
    assert len(eq) == 1 and eq[0].force == 0.0 and eq[0].stable
    low, high = eq[0].interval
    assert round(low, LENGTH_DIGITS) == 0.032 and round(high, LENGTH_DIGITS) == 0.048
    for lm0 in (0.033, 0.040, 0.047):  # anywhere inside: nothing moves
        res = ml.simulate(ml.Isometric(0.407, lm0, 0.0), p, duration=1.0)
        assert np.all(res.tendon_force == 0.0)
        assert np.ptp(res.muscle_length) < 1e-12


def test_isotonic_1300_points(p):
    eq = ml.equilibria(ml.Isotonic(1300.0, 0.025, 1.0), p)
    assert [(e.label, round(e.muscle_length, LENGTH_DIGITS), e.stable, e.physical) for e in eq] \
        == [("A", 0.0318, True, True), ("B", 0.0482, False, True), ("C", 0.0630, True, False)]
    assert all(e.force == 1300.0 for e in eq)


@pytest.mark.parametrize("lm0", [0.025, 0.035, 0.046])
def test_isotonic_1300_ends_at_A(p, lm0):
    a = ml.equilibria(ml.Isotonic(1300.0, lm0, 1.0), p)[0]
    lm, f, v = final(ml.simulate(ml.Isotonic(1300.0, lm0, 1.0), p, duration=1.0))
    assert lm == pytest.approx(a.muscle_length, abs=1e-5)
    assert round(lm, LENGTH_DIGITS) == 0.0318


def test_isotonic_1300_from_005_ends_near_C_on_the_parallel_element(p):
    res = ml.simulate(ml.Isotonic(1300.0, 0.05, 1.0), p, duration=1.0)
    c = ml.equilibria(ml.Isotonic(1300.0, 0.05, 1.0), p)[2]
    assert res.muscle_length[-1] == pytest.approx(c.muscle_length, abs=1e-4)
    # held by the parallel element alone: the contractile element's share is negligible
    assert res.parallel_force[-1] / 1300.0 > 0.99
