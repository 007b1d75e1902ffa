"""Property-based tests: random settings a student can reach (tests/strategies.py: every
experiment, every kind of activation, the three formulations) run and either give a finite,
accurate, physically consistent result or are refused in words.

The default profile is short (``make test``); ``HYPOTHESIS_PROFILE=deep`` runs a thousand
settings per property (see tests/conftest.py).
"""

from __future__ import annotations

import dataclasses
import math

import independent as ind
import numpy as np
import pytest
from hypothesis import assume, example, given, note
from phases import phase_samples
from strategies import settings

import musclelab as ml
from musclelab.formulations import get_formulation
from musclelab.formulations.base import ATOL, RTOL
from musclelab.response import integral

#: The accuracy claim of simulate: every muscle length within 2e-6 m of a tight solve, where
#: the problem is well conditioned (docs/api.md).
ACCURACY = 2e-6
#: Where a run is ill conditioned (it passes near an unstable equilibrium: a change of the
#: start grows CONDITION times or more), the integrator's local errors, each within its
#: tolerance RTOL |LM| + ATOL, grow as much: the error allowed is that tolerance times the
#: growth, times INTEGRATOR_STEPS_MARGIN for the errors of many steps adding up.
CONDITION, INTEGRATOR_STEPS_MARGIN, START_NUDGE = 100.0, 10.0, 1e-9
#: The integrated energy balance, on the run re-sampled at BALANCE_SAMPLES, closes to this
#: fraction of the work plus what the trapezoidal rule leaves (QUADRATURE_MARGIN times its
#: Richardson estimate, from the same integral on every other sample): a fast transient
#: makes the rule's error, a run whose speeds are not the rates of its lengths the residual.
BALANCE_SAMPLES, BALANCE_TOLERANCE, QUADRATURE_MARGIN = 20001, 1e-4, 10.0
#: Below ROUNDING F0M LM_opt (J) a residual is the rounding of the energies themselves. The
#: audit's speeds are the law's at the integrator's lengths x, so its residual is
#: int (FPE - FT)(v(x) - x') dt, and v(x) - x' = (v(x) - v(x*)) - e' with x* the tight solve
#: and e = x - x*: at most the largest force times int |v(x) - v(x*)| dt + int |e'| dt. Where
#: the tendon is stiff, dv/dLM is large and the first term far exceeds the error e itself.
ROUNDING, INTEGRATOR_MARGIN = 1e-12, 2.0
#: Our Gaussian fit and scipy's curve_fit meet at the same least-squares minimum to about this
#: precision for asymmetric fit points (a flat minimum: far points barely move the cost);
#: symmetric ones are in closed form. It bounds the speed's relative error and, near a steady
#: state where tau ~ tau0, its absolute error in units of vmax.
FIT_PRECISION = 1e-5


def run(experiment, p, duration, samples, model="evolution"):
    """The result, or None for a setting refused in words (ValueError, ModelDomainError)."""
    try:
        return ml.simulate(experiment, p, duration=duration, samples=samples, model=model)
    except ValueError as err:  # ModelDomainError and ProfileError are ValueErrors
        text = str(err)
        assert text and "Traceback" not in text and len(text) < 1500
        note(f"refused: {text}")
        return None


def independent_solve(res, p, law="evolution", upto=None):
    """The muscle length at ``res.t`` (its first ``upto`` samples) by tests/independent.py,
    from the experiment's numbers."""
    n = res.t.size if upto is None else upto
    return ind.solve_experiment(res.experiment, p, float(res.t[n - 1]), int(n), law)


def assert_physical(res):
    """A tendon never has a negative length, a muscle never a non-positive one."""
    assert np.all(res.tendon_length >= 0.0), res.tendon_length.min()
    assert np.all(res.muscle_length > 0.0), res.muscle_length.min()


def growth(res, p, law="evolution", upto=None):
    """How many times a change of START_NUDGE m of the start grows over the run (its first
    ``upto`` samples): the condition of the run, from two tight solves."""
    n = res.t.size if upto is None else upto
    lm0 = float(res.muscle_length[0])
    nudged = dataclasses.replace(res.experiment, initial_muscle_length=lm0 + START_NUDGE)
    a = ind.solve_experiment(dataclasses.replace(res.experiment, initial_muscle_length=lm0),
                             p, float(res.t[n - 1]), int(n), law)
    b = ind.solve_experiment(nudged, p, float(res.t[n - 1]), int(n), law)
    return float(np.max(np.abs(b - a))) / START_NUDGE


