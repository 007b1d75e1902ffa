"""How long a random in-range slider setting blocks the kernel, for every lab and preset.

The seeded sweep of tests/test_ui_sweep.py (the same settings, and more of the same streams:
tests/ui_settings.py), timed:
for each lab and preset it sets every control to a random in-range value and updates once,
as a student's slider move does, and prints the median, 99th percentile and maximum of the
two blocks of kernel-side work it gives, as musclelab/ui/timing.py records them (the update:
the runs, the equilibria, the force-length plane; the redraw: the other figures, with the
rigid-tendon analysis they show, a callback of its own in a kernel) against the 10 ms budget
for each, and of their sum, with the slowest settings in words. No run is kept or computed
ahead (musclelab/ui/cache.py), so every update computes its runs; the widget messages are
JSON-encoded as a kernel would send them (benchmarks/bench_ui_kernel.py).

    .venv/bin/python benchmarks/bench_ui_sweep.py [--settings 50] [--slowest 5]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import comm
import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests"))
sys.path.insert(0, str(REPO / "benchmarks"))

import results  # noqa: E402  (benchmarks/results.py: RESULTS.md)
from bench_ui_kernel import BUDGET_MS, EncodingComm, load_average  # noqa: E402
from ui_settings import BEFORE, SETTINGS_PER_PRESET, UPDATED, sweep, sweep_seed  # noqa: E402

#: Settings per lab and preset: the test's, and more from the same seeded streams.
BENCH_SETTINGS = 50


def describe(lab, setting) -> str:
    """The setting in short words: the lab's own, and the parameters changed."""
    words = lab.settings_words()
    changed = [name for name, s in lab.parameter_sliders.items() if s in setting]
    return words + (f"; parameters changed: {', '.join(changed)}" if changed else "")


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--settings", type=int, default=BENCH_SETTINGS,
                        help="random settings per lab and preset (the first "
                             f"{SETTINGS_PER_PRESET} are the test's)")
    parser.add_argument("--slowest", type=int, default=5, help="slowest settings to list")
    args = parser.parse_args(argv)
    comm.create_comm = EncodingComm

    import musclelab as ml
    from musclelab.ui import batch, timing
    from musclelab.ui.cache import SnapshotCache
    from musclelab.ui.labs import lab_class

    batch.channel().ready = True  # as once a page has loaded the channel's front end
    print(f"bench_ui_sweep: {args.settings} random settings per lab and preset, seeded as "
          f"tests/test_ui_sweep.py; every update computes its runs; load average before: "
          f"{load_average()}")
    print("update: the runs and the force-length plane; redraw: the other figures (a block of "
          "its own); over: blocks over the budget")
    print(f"{'lab':11s} {'preset':24s} {'updates':>7s} {'update ms (median/p99/max)':>27s} "
          f"{'redraw ms (median/max)':>23s} {'total max':>9s} {'over 10 ms':>10s}")
    every, every_redraw, totals, slow = [], [], [], []
    import musclelab.ui as mui

    # the test's: every experiment's lab, then the rigid-versus-elastic lab
    labs = (*(lab_class(name) for name in ml.EXPERIMENTS), mui.ComparisonLab)
    from musclelab.ui.app import freeze_heap

    for k, cls in enumerate(labs):
        lab = cls()
        freeze_heap()  # as the app notebook and the class server do once the app is built
        lab.cache = SnapshotCache(size=0)
        timer = timing.attach(lab)
        for j, preset in enumerate(ml.PRESETS):
            times, redraws = [], []
            for stage, setting in sweep(lab, preset, sweep_seed(k, j), args.settings):
                if stage == BEFORE:
                    timer.clear()
                if stage != UPDATED:
                    continue
                ms = timer.last_update * 1e3
                redraw = timer.last_redraw * 1e3 if timer.redraws \
                    else 0.0  # a setting refused: nothing redrawn
                times.append(ms)
                redraws.append(redraw)
                slow.append((max(ms, redraw), ms, redraw, lab.kind, preset,
                             describe(lab, setting)))
            t, r = np.array(times), np.array(redraws)
            every.extend(times)
            every_redraw.extend(redraws)
            totals.extend(t + r)
            over = np.count_nonzero(t > BUDGET_MS) + np.count_nonzero(r > BUDGET_MS)
            print(f"{lab.kind:11s} {preset:24s} {t.size:7d} {np.median(t):9.2f} /"
                  f"{np.percentile(t, 99):6.2f} /{t.max():6.1f} {np.median(r):12.2f} /"
                  f"{r.max():7.1f} {(t + r).max():9.1f} {over:10d}")
    t, r, total = np.array(every), np.array(every_redraw), np.array(totals)
    over = np.count_nonzero(t > BUDGET_MS) + np.count_nonzero(r > BUDGET_MS)
    print(f"all {t.size} updates: update median {np.median(t):.2f} ms, p99 "
          f"{np.percentile(t, 99):.1f} ms, max {t.max():.1f} ms; redraw median "
          f"{np.median(r):.2f} ms, p99 {np.percentile(r, 99):.1f} ms, max {r.max():.1f} ms; "
          f"both together max {total.max():.1f} ms; {over} blocks over the "
          f"{BUDGET_MS:.0f} ms budget ({100.0 * over / (2 * t.size):.1f} %)")
    print(f"slowest {args.slowest} (update + redraw):")
    for _, ms, redraw, kind, preset, words in sorted(slow, reverse=True)[:args.slowest]:
        print(f"  {ms:6.1f} + {redraw:5.1f} ms  {kind} / {preset}: {words}")
    print(f"load average after: {load_average()}")
    return 0


if __name__ == "__main__":
    with results.recorded():
        t0 = time.perf_counter()
        code = main()
        print(f"({time.perf_counter() - t0:.0f} s)")
    sys.exit(code)
