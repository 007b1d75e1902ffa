"""The three formulations on the same curves (model.md §5, §9): where the algebra says they must
agree, they do; each is checked against an independent statement; each refuses in words."""

import dataclasses

import independent as ind
import numpy as np
import pytest

import musclelab as ml
from musclelab.curves import curves_for
from musclelab.formulations import get_formulation
from musclelab.loading import GenericLoading, IsometricLoading
from musclelab.profiles import ConstantActivation, RampActivation

#: The accuracy claim of simulate (every muscle length within 2e-6 m of a tight solve).
ACCURACY = 2e-6
#: Steady states of two formulations are the same equilibrium, each reached to the integrator's
#: tolerance (rtol 1e-7) and the steady-state event's speed threshold.
STEADY_AGREEMENT = 1e-6


@pytest.mark.parametrize("name", ["evolution", "elastic_hill", "rigid_hill"])
def test_every_formulation_implements_the_protocol(p, name):
    law = get_formulation(name, p)
    assert law.name == name
    assert ml.simulate(ml.Isotonic(1300.0, 0.025), p, model=type(law)).model == name


def test_at_full_activation_and_optimal_length_elastic_hill_is_the_evolution_law(p):
    """With phi fL = 1 Hill's a is not scaled, and the two speeds are the same expression."""
    c = curves_for(p)
    evolution = ml.EvolutionLaw(p).rhs(IsometricLoading(0.43, c.tendon), ConstantActivation(1.0))
    hill = ml.ElasticHill(p).rhs(IsometricLoading(0.43, c.tendon), ConstantActivation(1.0))
    mu = c.force_length.mu
    assert c.force_length.scalar(mu) == 1.0
    for L in np.linspace(0.41, 0.44, 13):  # tendon forces from 0 to ~3 F0M at LM = mu
        f_e = ml.EvolutionLaw(p).rhs(IsometricLoading(L, c.tendon), ConstantActivation(1.0))
        f_h = ml.ElasticHill(p).rhs(IsometricLoading(L, c.tendon), ConstantActivation(1.0))
        assert f_h(0.0, mu) == pytest.approx(f_e(0.0, mu), rel=1e-13, abs=1e-15)
    # away from it they differ, in the direction the algebra says: lengthening under a load
    # (tau > tau0) Hill's scaled a gives the larger speed
    lm = 0.03
    assert hill(0.0, lm) > evolution(0.0, lm) > 0.0 or hill(0.0, lm) < evolution(0.0, lm) < 0.0


@pytest.mark.parametrize("experiment", [
    ml.Isometric(0.423, 0.048, 0.8), ml.Isometric(0.435, 0.035, 1.0),
    ml.Isotonic(1300.0, 0.025, 1.0), ml.Isotonic(800.0, 0.05, 0.6),
])
def test_elastic_hill_matches_an_independent_tight_solve(p, experiment):
    res = ml.simulate(experiment, p, model="elastic_hill")
    kind = experiment.kind
    value = experiment.total_length if kind == "isometric" else experiment.load
    t, lm = ind.tight_solve(kind, value, experiment.initial_muscle_length,
                            experiment.activation, law="elastic_hill")
    assert res.ok
    assert np.max(np.abs(res.muscle_length - lm)) < ACCURACY


@pytest.mark.parametrize("experiment", [
    ml.Isometric(0.423, 0.048, 1.0), ml.Isometric(0.435, 0.035, 0.7),
    ml.Isotonic(1300.0, 0.025, 1.0), ml.Isotonic(1300.0, 0.046, 1.0),
])
def test_the_elastic_models_reach_the_same_steady_state(p, experiment):
    evolution = ml.simulate(experiment, p, duration=3.0)
    hill = ml.simulate(experiment, p, duration=3.0, model="elastic_hill")
    for res in (evolution, hill):
        assert res.ok and any(e.name == "steady_state" for e in res.events), res.message
    assert hill.muscle_length[-1] == pytest.approx(evolution.muscle_length[-1],
                                                   rel=STEADY_AGREEMENT)
    assert hill.tendon_force[-1] == pytest.approx(evolution.tendon_force[-1],
                                                  rel=STEADY_AGREEMENT, abs=1e-6)
    # ... which are the equilibria, the same for both formulations
    eq_e = ml.equilibria(experiment, p)
    eq_h = ml.equilibria(experiment, p, model="elastic_hill")
    assert [(e.label, e.muscle_length) for e in eq_e] == [(e.label, e.muscle_length)
                                                            for e in eq_h]
    assert min(abs(e.muscle_length - evolution.muscle_length[-1]) for e in eq_e) < 1e-5