def assert_accurate(res, p, law="evolution", upto=None):
    """Every muscle length (of the first ``upto`` samples) within ACCURACY of the tight
    solve, or, for an ill-conditioned run, within what its condition lets the integrator's
    tolerance grow to."""
    lm = res.muscle_length[:upto]
    error = np.max(np.abs(lm - independent_solve(res, p, law, upto)))
    note(f"muscle-length error {error:.3g} m")
    if error <= ACCURACY:
        return
    kappa = growth(res, p, law, upto)
    note(f"condition: a change of the start grows {kappa:.3g} times")
    tolerance = RTOL * float(np.max(np.abs(lm))) + ATOL
    assert kappa >= CONDITION and error <= INTEGRATOR_STEPS_MARGIN * kappa * tolerance, error


def assert_finite(res):
    """Every array finite but the virtual activation, which is inf exactly where the muscle
    can deliver no force (below 1e-12 F0M) and the tendon carries some (Result's docstring)."""
    none = res.available_force <= 1e-12 * res.parameters.max_isometric_force
    for name in ml.COLUMNS:
        values = getattr(res, name)
        assert not np.any(np.isnan(values)), name
        if name == "virtual_activation":
            infinite = np.isinf(values)
            np.testing.assert_array_equal(infinite, none & (res.tendon_force > 0.0))
        else:
            assert np.all(np.isfinite(values)), name


def integrator_drift(res, p):
    """What the integrator's error in the lengths can move the energy balance of ``res`` by
    (J): the largest force times int |v(x) - v(x*)| dt + int |e'| dt (see ROUNDING above),
    with the law's speed v evaluated at the tight solve x* as at the run's lengths x."""
    tight = independent_solve(res, p)
    law = get_formulation("evolution", p)
    experiment = res.experiment
    v_tight = np.empty(res.t.size)
    for inside, loading in phase_samples(res, strict=False):  # each phase's own loading
        v_tight[inside] = law.outputs(res.t[inside], tight[inside], loading,
                                      experiment.activation_profile)["contraction_speed"]
    speed_gap = integral(np.abs(res.contraction_speed - v_tight), res.t)
    error_variation = np.sum(np.abs(np.diff(res.muscle_length - tight)))
    force = max(np.max(res.tendon_force), np.max(res.parallel_force), 0.0)
    return force * (speed_gap + error_variation)


