"""Solver speed and accuracy: the thesis cases, a sweep of random in-range settings, ml.compare.

1. The thesis cases: the median time of one 1-s ``ml.simulate(..., samples=1001)`` and, in the
   same run, a plain ``scipy.integrate.solve_ivp`` of the same law (LSODA, rtol 1e-8, numpy
   right-hand side, outputs vectorised over the samples), and the largest muscle-length error
   against a tight (DOP853, rtol 1e-11) solve of tests/independent.py.
2. A seeded sweep of random settings a student can reach: a preset with none, some or all of
   its parameters moved within the sliders' ranges, an experiment of ``ml.EXPERIMENTS`` with
   every input drawn within its description's range (an optional one left out half the time,
   a sampled L(t) instead of the exponential sometimes), a constant, step, ramp or sampled
   activation (a few knots, sometimes beyond [0, 1] and clipped) within the activation
   panel's ranges, a duration of 0.1-3 s, 401 samples (the labs' live resolution). Each
   setting is run by the three formulations; for each it prints the median, p99 and maximum
   CPU time of one simulate, how many runs a step cap stopped, how many were refused or
   stopped in words, and the worst muscle-length error against tests/independent.py over the
   well-conditioned runs (the rigid-tendon model has no ODE where the length is prescribed:
   there it prints its largest balance residual; under a load it is the elastic model).
3. ``ml.compare`` (three formulations) on the thesis cases, 1 s, 1001 samples, and the elastic
   Hill solve against a plain solve_ivp (LSODA, rtol 1e-8) of the same equations.

Run: ``.venv/bin/python benchmarks/bench_solver.py`` (``--quick``: fewer repetitions and a
200-setting sweep).
"""

from __future__ import annotations

import argparse
import dataclasses
import platform
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import musclelab as ml
from musclelab.curves import curves_for
from musclelab.integrator import MAX_STEPS
from musclelab.parameters import PARAMETER_NAMES, parameter_info
from musclelab.ui import defaults as d

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import independent as ind  # noqa: E402  (the second statement of the model)
import results  # noqa: E402  (benchmarks/results.py: RESULTS.md)
from phases import phase_samples  # noqa: E402  (tests/phases.py)

DURATION, SAMPLES = 1.0, 1001
ACCURACY_GOAL = 2e-6  # m
SWEEP_P99_GOAL, SWEEP_MAX_GOAL = 5e-3, 50e-3  # s
COMPARE_GOAL = 3e-3  # s, three solves of a 1-s case with 1001 samples
MODELS = ("evolution", "elastic_hill", "rigid_hill")
ACTIVATION_KINDS = ("constant", "step", "ramp", "samples")
#: Most knots of a drawn sampled activation or length.
MAX_KNOTS = 8
#: A run whose start, moved by START_NUDGE m, moves CONDITION times as much is ill conditioned:
#: the accuracy claim is for well-conditioned runs (tests/test_properties.py).
CONDITION, START_NUDGE = 100.0, 1e-9
CASES = {
    "isometric 0.423 / 0.048": ml.Isometric(0.423, 0.048, 1.0),
    "isometric 0.407 / 0.052": ml.Isometric(0.407, 0.052, 1.0),
    "isometric 0.4349 / 0.03": ml.Isometric(0.4349, 0.03, 1.0),
    "isotonic 1300 N / 0.025": ml.Isotonic(1300.0, 0.025, 1.0),
    "isotonic 1300 N / 0.046": ml.Isotonic(1300.0, 0.046, 1.0),
    "generic 0.415 -> 0.405": ml.Generic(ml.exponential_length(0.415, 0.405, 8.0), 1.0),
}


def median_time(fn, repeat, clock=time.perf_counter):
    times = []
    for _ in range(repeat):
        t0 = clock()
        fn()
        times.append(clock() - t0)
    return statistics.median(times)


def plain_rhs(experiment, p, law="evolution"):
    """The numpy right-hand side a researcher would hand to solve_ivp (same curves)."""
    c = curves_for(p)
    loading = experiment.loading(p)
    phi = experiment.activation_profile
    A = p.hill_a / p.max_isometric_force

    def rhs(t, y):
        lm = y[0]
        tau = loading.tendon_force(t, np.array([lm]))[0] - c.parallel(lm)
        tau0 = phi(t) * p.max_isometric_force * c.force_length(lm)
        den = tau + (p.hill_a if law == "evolution" else A * tau0)
        return [p.hill_b * (tau - tau0) / den]

    return rhs, experiment.initial_muscle_length_for(p), loading, phi


