"""The curves of model.md §4 against hand-computed values and their stated properties."""

import math

import numpy as np
import pytest

from musclelab.curves import ForceLength, curves_for

# Hand computations below carry about 12 significant digits.
HAND = 1e-10


def test_force_length_closed_form(p):
    fl = curves_for(p).force_length
    assert fl.mu == 0.04
    assert fl.sigma == pytest.approx(0.0065901, abs=5e-8)  # model.md §4
    assert fl.sigma == pytest.approx(0.02 / math.sqrt(2 * math.log(100)), rel=HAND)
    np.testing.assert_allclose(fl(np.array([0.02, 0.04, 0.06])), [0.01, 1.0, 0.01], rtol=HAND)
    assert fl.scalar(0.05) == pytest.approx(float(fl(0.05)), rel=1e-15)


def test_force_length_asymmetric_least_squares():
    fl = ForceLength(0.02, 0.04, 0.07)
    # the least-squares optimum: residuals at the three points balance, peak near LM_opt
    x = np.array([0.02, 0.04, 0.07])
    r = fl(x) - np.array([0.01, 1.0, 0.01])
    assert 0.04 < fl.mu < 0.055 and np.max(np.abs(r)) < 0.2
    # it is a local optimum: nudging mu or sigma does not lower the residual
    base = np.sum(r**2)
    for dmu, ds in [(1e-5, 0), (-1e-5, 0), (0, 1e-5), (0, -1e-5)]:
        g = np.exp(-((x - fl.mu - dmu) ** 2) / (2 * (fl.sigma + ds) ** 2))
        assert np.sum((g - [0.01, 1.0, 0.01]) ** 2) >= base - 1e-15


def test_force_length_fitted_once_per_parameter_set(p):
    assert curves_for(p) is curves_for(p)


def test_parallel_element_hand_values(p):
    fpe = curves_for(p).parallel
    assert fpe.scalar(0.048) == 0.0 and fpe.scalar(0.03) == 0.0
    lam = 0.06 / 0.048
    hand = 2 * 15 * lam / 0.048 * (lam**2 - 1) * math.exp(1.5 * (lam**2 - 1) ** 2)
    assert fpe.scalar(0.06) == pytest.approx(hand, rel=HAND)
    assert float(fpe(0.06)) == pytest.approx(hand, rel=HAND)
    assert hand == pytest.approx(706.37, abs=0.01)  # just under a = 707.5 N: the domain edge


def test_tendon_hand_values(p):
    ft = curves_for(p).tendon
    assert ft.scalar(0.375) == 0.0 and ft.scalar(0.3) == 0.0
    assert ft.scalar(0.394875) == pytest.approx(2830.0, rel=1e-12)  # FT(L0T) = F0M exactly
    hand = 2830 / (math.e**3 - 1) * (math.exp(3 * 0.01 / 0.019875) - 1)
    assert ft.scalar(0.385) == pytest.approx(hand, rel=HAND)


def test_tendon_inverse(p):
    ft = curves_for(p).tendon
    forces = np.array([0.0, 1.0, 1300.0, 2830.0, 5000.0])
    np.testing.assert_allclose(ft(ft.length(forces)), forces, rtol=1e-12, atol=1e-9)
    assert float(ft.length(2830.0)) == pytest.approx(0.394875, rel=1e-12)


@pytest.mark.parametrize("which,x", [("parallel", np.linspace(0.03, 0.062, 50)),
                                     ("tendon", np.linspace(0.36, 0.40, 50))])
def test_energy_derivative_is_force(p, which, x):
    """d(energy)/dL == force (OpenSim's curve contract; model.md §10)."""
    curve = getattr(curves_for(p), which)
    h = 1e-8
    dE = (curve.energy(x + h) - curve.energy(x - h)) / (2 * h)
    np.testing.assert_allclose(dE, curve(x), atol=1e-4 * float(np.max(curve(x))))
    kink = curve.kink
    assert float(curve.energy(kink)) == 0.0 and float(curve(kink)) == 0.0


def test_vectorised_equals_scalar(p):
    c = curves_for(p)
    for curve, xs in [(c.parallel, np.linspace(0.01, 0.07, 31)),
                      (c.tendon, np.linspace(0.35, 0.41, 31)),
                      (c.force_length, np.linspace(0.0, 0.08, 31))]:
        np.testing.assert_allclose(curve(xs), [curve.scalar(float(v)) for v in xs], rtol=1e-14)


@pytest.mark.parametrize("which,x", [("parallel", np.linspace(0.01, 0.07, 61)),
                                     ("tendon", np.linspace(0.35, 0.41, 61)),
                                     ("force_length", np.linspace(0.0, 0.08, 61))])
def test_slopes_are_the_derivatives(p, which, x):
    """The vectorised slope (value_and_slope's) and the scalar one (slope_scalar, a formula of
    its own) are the curve's derivative: central differences of the curve away from the kink,
    on either side of it; value_and_slope's value is the curve's."""
    curve = getattr(curves_for(p), which)
    x = x[np.abs(x - getattr(curve, "kink", -1.0)) > 1e-6]
    h = 1e-7
    numeric = (curve(x + h) - curve(x - h)) / (2 * h)
    scale = float(np.max(np.abs(numeric)))
    value, slope = curve.value_and_slope(x)
    np.testing.assert_allclose(slope, numeric, rtol=1e-6, atol=1e-7 * scale)
    np.testing.assert_allclose([curve.slope_scalar(float(v)) for v in x], numeric,
                               rtol=1e-6, atol=1e-7 * scale)
    np.testing.assert_allclose(value, curve(x), rtol=1e-13, atol=1e-12 * float(np.max(curve(x))))
