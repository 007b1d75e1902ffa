"""The Dormand–Prince integrator on problems with known solutions."""

import math

import numpy as np
import pytest
from scipy.integrate._ivp.rk import RK45

from musclelab.integrator import DENSE_P, StateOutOfDomain, integrate

KINK_LOCATION = 1e-8  # s; ten times the rtol of the kink test


def test_dense_output_coefficients_are_scipys():
    np.testing.assert_allclose(np.array(DENSE_P), RK45.P, rtol=1e-15)
    # at the step end the dense output is the 5th-order solution
    np.testing.assert_allclose(np.array(DENSE_P).sum(axis=1)[:6], RK45.B, rtol=1e-14)


def test_exponential_decay_dense_output():
    traj = integrate(lambda t, y: -3.0 * y, 0.0, 2.0, 2.0, rtol=1e-9, atol=1e-12)
    t = np.linspace(0, 2, 777)
    np.testing.assert_allclose(traj(t), 2.0 * np.exp(-3.0 * t), rtol=1e-7, atol=1e-10)
    assert traj.ok and traj.t_end == 2.0
    assert traj.scalar(1.234) == pytest.approx(2.0 * math.exp(-3.0 * 1.234), rel=1e-7)


def test_kink_locking_lands_on_the_kink():
    # dy/dt = 1 + max(y - 1, 0): a kink at y = 1, reached at t = 1; then y = exp(t - 1)
    f = lambda t, y: 1.0 + max(y - 1.0, 0.0)  # noqa: E731
    traj = integrate(f, 0.0, 0.0, 2.0, rtol=1e-9, atol=1e-12, kinks=(lambda t, y: y - 1.0,))
    (c,) = traj.crossings
    # located on the dense output of the step that straddled it: good to about rtol
    assert c.time == pytest.approx(1.0, abs=KINK_LOCATION) and c.sign == 1
    assert np.any(np.isclose(traj.t0, c.time, atol=1e-15))  # a step starts on the kink
    t = np.linspace(0, 2, 201)
    exact = np.where(t < 1, t, np.exp(t - 1))
    np.testing.assert_allclose(traj(t), exact, rtol=1e-8, atol=1e-10)


def test_breakpoint_step_acts_only_after_it():
    f = lambda t, y: 0.0 if t < 0.5 else 1.0  # noqa: E731
    traj = integrate(f, 0.0, 0.0, 1.0, breakpoints=(0.5,))
    np.testing.assert_allclose(traj(np.array([0.25, 0.5, 0.75, 1.0])), [0, 0, 0.25, 0.5],
                               atol=1e-12)


def test_out_of_domain_stops_cleanly():
    def f(t, y):
        if t > 0.4:
            raise StateOutOfDomain
        return 1.0

    traj = integrate(f, 0.0, 0.0, 1.0)
    assert not traj.ok and traj.reason == "domain"
    assert traj.t_end == pytest.approx(0.4, abs=1e-9)
    assert traj.y_end == pytest.approx(0.4, abs=1e-9)
