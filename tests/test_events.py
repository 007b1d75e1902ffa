"""Events a student cares about, with their times."""

import pytest

import musclelab as ml


def test_thesis_isometric_0407_events(p):
    """L = 407 mm, LM0 = 52 mm (what-the-labs-show.png): PE slack, -vmax touched, tendon taut."""
    res = ml.simulate(ml.Isometric(0.407, 0.052, 1.0), p)
    names = [e.name for e in res.events]
    assert names == ["parallel_slack", "speed_limit_reached", "tendon_taut", "steady_state"]
    t_taut = res.event_times("tendon_taut")[0]
    assert t_taut == pytest.approx(0.080, abs=1e-3)
    # at the taut event the tendon length equals its slack length (kink located exactly)
    i = res.t.searchsorted(t_taut)
    assert res.tendon_length[i - 1] <= p.tendon_slack_length <= res.tendon_length[i + 1]
    t_limit = res.event_times("speed_limit_reached")[0]
    assert t_limit == pytest.approx(0.054, abs=1e-3)
    # touched when the muscle passes its optimal length with tendon and PE slack
    j = res.t.searchsorted(t_limit)
    assert res.muscle_length[j] == pytest.approx(p.optimal_muscle_length, abs=5e-4)
    assert res.contraction_speed.min() == pytest.approx(-p.max_contraction_speed, abs=2e-5)


def test_unloaded_muscle_saturates_at_vmax(p):
    res = ml.simulate(ml.Isotonic(0.0, 0.05, 1.0), p)
    assert "speed_limit_reached" in [e.name for e in res.events]
    i = abs(res.muscle_length - p.optimal_muscle_length).argmin()
    assert res.contraction_speed[i] == pytest.approx(-p.max_contraction_speed, rel=1e-3)
    assert res.contractile_force[i] == pytest.approx(0.0, abs=2.0)  # "cannot provide any force"


def test_passive_recoil_below_vmax_crosses_the_limit(p):
    """tau < 0 (PE pulling a slack tendon) is legitimate and can exceed vmax."""
    res = ml.simulate(ml.Isometric(0.4349, 0.06, 1.0), p)
    names = [e.name for e in res.events]
    assert "speed_limit_left" in names
    assert res.contraction_speed[0] < -p.max_contraction_speed


def test_steady_state_time_and_message(p):
    res = ml.simulate(ml.Isometric(0.423, 0.048, 1.0), p)
    (ts,) = res.event_times("steady_state")
    assert 0.1 < ts < 0.6
    after = res.t >= ts + 1e-3
    assert abs(res.contraction_speed[after]).max() < 1e-3 * p.max_contraction_speed
    assert res.message == "Steady state: muscle length 32.3 mm, tendon force 1434 N."


def test_tendon_slack_event(p):
    # stretched muscle, tendon just taut: the muscle recoils passively and the tendon slackens
    res = ml.simulate(ml.Generic(ml.exponential_length(0.44, 0.41, 20.0), 0.0,
                                 initial_muscle_length=0.058), p)
    assert "tendon_slack" in [e.name for e in res.events]
