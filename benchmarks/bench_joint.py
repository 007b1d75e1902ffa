"""The ankle (model.md §12): how fast and how exact its runs, postures and holding lines are.

    .venv/bin/python benchmarks/bench_joint.py            # ~1 min
    .venv/bin/python benchmarks/bench_joint.py --quick    # fewer settings

Random in-range settings (both activations constant or a step each, gravity on or off, a start
within the range of motion): for each, the CPU time of

  ml.simulate_joint           a 1-s run (the default 1001 samples)
  solve_ivp LSODA, rtol 1e-7  the same four equations as tests/independent_joint.py states them
                              from model.md alone, restarted at each step of an activation (the
                              yardstick of a general solver at the package's tolerance)
  ml.static_postures          the postures of the setting's final activations
  ml.holding_activations      the line that holds the run's final angle

and, on every fourth setting, the worst angle and muscle-length errors of the run against the
independent solve at rtol 1e-11. The Ankle lab computes the first in one block of a slider move
and the third and fourth in a second (musclelab/ui/ankle/lab.py); the dashboard's budget is
10 ms per block (issue 16; benchmarks/bench_ui_kernel.py times the lab's blocks themselves).
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
import warnings
from pathlib import Path

import numpy as np

import musclelab as ml

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
import independent_joint as ij  # noqa: E402  (the four equations from model.md alone)
import results  # noqa: E402  (benchmarks/results.py: RESULTS.md)

SEED = 16


def cpu(f, *args, repeat: int = 3, **kw):
    """The smallest CPU time of ``repeat`` calls [s], and the last result."""
    best, out = math.inf, None
    for _ in range(repeat):
        t0 = time.process_time()
        out = f(*args, **kw)
        best = min(best, time.process_time() - t0)
    return best, out


def settings(n: int, rng):
    for _ in range(n):
        gravity = float(rng.choice([9.81, 0.0]))
        acts = []
        for _ in range(2):
            level = float(rng.uniform(0.0, 1.0))
            acts.append(level if rng.random() < 0.5 else
                        ml.step_activation(float(rng.uniform(0.05, 0.6)), level,
                                           initial=float(rng.uniform(0.0, 1.0))))
        theta0 = float(rng.uniform(math.radians(-15.0), math.radians(30.0)))
        yield gravity, acts[0], acts[1], theta0


def final_level(act) -> float:
    return float(act(1.0)) if not isinstance(act, float) else act


def pct(values, q):
    return float(np.percentile(values, q))


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="40 settings instead of 200")
    args = parser.parse_args(argv)
    n = 40 if args.quick else 200
    rng = np.random.default_rng(SEED)
    times = {"simulate_joint": [], "LSODA": [], "static_postures": [],
             "holding_activations": [], "statics": []}
    steps, errors, refused, stopped = [], [], 0, 0
    for k, (gravity, sol, ta, theta0) in enumerate(settings(n, rng)):
        ankle = ml.Ankle(gravity=gravity)
        try:
            t_run, run = cpu(ml.simulate_joint, ankle, sol, ta, initial_angle=theta0)
        except ValueError:
            refused += 1
            continue
        if not run.ok:
            stopped += 1
        J = ij.numbers_of_ankle(ankle)
        y0 = (theta0, 0.0, run.soleus.muscle_length[0], run.tibialis.muscle_length[0])
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            t_ref, _ = cpu(ij.solve_joint, J, sol, ta, 1.0, y0, run.t, rtol=1e-7, atol=1e-10,
                           repeat=1)
        t_post, _ = cpu(ml.static_postures, ankle, final_level(sol), final_level(ta))
        angle = float(np.clip(run.angle[-1], *ankle.angle_span))
        t_hold, _ = cpu(ml.holding_activations, ankle, angle)
        for name, value in (("simulate_joint", t_run), ("LSODA", t_ref),
                            ("static_postures", t_post), ("holding_activations", t_hold),
                            ("statics", t_post + t_hold)):
            times[name].append(value * 1e3)
        steps.append(run.steps)
        if k % 4 == 0 and run.ok:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                tight = ij.solve_joint(J, sol, ta, 1.0, y0, run.t)
            y = tight.y
            errors.append((float(np.nanmax(np.abs(run.angle - y[0]))),
                           float(np.nanmax(np.abs(run.soleus.muscle_length - y[2]))),
                           float(np.nanmax(np.abs(run.tibialis.muscle_length - y[3])))))
    print(f"bench_joint: {n} random settings of the ankle (constant or step activations, "
          f"gravity on/off), {refused} refused at the start, {stopped} stopped in words")
    print(f"{'':34}{'median':>9}{'p99':>9}{'max':>9}  [ms of CPU]")
    for name, values in times.items():
        label = {"statics": "the lab's statics block (3rd + 4th)"}.get(name, name)
        print(f"{label:34}{statistics.median(values):9.2f}{pct(values, 99):9.2f}"
              f"{max(values):9.2f}")
    ratio = [b / a for a, b in zip(times["simulate_joint"], times["LSODA"])]
    print(f"simulate_joint is {statistics.median(ratio):.1f}x faster than LSODA (median); "
          f"steps per 1-s run: median {statistics.median(steps):.0f}, max {max(steps)}")
    if errors:
        worst = np.max(np.array(errors), axis=0)
        print(f"worst error against the rtol 1e-11 solve ({len(errors)} runs): angle "
              f"{worst[0]:.2g} rad, soleus LM {worst[1]:.2g} m, tibialis LM {worst[2]:.2g} m")
    yard = ml.Isometric(0.423, 0.048, 1.0)
    t_iso = statistics.median(cpu(ml.simulate, yard, ml.soleus(), repeat=1)[0]
                              for _ in range(40))
    print(f"yardstick: one isometric run of ml.simulate {t_iso * 1e3:.2f} ms "
          f"(0.32-0.36 ms when this VM is quiet, since 12-25)")
    worst = max(statistics.median(times["simulate_joint"]), statistics.median(times["statics"]))
    print(f"target each block of a lab's update <= 10 ms (median; the run, the statics): "
          f"{'met' if worst <= 10 else 'MISSED'} (worst {worst:.1f} ms)")


if __name__ == "__main__":
    with results.recorded():
        main()