def test_the_rigid_tendon_model_has_no_equilibria_of_its_own(p):
    with pytest.raises(ValueError, match="rigid tendon has no equilibria of its own"):
        ml.equilibria(ml.Isometric(0.423, 0.048), p, model="rigid_hill")


def test_under_a_constant_load_the_rigid_model_moves_as_hill_s_relation_says(p):
    """Under a constant load the tendon length is constant, so a tendon rigid in speed changes
    nothing: the rigid model's muscle follows Hill's relation inverted (model.md §9), here
    against an independent tight solve of it, with a ramp of activation."""
    experiment = ml.Isotonic(1300.0, 0.025, ml.ramp_activation(0.1, 0.3, 0.9, initial=0.5))
    rigid = ml.simulate(experiment, p, model="rigid_hill")
    assert rigid.ok
    lm = ind.solve_experiment(experiment, p, 1.0, rigid.t.size, law="elastic_hill")
    assert np.max(np.abs(rigid.muscle_length - lm)) < ACCURACY
    assert np.all(rigid.tendon_speed == 0.0)


@pytest.mark.parametrize("experiment", [
    ml.Isometric(0.423, 0.048, 1.0),
    ml.Isometric(0.43, 0.04, ml.ramp_activation(0.1, 0.5, 1.0, initial=0.3)),
    ml.Generic(ml.exponential_length(0.415, 0.405, 8.0), 0.8),
    ml.Generic(ml.exponential_length(0.40, 0.43, 2.0), 1.0),
])
def test_the_rigid_tendon_model_needs_exactly_its_own_activation(p, experiment):
    """model.md §9's phi3E, computed from a rigid-tendon run's histories, is that run's input:
    the forward solve (the balance at v = dL/dt) and the inverse formula agree."""
    res = ml.simulate(experiment, p, model="rigid_hill")
    assert res.ok, res.message
    phi3, LM3, v3 = ml.rigid_tendon.required_activation(res, p)
    np.testing.assert_allclose(LM3, res.muscle_length, atol=1e-9)
    np.testing.assert_allclose(phi3, res.activation, atol=1e-6)
    # rigid in speed: the whole of dL/dt is the muscle's, the tendon's speed is zero
    np.testing.assert_allclose(res.contraction_speed, v3, atol=1e-12)
    assert np.all(res.tendon_speed == 0.0)


@pytest.mark.parametrize("tendon_strain", [0.053, 0.01, 0.002])
def test_with_a_stiff_tendon_both_elastic_models_approach_the_rigid_one(p, tendon_strain):
    """An activation step at 0.1 s: the rigid model's force jumps, the elastic models' follow
    as fast as the tendon lets the muscle shorten; the stiffer the tendon, the closer."""
    q = dataclasses.replace(p, tendon_strain_at_max_force=tendon_strain)
    L = q.tendon_length_at_max_force + 0.8 * q.optimal_muscle_length  # a taut tendon
    start = ml.passive_equilibrium(L, q)
    experiment = ml.Isometric(L, start, ml.ramp_activation(0.1, 0.1, 1.0, initial=0.2))
    rigid = ml.simulate(experiment, q, model="rigid_hill")
    after = rigid.t > 0.15
    gaps = {}
    for name in ("evolution", "elastic_hill"):
        res = ml.simulate(experiment, q, model=name)
        gaps[name] = np.max(np.abs(res.tendon_force[after] - rigid.tendon_force[after]))
    STIFF_GAPS.setdefault(tendon_strain, gaps)
    if tendon_strain == 0.002:
        for name in gaps:
            series = [STIFF_GAPS[e][name] for e in (0.053, 0.01, 0.002)]
            assert series[0] > series[1] > series[2], (name, series)
            assert series[2] < 0.01 * q.max_isometric_force, (name, series)


STIFF_GAPS: dict = {}


