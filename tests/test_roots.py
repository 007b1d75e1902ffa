"""Brent's method (musclelab.roots) against scipy's brentq, whose algorithm it writes out."""

from __future__ import annotations

import math

import pytest
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.optimize import brentq as scipy_brentq

from musclelab.roots import NoBracket, brentq

coefficients = st.floats(-10.0, 10.0, allow_nan=False)


@given(st.lists(coefficients, min_size=4, max_size=4))
def test_the_same_root_as_scipy(c):
    def f(x):
        return c[0] + c[1] * x + c[2] * x**3 + math.sin(3.0 * c[3] * x)

    assume(f(-3.0) * f(3.0) < 0.0)
    assert brentq(f, -3.0, 3.0, xtol=1e-13) == pytest.approx(
        scipy_brentq(f, -3.0, 3.0, xtol=1e-13), abs=2e-13)


@given(st.lists(st.floats(-1.0, 1.0, allow_nan=False), min_size=4, max_size=4),
       st.floats(0.01, 1.0))
def test_a_flat_cubic_finds_its_root(c, h):
    """Cubics of a sampled profile's interval, whose values can coincide so that the inverse
    quadratic step divides by zero (scipy's C code then bisects; a ZeroDivisionError once
    escaped here)."""
    def f(x):
        return ((c[0] * x + c[1]) * x + c[2]) * x + c[3]

    assume(f(0.0) * f(h) < 0.0)
    r = brentq(f, 0.0, h, xtol=1e-15)
    assert 0.0 <= r <= h and abs(f(r)) <= 1e-12 * (1.0 + sum(abs(v) for v in c))


def test_a_root_at_the_end_of_the_bracket_and_no_bracket():
    assert brentq(lambda x: x - 1.0, 0.0, 1.0) == 1.0
    with pytest.raises(NoBracket, match="have the same sign"):
        brentq(lambda x: x * x + 1.0, -1.0, 1.0)