def scipy_run(experiment, p, method, rtol, atol, law="evolution"):
    rhs, lm0, loading, phi = plain_rhs(experiment, p, law)
    t = np.linspace(0, DURATION, SAMPLES)
    sol = solve_ivp(rhs, (0, DURATION), [lm0], method=method, t_eval=t, rtol=rtol, atol=atol)
    formulation = ml.EvolutionLaw(p) if law == "evolution" else ml.ElasticHill(p)
    formulation.outputs(t, sol.y[0], loading, phi)  # every output, as simulate gives
    return sol.y[0]


def independent_error(res, p):
    """Largest |LM - LM_tight| against tests/independent.py, from the experiment's numbers."""
    lm = ind.solve_experiment(res.experiment, p, float(res.t[-1]), int(res.t.size))
    return float(np.max(np.abs(res.muscle_length - lm)))


def draw_parameters(rng):
    """A preset with none, some or all of its parameters moved within their sliders' ranges
    (None if the set is refused)."""
    p = ml.preset(str(rng.choice(list(ml.PRESETS))))
    names = list(PARAMETER_NAMES)
    moved = rng.choice([0, 0, 1, 2, 3, len(names)])
    changes = {name: float(rng.uniform(*parameter_info(name)["slider"][:2]))
               for name in rng.choice(names, size=moved, replace=False)}
    try:
        return dataclasses.replace(p, **changes) if changes else p
    except ValueError:
        return None


def draw_knots(rng, lo, hi, clip_margin=0.0):
    """2 to MAX_KNOTS increasing times over the activation panel's time range and values in
    ``[lo - margin, hi + margin]``."""
    n = int(rng.integers(2, MAX_KNOTS + 1))
    times = np.sort(rng.uniform(d.ACTIVATION_TIME_RANGE.min, d.ACTIVATION_TIME_RANGE.max, n))
    times[0] = 0.0 if rng.random() < 0.7 else times[0]
    if np.any(np.diff(times) <= 0.0):
        return None
    values = rng.uniform(lo - clip_margin, hi + clip_margin, n)
    return times.tolist(), values.tolist()


def draw_activation(rng):
    """Constant, step, ramp or samples (sometimes beyond [0, 1], clipped), with the
    activation panel's ranges."""
    level = float(rng.uniform(d.ACTIVATION_RANGE.min, d.ACTIVATION_RANGE.max))
    kind = ACTIVATION_KINDS[rng.integers(len(ACTIVATION_KINDS))]
    when = (d.ACTIVATION_TIME_RANGE.min, d.ACTIVATION_TIME_RANGE.max)
    if kind == "constant":
        return kind, level
    if kind == "step":
        return kind, ml.step_activation(float(rng.uniform(*when)), level)
    if kind == "ramp":
        a, b = sorted(rng.uniform(*when, 2))
        return kind, ml.ramp_activation(float(a), float(b), level)
    clip = bool(rng.random() < 0.5)
    knots = draw_knots(rng, d.ACTIVATION_RANGE.min, d.ACTIVATION_RANGE.max,
                       0.1 if clip else 0.0)
    if knots is None:
        return None
    return ("clipped samples" if clip else "samples",
            ml.sampled_activation(*knots, clip=clip))


def random_setting(rng):
    """One setting a student can reach (see the module docstring): (experiment, parameters,
    duration, activation kind), or None if it is refused while being built."""
    p = draw_parameters(rng)
    drawn = draw_activation(rng)
    if p is None or drawn is None:
        return None
    kind, activation = drawn
    description = ml.EXPERIMENTS[str(rng.choice(list(ml.EXPERIMENTS)))]
    values = {}
    for item in description.inputs:
        if item.optional and rng.random() < 0.5:
            values[item.name] = None
        else:
            values[item.name] = float(rng.uniform(*item.range(p)))
    for file in description.files:
        if file.reads == "length" and rng.random() < 0.3:
            knots = draw_knots(rng, *description.input(file.replaces[0]).range(p))
            if knots is None:
                return None
            values[file.name] = ml.sampled_length(*knots)
    try:
        experiment = description.build(values, activation)
    except ValueError:
        return None
    duration = float(rng.uniform(d.DURATION_RANGE.min, d.DURATION_RANGE.max))
    return experiment, p, duration, kind


def growth(res, p, law):
    """How many times a change of START_NUDGE m of the start grows over the run (its
    condition, from two tight solves)."""
    lm0 = float(res.muscle_length[0])
    ends = float(res.t[-1]), int(res.t.size)
    a = ind.solve_experiment(dataclasses.replace(res.experiment, initial_muscle_length=lm0),
                             p, *ends, law)
    b = ind.solve_experiment(dataclasses.replace(res.experiment,
                                                 initial_muscle_length=lm0 + START_NUDGE),
                             p, *ends, law)
    return float(np.max(np.abs(b - a))) / START_NUDGE


