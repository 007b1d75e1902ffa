"""The integrator (Dormand–Prince, Radau IIA where it is stiff) on problems with known
solutions."""

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.integrate._ivp.rk import RK45

from musclelab.domain import StateOutOfDomain
from musclelab.integrator import integrate
from musclelab.integrator.radau import Radau
from musclelab.integrator.tableaux import (
    DENSE_P,
    RADAU_A,
    RADAU_C,
    RADAU_E,
    RADAU_GAMMA,
    RADAU_P,
)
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


def test_radau_coefficients_are_the_collocation_method():
    """Radau IIA: c the zeros of the Radau polynomial with c_3 = 1, rows of A summing to c
    and integrating x and x^2 exactly at each c_i (stage order 3); gamma the real
    eigenvalue of A^-1; P the collocation polynomial through (c_i, z_i); E annihilates z
    of a cubic through 0 (the estimate is O(h^4))."""
    A, c = np.array(RADAU_A), np.array(RADAU_C)
    for k in (1, 2, 3):  # sum_j a_ij c_j^(k-1) = c_i^k / k
        np.testing.assert_allclose(A @ c ** (k - 1), c**k / k, rtol=1e-14)
    np.testing.assert_allclose(A[2], [(16 - 6**0.5) / 36, (16 + 6**0.5) / 36, 1 / 9])
    eig = np.linalg.eigvals(np.linalg.inv(A))
    assert min(abs(eig - RADAU_GAMMA)) < 1e-13
    V = np.array([[ci**k for k in (1, 2, 3)] for ci in c])
    np.testing.assert_allclose(np.array(RADAU_P), np.linalg.inv(V).T, rtol=1e-13)
    # the estimate's f(t, y) + E.z / h vanishes for z = h x + ... where y' = 1 exactly
    np.testing.assert_allclose(1.0 + np.dot(RADAU_E, c), 0.0, atol=1e-14)


def f_and_jac(t, y):
    return -5.0 * y * y + math.cos(3.0 * t), -10.0 * y


def jac(t, y):
    return -10.0 * y


def test_radau_has_order_five():
    """Fixed Radau IIA steps on y' = -5 y^2 + cos 3t: halving h divides the error at the end
    by ~32 (one wrong coefficient, or a Newton iteration stopped short, breaks the order)."""
    from scipy.integrate import solve_ivp

    def f(t, y):
        return -5.0 * y * y + math.cos(3.0 * t)

    ref = solve_ivp(lambda t, y: [f(t, y[0])], (0.0, 1.0), [1.0], method="DOP853",
                    rtol=1e-13, atol=1e-15)
    errors = []
    for n in (5, 10, 20):
        stepper = Radau(1e-12, 1e-14)
        t, y, h = 0.0, 1.0, 1.0 / n
        for _ in range(n):
            y, err = stepper.step(f, jac, f_and_jac, t, y, h, f(t, y))[:2]
            t += h
            stepper.accepted(t, err)
        errors.append(abs(y - ref.y[0, -1]))
    assert errors[0] / errors[1] > 24 and errors[1] / errors[2] > 24


def test_radau_dense_output_has_order_three():
    """Between the steps: the collocation polynomial's error, halving h, falls by ~16."""
    def f(t, y):
        return -5.0 * y * y + math.cos(3.0 * t)

    from scipy.integrate import solve_ivp

    ref = solve_ivp(lambda t, y: [f(t, y[0])], (0.0, 0.4), [1.0], method="DOP853",
                    rtol=1e-13, atol=1e-15, dense_output=True)
    errors = []
    for h in (0.025, 0.0125, 0.00625):
        q = Radau(1e-12, 1e-14).step(f, jac, f_and_jac, 0.0, 1.0, h, f(0.0, 1.0))[2]
        x = np.linspace(0.0, 1.0, 41)
        dense = 1.0 + h * x * (q[0] + x * (q[1] + x * (q[2] + x * q[3])))
        errors.append(np.max(np.abs(dense - ref.sol(x * h)[0])))
    assert errors[0] / errors[1] > 12 and errors[1] / errors[2] > 12


