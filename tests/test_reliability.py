"""The findings of the third reliability round, one test each (they failed before the fixes):
hostile and edge inputs refused in words, runs that leave what the unit can take stopped in
words, starts moved by a formulation said, warnings kept inside."""

from __future__ import annotations

import dataclasses
import warnings

import numpy as np
import pytest

import musclelab as ml

FORMULATIONS = ("evolution", "elastic_hill", "rigid_hill")


# --- 1: a prescribed length that leaves what the unit can take --------------------------------

@pytest.mark.parametrize("model", FORMULATIONS)
@pytest.mark.parametrize("length", [ml.exponential_length(0.415, 0.001),
                                    lambda t: 0.42 if t < 0.5 else 0.01],
                         ids=["exponential to 1 mm", "callable dropping to 10 mm"])
def test_a_total_length_below_the_muscle_stops_in_words(p, model, length):
    """Once ok=True with the tendon's length down to -18.8 mm: now every formulation stops
    (or is refused) in words before the tendon's length would be negative."""
    res = ml.simulate(ml.Generic(length), p, model=model)
    assert not res.ok
    assert np.all(res.tendon_length >= 0.0)
    assert res.message.startswith("Stopped") and "Traceback" not in res.message
    assert res.events[-1].name == "domain_reached"


def test_the_zero_tendon_length_stop_names_the_muscle_length(p):
    res = ml.simulate(ml.Generic(ml.exponential_length(0.415, 0.001)), p)
    assert "the prescribed total length fell to the muscle's own length" in res.message
    assert res.tendon_length[-1] >= 0.0 and res.t[-1] == pytest.approx(0.376, abs=2e-3)


# --- 4: a formulation that starts elsewhere than asked, and the analysis of its run ------------

def test_the_rigid_model_says_where_it_starts(p):
    """It started at 55.6 mm and 467 N without a word when asked to start at 20 mm."""
    res = ml.simulate(ml.Isometric(0.44, 0.02), p, model="rigid_hill")
    assert res.ok and res.muscle_length[0] == pytest.approx(0.0556, abs=1e-4)
    assert ("starts at a muscle length of 55.6 mm, not at the 20.0 mm asked" in res.message)


@pytest.mark.parametrize("model,experiment", [
    ("rigid_hill", ml.Isometric(0.44, 0.02)),
    ("elastic_hill", ml.Isometric(0.423, 0.048, 0.7)),
    ("evolution", ml.Generic(ml.exponential_length(0.415, 0.405), 1.0)),
])
def test_the_rigid_tendon_analysis_works_on_every_ok_run(p, model, experiment):
    """It re-ran the evolution law from the rigid run's asked-for 20 mm (the rigid model
    started at 55.6 mm) and raised ModelDomainError; it re-runs from the run's own start."""
    res = ml.simulate(experiment, p, model=model)
    assert res.ok
    analysis = ml.rigid_tendon_analysis(res)
    assert analysis.rerun is not None and analysis.rerun.ok
    assert analysis.rerun.muscle_length[0] == res.muscle_length[0]


def test_an_analysis_whose_rerun_cannot_start_says_why(p):
    """A run (of a formulation of one's own, say) whose first state lies in the evolution
    law's singular region: no re-run, the reason in words, no lag."""
    res = ml.simulate(ml.Isometric(0.4349, 0.045, 1.0), p, duration=0.2, samples=21)
    moved = dataclasses.replace(res, muscle_length=np.concatenate([[0.0602],
                                                                   res.muscle_length[1:]]))
    analysis = ml.rigid_tendon_analysis(moved)
    assert analysis.rerun is None and analysis.lag is None
    assert "cannot be re-run from this run's start" in analysis.message
    assert "singular region" in analysis.message


# --- 5 and 8: wrong types and foreign parameters refused in words -----------------------------

@pytest.fixture(scope="module")
def run(p):
    return ml.simulate(ml.Isometric(0.423, 0.048, 1.0), p, duration=0.2, samples=21)


@pytest.mark.parametrize("call,match", [
    (lambda res: ml.energy_audit(None), "the energy audit needs a run of musclelab"),
    (lambda res: ml.energy_audit("x"), "got str"),
    (lambda res: ml.energy_audit(res, "soleus"), "parameters = 'soleus' are not the run's"),
    (lambda res: ml.rigid_tendon_analysis(None), "rigid-tendon analysis needs a run"),
    (lambda res: ml.rigid_tendon_analysis(res, "x"), "parameters = 'x' are not the run's"),
    (lambda res: ml.energy_audit(res, clamp="no"), "clamp must be True or False, got 'no'"),
    (lambda res: ml.energy_audit(res, clamp=None), "clamp must be True or False, got None"),
    (lambda res: ml.energy_audit(res, ml.tibialis_anterior()),
     "parameters = 'tibialis anterior' are not the run's \\(soleus\\)"),
])
def test_analyses_refuse_what_is_not_a_run_of_theirs(run, call, match):
    """They raised AttributeError, or reported 8e16 J stored with another muscle's curves."""
    with pytest.raises(ValueError, match=match):
        call(run)


def test_the_run_s_own_parameters_are_accepted(run, p):
    assert ml.energy_audit(run, dataclasses.replace(p)).work_in == ml.energy_audit(run).work_in


# --- 9: lengths too small to mean anything ------------------------------------------------------

@pytest.mark.parametrize("build,name", [
    (lambda: ml.Isometric(5e-324, 0.04), "total_length"),
    (lambda: ml.Isotonic(1300.0, 5e-324), "initial_muscle_length"),
    (lambda: ml.Generic(ml.exponential_length(0.42, 0.41), 1.0, 5e-324),
     "initial_muscle_length"),
])
def test_a_length_of_a_denormal_is_refused_naming_itself(build, name):
    """Isometric(5e-324, 0.04) blamed the initial muscle length; Isotonic(1300, 5e-324) ran."""
    with pytest.raises(ValueError, match=rf"^{name} = 4.94066e-324 m is out of range: "
                                         r"allowed value >= 1e-06 m"):
        build()


# --- 10: no RuntimeWarning leaks from a setting that is then refused ----------------------------

def test_a_refused_rigid_setting_leaks_no_warning():
    q = dataclasses.replace(ml.soleus(), max_muscle_length=0.2015, fibre_twitch=23.5)
    experiment = ml.Isometric(0.5304714999977083, 0.09595704816184766,
                              ml.step_activation(1.4615, 0.0248, 0.1740))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(ml.ModelDomainError, match="tendon would carry"):
            ml.simulate(experiment, q, duration=1.79, samples=1167, model="rigid_hill")
        ml.equilibria(experiment, q)  # the scan of the overflowing load line


# --- 11: the contract says what the arrays hold -------------------------------------------------

def test_violated_is_a_bool_array_and_inf_means_no_force(p):
    res = ml.simulate(ml.Isometric(0.43, 0.045, activation=0.0), p, duration=0.3, samples=31)
    audit = ml.energy_audit(res)
    assert audit.violated.dtype == bool and audit.violated.shape == res.t.shape
    infinite = np.isinf(res.virtual_activation)
    assert infinite.any()  # a passive muscle below its resting length on a taut tendon
    np.testing.assert_array_equal(
        infinite, (res.available_force <= 1e-12 * p.max_isometric_force)
        & (res.tendon_force > 0.0))
