"""The Dormand–Prince integrator on problems with known solutions."""

import math

import numpy as np
import pytest
from scipy.integrate._ivp.rk import RK45

from musclelab.domain import StateOutOfDomain
from musclelab.integrator import integrate
from musclelab.integrator.steps import rosenbrock_step
from musclelab.integrator.tableaux import DENSE_P
from musclelab.trajectory import Kink, Stop, StopReason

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
    traj = integrate(f, 0.0, 0.0, 2.0, rtol=1e-9, atol=1e-12,
                     kinks=(Kink("y = 1", lambda t, y: y - 1.0),))
    (c,) = traj.crossings
    # located on the dense output of the step that straddled it: good to about rtol
    assert c.time == pytest.approx(1.0, abs=KINK_LOCATION)
    assert c.sign == 1 and c.name == "y = 1"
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
    assert not traj.ok and traj.reason is StopReason.DOMAIN and traj.status == 1
    assert traj.t_end == pytest.approx(0.4, abs=1e-9)
    assert traj.y_end == pytest.approx(0.4, abs=1e-9)


def test_rodas4_has_order_four():
    """Fixed steps of RODAS4 on y' = -5 y^2 + cos 3t: halving h divides the error by ~16
    (the coefficients are right; one wrong digit in them breaks the order)."""
    from scipy.integrate import solve_ivp

    def f(t, y):
        return -5.0 * y * y + math.cos(3.0 * t)

    ref = solve_ivp(lambda t, y: [f(t, y[0])], (0.0, 1.0), [1.0], rtol=1e-13, atol=1e-15)
    errors = []
    for n in (20, 40, 80):
        t, y, h = 0.0, 1.0, 1.0 / n
        for _ in range(n):
            y = rosenbrock_step(f, lambda t, y: -10.0 * y, t, y, h, f(t, y), 1e-6, 1e-10)[0]
            t += h
        errors.append(abs(y - ref.y[0, -1]))
    assert errors[0] / errors[1] > 12 and errors[1] / errors[2] > 12


@pytest.mark.parametrize("lam", [-1e5, -1e3])
def test_a_stiff_problem_switches_to_the_implicit_steps(lam):
    """y' = lam (y - cos t) - sin t, y = cos t: Dormand-Prince needs h |lam| < 3.3 (60 000
    steps at lam = -1e5); with the Jacobian the integrator switches and keeps the accuracy."""
    def f(t, y):
        return lam * (y - math.cos(t)) - math.sin(t)

    traj = integrate(f, 0.0, 1.0, 2.0, rtol=1e-7, atol=1e-10, jac=lambda t, y: lam)
    t = np.linspace(0, 2, 2001)
    assert traj.ok and traj.stiff_steps > 0.9 * traj.steps and traj.steps < 600
    np.testing.assert_allclose(traj(t), np.cos(t), atol=1e-6)
    explicit = integrate(f, 0.0, 1.0, 0.05, rtol=1e-7, atol=1e-10)  # no Jacobian: no switch
    # held by stability: h |lam| stays below ~3.3, so 0.05 s take more than 0.05 |lam| / 4
    assert explicit.stiff_steps == 0 and explicit.steps > 0.05 * abs(lam) / 4.0


def test_a_non_stiff_problem_stays_explicit():
    traj = integrate(lambda t, y: -3.0 * y, 0.0, 2.0, 2.0, rtol=1e-9, atol=1e-12,
                     jac=lambda t, y: -3.0)
    assert traj.stiff_steps == 0


def test_a_stop_ends_the_integration_where_it_reaches_zero():
    # y = t; stop at y = 0.3 (the stop function y - 0.3 is negative at the start)
    traj = integrate(lambda t, y: 1.0, 0.0, 0.0, 1.0,
                     stops=(Stop(StopReason.FORCE_LIMIT, lambda t, y: y - 0.3),))
    assert not traj.ok and traj.reason is StopReason.FORCE_LIMIT and traj.status == 1
    assert traj.t_end == pytest.approx(0.3, abs=1e-9) and traj.y_end == pytest.approx(0.3)
