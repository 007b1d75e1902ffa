"""Hill's quick release (model.md §6): held at L until t_r, then a constant load F. Checked
against this suite's own statement of the model (tests/independent.py): the run against a tight
two-phase solve, the step against the tendon curve's inverse, the speed after the release
against the law's relation at the state reached, both phases' equilibria against the roots of
the load lines; then the ways in (CLI, lab, comparison) and the refusals in words."""

from __future__ import annotations

import csv
import math
import re

import independent as ind
import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import brentq

import musclelab as ml
from musclelab.cli import main as cli_main

FORMULATIONS = ("evolution", "elastic_hill", "rigid_hill")
L_HELD = 0.4349  # the soleus near LT0 + LM_opt, on its slider grid
SETTINGS = {
    # (total length, initial muscle length, release time, load, activation)
    "held at LM_opt, released to 0.3 F0M": (L_HELD, 0.040, 0.3, 849.0, 1.0),
    "from 30 mm, released to 1300 N": (L_HELD, 0.030, 0.2, 1300.0, 1.0),
    "half active, released to 200 N": (0.43, 0.045, 0.4, 200.0, 0.5),
    "above the isometric force": (L_HELD, 0.040, 0.3, 2950.0, 1.0),
    "released at once": (L_HELD, 0.040, 0.0, 849.0, 1.0),
    "ramped activation": (L_HELD, 0.040, 0.5, 600.0,
                          ml.ramp_activation(0.0, 0.2, 0.8, initial=0.2)),
}
DURATION, SAMPLES = 1.2, 601


def phi_of(activation):
    return (lambda t: float(activation)) if isinstance(activation, float) else activation.scalar


def independent_state_at_release(e, law="evolution"):
    """LM(t_r) by a tight isometric solve (this suite's, not musclelab's)."""
    if e.release_time == 0.0:
        return e.initial_muscle_length
    phi, breakpoints = ind._activation_of(e.activation)
    _, lm = ind.tight_solve("isometric", e.total_length, e.initial_muscle_length, phi,
                            t_end=e.release_time, samples=2, breakpoints=breakpoints, law=law)
    return float(lm[-1])


def at(res, time):
    """The run's muscle length at ``time`` (a sample time here)."""
    return float(np.interp(time, res.t, res.muscle_length))


@pytest.fixture(params=list(SETTINGS), ids=list(SETTINGS))
def experiment(request):
    return ml.QuickRelease(*SETTINGS[request.param])


@pytest.mark.parametrize("law", ["evolution", "elastic_hill"])
def test_the_run_follows_an_independent_two_phase_solve(experiment, law, p):
    res = ml.simulate(experiment, p, duration=DURATION, samples=SAMPLES, model=law)
    assert res.ok, res.message
    expected = ind.solve_experiment(experiment, p, DURATION, SAMPLES, law)
    assert np.max(np.abs(res.muscle_length - expected)) <= 2e-6


@pytest.mark.parametrize("model", FORMULATIONS)
def test_the_step_is_the_tendons_recoil_from_its_held_force_to_the_load(experiment, model, p):
    res = ml.simulate(experiment, p, duration=DURATION, samples=SAMPLES, model=model)
    # the rigid model has no independent solve here: its own state at the release
    LM = (independent_state_at_release(experiment, model) if model != "rigid_hill"
          else at(res, experiment.release_time))
    held_tendon = experiment.total_length - LM
    m = res.measures
    assert m["force_before_release"].value == pytest.approx(ind.ft(held_tendon), rel=1e-6,
                                                            abs=1e-3)
    step = held_tendon - ind.lt_of_force(experiment.load)
    assert m["length_step"].value == pytest.approx(step, abs=2e-6)
    assert m["length_step"].unit == "m" and m["release_speed"].unit == "m/s"
    # after the release the total length is the muscle's plus LT(F): the step is in the run
    after = res.t > experiment.release_time
    assert np.allclose(res.tendon_length[after], ind.lt_of_force(experiment.load), atol=1e-9)


def test_the_speed_after_the_release_is_the_laws_at_that_state(experiment, p):
    res = ml.simulate(experiment, p, duration=DURATION, samples=SAMPLES)
    tr = experiment.release_time
    LM = independent_state_at_release(experiment)
    phi = phi_of(experiment.activation)(tr)
    # v = b (tau - tau0) / (tau + a), tau = F - FPE(LM)
    expected = ind.speed(experiment.load, LM, phi)
    assert res.measures["release_speed"].value == pytest.approx(expected, rel=1e-5, abs=1e-7)
    shortening = experiment.load < ind.fpe(LM) + phi * 2830.0 * ind.fl(LM)
    assert (res.measures["release_speed"].value < 0) == shortening


@pytest.mark.parametrize("model", ["elastic_hill", "rigid_hill"])
def test_the_classic_models_release_at_hills_speed(model, p):
    e = ml.QuickRelease(*SETTINGS["from 30 mm, released to 1300 N"])
    res = ml.simulate(e, p, duration=DURATION, samples=SAMPLES, model=model)
    LM = at(res, e.release_time)
    assert res.measures["release_speed"].value == pytest.approx(
        ind.hill_speed(e.load, LM, 1.0), rel=1e-5)


