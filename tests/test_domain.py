"""The singular region of the evolution law (model.md §5 "Domain")."""

import numpy as np
import pytest

import musclelab as ml


def test_start_in_singular_region_raises_in_words(p):
    with pytest.raises(ml.ModelDomainError) as err:
        ml.simulate(ml.Isometric(0.4349, 0.0602, 1.0), p)
    text = str(err.value)
    assert "singular region" in text and "60.2 mm" in text
    assert "below 60.0 mm" in text  # the limit LM = 0.060008 m, and which slider to move
    assert isinstance(err.value, ValueError)


def test_singular_limit_is_where_fpe_reaches_a(p):
    from musclelab.curves import curves_for
    from musclelab.formulations import EvolutionLaw
    from musclelab.loading import IsometricLoading

    law = EvolutionLaw(p)
    limit = law.singular_length(IsometricLoading(0.4349, curves_for(p).tendon))
    assert limit == pytest.approx(0.060008, abs=1e-6)
    assert curves_for(p).parallel.scalar(limit) == pytest.approx(p.hill_a, rel=1e-9)


def test_just_inside_the_domain_is_fast_but_fine(p):
    res = ml.simulate(ml.Isometric(0.4349, 0.06, 1.0), p)
    assert res.ok
    assert res.contraction_speed[0] == pytest.approx(-65.0, abs=1.0)  # model.md §5
    assert np.all(np.isfinite(res.muscle_length))
    assert res.muscle_length.max() <= 0.06 + 1e-12  # no runaway


def test_reaching_singular_region_mid_run_stops_with_samples(p):
    # a total length that drops at t = 0.3 s: the tendon goes slack under a muscle stretched
    # beyond 60.0 mm, whose parallel element then pulls harder than a
    def jump(t):
        return 0.449 if t < 0.3 else 0.40

    res = ml.simulate(ml.Generic(jump, 0.0, initial_muscle_length=0.0605), p, samples=1001)
    assert not res.ok and res.status == 1
    assert "singular region" in res.message and "t = 0.300 s" in res.message
    assert 250 < res.t.size < 1001 and res.t[-1] <= 0.3
    for name in ml.COLUMNS:
        assert getattr(res, name).size == res.t.size
        assert not np.any(np.isnan(getattr(res, name)))
    assert res.events[-1].name == "domain_reached"


def test_isotonic_start_beyond_what_the_load_allows(p):
    with pytest.raises(ml.ModelDomainError, match="singular"):
        ml.simulate(ml.Isotonic(0.0, 0.0605, 1.0), p)
    # a load keeps the same length inside the domain (tau = F - FPE > -a)
    assert ml.simulate(ml.Isotonic(1300.0, 0.0605, 1.0), p).ok
