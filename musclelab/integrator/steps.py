"""The explicit steps on a scalar state, in pure Python (a few microseconds each).

:func:`dopri_step` (Dormand–Prince 5(4)) takes a step and returns the new state with a scaled
error estimate; :func:`dense_coefficients` gives its continuous extension; :func:`initial_step`
the first step size. The implicit steps are :mod:`.radau`'s.
"""

from __future__ import annotations

from .tableaux import A2, A3, A4, A5, A6, DENSE_P, B, C, E

#: The first step of a run, and after each breakpoint of its inputs, is this fraction of the
#: classic estimate (:func:`initial_step`).
START_FRACTION = 0.1

#: What a right-hand side raises for a state outside the model's domain (besides
#: :class:`musclelab.domain.StateOutOfDomain`, arithmetic that overflows).
ARITHMETIC_ERRORS = (OverflowError, ZeroDivisionError)


# The tableau's entries as names of their own: the step reads them as globals, not by index.
_C2, _C3, _C4, _C5 = C[1:5]
(_A21,), (_A31, _A32), (_A41, _A42, _A43) = A2, A3, A4
(_A51, _A52, _A53, _A54), (_A61, _A62, _A63, _A64, _A65) = A5, A6
_B1, _B3, _B4, _B5, _B6 = B[0], B[2], B[3], B[4], B[5]  # B[1] is 0
_E1, _E3, _E4, _E5, _E6, _E7 = E[0], E[2], E[3], E[4], E[5], E[6]  # E[1] is 0


def dopri_step(f, t, y, h, k1, rtol, atol):
    """One Dormand–Prince step: the stages, the new state, the scaled error and Hairer's
    estimate of ``h |df/dy|`` from the last two stages (both at ``t + h``)."""
    k2 = f(t + _C2 * h, y + h * _A21 * k1)
    k3 = f(t + _C3 * h, y + h * (_A31 * k1 + _A32 * k2))
    k4 = f(t + _C4 * h, y + h * (_A41 * k1 + _A42 * k2 + _A43 * k3))
    k5 = f(t + _C5 * h, y + h * (_A51 * k1 + _A52 * k2 + _A53 * k3 + _A54 * k4))
    y6 = y + h * (_A61 * k1 + _A62 * k2 + _A63 * k3 + _A64 * k4 + _A65 * k5)
    t_new = t + h
    k6 = f(t_new, y6)
    y_new = y + h * (_B1 * k1 + _B3 * k3 + _B4 * k4 + _B5 * k5 + _B6 * k6)
    k7 = f(t_new, y_new)
    err_abs = h * (_E1 * k1 + _E3 * k3 + _E4 * k4 + _E5 * k5 + _E6 * k6 + _E7 * k7)
    size, size_new = abs(y), abs(y_new)
    scale = atol + rtol * (size_new if size_new > size else size)  # max() without the call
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