def test_elastic_hill_refuses_a_muscle_without_active_force(p):
    with pytest.raises(ml.ModelDomainError, match="classic Hill model with an elastic tendon "
                                                   "has no muscle speed"):
        ml.simulate(ml.Isometric(0.43, 0.045, activation=0.0), p, model="elastic_hill")
    # mid-run: the activation ramps down to zero; the run stops in words, never NaN
    res = ml.simulate(ml.Isometric(0.43, 0.045, ml.ramp_activation(0.2, 0.4, 0.0, initial=1.0)),
                      p, model="elastic_hill")
    assert not res.ok and "has no muscle speed" in res.message
    assert 0.2 < res.t[-1] <= 0.4
    for name in ml.COLUMNS:
        assert np.all(np.isfinite(getattr(res, name))) or name == "virtual_activation"


def test_rigid_hill_refuses_a_lengthening_faster_than_b(p):
    fast = ml.Generic(ml.exponential_length(0.40, 0.42, rate=10.0), 1.0)  # dL/dt(0) = 0.2 m/s
    with pytest.raises(ml.ModelDomainError, match="grows at 200.0 mm/s"):
        ml.simulate(fast, p, model="rigid_hill")
    # the evolution law has no such limit: its muscle lengthens slower than b, the tendon
    # takes the rest
    res = ml.simulate(fast, p)
    assert res.ok and res.contraction_speed.max() < p.hill_b


def test_rigid_hill_refuses_a_start_without_a_balance(p):
    """A total length shorter than the tendon's slack length: no muscle length balances the
    active muscle and the slack tendon. Refused in words (it raised StateOutOfDomain, an
    internal exception, through ml.simulate and ml.compare)."""
    q = dataclasses.replace(p, tendon_slack_length=0.6)
    with pytest.raises(ml.ModelDomainError, match="finds no muscle length at which tendon and "
                                                   "muscle balance at the total length 407.0 mm"):
        ml.simulate(ml.Isometric(0.407, 0.052), q, model="rigid_hill")
    assert set(ml.compare(ml.Isometric(0.407, 0.052), q, 1.0, 101).refused) == {"rigid_hill"}


def test_the_formulations_share_the_curves(p):
    laws = [get_formulation(name, p) for name in ("evolution", "elastic_hill", "rigid_hill")]
    assert all(law.curves is curves_for(p) for law in laws)


def test_the_jacobians_are_the_derivatives_of_the_right_hand_sides(p):
    """The stiff steps use df/dLM: checked against central differences."""
    c = curves_for(p)
    loading = GenericLoading(ml.exponential_length(0.44, 0.41), c.tendon)
    activation = RampActivation(0.1, 0.5, 0.9, initial=0.3)
    rng = np.random.default_rng(3)
    for law in (ml.EvolutionLaw(p), ml.ElasticHill(p)):
        f, jac = law.rhs(loading, activation), law.jacobian(loading, activation)
        for t, lm in zip(rng.uniform(0, 1, 50), rng.uniform(0.025, 0.05, 50)):
            h = 1e-7
            numeric = (f(t, lm + h) - f(t, lm - h)) / (2 * h)
            assert jac(t, lm) == pytest.approx(numeric, rel=1e-5, abs=1e-6)


def test_elastic_hill_on_a_slack_tendon_stops_in_words(p):
    """With tendon and parallel element slack, tau = 0 and Hill's inversion gives v = -b/A =
    -vmax whatever the length: the muscle would run through zero (once 200 000 steps and
    -193 mm). It stops where its active force vanishes, or at the latest at zero length."""
    q = dataclasses.replace(p, tendon_slack_length=0.5285)  # longer than the total length
    res = ml.simulate(ml.Isometric(0.407, 0.052, 1.0), q, model="elastic_hill")
    assert not res.ok and "has no muscle speed" in res.message
    assert res.muscle_length.min() > 0.0 and res.stats["steps"] < 100
    assert res.events[-1].name == "domain_reached"
    # a wide force-length curve keeps the active force up to zero length: the length stops it
    wide = dataclasses.replace(q, min_muscle_length=0.005, max_muscle_length=0.25)
    res = ml.simulate(ml.Isometric(0.407, 0.052, 1.0), wide, model="elastic_hill")
    assert not res.ok and "the muscle length reached 0 mm" in res.message
    assert res.muscle_length.min() >= 0.0 and res.stats["steps"] < 100
    # the evolution law slows down as the active force fades, and runs to the end
    assert ml.simulate(ml.Isometric(0.407, 0.052, 1.0), q).ok


