"""Coefficients of the two methods: Dormand–Prince 5(4) and Radau IIA of order 5.

Dormand–Prince 5(4) with its 4th-order continuous extension as in ``scipy.integrate.RK45``
(Hairer, Nørsett & Wanner, *Solving ODEs I*, §II.4–II.6). Radau IIA from Hairer & Wanner,
*Solving ODEs II*, §IV.5 and §IV.8 (the constants of Hairer's ``radau5.f``).
"""

from __future__ import annotations

# Dormand–Prince 5(4) tableau.
C = (0.0, 1 / 5, 3 / 10, 4 / 5, 8 / 9, 1.0, 1.0)
A2 = (1 / 5,)
A3 = (3 / 40, 9 / 40)
A4 = (44 / 45, -56 / 15, 32 / 9)
A5 = (19372 / 6561, -25360 / 2187, 64448 / 6561, -212 / 729)
A6 = (9017 / 3168, -355 / 33, 46732 / 5247, 49 / 176, -5103 / 18656)
B = (35 / 384, 0.0, 500 / 1113, 125 / 192, -2187 / 6784, 11 / 84)
#: Error estimate: 5th-order minus embedded 4th-order weights (stage 7 = FSAL stage).
E = (-71 / 57600, 0.0, 71 / 16695, -71 / 1920, 17253 / 339200, -22 / 525, 1 / 40)
#: Dense output: y(t0 + x h) = y0 + h * sum_j (sum_i k_i P[i][j]) x^(j+1).
DENSE_P = (
    (1.0, -8048581381 / 2820520608, 8663915743 / 2820520608, -12715105075 / 11282082432),
    (0.0, 0.0, 0.0, 0.0),
    (0.0, 131558114200 / 32700410799, -68118460800 / 10900136933, 87487479700 / 32700410799),
    (0.0, -1754552775 / 470086768, 14199869525 / 1410260304, -10690763975 / 1880347072),
    (0.0, 127303824393 / 49829197408, -318862633887 / 49829197408,
     701980252875 / 199316789632),
    (0.0, -282668133 / 205662961, 2019193451 / 616988883, -1453857185 / 822651844),
    (0.0, 40617522 / 29380423, -110615467 / 29380423, 69997945 / 29380423),
)

# Radau IIA of order 5 (Hairer & Wanner, *Solving ODEs II*, §IV.5 Table 5.6, §IV.8):
# z_i = h sum_j a_ij f(t + c_j h, y + z_j), y1 = y + z_3 (stiffly accurate).
_S6 = 6.0**0.5
RADAU_C = ((4.0 - _S6) / 10.0, (4.0 + _S6) / 10.0, 1.0)
RADAU_A = (((88.0 - 7.0 * _S6) / 360.0, (296.0 - 169.0 * _S6) / 1800.0,
            (-2.0 + 3.0 * _S6) / 225.0),
           ((296.0 + 169.0 * _S6) / 1800.0, (88.0 + 7.0 * _S6) / 360.0,
            (-2.0 - 3.0 * _S6) / 225.0),
           ((16.0 - _S6) / 36.0, (16.0 + _S6) / 36.0, 1.0 / 9.0))
#: The real eigenvalue of A^-1, and Hairer's embedded error estimate
#: err = (gamma/h - J)^-1 (f(t, y) + sum_i E_i z_i / h) (radau5.f's ESTRAD).
RADAU_GAMMA = 3.0 + 3.0 ** (2.0 / 3.0) - 3.0 ** (1.0 / 3.0)
RADAU_E = ((-13.0 - 7.0 * _S6) / 3.0, (-13.0 + 7.0 * _S6) / 3.0, -1.0 / 3.0)
#: The collocation polynomial y(t + x h) = y + sum_k (sum_i z_i P[i][k]) x^(k+1): the cubic
#: through (0, y) and (c_i, y + z_i).
RADAU_P = ((13.0 / 3.0 + 7.0 * _S6 / 3.0, -23.0 / 3.0 - 22.0 * _S6 / 3.0, 10.0 / 3.0 + 5.0 * _S6),
           (13.0 / 3.0 - 7.0 * _S6 / 3.0, -23.0 / 3.0 + 22.0 * _S6 / 3.0, 10.0 / 3.0 - 5.0 * _S6),
           (1.0 / 3.0, -8.0 / 3.0, 10.0 / 3.0))
