"""The public API exactly as docs/api.md writes it."""

import dataclasses

import numpy as np
import pytest

import musclelab as ml

ARRAYS = ("t", "muscle_length", "tendon_length", "total_length", "tendon_force",
          "parallel_force", "contractile_force", "available_force", "contraction_speed",
          "tendon_speed", "activation", "virtual_activation")


def test_api_md_walkthrough():
    p = ml.soleus()
    assert isinstance(p, ml.MuscleParameters)
    p2 = dataclasses.replace(p, max_isometric_force=3000.0)
    assert p2.max_isometric_force == 3000.0
    with pytest.raises(ValueError):
        dataclasses.replace(p, max_isometric_force=-3000.0)
    assert (p.max_contraction_speed, p.hill_a, p.hill_b) == pytest.approx((0.4, 707.5, 0.1))

    experiments = [
        ml.Isometric(total_length=0.423, initial_muscle_length=0.048, activation=1.0),
        ml.Isotonic(load=1300.0, initial_muscle_length=0.025, activation=1.0),
        ml.Generic(total_length=ml.exponential_length(0.415, 0.405, rate=8.0), activation=1.0),
        ml.Generic(total_length=ml.sampled_length([0, 1], [0.415, 0.405]),
                   activation=ml.sampled_activation([0, 0.5, 1], [0, 1, 1])),
        ml.Generic(total_length=lambda t: 0.41, activation=1.0),
    ]
    for exp in experiments:
        res = ml.simulate(exp, p, duration=1.0, samples=1001)
        assert isinstance(res, ml.Result)
        assert res.ok is True and isinstance(res.message, str) and res.message
        for name in ARRAYS:
            arr = getattr(res, name)
            assert isinstance(arr, np.ndarray) and len(arr) == 1001, name
        eqs = ml.equilibria(exp, p) if not isinstance(exp, ml.Generic) or \
            exp.total_length.final is not None else ml.equilibria(exp, p, time=1.0)
        assert eqs == sorted(eqs, key=lambda e: e.muscle_length)
        for e in eqs:
            assert isinstance(e, ml.Equilibrium)
            assert {"muscle_length", "force", "stable", "physical", "label"} <= set(
                f.name for f in dataclasses.fields(e))
    # Generic.initial_muscle_length defaults to the passive equilibrium at L(0)
    res = ml.simulate(experiments[2], p)
    assert res.muscle_length[0] == pytest.approx(ml.passive_equilibrium(0.415, p))


def test_domain_error_is_a_value_error():
    assert issubclass(ml.ModelDomainError, ValueError)


def test_ui_app_is_reachable_from_the_package():
    pytest.importorskip("ipywidgets")
    assert callable(ml.ui.App)


def test_api_md_formulations_comparison_energy_and_files(p, tmp_path):
    exp = ml.Isometric(total_length=0.423, initial_muscle_length=0.048, activation=1.0)
    res = ml.simulate(exp, p, duration=1.0, samples=1001)
    for model in ("rigid_hill", "elastic_hill", ml.RigidHill):
        assert ml.simulate(exp, p, model=model).ok
    c = ml.compare(exp, p, duration=1.0, samples=1001)
    assert isinstance(c, ml.Comparison) and isinstance(c.summary, ml.ComparisonSummary)
    for name in ("evolution", "elastic_hill", "rigid_hill"):
        assert isinstance(c.results[name], ml.Result) and np.array_equal(c.results[name].t,
                                                                           res.t)
        for field in ("rise_time", "lag", "peak_shortening_speed", "final_tendon_force"):
            assert name in getattr(c.summary, field)
    assert c.refused == {}
    r = ml.rigid_tendon_analysis(res)
    assert isinstance(r, ml.RigidTendonAnalysis)
    for name in ("required_activation", "virtual_activation"):
        assert getattr(r, name).shape == res.t.shape
    assert isinstance(r.rerun, ml.Result) and np.array_equal(r.rerun.t, res.t)
    assert r.lag > 0 and r.outside == () and r.message
    assert {str(f) for f in r.figures.values()} and all(
        isinstance(f, ml.Measure) and f.unit in ("J", "N·s", "s") for f in r.figures.values())
    a = ml.energy_audit(res, p)
    assert isinstance(a, ml.EnergyAudit)
    for name in ("stored_energy", "input_power", "dissipation", "violated"):
        assert getattr(a, name).shape == res.t.shape
    assert a.violated.dtype == bool
    assert ml.energy_audit(res, p, clamp=False).clamped is False
    ml.io.write_anybody(res, tmp_path)
    assert {f.name for f in tmp_path.iterdir()} == {"timepos.txt", "timeforce.txt"}
    (tmp_path / "phi.txt").write_text("0 0\n0.5 1\n")
    assert ml.io.read_activation(tmp_path / "phi.txt").scalar(0.5) == 1.0
