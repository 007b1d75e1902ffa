"""Hill's force–velocity curve recreated from quick releases (ml.force_velocity).

Checked against this suite's own statement of the model (tests/independent.py, written from
model.md alone): the state the hold leaves against a tight isometric solve; every release's
speed against the law's relation at that state, dLM/dt = b (tau - tau0) / (tau + a) with
tau = F - FPE(LM) and tau0 = phi F0M fL(LM) (model.md §5, §6), and the elastic-Hill model's
against its own (a phi fL for a, §9); where phi fL = 1 and FPE = 0, Hill's hyperbola
(F + a)(v + b) = (F0M + a) b itself; where phi fL < 1, the two curves part the way the
formulas say. Then the refusals in words.
"""

from __future__ import annotations

import math

import independent as ind
import numpy as np
import pytest
from hypothesis import assume, given
from hypothesis import settings as hypothesis_settings
from hypothesis import strategies as st
from strategies import parameter_sets

import musclelab as ml

L_HELD = 0.4349  # the soleus near LT0 + LM_opt
#: The speeds against the independent relation at the package's own state at the release:
#: the measure is the formulation's speed at that state, to rounding.
SPEED_RTOL, SPEED_ATOL = 1e-9, 1e-12
#: The same for any parameter set: fL's least-squares fit of an asymmetric set agrees with
#: this suite's to about 1e-6.
FIT_RTOL = 1e-5


def phi_at(activation, t):
    return float(activation) if isinstance(activation, (int, float)) else activation.scalar(t)


def law(F, LM, phi, P):
    """model.md §6: v = b (tau - tau0) / (tau + a), tau = F - FPE(LM), tau0 = phi F0M fL(LM)."""
    tau = F - ind.fpe(LM, P)
    return P.B * (tau - phi * P.F0M * ind.fl(LM, P)) / (tau + P.A)


def elastic_hill(F, LM, phi, P):
    """model.md §9: v = b (tau - tau0) / (tau + a phi fL)."""
    tau = F - ind.fpe(LM, P)
    phi_fl = phi * ind.fl(LM, P)
    with np.errstate(invalid="ignore", divide="ignore"):  # phi fL = 0: no speed at all
        return P.B * (tau - phi_fl * P.F0M) / (tau + P.A * phi_fl)


def hyperbola(F, P):
    """Hill (1938): (F + a)(v + b) = (F0 + a) b with v = -dLM/dt, solved for dLM/dt."""
    return -((P.F0M + P.A) * P.B / (F + P.A) - P.B)


@pytest.mark.parametrize(("LM0", "tr", "activation"), [
    (0.040, 0.3, 1.0), (0.030, 0.2, 1.0), (0.045, 0.4, 0.5), (0.040, 0.0, 1.0),
    (0.040, 0.5, ml.ramp_activation(0.0, 0.2, 0.8, initial=0.2))])
def test_each_release_is_the_laws_speed_at_the_state_the_hold_leaves(LM0, tr, activation):
    p = ml.soleus()
    fv = ml.force_velocity(p, L_HELD, LM0, tr, activation=activation)
    assert fv.refused == ()
    # the hold, solved independently (tight DOP853 on model.md's equations)
    if tr == 0.0:
        LM = LM0
    else:
        phi_fn, breakpoints = ind._activation_of(activation)
        _, lm = ind.tight_solve("isometric", L_HELD, LM0, phi_fn, t_end=tr, samples=2,
                                breakpoints=breakpoints)
        LM = float(lm[-1])
    assert fv.muscle_length_at_release == pytest.approx(LM, abs=2e-6)
    assert fv.force_before_release == pytest.approx(ind.ft(L_HELD - LM), rel=1e-4, abs=1e-6)
    phi = phi_at(activation, tr)
    assert fv.activation_at_release == pytest.approx(phi, rel=1e-12)
    assert fv.force_length_factor == pytest.approx(ind.fl(LM), rel=1e-4)
    assert fv.passive_force == pytest.approx(ind.fpe(LM), abs=1e-3)
    # 50 loads from 0 to 1.25 times the isometric force FPE + phi F0M fL at the release
    isometric = float(ind.fpe(LM) + phi * ind.F0M * ind.fl(LM))
    assert fv.load.size == 50 and fv.load[0] == 0.0
    assert fv.load[-1] == pytest.approx(1.25 * isometric, rel=1e-4)
    assert fv.isometric_force == pytest.approx(isometric, rel=1e-4)
    assert np.all(np.diff(fv.load) > 0)
    # the speeds: the law's relation at the state, and the elastic-Hill model's
    LMr = fv.muscle_length_at_release
    assert np.allclose(fv.release_speed, law(fv.load, LMr, phi, ind.SOLEUS),
                       rtol=SPEED_RTOL, atol=SPEED_ATOL)
    # the elastic-Hill model's releases start from its own hold
    if tr == 0.0:
        LM_hill = LM0
    else:
        _, lm = ind.tight_solve("isometric", L_HELD, LM0, phi_fn, t_end=tr, samples=2,
                                breakpoints=breakpoints, law="elastic_hill")
        LM_hill = float(lm[-1])
    assert fv.elastic_hill_muscle_length_at_release == pytest.approx(LM_hill, abs=2e-6)
    LMh = fv.elastic_hill_muscle_length_at_release
    assert np.allclose(fv.elastic_hill_speed, elastic_hill(fv.load, LMh, phi, ind.SOLEUS),
                       rtol=SPEED_RTOL, atol=SPEED_ATOL)
    # shortening below the isometric force, lengthening above, still at it
    shortening = fv.load < fv.isometric_force
    assert np.all((fv.release_speed < 0) == shortening)
    hill_isometric = ind.fpe(LMh) + phi * ind.F0M * ind.fl(LMh)
    assert np.all((fv.elastic_hill_speed < 0) == (fv.load < hill_isometric))
    assert np.array_equal(fv.shortening_speed, -fv.release_speed)