#: Settings deep runs found, kept in every run: an asymmetric Gaussian fit whose flat cost
#: left the reference's fit short of the minimum (error 2.3e-6 m); an activation of 1e-158,
#: whose 1e-160 m/s speed made scipy's DOP853 reject every step; a sampled L(t) with knots
#: 0.25 ms apart (15.6 mm in that time), whose energy balance at 20001 samples is the
#: trapezoidal rule's error, beyond its Richardson estimate (it closes at 4 times the samples).
FOUND_EVOLUTION = [
    (ml.Isometric(0.54, 0.051, 1.0),
     ml.MuscleParameters(1113.0, 0.0390625, 0.045, 0.0675, 0.054, 0.5, 0.053, 3.0,
                         6.636704946996466, 1.5, 10.0, name="gastrocnemius (modified)"),
     1.0, 401),
    (ml.Isometric(0.431, 0.029, 1.951639702335214e-158), ml.gastrocnemius_medialis(), 1.0,
     401),
    (ml.Generic(ml.sampled_length(
        [0.23046875, 0.23071694739799944, 0.24209930664443408, 0.40569601761701524,
         0.5631915031428816, 0.784117822918667, 0.7843660203166665, 1.00760530606288,
         1.2279001094984492, 1.4402703042910447, 1.6673050358774746, 1.9111056074522028,
         2.103157580373415, 2.2256079336329204],
        [0.296875, 0.28125, 0.28125, 0.3125, 0.3125, 0.31893276727058983, 0.318359375,
         0.2890625, 0.3125, 0.3125, 0.3125, 0.3125, 0.3125, 0.3125]), 0.0),
     ml.MuscleParameters(100.0, 0.005, 0.01, 0.045, 0.036, 0.268, 0.053, 3.0,
                         11.249999999999998, 1.5, 10.0, name="soleus (Delp 1990) (modified)"),
     1.03125, 401),
    # an isotonic run across a force-length Gaussian only 1.3 mm wide: the speed constant on
    # both sides of the equilibrium between, so the error control let 7-mm steps cross it
    # (18.7 mm past it at the end); a step now moves LM by at most sigma
    (ml.Isotonic(3.0, 0.125, 1.0),
     ml.MuscleParameters(100.0, 0.0625, 0.14453125, 0.1484375, 0.1875, 0.5, 0.125, 1.0, 1.0,
                         1.0, 3.0, name="soleus (modified)"),
     3.0, 401),
    # a quick release whose loaded phase cannot start (its release at t = 1 s lands in the
    # singular region): the run keeps the samples before it, and the tight solve of the
    # loaded phase, asked for none of them, ran backwards from 1 s to 0.995 s
    (ml.QuickRelease(0.65625, 0.125, 1.0, 0.0, activation=0.0),
     ml.MuscleParameters(100.0, 0.0625, 0.125, 0.25, 0.140625, 0.484375, 0.09375, 0.5, 6.0,
                         1.0, 3.0, name="soleus (modified)"),
     2.0, 401),
    # the same for the tight solve: a muscle pulled by its load at a constant speed towards a
    # Gaussian 0.5 mm wide settles at A on its ascending side; DOP853's error estimate was
    # zero and its steps crossed the curve (18.3 mm past A at the end); the reference now
    # stops at the curve's edges, 4 widths from its peak (tests/independent.py)
    (ml.Isotonic(14.0, 0.0625, 1.0),
     ml.MuscleParameters(100.0, 0.0625, 0.098, 0.099609375, 0.125, 0.5, 0.125, 1.0, 1.0, 1.0,
                         2.0, name="soleus (modified)"),
     3.0, 401),
]
#: A passive start at -vmax, where the first step of Hairer's size had an embedded error
#: estimate 800 times too small (error 2.3e-6 m before the integrator's START_FRACTION).
FOUND_ELASTIC = [(ml.Generic(ml.exponential_length(0.4305, 0.395, rate=0.5), 0.84375),
                  ml.soleus(), 1.0, 401),
                 # the activation falls to 0 (clipped): the run stops in words where phi fL
                 # falls below 1e-6; the tight solve of its last samples failed (NaN)
                 (ml.QuickRelease(0.4305, 0.016875, 0.5148762100670602, 0.0, activation=(
                     ml.sampled_activation(
                         [0.0, 0.16746155597855222, 0.33492311195710445, 0.50163754996982,
                          0.9682719552903507, 1.1881821993429447, 1.8332855619872843],
                         [0.10000000000000009, 0.030640490622932268, -0.004459713490645334,
                          -1.0699241216910576e-252, 0.0, 0.0, 0.0], clip=True))),
                  dataclasses.replace(ml.gastrocnemius_medialis(), tendon_slack_length=0.408,
                                      fibre_twitch=10.0), 1.5021533900391637, 401),
                 # a run that stops in words (no muscle speed at 0.551 s) whose tight solve
                 # fails from its start ("step size less than spacing", a slack tendon at
                 # F0M = 100 N); its accuracy is checked before its activation first falls
                 # below the margin, between samples as well
                 (ml.QuickRelease(0.395, 0.04123741050800388, 0.9131714012319883, 0.0,
                                  activation=ml.sampled_activation(
                     [0.0, 0.07495070213634672, 0.32952943581754357, 0.5502592613991191,
                      0.5505389281981353, 0.8058786275164597, 1.0604126458981145,
                      1.2213730740865754, 1.4695854317114827, 1.7439850683413873,
                      1.9160999602951343],
                     [0.33194193205705985, 0.5320418201777973, 0.02, 0.7181032669478081,
                      9.422487571433969e-181, 2.225073858507e-311, 0.0, 0.0, 0.0, 0.0, 0.0])),
                  dataclasses.replace(ml.soleus(), max_isometric_force=100.0),
                  2.2303767972755564, 401)]
#: Below this fraction of F0M of active force (phi F0M fL) the elastic Hill model's speed is
#: ill-conditioned: a run that stops at the activation guard is checked up to there.
HILL_ACTIVE_MARGIN = 1e-3


