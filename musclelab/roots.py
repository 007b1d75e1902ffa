"""Brent's method for a root of a scalar function in a bracket, and a golden-section search
for a minimum, in pure Python.

The algorithm of ``scipy.optimize.brentq`` (Brent 1973, *Algorithms for Minimization without
Derivatives*, ch. 4; scipy's ``brentq.c``) written out, so that the solver needs no
``scipy.optimize`` (half a second to import) for its handful of roots per run: equilibria,
event times, the passive equilibrium, the singular length. ``tests/test_roots.py`` compares it
with scipy's.
"""

from __future__ import annotations

import math

#: The golden section's ratio, (sqrt 5 - 1) / 2.
GOLDEN = 0.6180339887498949
#: scipy's default relative tolerance, 4 machine epsilons.
RTOL = 4.0 * 2.220446049250313e-16
MAX_ITERATIONS = 100


class NoBracket(ValueError):
    """``f(a)`` and ``f(b)`` have the same sign: no root is bracketed."""


def brentq(f, a: float, b: float, *, xtol: float = 2e-12, rtol: float = RTOL,
           maxiter: int = MAX_ITERATIONS) -> float:
    """A root of ``f`` in ``[a, b]``, where ``f(a)`` and ``f(b)`` differ in sign.

    Parameters
    ----------
    f : callable
        A continuous function of one float.
    a, b : float
        The bracket.
    xtol, rtol : float
        The root is returned within ``xtol + rtol |x|`` (as scipy's brentq).
    maxiter : int
        Most iterations; the last estimate is returned after them.

    Returns
    -------
    float
        The root.

    Raises
    ------
    NoBracket
        ``f(a)`` and ``f(b)`` have the same sign (a ValueError).
    """
    x_pre, x_cur = float(a), float(b)
    f_pre, f_cur = f(x_pre), f(x_cur)
    if f_pre == 0.0:
        return x_pre
    if f_cur == 0.0:
        return x_cur
    if math.copysign(1.0, f_pre) == math.copysign(1.0, f_cur):
        raise NoBracket(f"f(a) = {f_pre:.6g} and f(b) = {f_cur:.6g} have the same sign: no "
                        f"root is bracketed in [{a:.6g}, {b:.6g}]")
    x_blk = f_blk = s_pre = s_cur = 0.0
    for _ in range(maxiter):
        if f_pre != 0.0 and f_cur != 0.0 and \
                math.copysign(1.0, f_pre) != math.copysign(1.0, f_cur):
            x_blk, f_blk = x_pre, f_pre
            s_pre = s_cur = x_cur - x_pre
        if abs(f_blk) < abs(f_cur):
            x_pre, x_cur, x_blk = x_cur, x_blk, x_cur
            f_pre, f_cur, f_blk = f_cur, f_blk, f_cur
        delta = 0.5 * (xtol + rtol * abs(x_cur))
        s_bis = 0.5 * (x_blk - x_cur)
        if f_cur == 0.0 or abs(s_bis) < delta:
            return x_cur
        if abs(s_pre) > delta and abs(f_cur) < abs(f_pre):
            if x_pre == x_blk:  # secant
                den = f_cur - f_pre
                s_try = -f_cur * (x_cur - x_pre) / den if den else math.inf
            else:  # inverse quadratic extrapolation
                d_pre = (f_pre - f_cur) / (x_pre - x_cur)
                d_blk = (f_blk - f_cur) / (x_blk - x_cur)
                den = d_blk * d_pre * (f_blk - f_pre)
                # a zero divisor: no step to try (in C it gives inf or nan, and a bisection)
                s_try = -f_cur * (f_blk * d_blk - f_pre * d_pre) / den if den else math.inf
            if 2.0 * abs(s_try) < min(abs(s_pre), 3.0 * abs(s_bis) - delta):
                s_pre, s_cur = s_cur, s_try  # a good short step
            else:
                s_pre = s_cur = s_bis
        else:
            s_pre = s_cur = s_bis
        x_pre, f_pre = x_cur, f_cur
        x_cur += s_cur if abs(s_cur) > delta else (delta if s_bis > 0.0 else -delta)
        f_cur = f(x_cur)
    return x_cur


def golden_minimum(fun, lo: float, hi: float, xtol: float = 1e-8) -> tuple[float, float]:
    """Minimum of a unimodal ``fun`` on ``[lo, hi]`` by golden-section search, to a bracket
    narrower than ``xtol``: ``(x, fun(x))`` at the bracket's middle."""
    r = GOLDEN
    a, b = lo, hi
    c, d = b - r * (b - a), a + r * (b - a)
    fc, fd = fun(c), fun(d)
    while b - a > xtol:
        if fc < fd:
            b, d, fd = d, c, fc
            c = b - r * (b - a)
            fc = fun(c)
        else:
            a, c, fc = c, d, fd
            d = a + r * (b - a)
            fd = fun(d)
    x = 0.5 * (a + b)
    return x, fun(x)