def test_each_release_is_the_runs_own_measure():
    p = ml.soleus()
    fv = ml.force_velocity(p, L_HELD, 0.03, 0.2, loads=[0.0, 500.0, 1300.0, 3000.0])
    for F, v, v_hill in zip(fv.load, fv.release_speed, fv.elastic_hill_speed, strict=True):
        e = ml.QuickRelease(L_HELD, 0.03, 0.2, F)
        for model, speed in (("evolution", v), ("elastic_hill", v_hill)):
            res = ml.simulate(e, p, duration=0.5, samples=51, model=model)
            assert speed == pytest.approx(res.measures["release_speed"].value, rel=1e-9)


def test_the_thesis_numbers_of_the_quick_release_tutorial():
    # notebooks/05-quick-release.ipynb: 849 N gives -0.127 m/s, 0 N gives -vmax
    fv = ml.force_velocity(ml.soleus(), L_HELD, 0.04, 0.3, loads=[0.0, 849.0, 2500.0])
    assert [round(float(v), 3) for v in fv.release_speed] == [-0.4, -0.127, -0.01]


@hypothesis_settings(max_examples=25)
@given(p=parameter_sets(), data=st.data())
def test_where_phi_fl_is_one_the_law_is_hills_hyperbola(p, data):
    """Released at once from the peak of fL at full activation: phi fL = 1 and, with the
    parallel element slack there, every release is on Hill's hyperbola."""
    P = ind.numbers_of(p)
    mu = P.gaussian[0]
    assume(mu < P.L0M and p.min_muscle_length < mu)
    L = data.draw(st.floats(mu + 0.9 * P.LST, mu + P.L0T * 1.05))
    loads = data.draw(st.lists(st.floats(0.0, 3.0 * P.F0M), min_size=2, max_size=6))
    fv = ml.force_velocity(p, L, mu, 0.0, loads=loads)
    assert fv.phi_fl == pytest.approx(1.0, abs=1e-9) and fv.passive_force == 0.0
    expected = hyperbola(fv.load, P)
    assert np.allclose(fv.release_speed, expected, rtol=1e-7, atol=1e-10)
    assert np.allclose(fv.elastic_hill_speed, expected, rtol=1e-7, atol=1e-10)
    assert np.allclose(fv.hill_speed(), expected, rtol=1e-12, atol=1e-14)