#: Reliability issue 3's sampled activations that the integrator stepped over (its knots and
#: clip crossings now end segments; errors 2.3e-6 to 8.1e-6 m before), and its ill-conditioned
#: one (a change of the start grows some 1500 times: 9.4e-5 m, then 9.2e-6 m).
SAMPLED = [
    (ml.Isotonic(212.97923854534355, 0.11626902734285409, activation=ml.sampled_activation(
        [0.0, 0.010572750020593135, 0.026665954997885617, 0.029190813125545036,
         0.06324542923205069, 0.07051160024203071, 0.08049587468495499, 0.08387229968362105,
         0.10771444452079705, 0.11839200829256881, 0.13541927952357996, 0.13605712051509009,
         0.15499702792982312, 0.19520579644358443, 0.21717562194229734, 0.2390599816528504,
         0.25103850283347456, 0.26057150195894246, 0.26919785877382696, 0.3004155134853104,
         0.31521284053738136],
        [0.24843951040437082, 0.26468051787767577, 0.8765761135084823, 0.8919179506552761,
         -0.02369056965910063, 0.8200052450324269, 0.8816917503064943, 0.43302464097323645,
         0.35640488939616466, 0.3143384236912371, 1.0843623281404995, 0.1922266392478472,
         0.10382580571236308, 0.6716736498188961, 0.34386655147201295, 0.35196386293800364,
         0.45021692965569615, 0.42391222795779715, 0.4050865740101237, 0.0643104700525137,
         0.5129968655411011], clip=True)),
     ml.MuscleParameters(**{**ml.tibialis_anterior().__dict__, "pe_c1": 15.5}),
     0.3002027052736965, 1998),
    (ml.Isotonic(326.33949004953473, 0.04424619566450949, activation=ml.sampled_activation(
        [0.0, 0.04616894165778998, 0.07039134749332197, 0.12171783440805967,
         0.22643674410896147, 0.2429822177298002, 0.3308915836194523, 0.35801147334161054,
         0.3619636692551053, 0.3721545876100971],
        [-0.06612363767350975, 0.6374477792618479, 0.6898534464090955, -0.0662321256303342,
         0.3880876281028921, -0.07165570939349145, -0.031195503567028424, 0.20990435028613694,
         0.5914495783903845, -0.07159875309539943], clip=True)),
     ml.MuscleParameters(**{**ml.gastrocnemius_medialis().__dict__,
                            "resting_muscle_length": 0.108,
                            "optimal_muscle_length": 0.05206738271923656,
                            "min_muscle_length": 0.02603369135961828,
                            "max_muscle_length": 0.07810107407885486}),
     0.35443294058104485, 1148),
    (ml.Isotonic(377.7318158082244, 0.05983869563827285, activation=ml.sampled_activation(
        [0.0, 0.17447196700301074, 0.463160205889043, 0.7900571923591535, 1.4217760058819529,
         1.8182902079761765],
        [0.29372255624616195, 0.2397332659548075, 0.38572367734193, 0.5511132837598715,
         0.7843288352409424, 0.9028800030911338])),
     ml.MuscleParameters(**{**ml.tibialis_anterior().__dict__,
                            "optimal_muscle_length": 0.07621428795823561,
                            "min_muscle_length": 0.038107143979117804,
                            "max_muscle_length": 0.11432143193735342}),
     1.7317049599773109, 2952),
]


