"""Radau IIA of order 5 on a scalar state, with full Newton iterations.

The stage equations ``z_i = h sum_j a_ij f(t + c_j h, y + z_j)`` (Hairer & Wanner, *Solving
ODEs II*, §IV.8) are solved by Newton's method with each stage's own derivative
``J_i = df/dy(t + c_i h, y + z_i)``::

    (I - h A diag(J_1, J_2, J_3)) dz = h A F(z) - z,

a 3×3 linear system (Cramer's rule). For a scalar state the derivatives cost little, and full
Newton converges where the right-hand side changes much within a step (the elastic Hill model
near its singularity, where ``df/dy`` changes several times over a step), where radau5.f's
simplified Newton (one derivative per step) holds the step short. The rest is radau5.f's:
the convergence control (rate ``theta``; converged when ``theta / (1 - theta) |dz|`` is below
``newton_tol`` times the tolerance, failed where ``theta`` nears 1 or after MAX_ITERATIONS;
without radau5.f's test of a linear rate too slow to converge in time, which refuses the
quadratic first iterations of full Newton), Hairer's embedded error estimate, refined by one
evaluation after a rejection, Gustafsson's predictive step-size controller, and the last
step's collocation polynomial, extrapolated, as the start of the iterations.

The dense output is the collocation polynomial, the cubic through ``(0, y)`` and
``(c_i, y + z_i)``. Its error, O(h^4) where the step's end is O(h^6), is estimated by its
distance at the midpoint to the cubic Hermite interpolant through ``(y, f(t, y))`` and
``(y_new, f(t + h, y_new))`` (which is the less accurate of the two), and the larger of this
and Hairer's estimate controls the step: on a scalar problem Hairer's estimate, filtered by
``(1 - h gamma0 J)^-1``, shows little of the error between the step's ends.
"""

from __future__ import annotations

from ..domain import StateOutOfDomain
from .steps import ARITHMETIC_ERRORS
from .tableaux import RADAU_A, RADAU_C, RADAU_E, RADAU_GAMMA, RADAU_P

#: Newton iterations per step at most, and radau5.f's step-size bounds and safety factor.
MAX_ITERATIONS = 7
MIN_FACTOR, MAX_FACTOR, SAFETY = 0.2, 8.0, 0.9
#: What an iterate raises outside the model's domain: the iterations failed, not the step.
ITERATE_ERRORS = (StateOutOfDomain, *ARITHMETIC_ERRORS)
_EPS = 2.220446049250313e-16


class NoConvergence(Exception):
    """The Newton iterations of a step failed (diverged, did not converge in MAX_ITERATIONS, or
    an iterate left the domain) after ``calls`` evaluations of ``f``: the step is retried
    shorter."""

    def __init__(self, calls: int):
        super().__init__(calls)
        self.calls = calls