@pytest.mark.parametrize("lam", [-1e5, -1e3])
def test_a_stiff_problem_switches_to_the_implicit_steps(lam):
    """y' = lam (y - cos t) - sin t, y = cos t: Dormand-Prince needs h |lam| < 3.3 (60 000
    steps at lam = -1e5); with the Jacobian the integrator switches after a few explicit
    steps (the evidence of stiffness, from a first step of 1e-5 s) and keeps the accuracy
    between the steps as at their ends."""
    def f(t, y):
        return lam * (y - math.cos(t)) - math.sin(t)

    traj = integrate(f, 0.0, 1.0, 2.0, rtol=1e-7, atol=1e-10, jac=lambda t, y: lam)
    t = np.linspace(0, 2, 2001)
    explicit = traj.steps - traj.stiff_steps
    assert traj.ok and explicit <= 10 and traj.steps < 100
    assert traj.t0[explicit] < 0.02  # the implicit steps take all but the start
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


@settings(max_examples=40, deadline=None)
@given(level=st.floats(0.9, 0.99999), frequency=st.floats(0.5, 3.0))
def test_a_stop_reached_and_left_inside_one_step_ends_the_integration(level, frequency):
    """y = sin(w t) / w rises to 1/w and falls back: a stop at ``level`` of that peak is
    reached and left within a few ms, inside one step of this smooth run, and searched there
    (the stop's margin): the run ends where y first reaches it, as the formula says (without
    the search, such runs can step over the peak and end at 2 periods)."""
    w = 2.0 * math.pi * frequency
    peak = 1.0 / w
    threshold = level * peak
    traj = integrate(lambda t, y: math.cos(w * t), 0.0, 0.0, 2.0 / frequency,
                     stops=(Stop(StopReason.FORCE_LIMIT, lambda t, y: y - threshold,
                                 0.5 * peak),))
    assert traj.reason is StopReason.FORCE_LIMIT, (traj.t_end, traj.steps)
    # where the exact y is at the threshold (the time itself is ill-conditioned at the peak),
    # the first time: before the peak
    assert abs(math.sin(w * traj.t_end) / w - threshold) <= 1e-6 * peak
    assert traj.t_end <= math.pi / (2.0 * w)


STIFF_LAMBDA = -1e5


def test_implicit_steps_stop_where_a_stop_reaches_zero():
    """y = cos t on a stiff manifold, stopped at y = 0.2 (t = arccos 0.2), located on the
    implicit steps' dense output."""
    def f(t, y):
        return STIFF_LAMBDA * (y - math.cos(t)) - math.sin(t)

    traj = integrate(f, 0.0, 1.0, 2.0, jac=lambda t, y: STIFF_LAMBDA,
                     stops=(Stop(StopReason.FORCE_LIMIT, lambda t, y: 0.2 - y),))
    assert traj.reason is StopReason.FORCE_LIMIT and traj.stiff_steps > 0.5 * traj.steps
    assert traj.t_end == pytest.approx(math.acos(0.2), abs=KINK_LOCATION)
    assert traj.y_end == pytest.approx(0.2, abs=KINK_LOCATION)  # |dy/dt| < 1


def test_implicit_steps_land_on_a_kink():
    """The manifold y = cos t pulled by a second, one-sided spring below y = 0.5 (a kink of
    f at y = 0.5): the stiff steps end on the kink (a step starts there) and the solution
    matches a tight solve on either side."""
    from scipy.integrate import solve_ivp

    def f(t, y):
        return STIFF_LAMBDA * (y - math.cos(t)) - math.sin(t) + 1e3 * max(0.5 - y, 0.0)

    def jac(t, y):
        return STIFF_LAMBDA - (1e3 if y < 0.5 else 0.0)

    traj = integrate(f, 0.0, 1.0, 1.5, jac=jac, kinks=(Kink("y = 0.5", lambda t, y: y - 0.5),))
    (c,) = traj.crossings
    assert traj.ok and c.sign == -1 and traj.stiff_steps > 0.5 * traj.steps
    assert np.any(traj.t0 == c.time)  # a step starts on the kink
    ref = solve_ivp(lambda t, y: [f(t, y[0])], (0.0, 1.5), [1.0], method="Radau",
                    jac=lambda t, y: [[jac(t, y[0])]], rtol=1e-12, atol=1e-14,
                    dense_output=True)
    t = np.linspace(0.0, 1.5, 301)
    np.testing.assert_allclose(traj(t), ref.sol(t)[0], atol=1e-7)
