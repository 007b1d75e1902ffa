"""ml.compare and the thesis's rigid-tendon comparison recreated (model.md §9)."""

import independent as ind
import numpy as np
import pytest

import musclelab as ml
from musclelab.response import crossing_time, lag, rise_time

#: The thesis reports lags of 11 to 233 ms between the evolution law and its re-run with the
#: rigid-tendon model's activation, made with AnyBody's own curves (model.md §8 note): here the
#: sign and the order of magnitude are what must agree.
THESIS_LAG_RANGE = (0.011, 0.233)
THESIS_CASES = {
    "isometric L = 0.423 m": ml.Isometric(0.423, 0.048, 1.0),
    "isometric L = 0.407 m": ml.Isometric(0.407, 0.052, 1.0),
    "isometric, activation step": ml.Isometric(0.423, 0.048, ml.step_activation(0.1, 1.0)),
    "generic 0.415 -> 0.405 m": ml.Generic(ml.exponential_length(0.415, 0.405, 8.0), 1.0),
    "generic, activation step": ml.Generic(ml.exponential_length(0.415, 0.405, 8.0),
                                           ml.step_activation(0.1, 1.0)),
}


def test_response_measures_on_a_known_curve():
    t = np.linspace(0.0, 3.0, 300001)
    y = 5.0 * (1.0 - np.exp(-t / 0.1))  # y(t) = 5 (1 - exp(-t/tau)), tau = 0.1 s
    # 10 % to 90 %: tau ln 9; half response at tau ln 2 (y(3) = 5 (1 - e^-30) = 5)
    assert rise_time(t, y) == pytest.approx(0.1 * np.log(9.0), rel=1e-4)
    assert crossing_time(t, y, 0.5) == pytest.approx(0.1 * np.log(2.0), rel=1e-4)
    later = 5.0 * (1.0 - np.exp(-np.maximum(t - 0.03, 0.0) / 0.1))
    assert lag(t, later, y) == pytest.approx(0.03, abs=1e-4)
    assert rise_time(t, np.ones_like(t)) is None  # nothing to measure
    # measured from a common start: a response already at its end has reached every level
    assert crossing_time(t, np.full_like(t, 5.0), 0.5, start=0.0) == 0.0


def test_compare_runs_the_three_formulations_on_one_grid(p):
    c = ml.compare(ml.Isometric(0.423, 0.048, 1.0), p, duration=1.0, samples=501)
    assert set(c.results) == {"evolution", "elastic_hill", "rigid_hill"}
    for name, res in c.results.items():
        assert res.model == name and res.ok
        np.testing.assert_array_equal(res.t, np.linspace(0.0, 1.0, 501))
    s = c.summary
    assert s.response == "tendon_force"
    # the three end at the same equilibrium A (1434 N at 32.3 mm)
    for name in c.results:
        assert round(s.final_tendon_force[name]) == 1434
        assert s.final_muscle_length[name] == pytest.approx(0.0323, abs=5e-5)
    # the rigid tendon takes the force at once; the evolution law comes later
    assert s.rise_time["rigid_hill"] == 0.0 and s.lag["evolution"] == 0.0
    assert s.lag["rigid_hill"] == pytest.approx(crossing_time(
        c.results["evolution"].t, c.results["evolution"].tendon_force, 0.5), abs=1e-12)
    assert s.peak_shortening_speed["evolution"] < 0.0 == s.peak_shortening_speed["rigid_hill"]
    assert s.external_work["evolution"] == 0.0  # the total length is held


def test_a_formulation_that_cannot_start_is_reported_not_raised(p):
    c = ml.compare(ml.Isometric(0.43, 0.045, activation=0.0), p)
    assert set(c.refused) == {"elastic_hill"}
    assert "has no muscle speed" in c.refused["elastic_hill"]
    refused = c.results["elastic_hill"]
    assert not refused.ok and refused.t.size == 0
    assert c.summary.rise_time["elastic_hill"] is None
    assert c.results["evolution"].ok and c.results["rigid_hill"].ok


