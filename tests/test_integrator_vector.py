"""The small-vector integrator (musclelab/integrator/vector.py) on problems with known
solutions: accuracy, a kink no step straddles, a stop located on the dense output, the domain."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from musclelab.domain import StateOutOfDomain
from musclelab.integrator import integrate_vector, vector
from musclelab.trajectory import Kink, Stop, StopReason


def oscillator(t, y):
    return (y[1], -y[0])


def test_harmonic_oscillator_to_its_tolerance_on_the_dense_output():
    traj = integrate_vector(oscillator, 0.0, (1.0, 0.0), 10.0, rtol=1e-9, atol=1e-12)
    assert traj.ok
    t = np.linspace(0.0, 10.0, 777)  # between the steps: the continuous extension
    y = traj(t)
    assert np.max(np.abs(y[:, 0] - np.cos(t))) < 1e-7
    assert np.max(np.abs(y[:, 1] + np.sin(t))) < 1e-7


def test_a_kink_is_crossed_on_it_and_reported_once():
    """y' = -1 above 0.5, -3 below (a kink at y = 0.5, crossed at t = 0.5)."""
    def f(t, y):
        return (-1.0 if y[0] > 0.5 else -3.0,)
    traj = integrate_vector(f, 0.0, (1.0,), 0.6, rtol=1e-10, atol=1e-12,
                            kinks=(Kink("half", lambda t, y: y[0] - 0.5),))
    (crossing,) = traj.crossings
    assert crossing.name == "half" and crossing.sign == -1
    # located on the dense output of the step that straddled it, redone to end there: within
    # a few 1e-9 s (the stages of the straddling step saw both sides)
    assert crossing.time == pytest.approx(0.5, abs=1e-8)
    # piecewise linear, so exact if no step straddles the kink
    assert traj.y_end[0] == pytest.approx(0.5 - 3.0 * 0.1, abs=1e-8)
    assert any(abs(t0 - 0.5) < 1e-8 for t0 in traj.t0)  # a step starts on it


def test_a_stop_ends_the_run_where_it_is_reached():
    stop = Stop(StopReason.ZERO_MUSCLE_LENGTH, lambda t, y: -y[0])
    traj = integrate_vector(oscillator, 0.0, (1.0, 0.0), 5.0, rtol=1e-10, atol=1e-12,
                            stops=(stop,))
    assert traj.reason is StopReason.ZERO_MUSCLE_LENGTH and traj.stop is stop
    assert traj.t_end == pytest.approx(math.pi / 2, abs=1e-8)


def test_a_right_hand_side_that_leaves_its_domain_stops_the_run_there():
    """y' = 1 until y reaches 1, where the model has no speed: the run stops near t = 1."""
    def f(t, y):
        if y[0] >= 1.0:
            raise StateOutOfDomain
        return (1.0,)
    traj = integrate_vector(f, 0.0, (0.0,), 5.0)
    assert traj.reason is StopReason.DOMAIN
    assert traj.t_end == pytest.approx(1.0, abs=1e-6)


def test_a_breakpoint_is_a_step_end():
    """An input that jumps at t = 0.3: y' = 0 before, 1 after; exact with a step ending there."""
    def f(t, y):
        return (0.0 if t < 0.3 else 1.0, 0.0)
    traj = integrate_vector(f, 0.0, (0.0, 0.0), 1.0, breakpoints=(0.3,))
    assert traj.y_end[0] == pytest.approx(0.7, abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(st.lists(st.floats(-10.0, 10.0), min_size=9, max_size=9), st.floats(1e-6, 0.1))
def test_the_four_component_step_is_the_general_step(numbers, h):
    """The written-out step for four components (the joint's) gives the general step's stages,
    new state and error estimate, on a right-hand side that mixes the components."""
    y, k1, t = numbers[:4], numbers[4:8], numbers[8]

    def f(t, y):
        return (y[1] + 0.3 * t, -y[0] + y[3] ** 2 / 50.0, math.sin(y[2]) * y[1],
                y[0] - 2.0 * y[3] + t * t)

    k_general, y_general = vector._dopri(f, t, y, h, k1)
    k_four, y_four = vector._dopri4(f, t, y, h, k1)
    np.testing.assert_allclose(y_four, y_general, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(np.array(k_four), np.array(k_general), rtol=1e-12, atol=1e-12)
    atol = (1e-9, 1e-7, 1e-10, 1e-10)
    # the estimate is a difference of nearly equal stages: equal to rounding, which the step
    # controller (comparing it with 1) cannot tell apart
    assert vector._error4(k_four, y, y_four, h, 1e-7, atol) == pytest.approx(
        vector._error(k_general, y, y_general, h, 1e-7, atol), rel=1e-9, abs=1e-9)


@settings(max_examples=40, deadline=None)
@given(level=st.floats(0.9, 0.99999), frequency=st.floats(0.5, 3.0), n=st.sampled_from([2, 4]))
def test_a_stop_reached_and_left_inside_one_step_ends_the_run(level, frequency, n):
    """y0 = sin(w t) / w rises to 1/w and falls back (the other components stay put): a stop
    at ``level`` of that peak is reached and left within one step, found by the search of
    the stop's margin; the run ends where the exact y0 first reaches it."""
    w = 2.0 * math.pi * frequency
    peak = 1.0 / w
    threshold = level * peak
    traj = integrate_vector(lambda t, y: [math.cos(w * t)] + [0.0] * (n - 1), 0.0,
                            [0.0] * n, 2.0 / frequency,
                            stops=(Stop(StopReason.FORCE_LIMIT, lambda t, y: y[0] - threshold,
                                        0.5 * peak),))
    assert traj.reason is StopReason.FORCE_LIMIT, traj.t_end
    assert abs(math.sin(w * traj.t_end) / w - threshold) <= 1e-6 * peak
    assert traj.t_end <= math.pi / (2.0 * w)