def test_a_stiff_stretch_of_elastic_hill_is_taken_by_the_implicit_steps(p):
    """Low activation holding a heavy load on the parallel element: near the steady state
    tau ~ tau0 ~ 0.08 N and df/dLM ~ -6e5 1/s. Dormand-Prince alone needed 200 000 steps."""
    q = dataclasses.replace(p, max_muscle_length=0.2093)
    res = ml.simulate(ml.Isotonic(2553.12, 0.02125, 0.0699), q, duration=2.727,
                      model="elastic_hill")
    assert res.ok and res.stats["stiff_steps"] > 0 and res.stats["steps"] < 1000


def test_elastic_hill_follows_a_fast_stiff_and_nonlinear_stretch_in_few_steps():
    """Reliability issue 3 (every parameter within its slider's range): the total length drops
    fast while the muscle, with an active force of ~1e-5 F0M, follows it on a slow manifold
    where |df/dLM| ~ 1e6 1/s and the denominator tau + A tau0 changes threefold within a
    step. A linearly implicit method (RODAS4, one Jacobian per step) needed 8123 steps of
    ~1 us there (144-280 ms); full Newton iterations of Radau IIA take long steps."""
    q = dataclasses.replace(ml.soleus(), max_isometric_force=5430.0, min_muscle_length=0.0085,
                            optimal_muscle_length=0.0635, max_muscle_length=0.105,
                            resting_muscle_length=0.063, tendon_slack_length=0.151,
                            tendon_strain_at_max_force=0.132, tendon_shape=1.9, pe_c1=43.5,
                            pe_c2=3.6, fibre_twitch=25.0)
    length = ml.sampled_length(
        [0.0, 0.0567612608968786, 0.9599941010879053, 1.1276234298881338, 1.2701349273360865,
         1.351621511040379, 1.5518760822005213, 1.5605170938652475, 1.569959151165326,
         1.9152225461352217],
        [0.1558157008078227, 0.15566100473264569, 0.15405273240117465, 0.15543035421257442,
         0.15490561127595506, 0.15521452152178797, 0.1555605320740526, 0.15439901593654612,
         0.15505112053512188, 0.1538086274648132])
    experiment = ml.Generic(length, ml.ramp_activation(0.2672448437077688, 0.8726786560600437,
                                                       0.060151727419702095,
                                                       0.43900411807896367))
    res = ml.simulate(experiment, q, duration=2.145804560467016, samples=1001,
                      model="elastic_hill")
    assert res.ok and res.stats["steps"] < 400, res.stats


def test_elastic_hill_reaches_its_vanishing_active_force_in_few_steps():
    """Reliability issue 3: a low activation on a muscle shortened far from its optimal length
    (fL ~ 3e-5): the active force falls to the model's guard (1e-6 F0M) at 0.048 s, on a stiff
    stretch where RODAS4 took 3203 steps (55-95 ms); the run stops there in words, every
    length within the accuracy claim of the tight solve."""
    q = dataclasses.replace(ml.soleus(), max_isometric_force=2820.0, min_muscle_length=0.0725,
                            optimal_muscle_length=0.1115, max_muscle_length=0.1205,
                            resting_muscle_length=0.0915, tendon_slack_length=0.294,
                            tendon_strain_at_max_force=0.136, tendon_shape=3.3, pe_c1=71.0,
                            pe_c2=2.9, fibre_twitch=13.5)
    experiment = ml.Generic(ml.exponential_length(0.44694497792081167, 0.3604518606887552,
                                                  rate=13.029869223268363),
                            0.03285339952272026, initial_muscle_length=0.09915259164243911)
    res = ml.simulate(experiment, q, duration=1.4323506474131935, samples=3267,
                      model="elastic_hill")
    assert not res.ok and "has no muscle speed" in res.message
    assert 0.045 < res.t[-1] < 0.05 and res.stats["steps"] < 300, res.stats
    lm = ind.solve_experiment(res.experiment, q, float(res.t[-1]), int(res.t.size),
                              "elastic_hill")
    assert np.max(np.abs(res.muscle_length - lm)) < ACCURACY