@hypothesis_settings(max_examples=25)
@given(p=parameter_sets(), data=st.data())
def test_any_hold_any_loads_give_the_laws_relation(p, data):
    description = ml.EXPERIMENTS["quick_release"]
    L = data.draw(st.floats(*description.input("total_length").range(p)))
    LM0 = data.draw(st.floats(*description.input("initial_muscle_length").range(p)))
    assume(LM0 < L)
    tr = data.draw(st.sampled_from([0.0, data.draw(st.floats(0.0, 0.5))]))
    phi = data.draw(st.floats(0.0, 1.0))
    loads = data.draw(st.lists(st.floats(0.0, 2.0 * p.max_isometric_force), min_size=2,
                               max_size=6))
    try:
        fv = ml.force_velocity(p, L, LM0, tr, loads=loads, activation=phi)
    except ValueError as err:  # a setting outside the model is refused in words
        assert str(err)
        return
    P = ind.numbers_of(p)
    LM = fv.muscle_length_at_release
    ran = np.isfinite(fv.release_speed)
    ran_hill = np.isfinite(fv.elastic_hill_speed)
    # every release that did not run says why, one sentence each
    assert len(fv.refused) == np.count_nonzero(~ran) + np.count_nonzero(~ran_hill)
    assert all("N (" in why for why in fv.refused)
    # rtol: an asymmetric set's fL is a least-squares fit on a flat cost, which this suite's
    # fit and the package's find to about 1e-6 of fL (soleus-like sets: exact, see above)
    expected = law(fv.load, LM, phi, P)
    assert np.allclose(fv.release_speed[ran], expected[ran], rtol=FIT_RTOL, atol=1e-10)
    expected_hill = elastic_hill(fv.load, fv.elastic_hill_muscle_length_at_release, phi, P)
    assert np.allclose(fv.elastic_hill_speed[ran_hill], expected_hill[ran_hill],
                       rtol=FIT_RTOL, atol=1e-10)
    # the law's release runs wherever its denominator tau + a is positive
    tau = fv.load - ind.fpe(LM, P)
    assert np.all(ran[tau + P.A > 1e-6 * P.F0M])


def test_where_phi_fl_is_below_one_the_curves_part():
    """Half active: both cross zero speed at the isometric force, but with no load the law
    shortens at phi fL vmax and the elastic-Hill model at vmax (its a is scaled by phi fL)."""
    p = ml.soleus()
    fv = ml.force_velocity(p, L_HELD, 0.04, 0.3, activation=0.5)
    assert fv.phi_fl < 0.9
    vmax = p.max_contraction_speed
    assert fv.load[0] == 0.0 and fv.passive_force == 0.0
    assert fv.release_speed[0] == pytest.approx(-fv.phi_fl * vmax, rel=1e-9)
    assert fv.elastic_hill_speed[0] == pytest.approx(-vmax, rel=1e-9)
    # Hill's hyperbola is for phi fL = 1: it holds F0M, not the half-active isometric force
    assert fv.isometric_force < 0.9 * p.max_isometric_force
    assert np.all(fv.hill_speed() < fv.release_speed)
    assert fv.steady_force == pytest.approx(fv.phi_fl * p.max_isometric_force)


@pytest.mark.parametrize(("kwargs", "words"), [
    ({"release_time": -0.1}, "release_time"),
    ({"release_time": math.nan}, "release_time"),
    ({"release_time": 1e5}, "release_time"),
    ({"loads": [-5.0, 100.0]}, "loads[0] = -5 N"),
    ({"loads": [0.0, math.inf]}, "loads[1]"),
    ({"loads": [0.0, "heavy"]}, "loads[1]"),
    ({"loads": [100.0]}, "loads has 1 value"),
    ({"loads": np.linspace(0, 1, 1001)}, "loads has 1001 values"),
    ({"activation": 1.5}, "activation"),
    ({"initial_muscle_length": 0.5}, "initial_muscle_length"),
    ({"total_length": -1.0}, "total_length"),
])
def test_bad_inputs_are_refused_naming_them(kwargs, words):
    args = {"total_length": L_HELD, "initial_muscle_length": 0.04, "release_time": 0.3,
            **kwargs}
    with pytest.raises(ValueError) as info:
        ml.force_velocity(ml.soleus(), **args)
    assert words in str(info.value)


def test_a_range_error_says_the_range():
    with pytest.raises(ValueError, match=r"release_time = -0.1 s .*0"):
        ml.force_velocity(ml.soleus(), L_HELD, 0.04, -0.1)
    with pytest.raises(ValueError, match=r"allowed 2 to 1000"):
        ml.force_velocity(ml.soleus(), L_HELD, 0.04, 0.3, loads=[1.0])


def test_the_result_is_frozen():
    fv = ml.force_velocity(ml.soleus(), L_HELD, 0.04, 0.3, loads=[0.0, 1.0])
    with pytest.raises(AttributeError):
        fv.release_time = 1.0