@given(settings())
@example(FOUND_EVOLUTION[0])
@example(FOUND_EVOLUTION[1])
@example(FOUND_EVOLUTION[2])
@example(FOUND_EVOLUTION[3])
@example(FOUND_EVOLUTION[4])
@example(FOUND_EVOLUTION[5])
@example(SAMPLED[0])
@example(SAMPLED[1])
@example(SAMPLED[2])
def test_evolution_law_is_finite_accurate_and_consistent(setting):
    experiment, p, duration, samples = setting
    res = run(experiment, p, duration, samples)
    if res is None:  # refused in words (run() checked the words)
        return
    note(f"{res.message} ({res.stats})")
    assert res.message and res.t.size >= 1
    assert_finite(res)
    assert_physical(res)
    assume(res.t.size >= 2)
    assert_accurate(res, p)
    # the speed the law gives, from independent formulas and the run's own state
    P = ind.numbers_of(p)
    np.testing.assert_allclose(
        res.contraction_speed, ind.speed(res.tendon_force, res.muscle_length, res.activation, P),
        rtol=FIT_PRECISION, atol=FIT_PRECISION * P.VMAX)
    # lengths: the tendon's length is the inverse of its force where it is taut
    taut = res.tendon_force > 1e-6 * p.max_isometric_force
    np.testing.assert_allclose(res.tendon_length[taut], ind.lt_of_force(res.tendon_force[taut], P),
                               rtol=1e-9)
    # the contractile element never pushes, and gives nothing at the speed limit (eq. 2.9)
    assert np.all(res.contractile_force >= 0.0)
    assert np.all(res.contractile_force[res.contraction_speed < -P.VMAX] == 0.0)
    # energy: the second law at every sample, the balance over the run
    assert not ml.energy_audit(res).violated.any()
    if res.ok:
        fine = ml.simulate(experiment, p, duration=duration, samples=BALANCE_SAMPLES)
        audit = ml.energy_audit(fine)
        assert not audit.violated.any()
        # the residual is the integral of dPsi/dt minus the change of Psi: the rule's error
        quadrature = abs(integral(audit.stored_power, audit.t)
                         - integral(audit.stored_power[::2], audit.t[::2])) / 3.0
        scale = max(abs(audit.work_in), abs(audit.stored_change), abs(audit.dissipated))
        rounding = ROUNDING * p.max_isometric_force * p.optimal_muscle_length
        allowed = BALANCE_TOLERANCE * scale + QUADRATURE_MARGIN * quadrature + rounding
        if abs(audit.residual) > allowed:  # the integrator's share needs a second tight solve
            allowed += INTEGRATOR_MARGIN * integrator_drift(fine, p)
        if abs(audit.residual) > allowed:
            # a transient narrower than a few samples (knots of L(t) 0.25 ms apart) is not in
            # the rule's asymptotic range, where the Richardson estimate holds: the same run
            # sampled 4 times as densely must close the balance at least 8 times better (the
            # trapezoidal rule's error falls 16 times), or within the allowance
            denser = ml.energy_audit(ml.simulate(experiment, p, duration=duration,
                                                 samples=4 * BALANCE_SAMPLES - 3))
            assert abs(denser.residual) <= max(allowed, abs(audit.residual) / 8.0)
        else:
            assert abs(audit.residual) <= allowed


@given(settings())
@example(FOUND_ELASTIC[0])
@example(FOUND_ELASTIC[1])
@example(FOUND_ELASTIC[2])
def test_elastic_hill_is_finite_accurate_and_physical(setting):
    experiment, p, duration, samples = setting
    res = run(experiment, p, duration, samples, model="elastic_hill")
    if res is None:  # refused in words
        return
    assert_finite(res)
    assert_physical(res)
    assume(res.t.size >= 2)
    P = ind.numbers_of(p)
    upto = None
    if not res.ok:
        # Hill's relation loses the speed as phi F0M fL -> 0, where the run stops in words:
        # the approach is ill-conditioned (the speed swings between -vmax and b within a
        # vanishing change of force), and the tight solve fails on it (NaN in Radau's
        # Jacobian, or no end). The claim is checked while the muscle can still make
        # HILL_ACTIVE_MARGIN F0M.
        active = res.activation * P.F0M * ind.fl(res.muscle_length, P)
        weak = np.flatnonzero(active < HILL_ACTIVE_MARGIN * P.F0M)
        upto = int(weak[0]) if weak.size else None
        # and before the output interval in which the activation itself first falls below
        # the margin (a sampled profile can collapse between two samples)
        fine = np.linspace(0.0, float(res.t[-1]), 50 * res.t.size)
        phi = ml.profiles.as_activation(experiment.activation)(fine)
        lm = np.interp(fine, res.t, res.muscle_length)
        low = np.flatnonzero(phi * P.F0M * ind.fl(lm, P) < HILL_ACTIVE_MARGIN * P.F0M)
        if low.size:
            before = int(np.searchsorted(res.t, fine[low[0]], side="right")) - 1
            upto = before if upto is None else min(upto, before)
        assume(upto is None or upto >= 2)
    try:
        assert_accurate(res, p, law="elastic_hill", upto=upto)
    except ind.TightSolveFailed as failed:
        # a run the model stopped in words, whose tight solve (DOP853, then Radau) gives up
        # too: nothing independent to compare with (FOUND_ELASTIC[2], a slack tendon at
        # F0M = 100 N); an ok run must always have its tight solve
        if res.ok:
            raise
        note(f"the tight solve failed: {failed}")
    # Hill's relation inverted (model.md §9), from independent formulas and the run's state
    np.testing.assert_allclose(
        res.contraction_speed,
        ind.hill_speed(res.tendon_force, res.muscle_length, res.activation, P),
        rtol=FIT_PRECISION, atol=FIT_PRECISION * P.VMAX)


