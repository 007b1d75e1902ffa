"""Property-based tests: random settings a student can reach (tests/strategies.py) run and
either give a finite, accurate, physically consistent result or are refused in words.

The default profile is short (``make test``); ``HYPOTHESIS_PROFILE=deep`` runs a thousand
settings per property (see tests/conftest.py).
"""

from __future__ import annotations

import math

import independent as ind
import numpy as np
import pytest
from hypothesis import example, given, note
from strategies import settings

import musclelab as ml
from musclelab.formulations import get_formulation
from musclelab.response import integral

#: The accuracy claim of simulate: every muscle length within 2e-6 m of a tight solve.
ACCURACY = 2e-6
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


def independent_solve(res, p, law="evolution"):
    """The muscle length at ``res.t`` by tests/independent.py, from the experiment's numbers."""
    return ind.solve_experiment(res.experiment, p, float(res.t[-1]), int(res.t.size), law)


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
    v_tight = law.outputs(res.t, tight, experiment.loading(p),
                          experiment.activation_profile)["contraction_speed"]
    speed_gap = integral(np.abs(res.contraction_speed - v_tight), res.t)
    error_variation = np.sum(np.abs(np.diff(res.muscle_length - tight)))
    force = max(np.max(res.tendon_force), np.max(res.parallel_force), 0.0)
    return force * (speed_gap + error_variation)


#: Settings deep runs found, kept in every run: an asymmetric Gaussian fit whose flat cost
#: left the reference's fit short of the minimum (error 2.3e-6 m); an activation of 1e-158,
#: whose 1e-160 m/s speed made scipy's DOP853 reject every step.
FOUND_EVOLUTION = [
    (ml.Isometric(0.54, 0.051, 1.0),
     ml.MuscleParameters(1113.0, 0.0390625, 0.045, 0.0675, 0.054, 0.5, 0.053, 3.0,
                         6.636704946996466, 1.5, 10.0, name="gastrocnemius (modified)"),
     1.0, 401),
    (ml.Isometric(0.431, 0.029, 1.951639702335214e-158), ml.gastrocnemius_medialis(), 1.0,
     401),
]
#: A passive start at -vmax, where the first step of Hairer's size had an embedded error
#: estimate 800 times too small (error 2.3e-6 m before the integrator's START_FRACTION).
FOUND_ELASTIC = [(ml.Generic(ml.exponential_length(0.4305, 0.395, rate=0.5), 0.84375),
                  ml.soleus(), 1.0, 401)]


@given(settings())
@example(FOUND_EVOLUTION[0])
@example(FOUND_EVOLUTION[1])
def test_evolution_law_is_finite_accurate_and_consistent(setting):
    experiment, p, duration, samples = setting
    res = run(experiment, p, duration, samples)
    if res is None:
        return
    note(f"{res.message} ({res.stats})")
    assert res.message and res.t.size >= 1
    assert_finite(res)
    if res.t.size < 2:
        return
    # the accuracy claim, against the independent tight solve
    error = np.max(np.abs(res.muscle_length - independent_solve(res, p)))
    note(f"muscle-length error {error:.3g} m")
    assert error <= ACCURACY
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
        assert abs(audit.residual) <= allowed


@given(settings())
@example(FOUND_ELASTIC[0])
def test_elastic_hill_is_finite_and_accurate(setting):
    experiment, p, duration, samples = setting
    res = run(experiment, p, duration, samples, model="elastic_hill")
    if res is None or res.t.size < 2:
        return
    assert_finite(res)
    error = np.max(np.abs(res.muscle_length - independent_solve(res, p, law="elastic_hill")))
    note(f"muscle-length error {error:.3g} m")
    assert error <= ACCURACY


@given(settings())
def test_rigid_hill_and_compare_are_finite(setting):
    experiment, p, duration, samples = setting
    try:
        c = ml.compare(experiment, p, duration=duration, samples=samples)
    except ValueError as err:
        assert str(err)
        return
    for name, res in c.results.items():
        assert res.message, name
        if res.t.size:
            assert_finite(res)
    rigid = c.results["rigid_hill"]
    if rigid.t.size > 1 and experiment.kind != "isotonic":
        phi3, LM, v = ml.rigid_tendon.required_activation(rigid, p)
        # the forward solve (the balance at v = dL/dt) and the inverse formula of model.md §9
        # agree wherever the active element can make force (not at the speed limit, where
        # phi3E = 0 / 0)
        from musclelab.curves import curves_for

        c_ = curves_for(p)
        active = c_.force_length(LM) * c_.force_velocity(v) > 1e-3
        # ... and where the tendon carries force: a slack tendon (FT = 0) does not tell the
        # muscle length, L - LT(0) is only the shortest it can have
        taut = rigid.tendon_force > 1e-6 * p.max_isometric_force
        np.testing.assert_allclose(phi3[active & taut], rigid.activation[active & taut],
                                   atol=1e-5)


@given(settings(source="allowed"))
def test_any_allowed_parameter_set_computes_or_refuses_in_words(setting):
    """Beyond the sliders: every value the parameter set accepts, however unphysical."""
    experiment, p, duration, samples = setting
    res = run(experiment, p, duration, samples)
    if res is not None:
        assert_finite(res)
    try:
        found = ml.equilibria(experiment, p)
    except ValueError as err:
        assert str(err)
        return
    assert all(math.isfinite(e.muscle_length) and math.isfinite(e.force) for e in found)


@pytest.mark.parametrize("preset", list(ml.PRESETS))
def test_presets_start_the_labs_at_a_valid_run(preset):
    """The labs' starting settings (ui/defaults.py) are inside the model for every preset."""
    from musclelab.ui import defaults as d

    p = ml.preset(preset)
    iso, ton, gen = d.isometric_defaults(p), d.isotonic_defaults(p), d.generic_defaults(p)
    for experiment in (ml.Isometric(d.m(iso["total_length"]), d.m(iso["initial_length"])),
                       ml.Isotonic(ton["load"], d.m(ton["initial_length"])),
                       ml.Generic(ml.exponential_length(d.m(gen["total_length"]),
                                                        d.m(gen["final_length"]),
                                                        gen["rate"]))):
        assert ml.simulate(experiment, p).ok