def rigid_residual(res, p):
    """The rigid-tendon run's largest balance residual FT(L - LM) - FPE - phi F0M fL fV(dL/dt)
    from tests/independent.py's formulas, on the samples of the phases where the length is
    prescribed: (over F0M, over the larger of F0M and the contractile force there); None if no
    phase prescribes it (under a load it is the elastic model, checked as such). The second
    is the one to read where fV is large: the reference's Gaussian fL (scipy's curve_fit)
    meets the code's to about 1e-5 for asymmetric fit points (tests/test_properties.py's
    FIT_PRECISION), and fV, up to ~25 near b, multiplies that difference."""
    held = np.zeros(res.t.size, dtype=bool)
    for inside, loading in phase_samples(res):
        if loading.controls == "length":
            held |= inside
    if not held.any() or res.t.size < 2:
        return None
    P = ind.numbers_of(p)
    v, LM = res.contraction_speed[held], res.muscle_length[held]
    fv = np.where(v < -P.VMAX, 0.0, 0.25 * (P.VMAX + v) / (0.25 * P.VMAX - v))
    active = res.activation[held] * P.F0M * ind.fl(LM, P) * fv
    balance = np.abs(ind.ft(res.total_length[held] - LM, P) - ind.fpe(LM, P) - active)
    return (float(np.max(balance)) / P.F0M,
            float(np.max(balance / np.maximum(P.F0M, np.abs(active)))))


class Tally:
    """One formulation's figures over the sweep."""

    def __init__(self):
        self.times, self.outcomes, self.capped = [], {}, 0
        self.slowest = (0.0, None)
        self.worst, self.ill, self.unchecked = (0.0, None), 0, 0
        self.residual = (0.0, None)
        self.relative_residual = 0.0

    def count(self, key):
        self.outcomes[key] = self.outcomes.get(key, 0) + 1


def sweep(n, seed=20261215, check_accuracy=True):
    """``n`` random settings, each run by every formulation: a :class:`Tally` each."""
    rng = np.random.default_rng(seed)
    tallies = {model: Tally() for model in MODELS}
    # warm every import and cache path once (first calls import scipy modules)
    for model in MODELS:
        ml.simulate(ml.Isometric(0.423, 0.048, ml.step_activation(0.1, 1.0, 0.5)), ml.soleus(),
                    model=model)
    done = 0
    while done < n:
        setting = random_setting(rng)
        if setting is None:
            continue
        done += 1
        exp, p, duration, kind = setting
        for model, tally in tallies.items():
            t0 = time.process_time()
            try:
                res = ml.simulate(exp, p, duration=duration, samples=d.LIVE_SAMPLES,
                                  model=model)
            except ValueError:
                tally.times.append(time.process_time() - t0)
                tally.count("refused at the start")
                continue
            elapsed = time.process_time() - t0
            tally.times.append(elapsed)
            if elapsed > tally.slowest[0]:
                tally.slowest = (elapsed, setting)
            tally.count("ran to the end" if res.ok else "stopped in words")
            tally.capped += res.stats["steps"] >= MAX_STEPS
            if not check_accuracy or res.t.size < 2:
                continue
            law = "elastic_hill" if model == "rigid_hill" else model
            if model == "rigid_hill":
                residuals = rigid_residual(res, p)
                if residuals is not None:
                    residual, relative = residuals
                    tally.relative_residual = max(tally.relative_residual, relative)
                    if residual > tally.residual[0]:
                        tally.residual = (residual, (setting, model))
                    continue
            if not res.ok:
                continue
            try:
                lm = ind.solve_experiment(res.experiment, p, float(res.t[-1]),
                                          int(res.t.size), law)
            except Exception:  # the reference refuses what it cannot solve
                tally.unchecked += 1
                continue
            err = float(np.max(np.abs(res.muscle_length - lm)))
            if err > ACCURACY_GOAL:
                try:
                    condition = growth(res, p, law)
                except Exception:  # the reference cannot solve the nudged start
                    tally.unchecked += 1
                    continue
                if condition >= CONDITION:
                    tally.ill += 1  # ill conditioned: the claim does not apply
                    continue
            if err > tally.worst[0]:
                tally.worst = (err, (setting, model))
    return tallies


