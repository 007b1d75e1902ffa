"""ml.sweep against the loop of ml.simulate and solve_ivp, on the same mixed 1-s scenarios.

The scenarios (seeded): the isometric, isotonic and quick-release experiments in equal parts,
every input drawn within the range its slider offers (ml.EXPERIMENTS) for one of the four
presets, a constant, step or ramp activation (levels in [0, 1], times in the first 0.6 s), the
evolution law for two lanes in three and the elastic-tendon Hill model for the third; 1 s, 1001
samples. These are the lanes the vectorised kernel integrates. It prints, in one run:

1. ``ml.sweep`` of 10,000 of them (CPU time, the extra memory its arrays take, tracemalloc's
   peak), the loop of ``ml.simulate`` over the same 10,000, and ``solve_ivp`` (LSODA, rtol
   1e-8, a plain numpy right-hand side) per scenario on a sample of them; the largest
   difference of a lane's final muscle length from its simulate run, and from the tight solve
   of tests/independent.py on a sample.
2. ``ml.sweep`` of 100 of them (the size of a live figure): median CPU time.
3. A fully mixed batch (the generic experiment, sampled activations and the rigid-tendon model
   too): the lanes the kernel does not cover run one by one (``simulation.run_end``: how
   ``ml.simulate`` ends, without its samples).

Before the figures, the time of one ``ml.simulate`` of the thesis's isometric case (0.32-0.36
ms on a quiet machine) tells how busy the machine is. Run: ``.venv/bin/python
benchmarks/bench_sweep.py`` (``--quick``: 2,000 lanes).
"""

from __future__ import annotations

import argparse
import platform
import statistics
import sys
import time
import tracemalloc
import warnings
from pathlib import Path

import numpy as np
from scipy.integrate import solve_ivp

import musclelab as ml
from musclelab.curves import curves_for
from musclelab.loading import phase_spans
from musclelab.sweeps.lanes import covered
from musclelab.sweeps.outcomes import Lane

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import independent as ind  # noqa: E402  (the second statement of the model)
import results  # noqa: E402  (benchmarks/results.py: RESULTS.md)

DURATION, SAMPLES = 1.0, 1001
GOAL_SECONDS, GOAL_RATIO, GOAL_MB, GOAL_SMALL = 0.5, 15.0, 300.0, 20e-3
KINDS = ("isometric", "isotonic", "quick_release")


def scenarios(n: int, seed: int = 20261221, mixed: bool = False):
    """``n`` lanes: kernel lanes, or with ``mixed`` every experiment, activation and model."""
    rng = np.random.default_rng(seed)
    presets = [ml.preset(name) for name in ml.PRESETS]
    kinds = tuple(ml.EXPERIMENTS) if mixed else KINDS
    lanes = []
    while len(lanes) < n:
        p = presets[rng.integers(len(presets))]
        description = ml.EXPERIMENTS[kinds[len(lanes) % len(kinds)]]
        values = {item.name: None if item.optional and rng.random() < 0.5
                  else float(rng.uniform(*item.range(p))) for item in description.inputs}
        if "release_time" in values:
            values["release_time"] = float(rng.uniform(0.0, 0.9))
        activation = _activation(rng, mixed)
        try:
            experiment = description.build(values, activation)
        except ValueError:
            continue
        models = ("evolution", "evolution", "elastic_hill") + (("rigid_hill",) if mixed else ())
        lanes.append(Lane(experiment, p, models[rng.integers(len(models))]))
    return lanes


def _activation(rng, mixed):
    level = float(rng.uniform(0.0, 1.0))
    kind = rng.integers(4) if mixed else rng.integers(3)
    if kind == 1:
        return ml.step_activation(float(rng.uniform(0.0, 0.6)), level)
    if kind == 2:
        a, b = sorted(rng.uniform(0.0, 0.6, 2))
        return ml.ramp_activation(float(a), float(b), level)
    if kind == 3:
        t = np.sort(rng.uniform(0.0, 1.0, 5))
        t[0] = 0.0
        return ml.sampled_activation(t, rng.uniform(0.0, 1.0, 5))
    return level


def sweep(lanes):
    return ml.sweep([lane.experiment for lane in lanes], [lane.parameters for lane in lanes],
                    DURATION, SAMPLES, model=[lane.model for lane in lanes])


def loop(lanes):
    out = []
    for lane in lanes:
        try:
            out.append(ml.simulate(lane.experiment, lane.parameters, DURATION, SAMPLES,
                                   model=lane.model))
        except ValueError:
            out.append(None)
    return out


def cpu(fn):
    t0 = time.process_time()
    value = fn()
    return time.process_time() - t0, value