def test_rigid_hill_follows_a_sampled_activation_without_a_scan_at_every_knot(monkeypatch):
    """Reliability issue 3 (42 ms): a sampled activation of 29 knots on a gastrocnemius with
    tendon_shape 0.8, whose balance jumps between branches 17 times. The full scan for a
    root (choose_root) ran at every knot (46 scans, 67 Newton calls); at a corner the inputs
    are continuous and the stretch starts near the last solution, and a time fixed after a
    jump re-solves the rest only where it does not follow on."""
    from musclelab import continuation
    from musclelab.formulations import rigid_hill

    calls = {"scan": 0, "newton": 0}
    scan, newton = rigid_hill.choose_root, continuation.newton

    def counted_scan(*args):
        calls["scan"] += 1
        return scan(*args)

    def counted_newton(*args, **kwargs):
        calls["newton"] += 1
        return newton(*args, **kwargs)

    monkeypatch.setattr(rigid_hill, "choose_root", counted_scan)
    monkeypatch.setattr(continuation, "newton", counted_newton)
    q = dataclasses.replace(ml.gastrocnemius_medialis(), tendon_shape=0.8)
    activation = ml.sampled_activation(
        [0.030064524885419632, 0.06539570355149087, 0.09662606258109453, 0.15630380003838726,
         0.1933606790400143, 0.29015869054483184, 0.2917727226678953, 0.3358449482494946,
         0.3426922132780424, 0.34998352255776255, 0.36814864773362804, 0.3801611390136865,
         0.3807436775205725, 0.389642067294583, 0.39540698170675453, 0.4051494588420725,
         0.41537734646324764, 0.42711263344145284, 0.495541976330969, 0.5194678304063082,
         0.5231684702523843, 0.5332497158714544, 0.550034196442029, 0.5896758944324579,
         0.5988449608109874, 0.604906125551869, 0.6075060750800616, 0.6088081963845289,
         0.6192247493372176],
        [0.3937859363141608, 0.2858757149350445, 0.2037121622909692, 0.7818571965750564,
         0.36847367776836915, 0.1520123672699957, 0.9722480816811444, 0.5689232208361953,
         0.7230442194142782, 0.26410536802996054, 0.13183197165313984, 1.0341577165309463,
         0.2091371613437575, -0.050436430770159246, 1.0472344987077102, 0.018343134152547527,
         0.5277175964478253, 0.6493238417833205, 0.6990238717911813, 0.04777887616382415,
         0.09685513575536311, 0.40278385281585194, 0.3995051493474461, 0.5870220357178506,
         0.47257788120008004, 0.9621460461998447, -0.009829668983925177, 0.3071731556894184,
         0.9562609237956184], clip=True)
    experiment = ml.Isometric(0.4698466742983516, 0.06275498597977491, activation)
    res = ml.simulate(experiment, q, duration=0.5962888778155992, samples=1001,
                      model="rigid_hill")
    assert res.ok, res.message
    assert calls["scan"] < 25 and calls["newton"] < 55, calls
    phi3, LM3, _ = ml.rigid_tendon.required_activation(res, q)  # the balance holds
    np.testing.assert_allclose(phi3, res.activation, atol=1e-6)


def test_rigid_hill_without_a_balance_mid_run_stops_in_words(p):
    q = dataclasses.replace(p, tendon_slack_length=0.40)
    res = ml.simulate(ml.Generic(ml.exponential_length(0.43, 0.395, 4.0), 1.0), q,
                      model="rigid_hill")
    assert not res.ok and "finds no muscle length at which tendon and muscle balance" \
        in res.message
    assert 0.0 < res.t[-1] < 1.0 and res.events[-1].name == "domain_reached"


def test_elastic_hill_refuses_a_vanishing_active_force(p):
    """Far from the optimal length (fL ~ 1e-13) the elastic-Hill speed swings from -vmax to +b
    within 1e-12 m of tendon stretch: once 200 000 steps; below a millionth of F0M of active
    force the model is refused in words."""
    from musclelab.domain import MIN_ACTIVE_FRACTION

    q = ml.MuscleParameters(
        max_isometric_force=2706.3, min_muscle_length=0.0645, optimal_muscle_length=0.10047,
        max_muscle_length=0.1679, resting_muscle_length=0.1522, tendon_slack_length=0.29634,
        tendon_strain_at_max_force=0.1144, tendon_shape=5.645, pe_c1=34.31, pe_c2=4.067,
        fibre_twitch=23.06)
    experiment = ml.Generic(ml.exponential_length(0.30555, 0.326079, rate=25.0775), 0.87)
    LM0 = experiment.initial_muscle_length_for(q)
    assert 0.87 * curves_for(q).force_length.scalar(LM0) < MIN_ACTIVE_FRACTION
    with pytest.raises(ml.ModelDomainError, match="has no muscle speed"):
        ml.simulate(experiment, q, model="elastic_hill", duration=2.557)
    assert ml.simulate(experiment, q, duration=2.557).ok  # the evolution law has no such gap
