"""The rigid-tendon model's balance solver (musclelab/continuation.py, model.md §9).

Newton's method on many times at once must reach the balance's root from the starts the
continuation gives it (the previous time's solution), also where Newton's plain step goes
astray: from beyond the tendon's kink on a stiff tendon's flat toe, from far below the root
on a stiff tendon's steep side, and on the descending limb of fL where the balance rises
with the length. The roots are checked against Brent's method on
tests/independent.py's formulas. And in a rest interval (every force zero: any muscle length
solves the balance) the model's own assumption, a tendon rigid in speed, picks the length.
"""

from __future__ import annotations

import dataclasses

import independent as ind
import numpy as np
import pytest
from scipy.optimize import brentq

import musclelab as ml
from musclelab.continuation import Balance, newton
from musclelab.curves import curves_for

# two parameter sets a student reaches with the parameter sliders (bench_solver.py's sweep
# drew them): a stiff tibialis tendon, and a soleus whose fL falls steeply past LM_opt
STIFF_TENDON = dataclasses.replace(
    ml.tibialis_anterior(), max_isometric_force=2775.554890338054,
    min_muscle_length=0.030837764366998924, optimal_muscle_length=0.11170856411508179,
    max_muscle_length=0.21773149178218665, resting_muscle_length=0.14573408069293706,
    tendon_slack_length=0.13263398134566032, tendon_strain_at_max_force=0.07284123731076363,
    tendon_shape=9.035159869528448, pe_c1=27.74818134497937, pe_c2=1.050036464529965)
STEEP_FL = dataclasses.replace(
    ml.preset("soleus (Delp 1990)"), max_isometric_force=766.1998825728236,
    min_muscle_length=0.07844911938131037, optimal_muscle_length=0.12824017106167407,
    max_muscle_length=0.18491521813386225, resting_muscle_length=0.17173941776669666,
    tendon_slack_length=0.4530804173546351, tendon_strain_at_max_force=0.1395827341417392,
    tendon_shape=9.005315897100363, pe_c1=18.720902547062046, pe_c2=0.44841776842119163)
# a gastrocnemius with a longer tendon slack length (the sweep's slowest rigid-Hill runs): a
# stretch's first solution is far below the later times' roots, on the tendon's steep side
LONG_SLACK = dataclasses.replace(ml.gastrocnemius_medialis(),
                                 tendon_slack_length=0.07713099160561916)


def independent_root(p, L, c, lo, hi):
    """The root of FT(L - LM) - FPE(LM) - c fL(LM) in (lo, hi), by Brent's method."""
    P = ind.numbers_of(p)

    def g(lm):
        return ind.ft(L - lm, P) - ind.fpe(lm, P) - c * ind.fl(lm, P)

    return brentq(g, lo, hi, xtol=1e-15)


@pytest.mark.parametrize("p, L, c, start, bracket, iterations", [
    # beyond the kink (the tendon slack at the start): Newton's step at the kink, where
    # the tendon's toe is flat, went back out to the slack side time after time
    (STIFF_TENDON, 0.2553, 150.0, 0.12848, (0.09, 0.1227), 8),
    # just past L0M on a steep fL: the balance rises with the length below L0M, and
    # Newton's step there led away from the root (a cycle of four lengths)
    (STEEP_FL, 0.6519901899451758, 92.43366815898935, 0.17180481511732734, (0.16, 0.1705),
     15),
    # 5 to 8 mm short of the root with the tendon pulling 4 to 40 times F0M: Newton's step on
    # the balance crept down the tendon's exponential about a millimetre per step (9 and
    # more than 15 steps); in the tendon's length its logarithm leaves a few
    (LONG_SLACK, 0.10841332793133379, 437.0824161919606, 0.025307076355715698,
     (0.0253, 0.035), 5),
    (LONG_SLACK, 0.12207520230935565, 111.70508157245325, 0.029444299080438382,
     (0.035, 0.05), 8),
])
def test_newton_reaches_the_root_where_its_plain_step_goes_astray(p, L, c, start, bracket,
                                                                  iterations):
    root = independent_root(p, L, c, *bracket)
    x, converged = newton(Balance(curves_for(p)), np.full(3, L), np.full(3, c),
                          np.full(3, start), iterations=iterations)
    assert converged.all()
    np.testing.assert_allclose(x, root, atol=1e-9)


def test_at_rest_the_tendon_keeps_its_length_and_the_muscle_moves_with_L():
    """No activation and a tendon going slack as L shortens: every force is zero, so the
    balance holds at any muscle length; the tendon, rigid in speed, keeps the length it had
    when the forces vanished, and LM = L - LT follows the total length's shortening."""
    p = ml.soleus()
    L = ml.exponential_length(0.4349, 0.38, 20.0)
    res = ml.simulate(ml.Generic(L, 0.0), p, duration=0.5, samples=201, model="rigid_hill")
    assert res.ok, res.message
    rest = ((res.tendon_force <= 1e-9 * p.max_isometric_force)
            & (res.muscle_length < p.resting_muscle_length))
    assert rest.sum() > 100
    first = int(np.flatnonzero(rest)[0])
    inside = rest & (np.arange(rest.size) >= first)
    np.testing.assert_allclose(res.tendon_length[inside], res.tendon_length[first],
                               atol=1e-12)
    assert res.muscle_length[-1] < res.muscle_length[first] - 0.02  # it moved with L