def lsoda(lane):
    """One scenario by solve_ivp (LSODA, rtol 1e-8, atol 1e-10), phase by phase, on a plain
    numpy right-hand side of the same law; the outputs at the samples as simulate gives."""
    e, p = lane.experiment, lane.parameters
    c = curves_for(p)
    law = ml.EvolutionLaw(p) if lane.model == "evolution" else ml.ElasticHill(p)
    A = p.hill_a / p.max_isometric_force
    phi = e.activation_profile
    lm = e.initial_muscle_length_for(p)
    t = np.linspace(0.0, DURATION, SAMPLES)
    for start, end, loading in phase_spans(e.loading(p), DURATION):
        def rhs(tt, y, loading=loading):
            tau = loading.tendon_force(tt, y)[0] - c.parallel(y[0])
            tau0 = phi(tt) * p.max_isometric_force * c.force_length(y[0])
            den = tau + (p.hill_a if lane.model == "evolution" else A * tau0)
            return [p.hill_b * (tau - tau0) / den]

        inside = t[(t >= start) & (t <= end)]
        sol = solve_ivp(rhs, (start, end), [lm], method="LSODA", t_eval=inside, rtol=1e-8,
                        atol=1e-10)
        if not sol.success or sol.y.shape[1] == 0 or not np.isfinite(sol.y[0][-1]):
            return None
        law.outputs(inside, sol.y[0], loading, phi)
        lm = float(sol.y[0][-1])
    return lm


def yardstick() -> float:
    p, e = ml.soleus(), ml.Isometric(0.423, 0.048, 1.0)
    ml.simulate(e, p)
    return statistics.median(cpu(lambda: ml.simulate(e, p))[0] for _ in range(40))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="2,000 lanes")
    args = ap.parse_args()
    n = 2000 if args.quick else 10_000
    warnings.simplefilter("ignore")
    print(f"machine: {platform.machine()}, {platform.python_version()}, numpy {np.__version__}")
    print(f"yardstick: one ml.simulate of the isometric thesis case {1e3 * yardstick():.2f} ms "
          "CPU (0.32-0.36 ms on a quiet machine, since 12-25)")
    lanes = scenarios(n)
    sweep(lanes[:50])  # imports, caches
    t_sweep, s = cpu(lambda: sweep(lanes))
    tracemalloc.start()
    sweep(lanes)
    peak = tracemalloc.get_traced_memory()[1] / 1e6
    tracemalloc.stop()
    t_loop, runs = cpu(lambda: loop(lanes))
    ended = [i for i, r in enumerate(runs) if r is not None and r.ok]
    sample = [lanes[i] for i in ended[:: max(1, len(ended) // 200)]]  # runs that reach the end
    t_lsoda, _ = cpu(lambda: [lsoda(lane) for lane in sample])
    per_lsoda = t_lsoda / len(sample)
    diff = max(abs(s.final_muscle_length[i] - runs[i].muscle_length[-1]) for i in ended)
    checked = [i for i in ended[:: max(1, len(ended) // 40)]]
    tight = max(abs(s.final_muscle_length[i] - ind.solve_experiment(
        lanes[i].experiment, lanes[i].parameters, DURATION, SAMPLES, lanes[i].model)[-1])
        for i in checked)
    print(f"\n1. {n} mixed 1-s scenarios ({int(s.refused.sum())} refused at their start, "
          f"{int(s.ok.sum())} reached the end, {int(np.isfinite(s.time_at_vmax).sum())} "
          "reached -vmax)")
    print(f"   ml.sweep             {t_sweep:8.3f} s CPU   (goal <= {GOAL_SECONDS} s: "
          f"{'met' if t_sweep <= GOAL_SECONDS else 'NOT MET'})")
    print(f"   loop of ml.simulate  {t_loop:8.3f} s CPU   ({t_loop / t_sweep:.1f}x the sweep; "
          f"goal >= {GOAL_RATIO:g}x: {'met' if t_loop / t_sweep >= GOAL_RATIO else 'NOT MET'})")
    print(f"   solve_ivp (LSODA)    {per_lsoda * n:8.3f} s CPU   (per scenario "
          f"{1e3 * per_lsoda:.2f} ms on {len(sample)} that reach the end, times {n})")
    print(f"   memory: tracemalloc peak {peak:.0f} MB during the sweep (goal <= {GOAL_MB:g} MB: "
          f"{'met' if peak <= GOAL_MB else 'NOT MET'})")
    print(f"   final muscle length: largest |sweep - simulate| {diff:.2g} m over {len(ended)} "
          f"lanes; largest |sweep - tight solve| {tight:.2g} m over {len(checked)}")
    small = lanes[:100]
    t_small = statistics.median(cpu(lambda: sweep(small))[0] for _ in range(7))
    t_small_loop = cpu(lambda: loop(small))[0]
    print(f"\n2. 100 scenarios: ml.sweep {1e3 * t_small:.1f} ms CPU (median of 7; goal <= "
          f"{1e3 * GOAL_SMALL:g} ms: {'met' if t_small <= GOAL_SMALL else 'NOT MET'}); the loop "
          f"{1e3 * t_small_loop:.1f} ms")
    mixed = scenarios(n // 5, mixed=True)
    share = sum(covered(lane) for lane in mixed) / len(mixed)
    t_mixed, _ = cpu(lambda: sweep(mixed))
    t_mixed_loop, _ = cpu(lambda: loop(mixed))
    print(f"\n3. {len(mixed)} fully mixed scenarios ({100 * share:.0f} % in the kernel): "
          f"ml.sweep {t_mixed:.3f} s, loop {t_mixed_loop:.3f} s ({t_mixed_loop / t_mixed:.1f}x)")


if __name__ == "__main__":
    with results.recorded():
        main()