def test_the_equilibria_are_the_held_ones_before_the_release_and_the_loads_after(p):
    e = ml.QuickRelease(L_HELD, 0.04, 0.3, 1300.0)

    def roots(residual):
        grid = np.linspace(0.005, 0.08, 3001)
        values = [residual(x) for x in grid]
        return [brentq(residual, a, b, xtol=1e-14) for a, b, fa, fb in
                zip(grid[:-1], grid[1:], values[:-1], values[1:]) if fa * fb < 0]

    def held(lm):  # FT(L - LM) = FPE + F0M fL
        return ind.ft(L_HELD - lm) - ind.fpe(lm) - 2830.0 * ind.fl(lm)

    def loaded(lm):  # F = FPE + F0M fL
        return 1300.0 - ind.fpe(lm) - 2830.0 * ind.fl(lm)

    for time, residual in ((0.1, held), (0.5, loaded), (None, loaded)):
        found = [q.muscle_length for q in ml.equilibria(e, p, time=time)]
        assert found == pytest.approx(roots(residual), abs=1e-9)
    assert [q.label for q in ml.equilibria(e, p, time=0.5)] == ["A", "B", "C"]


@pytest.mark.parametrize("kwargs, words", [
    ({"release_time": -0.1}, r"release_time = -0\.1 s .*>= 0"),
    ({"release_time": math.nan}, "release_time"),
    ({"release_time": math.inf}, "release_time"),
    ({"release_time": "0.3"}, "release_time"),
    ({"load": -5.0}, r"load = -5 N"),
    ({"load": math.inf}, "load"),
    ({"load": None}, "load"),
    ({"initial_muscle_length": 0.5}, "initial_muscle_length"),
])
def test_bad_inputs_are_refused_in_words(kwargs, words):
    values = dict(total_length=L_HELD, initial_muscle_length=0.04, release_time=0.3,
                  load=849.0)
    values.update(kwargs)
    with pytest.raises(ValueError, match=words):
        ml.QuickRelease(**values)


def test_a_release_after_the_run_and_a_load_beyond_the_unit_are_refused_in_words(p):
    late = ml.QuickRelease(L_HELD, 0.04, 1.5, 849.0)
    with pytest.raises(ValueError, match=r"release_time = 1\.5 s is not before the end of the "
                                         r"run \(duration = 1 s\)"):
        ml.simulate(late, p, duration=1.0)
    with pytest.raises(ValueError, match="load"):
        ml.simulate(ml.QuickRelease(L_HELD, 0.04, 0.3, 1e9), p)


@pytest.mark.parametrize("model", FORMULATIONS)
def test_every_formulation_runs_it_and_the_comparison_measures_the_muscle_length(model, p):
    e = ml.QuickRelease(*SETTINGS["from 30 mm, released to 1300 N"])
    assert ml.simulate(e, p, model=model).ok
    comparison = ml.compare(e, p)
    assert comparison.summary.response == "muscle_length"
    assert set(comparison.results) == set(FORMULATIONS)


def test_the_command_line_runs_it_and_prints_the_measures(tmp_path, capsys):
    setting = ["simulate", "quick-release", "--total-length", str(L_HELD), "--initial-length",
               "0.04", "--release-time", "0.3", "--load", "849"]
    assert cli_main(setting) == 0
    printed = capsys.readouterr().out
    assert re.search(r"length step +7\.25 mm: the step in total length", printed)
    assert re.search(r"release speed +-127\.27 mm/s", printed)
    out = tmp_path / "release.csv"
    assert cli_main([*setting, "--out", str(out)]) == 0
    with out.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) > 100
    code = cli_main(["simulate", "quick-release", "--total-length", str(L_HELD),
                     "--initial-length", "0.04", "--release-time", "-1", "--load", "849"])
    assert code != 0
    assert "release_time" in capsys.readouterr().err


def test_the_lab_shows_the_step_and_the_speed():
    import musclelab.ui as mui

    lab = mui.QuickReleaseLab()
    assert lab.status_line.level == "ok"
    details = lab.status_line.status.details
    assert re.search(r"Measured: the step in total length at the release \(.*\) = 7\.2\d* mm",
                     details)
    assert re.search(r"the muscle's speed just after the release, under the load F = "
                     r"-0\.127\d* m/s", details)


@pytest.mark.parametrize("model", ["evolution", "elastic_hill"])
@pytest.mark.parametrize("load", [300.0, 849.0, 3200.0])
def test_the_energy_balance_closes_with_the_recoils_loss(model, load, p):
    """The tendon's recoil at the release is no integral: once it was left out, the balance
    of a quick release missed 12 J of 618 (2 %). The loss at the step, from independent
    formulas: the tendon's energy between LT- and LT(F) beyond the load's work."""
    e = ml.QuickRelease(L_HELD, 0.04, 0.3, load)
    res = ml.simulate(e, p, samples=4001, model=model)
    audit = ml.energy_audit(res)
    assert not audit.violated.any()
    assert audit.relative_residual < 1e-6
    ((time, work, stored, lost),) = audit.phase_changes
    before = L_HELD - res.phase_changes[0].before["muscle_length"]
    after = ind.lt_of_force(load)
    expected_stored = quad(ind.ft, before, after, epsabs=1e-12)[0]
    assert time == 0.3 and stored == pytest.approx(expected_stored, rel=1e-9)
    assert work == pytest.approx(load * (after - before), rel=1e-12)
    assert lost == pytest.approx(work - expected_stored, rel=1e-8) and lost >= 0.0