class Radau:
    """Radau IIA steps with what they carry from one step to the next: the last accepted
    step's collocation polynomial (the next iterations' start), the Newton rate and the last
    error and length (the step-size controller).

    :meth:`step` tries a step; :meth:`accepted` commits it and :meth:`rejected` retries it
    (each gives the next step's length over this one's); :meth:`restart` forgets the past
    (an input jumped).
    """

    __slots__ = ("rtol", "atol", "newton_tol", "eta", "iterations", "last", "h_old",
                 "err_old", "refine", "_try", "_j0")

    def __init__(self, rtol: float, atol: float):
        self.rtol, self.atol = rtol, atol
        self.newton_tol = max(10.0 * _EPS / rtol, min(0.03, rtol**0.5))
        self.iterations = 0
        self._try = self._j0 = None
        self.restart()

    def restart(self) -> None:
        """Forget the steps so far."""
        self.eta = 1.0
        self.last = None  # (end time, length, start state, dense coefficients)
        self.h_old = self.err_old = None
        self.refine = True  # the first step's error estimate is refined when it fails

    def _start(self, t, y, h, f0):
        """The iterations' start: the last step's polynomial extrapolated, or Euler's."""
        c1, c2, _ = RADAU_C
        last = self.last
        if last is None or last[0] != t:
            return c1 * h * f0, c2 * h * f0, h * f0
        _, h0, y0, (q0, q1, q2, _) = last
        out = []
        for c in (c1, c2, 1.0):
            x = 1.0 + c * h / h0
            out.append(y0 + h0 * x * (q0 + x * (q1 + x * q2)) - y)
        return out

    def step(self, f, jac, f_and_jac, t, y, h, f0):
        """A step of length ``h`` from ``(t, y)`` (``f0 = f(t, y)``; ``f_and_jac(t, y)`` gives
        ``f`` and ``df/dy`` at once, for the iterations): the new state, the scaled
        error, the dense coefficients, ``h |df/dy(t, y)|``, ``f(t + h, y_new)`` and the
        evaluations of ``f`` taken. Raises :class:`NoConvergence`."""
        (a11, a12, a13), (a21, a22, a23), (a31, a32, a33) = RADAU_A
        c1, c2, _ = RADAU_C
        t1, t2, t3 = t + c1 * h, t + c2 * h, t + h
        if self.last is None or self.last[0] != t:  # a fresh start: no history
            self.h_old = self.err_old = None
            self.refine = True
        z1, z2, z3 = self._start(t, y, h, f0)
        scale = self.atol + self.rtol * abs(y)
        tol = self.newton_tol
        eta = max(self.eta, _EPS) ** 0.8
        old = None
        calls = 0
        converged = False
        iterations = 0
        while iterations < MAX_ITERATIONS:
            iterations += 1
            try:
                F1, J1 = f_and_jac(t1, y + z1)
                F2, J2 = f_and_jac(t2, y + z2)
                F3, J3 = f_and_jac(t3, y + z3)
                calls += 3
                hJ1, hJ2, hJ3 = h * J1, h * J2, h * J3
                r1 = h * (a11 * F1 + a12 * F2 + a13 * F3) - z1
                r2 = h * (a21 * F1 + a22 * F2 + a23 * F3) - z2
                r3 = h * (a31 * F1 + a32 * F2 + a33 * F3) - z3
                m11, m12, m13 = 1.0 - a11 * hJ1, -a12 * hJ2, -a13 * hJ3
                m21, m22, m23 = -a21 * hJ1, 1.0 - a22 * hJ2, -a23 * hJ3
                m31, m32, m33 = -a31 * hJ1, -a32 * hJ2, 1.0 - a33 * hJ3
                c11, c12, c13 = m22 * m33 - m23 * m32, m23 * m31 - m21 * m33, \
                    m21 * m32 - m22 * m31
                inv = 1.0 / (m11 * c11 + m12 * c12 + m13 * c13)
                d1 = (c11 * r1 + (m13 * m32 - m12 * m33) * r2 + (m12 * m23 - m13 * m22) * r3) * inv
                d2 = (c12 * r1 + (m11 * m33 - m13 * m31) * r2 + (m13 * m21 - m11 * m23) * r3) * inv
                d3 = (c13 * r1 + (m12 * m31 - m11 * m32) * r2 + (m11 * m22 - m12 * m21) * r3) * inv
            except ITERATE_ERRORS:
                break
            size = ((d1 * d1 + d2 * d2 + d3 * d3) / 3.0) ** 0.5 / scale
            if old is not None:
                theta = size / old
                if not theta < 0.99:
                    break  # diverging
                eta = theta / (1.0 - theta)
            z1, z2, z3 = z1 + d1, z2 + d2, z3 + d3
            if eta * size <= tol or size == 0.0:
                converged = True
                break
            old = max(size, _EPS)
        self.iterations = iterations
        self.eta = eta
        if not converged:
            raise NoConvergence(calls)
        y_new = y + z3
        j0 = self._j0
        if j0 is None or j0[0] != t or j0[1] != y:
            j0 = self._j0 = (t, y, jac(t, y))
        J0 = j0[2]
        e1, e2, e3 = RADAU_E
        ze = (e1 * z1 + e2 * z2 + e3 * z3) / h
        pivot = 1.0 / (RADAU_GAMMA / h - J0)
        err_abs = (f0 + ze) * pivot
        scale = self.atol + self.rtol * max(abs(y), abs(y_new))
        err = abs(err_abs) / scale
        if err > 1.0 and self.refine:
            try:
                err = abs((f(t, y + err_abs) + ze) * pivot) / scale
            except ITERATE_ERRORS:
                pass
            calls += 1
        (p11, p12, p13), (p21, p22, p23), (p31, p32, p33) = RADAU_P
        inv_h = 1.0 / h
        q0, q1, q2 = ((z1 * p11 + z2 * p21 + z3 * p31) * inv_h,
                      (z1 * p12 + z2 * p22 + z3 * p32) * inv_h,
                      (z1 * p13 + z2 * p23 + z3 * p33) * inv_h)
        f1 = f(t3, y_new)
        # the dense output's error: the collocation polynomial against the cubic Hermite
        # interpolant through (y, f0) and (y_new, f1), at the midpoint
        gap = 0.5 * h * (q0 + 0.5 * (q1 + 0.5 * q2)) - 0.5 * z3 - 0.125 * h * (f0 - f1)
        err = max(err, abs(gap) / scale)
        q = (q0, q1, q2, 0.0)
        self._try = (h, y, q)
        return y_new, err, q, h * abs(J0), f1, calls + 1

    def accepted(self, t_end: float, err: float) -> float:
        """The step last tried is accepted and ends at ``t_end``: the next step's length
        over its own (radau5.f: a safety factor lowered by the Newton iterations taken, and
        Gustafsson's prediction from the last two errors)."""
        h, y, q = self._try
        quot = self._quotient(err)
        if self.h_old is not None:
            predicted = (self.h_old / h) * (err * err / self.err_old) ** 0.25 / SAFETY
            quot = max(quot, 1.0 / MAX_FACTOR, min(1.0 / MIN_FACTOR, predicted))
        self.last = (t_end, h, y, q)
        self.h_old, self.err_old = h, max(1e-2, err)
        self.refine = False
        return 1.0 / quot

    def rejected(self, err: float) -> float:
        """The step last tried is rejected with the scaled error ``err`` (None: its
        iterations failed): the retried step's length over its own."""
        self.refine = True
        return 0.5 if err is None else 1.0 / self._quotient(err)

    def _quotient(self, err: float) -> float:
        safety = min(SAFETY, SAFETY * (1 + 2 * MAX_ITERATIONS)
                     / (self.iterations + 2 * MAX_ITERATIONS))
        return max(1.0 / MAX_FACTOR, min(1.0 / MIN_FACTOR, err**0.25 / safety))