def report(model, tally):
    times = np.array(tally.times)
    p99, top = np.percentile(times, 99), times.max()
    print(f"{model}:")
    print(f"  CPU time of one simulate: median {np.median(times) * 1e3:.2f} ms, p99 "
          f"{p99 * 1e3:.2f} ms, max {top * 1e3:.2f} ms (goals: p99 < "
          f"{SWEEP_P99_GOAL * 1e3:g} ms, max < {SWEEP_MAX_GOAL * 1e3:g} ms): "
          + ("met" if p99 < SWEEP_P99_GOAL and top < SWEEP_MAX_GOAL else "NOT MET"))
    if top >= SWEEP_MAX_GOAL:
        print(f"    slowest setting: {tally.slowest[1]}")
    print("  outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(tally.outcomes.items())))
    print(f"  stopped by a step cap: {tally.capped} (goal 0)")
    err, where = tally.worst
    if model == "rigid_hill":
        res_max, res_where = tally.residual
        print(f"  prescribed length: no ODE, the largest balance residual {res_max:.2e} F0M "
              f"(tests/test_properties.py allows 1e-6 F0M), {tally.relative_residual:.1e} of "
              f"the larger of F0M and the contractile force (the reference's fL fit meets the "
              f"code's to ~1e-5, times fV); under a load it is the elastic model:")
    print(f"  worst muscle-length error against a tight solve (well-conditioned runs that ran "
          f"to the end; {tally.ill} ill conditioned, {tally.unchecked} not solved by the "
          f"reference): {err:.2e} m (goal <= {ACCURACY_GOAL:g} m): "
          f"{'met' if err <= ACCURACY_GOAL else 'NOT MET'}")
    if err > ACCURACY_GOAL:
        print(f"    worst setting: {where}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="fewer repetitions, smaller sweep")
    args = ap.parse_args()
    rep_fast, rep_slow, n_sweep = (20, 3, 200) if args.quick else (200, 10, 1000)
    warnings.simplefilter("ignore")
    p = ml.soleus()
    print(f"machine: {platform.machine()}, {platform.python_version()}, numpy {np.__version__}")

    print("\n1. thesis cases, one 1-s run with 1001 samples")
    print(f"{'case':26s} {'simulate':>10s} {'LSODA':>10s} {'ratio':>6s} {'max |dLM|':>10s}")
    worst = 0.0
    for name, exp in CASES.items():
        ml.simulate(exp, p, DURATION, SAMPLES)  # warm the caches (curve fit)
        t_fast = median_time(lambda e=exp: ml.simulate(e, p, DURATION, SAMPLES), rep_fast)
        t_plain = median_time(lambda e=exp: scipy_run(e, p, "LSODA", 1e-8, 1e-10), rep_slow)
        err = independent_error(ml.simulate(exp, p, DURATION, SAMPLES), p)
        worst = max(worst, err)
        print(f"{name:26s} {t_fast * 1e3:8.3f}ms {t_plain * 1e3:8.2f}ms "
              f"{t_plain / t_fast:5.0f}x {err:10.2e}")
    print(f"worst muscle-length error {worst:.2e} m (goal <= {ACCURACY_GOAL:g} m): "
          f"{'met' if worst <= ACCURACY_GOAL else 'NOT MET'}")

    print(f"\n2. sweep of {n_sweep} random in-range settings (seeded; all presets, slider "
          f"ranges, every experiment from its description, constant, step, ramp and sampled "
          f"activations; {d.LIVE_SAMPLES} samples), each run by the three formulations")
    for model, tally in sweep(n_sweep).items():
        report(model, tally)

    print("\n3. ml.compare (evolution law, elastic Hill, rigid Hill), 1 s, 1001 samples")
    print(f"{'case':26s} {'compare':>10s} {'elastic':>10s} {'LSODA':>10s} {'ratio':>6s}")
    slowest = 0.0
    for name, exp in CASES.items():
        ml.compare(exp, p, DURATION, SAMPLES)
        t_cmp = median_time(lambda e=exp: ml.compare(e, p, DURATION, SAMPLES), rep_fast // 2)
        slowest = max(slowest, t_cmp)
        t_el = median_time(lambda e=exp: ml.simulate(e, p, DURATION, SAMPLES,
                                                      model="elastic_hill"), rep_fast)
        t_ref = median_time(lambda e=exp: scipy_run(e, p, "LSODA", 1e-8, 1e-10, "elastic"),
                            rep_slow)
        print(f"{name:26s} {t_cmp * 1e3:8.3f}ms {t_el * 1e3:8.3f}ms {t_ref * 1e3:8.2f}ms "
              f"{t_ref / t_el:5.0f}x")
    print(f"slowest compare {slowest * 1e3:.2f} ms (goal < {COMPARE_GOAL * 1e3:g} ms): "
          f"{'met' if slowest < COMPARE_GOAL else 'NOT MET'}")


if __name__ == "__main__":
    with results.recorded():
        code = main()
    sys.exit(code)