def test_under_a_constant_load_the_response_is_the_muscle_length(p):
    c = ml.compare(ml.Isotonic(1300.0, 0.025, 1.0), p)
    s = c.summary
    assert s.response == "muscle_length"
    assert s.rise_time["evolution"] > 0.0 and s.lag["elastic_hill"] is not None
    assert s.final_muscle_length["rigid_hill"] == s.final_muscle_length["elastic_hill"]


@pytest.mark.parametrize("name", list(THESIS_CASES))
def test_the_recreated_comparison_lags_as_the_thesis_reports(p, name):
    res = ml.simulate(THESIS_CASES[name], p)
    a = ml.rigid_tendon_analysis(res)
    assert a.outside == () and "follows the whole run" in a.message
    assert THESIS_LAG_RANGE[0] <= a.lag <= THESIS_LAG_RANGE[1], a.lag
    # the re-run reaches the same end (within what its lag leaves of L(t)'s last change at
    # t = 1 s): only the timing differs
    assert a.rerun.tendon_force[-1] == pytest.approx(res.tendon_force[-1], rel=2e-3)
    np.testing.assert_allclose(a.virtual_activation, res.virtual_activation)


def test_where_the_rigid_model_cannot_follow_it_says_so(p):
    """From LM0 = 30 mm the tendon is slack: the rigid model puts the muscle at L - LT(FT),
    near 60 mm where it is weak, and needs more than full activation while the force rises."""
    res = ml.simulate(ml.Isometric(0.4349, 0.03, 1.0), p)
    a = ml.rigid_tendon_analysis(res)
    assert a.outside and a.outside[0][0] == 0.0
    assert "cannot follow this run" in a.message and "more than full activation" in a.message
    start, end = a.outside[0]
    inside = (a.t >= start) & (a.t <= end)
    assert np.all(~((a.required_activation[inside] >= 0) & (a.required_activation[inside] <= 1)))
    assert a.rerun.activation.max() <= 1.0  # clipped for the re-run, and said so
    assert "clipped to [0, 1]" in a.message


def test_the_work_figures_have_units_and_meaning(p):
    res = ml.simulate(ml.Isometric(0.423, 0.048, 1.0), p)
    figures = ml.rigid_tendon_analysis(res).figures
    assert {f.unit for f in figures.values()} <= {"J", "N·s", "s"}
    assert all(f.meaning for f in figures.values())
    assert figures["work_on_unit"].value == 0.0 and figures["impulse"].unit == "N·s"
    # held at a fixed total length, what the muscle does on the tendon is stored in it:
    # -∫ FT v dt = ∫ FT vT dt = PsiT(end) - PsiT(start)
    stored = ml.energy_audit(res).stored_energy
    assert figures["muscle_work"].value == pytest.approx(stored[-1] - stored[0], rel=1e-3)


@pytest.mark.parametrize("name", list(THESIS_CASES))
@pytest.mark.parametrize("samples", [401, 1001])
def test_the_rerun_with_phi3e_follows_a_tight_solve(name, samples, p):
    """The re-run's phi3E, sampled at every one of the run's samples, is stepped over (its
    knots are no corners: a step onto each made it 10-15 times slower); it still follows a
    tight solve that stops at every knot (tests/independent.py) within the 2e-6 m promise."""
    res = ml.simulate(THESIS_CASES[name], p, samples=samples, model="rigid_hill")
    a = ml.rigid_tendon_analysis(res)
    assert a.rerun is not None and a.rerun.ok, a.message
    expected = ind.solve_experiment(a.rerun.experiment, p, float(a.rerun.t[-1]),
                                    int(a.rerun.t.size))
    assert np.max(np.abs(a.rerun.muscle_length - expected)) <= 2e-6
