"""The evolution law's right-hand side against its definition from the curves (model.md §5)."""

import numpy as np
import pytest

import musclelab as ml
from musclelab.curves import curves_for
from musclelab.domain import MIN_ACTIVE_FRACTION, StateOutOfDomain
from musclelab.formulations import ElasticHill, EvolutionLaw
from musclelab.loading import GenericLoading, IsometricLoading, IsotonicLoading
from musclelab.profiles import ConstantActivation, RampActivation


@pytest.mark.parametrize("activation", [ConstantActivation(0.7), RampActivation(0.1, 0.5, 0.9)])
@pytest.mark.parametrize("model", [EvolutionLaw, ElasticHill])
def test_inline_rhs_equals_the_curves(p, activation, model):
    """The right-hand side written out inline (formulations.base.hill_rhs) is the law of model.md
    §5 (den = tau + a) or §9 (den = tau + A tau0) evaluated with the curves and the loading's
    own tendon force, on either side of the tendon's and the parallel element's kinks."""
    c = curves_for(p)
    law = model(p)
    rng = np.random.default_rng(1)
    loadings = [IsometricLoading(0.43, c.tendon), IsotonicLoading(1300.0, c.tendon),
                GenericLoading(ml.exponential_length(0.44, 0.41), c.tendon)]
    slack = 0
    for loading in loadings:
        f = law.rhs(loading, activation)
        for t, lm in zip(rng.uniform(0, 1, 200), rng.uniform(0.01, 0.059, 200)):
            FT = loading.tendon_force_scalar(t, lm)
            slack += FT == 0.0
            tau = FT - float(c.parallel(lm))
            tau0 = activation.scalar(t) * p.max_isometric_force * float(c.force_length(lm))
            den = tau + (p.hill_a if model is EvolutionLaw
                         else p.hill_a / p.max_isometric_force * tau0)
            active = model is EvolutionLaw or tau0 > MIN_ACTIVE_FRACTION * p.max_isometric_force
            if not (den > 0.0 and active):
                with pytest.raises(StateOutOfDomain):
                    f(t, lm)
                continue
            expected = p.hill_b * (tau - tau0) / den
            assert f(t, lm) == pytest.approx(expected, rel=1e-12, abs=1e-15)
    assert slack  # some of the states have a slack tendon


@pytest.mark.parametrize("activation", [ConstantActivation(0.7), RampActivation(0.1, 0.5, 0.9)])
@pytest.mark.parametrize("model", [EvolutionLaw, ElasticHill])
def test_inline_rhs_and_slope_equal_the_curves(p, activation, model):
    """formulations.base.hill_rhs_and_slope: its f is hill_rhs's, its df/dLM the quotient rule
    on the curves' own slopes and the loading's tendon stiffness, on either side of the
    kinks; it refuses where hill_rhs refuses."""
    c = curves_for(p)
    law = model(p)
    rng = np.random.default_rng(2)
    A = p.hill_a / p.max_isometric_force if model is ElasticHill else 0.0
    for loading in [IsometricLoading(0.43, c.tendon), IsotonicLoading(1300.0, c.tendon),
                    GenericLoading(ml.exponential_length(0.44, 0.41), c.tendon)]:
        f, fj = law.rhs(loading, activation), law.rhs_and_jacobian(loading, activation)
        for t, lm in zip(rng.uniform(0, 1, 200), rng.uniform(0.01, 0.059, 200)):
            try:
                value = f(t, lm)
            except StateOutOfDomain:
                with pytest.raises(StateOutOfDomain):
                    fj(t, lm)
                continue
            tau = loading.tendon_force_scalar(t, lm) - c.parallel.scalar(lm)
            dtau = loading.tendon_force_slope_scalar(t, lm) - c.parallel.slope_scalar(lm)
            level = activation.scalar(t) * p.max_isometric_force
            tau0, dtau0 = level * c.force_length.scalar(lm), level * c.force_length.slope_scalar(lm)
            den = tau + (A * tau0 if model is ElasticHill else p.hill_a)
            dden = dtau + A * dtau0
            slope = p.hill_b * ((dtau - dtau0) * den - (tau - tau0) * dden) / den**2
            got_f, got_slope = fj(t, lm)
            assert got_f == pytest.approx(value, rel=1e-13, abs=1e-15)
            assert got_slope == pytest.approx(slope, rel=1e-10, abs=1e-9)


def test_rhs_refuses_the_singular_region(p):
    law = EvolutionLaw(p)
    f = law.rhs(IsometricLoading(0.4349, curves_for(p).tendon), ConstantActivation(1.0))
    with pytest.raises(StateOutOfDomain):
        f(0.0, 0.0602)


def test_speed_saturates_at_minus_vmax(p):
    """tau = 0 gives v = -vmax fL phi: exactly -vmax at LM_opt, full activation (model.md §5)."""
    law = EvolutionLaw(p)
    assert float(law.speed(0.0, p.max_isometric_force)) == pytest.approx(-0.4, rel=1e-15)
    f = law.rhs(IsotonicLoading(0.0, curves_for(p).tendon), ConstantActivation(1.0))
    assert f(0.0, 0.04) == pytest.approx(-p.max_contraction_speed, rel=1e-15)
