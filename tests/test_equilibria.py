"""Equilibria A, B, C (model.md §7) and the passive equilibrium (§6)."""

import independent as ind
import numpy as np
import pytest

import musclelab as ml


def g_isometric(L, lm, phi):
    return ind.ft(L - lm) - ind.fpe(lm) - phi * ind.F0M * ind.fl(lm)


@pytest.mark.parametrize("L", [0.407, 0.415, 0.423, 0.4349, 0.45])
@pytest.mark.parametrize("phi", [0.0, 0.3, 1.0])
def test_isometric_roots_are_zeros_of_g_with_the_right_stability(p, L, phi):
    eqs = ml.equilibria(ml.Isometric(L, 0.03, phi), p)
    assert eqs, "there is always at least one equilibrium"
    assert [e.label for e in eqs] == list("ABCDEFGHIJ"[: len(eqs)])
    assert [e.muscle_length for e in eqs] == sorted(e.muscle_length for e in eqs)
    for e in eqs:
        if e.interval:
            continue
        assert abs(g_isometric(L, e.muscle_length, phi)) < 1e-6 * ind.F0M
        slope = (g_isometric(L, e.muscle_length + 1e-7, phi)
                 - g_isometric(L, e.muscle_length - 1e-7, phi))
        assert e.stable == (slope < 0)
        assert e.physical == (0.02 <= e.muscle_length <= 0.06)
        assert e.force == pytest.approx(float(ind.ft(L - e.muscle_length)), abs=1e-6)
    # stable and unstable alternate along a curve crossing
    kinds = [e.stable for e in eqs if not e.interval]
    assert all(a != b for a, b in zip(kinds, kinds[1:]))


def test_three_points_on_a_moderate_load(p):
    for F in (500.0, 1300.0, 2500.0):
        eqs = ml.equilibria(ml.Isotonic(F, 0.03, 1.0), p)
        assert [e.stable for e in eqs] == [True, False, True]


def test_load_above_the_peak_leaves_only_the_passive_branch(p):
    eqs = ml.equilibria(ml.Isotonic(3000.0, 0.03, 1.0), p)
    assert len(eqs) == 1 and eqs[0].stable and not eqs[0].physical
    assert float(ind.fpe(eqs[0].muscle_length)) + 2830 * float(ind.fl(eqs[0].muscle_length)) \
        == pytest.approx(3000.0, rel=1e-6)


def test_simulation_ends_at_the_stable_equilibrium_it_started_near(p):
    exp = ml.Isometric(0.415, 0.05, 0.6)
    eqs = ml.equilibria(exp, p)
    res = ml.simulate(exp, p, duration=3.0)
    stable = [e.muscle_length for e in eqs if e.stable]
    assert min(abs(res.muscle_length[-1] - s) for s in stable) < 1e-5


def test_profiles_use_their_long_run_value(p):
    step = ml.step_activation(0.2, level=1.0, initial=0.0)
    late = ml.equilibria(ml.Isometric(0.423, 0.048, step), p)
    assert [round(e.force) for e in late] == [1434]
    early = ml.equilibria(ml.Isometric(0.423, 0.048, step), p, time=0.0)
    assert early[0].force == 0.0
    gen = ml.equilibria(ml.Generic(ml.exponential_length(0.44, 0.423), 1.0), p)
    assert [round(e.force) for e in gen] == [1434]
    with pytest.raises(ValueError, match="pass time="):
        ml.equilibria(ml.Isometric(0.423, 0.048, lambda t: 1.0), p)


def test_passive_equilibrium_interval_rule(p):
    assert ml.passive_equilibrium(0.407, p) == pytest.approx(0.032)  # lower end: tendon taut
    assert ml.passive_equilibrium(0.423, p) == pytest.approx(0.048)  # both exactly at the kink
    lm = ml.passive_equilibrium(0.44, p)  # both forces positive and equal
    assert lm > 0.048 and float(ind.ft(0.44 - lm)) == pytest.approx(float(ind.fpe(lm)),
                                                                   rel=1e-9)
    assert float(ind.ft(0.44 - lm)) > 0


def test_equilibrium_kind(p):
    eqs = ml.equilibria(ml.Isotonic(1300.0, 0.03, 1.0), p)
    assert [e.kind for e in eqs] == ["stable", "unstable", "stable"]
    (interval,) = ml.equilibria(ml.Isometric(0.407, 0.04, 0.0), p)
    assert interval.kind == "neutral"
    assert np.isclose(interval.interval[1], 0.048)
