"""Physics invariants of every result: balances, kinematics, the second law, no NaN."""

import numpy as np
import pytest

import musclelab as ml

EXPERIMENTS = [
    ml.Isometric(0.407, 0.052, 1.0),
    ml.Isometric(0.423, 0.035, 0.0),
    ml.Isometric(0.44, 0.045, ml.ramp_activation(0.1, 0.3, 0.8)),
    ml.Isotonic(1300.0, 0.046, 1.0),
    ml.Isotonic(0.0, 0.05, 1.0),
    ml.Generic(ml.exponential_length(0.415, 0.405, 8.0), 1.0),
    ml.Generic(ml.sampled_length([0, 0.3, 0.6, 1.0], [0.42, 0.43, 0.41, 0.42]),
               ml.sampled_activation([0, 0.2, 0.5, 1.0], [0.0, 1.0, 0.4, 0.9])),
]
# Relative tolerance of balances that are reconstructions of the same arrays (rounding only).
ROUNDING = 1e-9


@pytest.fixture(params=range(len(EXPERIMENTS)), ids=lambda i: EXPERIMENTS[i].kind + str(i))
def res(request, p):
    return ml.simulate(EXPERIMENTS[request.param], p, duration=1.0, samples=2001)


def test_shapes_and_finiteness(res):
    for name in ml.COLUMNS:
        arr = getattr(res, name)
        assert arr.shape == (2001,), name
        assert not np.any(np.isnan(arr)), name
    for name in ml.COLUMNS:
        if name != "virtual_activation":
            assert np.all(np.isfinite(getattr(res, name))), name


def test_force_balance(res):
    """FT = FCE + FPE + FD (model.md §2) and FM = FPE + FCE."""
    scale = res.parameters.max_isometric_force
    np.testing.assert_allclose(res.contractile_force + res.parallel_force + res.damper_force,
                               res.tendon_force, atol=ROUNDING * scale)
    np.testing.assert_allclose(res.available_force, res.parallel_force + res.contractile_force,
                               atol=ROUNDING * scale)


def test_length_and_speed_kinematics(res):
    """L = LM + LT and vT = dL/dt - v, the second checked against finite differences."""
    np.testing.assert_allclose(res.muscle_length + res.tendon_length, res.total_length,
                               atol=1e-12)
    dt = res.t[1] - res.t[0]
    # central differences of the sampled lengths against the model's speeds (O(dt^2) error)
    dLM = np.gradient(res.muscle_length, dt)[2:-2]
    np.testing.assert_allclose(dLM, res.contraction_speed[2:-2], atol=5e-3)
    dL = np.gradient(res.total_length, dt)[2:-2]
    np.testing.assert_allclose(dL - res.contraction_speed[2:-2], res.tendon_speed[2:-2],
                               atol=5e-3)


def test_contractile_force_clamp(res):
    """FCE = k (v + vmax) for v >= -vmax, else 0 (eq. 2.9): never negative."""
    assert np.all(res.contractile_force >= 0.0)
    vmax = res.parameters.max_contraction_speed
    assert np.all(res.contractile_force[res.contraction_speed < -vmax] == 0.0)


def test_second_law(res):
    """Dissipation P_int - dPsi/dt = FCE (v + vmax) + FD v >= 0 (thesis eq. 2.4, model.md §10)."""
    vmax = res.parameters.max_contraction_speed
    v = res.contraction_speed
    dissipation = res.contractile_force * (v + vmax) + res.damper_force * v
    assert np.all(dissipation >= -1e-9 * res.parameters.max_isometric_force)


def test_virtual_activation(res):
    """FT / FM where FM > 0; 0 where both vanish; inf where force is needed but none exists."""
    va, FT, FM = res.virtual_activation, res.tendon_force, res.available_force
    pos = FM > 0
    np.testing.assert_allclose(va[pos], FT[pos] / FM[pos])
    assert np.all(va[(FM == 0) & (FT == 0)] == 0.0)
    assert np.all(np.isinf(va[(FM == 0) & (FT > 0)]))
