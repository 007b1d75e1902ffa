"""An independent statement of the model (model.md §3–§6) and a tight-tolerance solve of it.

Written from model.md alone, sharing no code with musclelab, so that tests compare the package
against a second implementation: scipy's DOP853 at rtol = 1e-11 on a plain numpy right-hand side.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

# Generic soleus, model.md §3.
F0M, LM_MIN, LM_OPT, LM_MAX, L0M = 2830.0, 0.02, 0.04, 0.06, 0.048
LST, EPS0, J, C1, C2, TWITCH = 0.375, 0.053, 3.0, 15.0, 1.5, 10.0
VMAX = TWITCH * LM_OPT
A, B = 0.25 * F0M, 0.25 * VMAX
L0T = LST * (1 + EPS0)
SIGMA = (LM_MAX - LM_OPT) / np.sqrt(2 * np.log(100.0))

TIGHT_RTOL, TIGHT_ATOL = 1e-11, 1e-14


def fl(lm):
    return np.exp(-((lm - LM_OPT) ** 2) / (2 * SIGMA**2))


def fpe(lm):
    lam = lm / L0M
    return np.where(lm > L0M, 2 * C1 * lam / L0M * (lam**2 - 1) * np.exp(C2 * (lam**2 - 1) ** 2),
                    0.0)


def ft(lt):
    return np.where(lt > LST, F0M / (np.e**J - 1) * (np.exp(J * (lt - LST) / (L0T - LST)) - 1),
                    0.0)


def lt_of_force(f):
    return LST + (L0T - LST) / J * np.log(f * (np.e**J - 1) / F0M + 1)


def speed(tendon_force, lm, phi):
    tau = tendon_force - fpe(lm)
    return B * (tau - phi * F0M * fl(lm)) / (tau + A)


def tight_solve(kind, value, lm0, phi=1.0, t_end=1.0, samples=1001, length=None):
    """Muscle length at ``samples`` times for an isometric (value = L), isotonic (value = F)
    or generic (``length`` = callable L(t)) experiment with constant activation ``phi``."""

    def rhs(t, y):
        lm = y[0]
        if kind == "isometric":
            f = ft(value - lm)
        elif kind == "isotonic":
            f = value
        else:
            f = ft(length(t) - lm)
        return [float(speed(f, lm, phi))]

    t = np.linspace(0, t_end, samples)
    sol = solve_ivp(rhs, (0, t_end), [lm0], method="DOP853", t_eval=t, rtol=TIGHT_RTOL,
                    atol=TIGHT_ATOL)
    assert sol.success, sol.message
    return t, sol.y[0]