@given(settings())
def test_rigid_hill_is_finite_physical_and_in_balance(setting):
    """The rigid-tendon model's run balances muscle and tendon at every sample (model.md §9:
    FT(L - LM) = FPE + phi F0M fL fV(dL/dt), from independent formulas) where the length is
    prescribed, and has the elastic model's speed under a constant load."""
    experiment, p, duration, samples = setting
    res = run(experiment, p, duration, samples, model="rigid_hill")
    if res is None:  # refused in words
        return
    assert_finite(res)
    assert_physical(res)
    assume(res.t.size >= 2)
    P = ind.numbers_of(p)
    # each phase of the loading on its own samples (a quick release: held, then loaded)
    for inside, loading in phase_samples(res):
        if loading.controls == "length":  # the total length is prescribed
            t, L, LM = res.t[inside], res.total_length[inside], res.muscle_length[inside]
            speed, phi = res.contraction_speed[inside], res.activation[inside]
            fv = np.where(speed < -P.VMAX, 0.0,
                          0.25 * (P.VMAX + speed) / (0.25 * P.VMAX - speed))
            balance = (ind.ft(L - LM, P) - ind.fpe(LM, P)
                       - phi * P.F0M * ind.fl(LM, P) * fv)
            assert np.max(np.abs(balance), initial=0.0) <= 1e-6 * P.F0M
            assert np.all(res.tendon_speed[inside] == 0.0)
            # v = dL/dt, from the profile's own numbers (away from L(t)'s corners, where
            # the code may take either side's rate)
            if isinstance(experiment.total_length, float):  # held (isometric, before t_r)
                expected = np.zeros(t.size)
            else:
                expected = ind.total_length_rate(experiment.total_length, t)
            corners = np.array([*getattr(experiment.total_length, "t", ())])
            smooth = np.ones(t.size, dtype=bool)
            for corner in corners:
                smooth &= np.abs(t - corner) > 1e-9
            np.testing.assert_allclose(speed[smooth], expected[smooth],
                                       atol=1e-6 * P.VMAX, rtol=1e-6)
        else:  # a constant load: the elastic model's speed, from independent formulas
            np.testing.assert_allclose(
                res.contraction_speed[inside],
                ind.hill_speed(res.tendon_force[inside], res.muscle_length[inside],
                               res.activation[inside], P),
                rtol=FIT_PRECISION, atol=FIT_PRECISION * P.VMAX)


@given(settings())
def test_compare_is_finite_and_refuses_in_words(setting):
    experiment, p, duration, samples = setting
    try:
        c = ml.compare(experiment, p, duration=duration, samples=samples)
    except ValueError as err:
        assert str(err) and "Traceback" not in str(err)
        return
    for name, res in c.results.items():
        assert res.message, name
        if res.t.size:
            assert_finite(res)
            assert_physical(res)


@given(settings(source="allowed"))
def test_any_allowed_parameter_set_computes_or_refuses_in_words(setting):
    """Beyond the sliders: every value the parameter set accepts, however unphysical."""
    experiment, p, duration, samples = setting
    res = run(experiment, p, duration, samples)
    if res is not None:
        assert_finite(res)
        assert_physical(res)
    try:
        found = ml.equilibria(experiment, p)
    except ValueError as err:
        assert str(err)
        return
    assert all(math.isfinite(e.muscle_length) and math.isfinite(e.force) for e in found)


@pytest.mark.parametrize("preset", list(ml.PRESETS))
@pytest.mark.parametrize("name", list(ml.EXPERIMENTS))
def test_presets_start_the_labs_at_a_valid_run(preset, name):
    """Every experiment's default setting (its description's) is inside the model for every
    preset, with every formulation."""
    p = ml.preset(preset)
    experiment = ml.EXPERIMENTS[name].experiment(p)
    for model in ("evolution", "elastic_hill", "rigid_hill"):
        assert ml.simulate(experiment, p, model=model).ok
