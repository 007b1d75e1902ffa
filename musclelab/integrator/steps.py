"""One step of each method, on a scalar state, in pure Python (a few microseconds each).

:func:`dopri_step` (Dormand–Prince 5(4)) and :func:`rosenbrock_step` (RODAS4) take a step and
return the new state with a scaled error estimate; :func:`dense_coefficients` gives a
Dormand–Prince step's continuous extension; :func:`initial_step` the first step size.
"""

from __future__ import annotations

import math

from .tableaux import A2, A3, A4, A5, A6, DENSE_P, R_A, R_C, R_D, R_GAMMA, R_H, R_TIME, B, C, E

#: The first step of a run, and after each breakpoint of its inputs, is this fraction of the
#: classic estimate (:func:`initial_step`).
START_FRACTION = 0.1

#: What a right-hand side raises for a state outside the model's domain (besides
#: :class:`musclelab.domain.StateOutOfDomain`, arithmetic that overflows).
ARITHMETIC_ERRORS = (OverflowError, ZeroDivisionError)


def dopri_step(f, t, y, h, k1, rtol, atol):
    """One Dormand–Prince step: the stages, the new state, the scaled error and Hairer's
    estimate of ``h |df/dy|`` from the last two stages (both at ``t + h``)."""
    a2, a3, a4, a5, a6 = A2, A3, A4, A5, A6
    k2 = f(t + C[1] * h, y + h * a2[0] * k1)
    k3 = f(t + C[2] * h, y + h * (a3[0] * k1 + a3[1] * k2))
    k4 = f(t + C[3] * h, y + h * (a4[0] * k1 + a4[1] * k2 + a4[2] * k3))
    k5 = f(t + C[4] * h, y + h * (a5[0] * k1 + a5[1] * k2 + a5[2] * k3 + a5[3] * k4))
    y6 = y + h * (a6[0] * k1 + a6[1] * k2 + a6[2] * k3 + a6[3] * k4 + a6[4] * k5)
    k6 = f(t + h, y6)
    b = B
    y_new = y + h * (b[0] * k1 + b[2] * k3 + b[3] * k4 + b[4] * k5 + b[5] * k6)
    k7 = f(t + h, y_new)
    e = E
    err_abs = h * (e[0] * k1 + e[2] * k3 + e[3] * k4 + e[4] * k5 + e[5] * k6 + e[6] * k7)
    scale = atol + rtol * max(abs(y), abs(y_new))
    dy = y_new - y6
    h_lambda = abs(h * (k7 - k6) / dy) if dy != 0.0 else 0.0
    return (k1, k2, k3, k4, k5, k6, k7), y_new, abs(err_abs) / scale, h_lambda


def dense_coefficients(k):
    """Dormand–Prince ``q_j = sum_i k_i P[i][j]``, unrolled (stage 2 has zero weights)."""
    k1, _, k3, k4, k5, k6, k7 = k
    P1, P3, P4, P5, P6, P7 = (DENSE_P[i] for i in (0, 2, 3, 4, 5, 6))
    return [k1 * P1[j] + k3 * P3[j] + k4 * P4[j] + k5 * P5[j] + k6 * P6[j] + k7 * P7[j]
            for j in range(4)]


def dense_value(y0, h, q, x):
    """Dense output at fraction ``x`` of a step, from its coefficients ``q``."""
    return y0 + h * x * (q[0] + x * (q[1] + x * (q[2] + x * q[3])))


def rosenbrock_step(f, jac, t, y, h, f0, rtol, atol):
    """One RODAS4 step: the new state, the scaled error, the dense coefficients, ``h |df/dy|``
    and ``f(t + h, y_new)``. For a scalar state each linear solve is one division."""
    J = jac(t, y)
    delta = math.sqrt(2.2e-16 * max(1e-5, abs(t)))
    f_t = (f(t + delta, y) - f0) / delta
    w = 1.0 / (1.0 / (R_GAMMA * h) - J)  # the scalar (1/(gamma h) - J)^-1
    A, Cc, c, d = R_A, R_C, R_TIME, R_D
    u1 = w * (f0 + h * d[0] * f_t)
    u2 = w * (f(t + c[1] * h, y + A[0][0] * u1) + h * d[1] * f_t + Cc[0][0] / h * u1)
    u3 = w * (f(t + c[2] * h, y + A[1][0] * u1 + A[1][1] * u2) + h * d[2] * f_t
              + (Cc[1][0] * u1 + Cc[1][1] * u2) / h)
    u4 = w * (f(t + c[3] * h, y + A[2][0] * u1 + A[2][1] * u2 + A[2][2] * u3) + h * d[3] * f_t
              + (Cc[2][0] * u1 + Cc[2][1] * u2 + Cc[2][2] * u3) / h)
    y5 = y + A[3][0] * u1 + A[3][1] * u2 + A[3][2] * u3 + A[3][3] * u4
    u5 = w * (f(t + h, y5) + (Cc[3][0] * u1 + Cc[3][1] * u2 + Cc[3][2] * u3 + Cc[3][3] * u4) / h)
    y6 = y5 + u5
    u6 = w * (f(t + h, y6) + (Cc[4][0] * u1 + Cc[4][1] * u2 + Cc[4][2] * u3 + Cc[4][3] * u4
                              + Cc[4][4] * u5) / h)
    y_new = y6 + u6
    scale = atol + rtol * max(abs(y), abs(y_new))
    # Dense output: RODAS4's own 3rd-order interpolant is y + x (dy + (1 - x) (K1 + x K2)),
    # K = H u. In the moderately stiff regime (h |df/dy| of a few) it is off by ten times more
    # than the cubic Hermite interpolant through (y, f0) and (y_new, f1), which is what the
    # samples are drawn from; the two midpoints' difference estimates the interpolation error,
    # and the larger of it and u6 controls the step.
    f1 = f(t + h, y_new)
    H1, H2 = R_H
    u = (u1, u2, u3, u4, u5)
    K1 = sum(a * b for a, b in zip(H1, u))
    K2 = sum(a * b for a, b in zip(H2, u))
    delta_y = y_new - y
    mid_rodas = y + 0.5 * (delta_y + 0.5 * (K1 + 0.5 * K2))
    # Hermite: y + h x (f0 + x (3 s - 2 f0 - f1) + x^2 (f0 + f1 - 2 s)), s = (y_new - y) / h
    slope = delta_y / h
    q = (f0, 3.0 * slope - 2.0 * f0 - f1, f0 + f1 - 2.0 * slope, 0.0)
    mid_hermite = y + 0.5 * h * (q[0] + 0.5 * (q[1] + 0.5 * q[2]))
    err = max(abs(u6), abs(mid_rodas - mid_hermite)) / scale
    return y_new, err, q, h * abs(J), f1


def initial_step(f, t, y, f0, span, rtol, atol, domain_errors):
    """Starting step size (Hairer, Nørsett & Wanner, Solving ODEs I, §II.4) times
    START_FRACTION, and the right-hand-side evaluations it took: from rest a muscle can be at
    its fastest at once (the speed jumps to -vmax as the activation does), and over a step of
    Hairer's size the embedded error estimate can then be a thousand times too small (its
    asymptotic regime starts below)."""
    scale = atol + rtol * abs(y)
    d0, d1 = abs(y) / scale, abs(f0) / scale
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, span)
    try:
        f1 = f(t + h0, y + h0 * f0)
    except domain_errors:
        return h0 * 0.01, 1
    d2 = abs(f1 - f0) / scale / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.2
    return min(START_FRACTION * min(100 * h0, h1), span), 1
