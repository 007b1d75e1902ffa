"""Kernel-side time of one lab update (solve + equilibria + mark updates), per lab.

Drags the main slider of each lab (its experiment's first input) across its range, as a student
would (the rigid-vs-elastic lab once per experiment: each of its updates solves three
formulations, re-runs the evolution law with the rigid model's activation and audits the
energy), and prints the median, 90th percentile and maximum of the two blocks of work a slider
move gives the kernel (the target is under 10 ms for each), as musclelab/ui/timing.py records
them from outside the lab: the update, the runs and the force-length plane, and the redraw of
the other figures (with the rigid-tendon analysis they show), which a kernel runs as a callback
of its own a moment later (musclelab/ui/schedule.py; moves that come faster share one redraw),
so that other messages are served in between; and their sum, plus the time of one scrubber
step. Those updates keep no run (musclelab/ui/cache.py), so each one solves; "kept ms" is the
median of the same drag repeated with the runs kept, as a slider that comes back to a value, or
steps onto one computed ahead, finds them. The widget messages go as they do to a browser that
has answered (musclelab/ui/batch.py: one batch for the force-length plane and the status line,
one for the time and speed figures) and are JSON-encoded as a kernel would send them (their
binary buffers counted), so the serialisation cost is included; no front end is needed.

    .venv/bin/python benchmarks/bench_ui_kernel.py [--steps 200]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time

import comm
import numpy as np
import results  # noqa: E402  (benchmarks/results.py: RESULTS.md)

BUDGET_MS = 10.0


class EncodingComm(comm.DummyComm):
    """A comm that encodes every message like a kernel would, then drops it."""

    sent_bytes = 0
    messages = 0

    def publish_msg(self, msg_type, data=None, metadata=None, buffers=None, **keys):
        payload = json.dumps(data, default=str)
        EncodingComm.messages += 1
        EncodingComm.sent_bytes += len(payload) + sum(memoryview(b).nbytes for b in buffers or ())


def _drag_values(s, steps):
    """A back-and-forth drag over the middle 80 % of a slider's range."""
    lo, hi = s.min + 0.1 * (s.max - s.min), s.max - 0.1 * (s.max - s.min)
    ramp = np.linspace(lo, hi, steps // 2)
    return np.round(np.concatenate([ramp, ramp[::-1]]) / s.step) * s.step


def kept_run_ms(lab, timer, control, steps) -> float:
    """Median update time of a drag over values whose runs are kept already."""
    from musclelab.ui.cache import SnapshotCache

    lab.cache = SnapshotCache()
    for value in _drag_values(control, steps):  # computes and keeps the runs
        control.value = float(value)
    timer.clear()
    for value in _drag_values(control, steps):
        control.value = float(value)
    return statistics.median(np.array(timer.updates) * 1e3)


def bench_lab(lab, timer, control, steps):
    from musclelab.ui.cache import SnapshotCache

    lab.cache = SnapshotCache(size=0)  # every update solves
    timer.clear()
    EncodingComm.messages = EncodingComm.sent_bytes = 0
    for value in _drag_values(control, steps):
        control.value = float(value)
    times = np.array(timer.updates) * 1e3
    redraws = np.array(timer.redraws) * 1e3
    n_updates = len(times)
    per_update_kb = EncodingComm.sent_bytes / max(n_updates, 1) / 1024
    per_update_messages = EncodingComm.messages / max(n_updates, 1)
    scrub = []
    n = len(lab.snapshot.t)
    for i in np.linspace(0, n - 1, 100).astype(int):
        t0 = time.perf_counter()
        lab.time_index.value = int(i)
        scrub.append((time.perf_counter() - t0) * 1e3)
    return times, redraws, per_update_kb, per_update_messages, scrub


def bench_ankle(lab, steps):
    """The Ankle lab, each of its two blocks timed (the run and its figures; the statics: the
    postures, the plane, the holding line, the words) over moves of the tibialis's activation
    slider; the messages and kB per move; the time cursor."""
    sched = lab.scheduler
    blocks = {"run": [], "statics": []}

    def timed(block, name):
        def wrapper(*args):
            t0 = time.perf_counter()
            try:
                return block(*args)
            finally:
                blocks[name].append((time.perf_counter() - t0) * 1e3)
        return wrapper

    run_block, statics_block = sched.update_block, sched.redraw_block
    sched.update_block, sched.redraw_block = timed(run_block, "run"), timed(statics_block,
                                                                            "statics")
    control = lab.tibialis.level
    EncodingComm.messages = EncodingComm.sent_bytes = 0
    try:
        for value in _drag_values(control, steps):
            control.value = float(value)
    finally:
        sched.update_block, sched.redraw_block = run_block, statics_block
    n = len(blocks["run"])
    kb = EncodingComm.sent_bytes / max(n, 1) / 1024
    messages = EncodingComm.messages / max(n, 1)
    scrub = []
    for i in np.linspace(0, lab.run.t.size - 1, 100).astype(int):
        t0 = time.perf_counter()
        lab.scrubber.index.value = int(i)
        scrub.append((time.perf_counter() - t0) * 1e3)
    return np.array(blocks["run"]), np.array(blocks["statics"]), kb, messages, scrub


def load_average() -> str:
    """The machine's load average, as /proc/loadavg gives it (timings depend on it)."""
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "unknown"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200, help="slider positions per lab")
    args = parser.parse_args()
    comm.create_comm = EncodingComm

    t0 = time.perf_counter()
    import musclelab as ml
    import musclelab.ui as mui
    from musclelab.ui import batch, timing

    batch.channel().ready = True  # as once a page has loaded the channel's front end

    app = mui.App()
    print(f"App() built and first-drawn in {(time.perf_counter() - t0) * 1e3:.0f} ms "
          f"(imports, the isometric lab and its first run; the other labs are built on first "
          f"use)")
    t0 = time.perf_counter()
    app.lab("comparison")
    print(f"the rigid-vs-elastic lab built and first-drawn in "
          f"{(time.perf_counter() - t0) * 1e3:.0f} ms (three formulations, the rigid-tendon "
          f"analysis and the energy audits)")
    for name in app.names:
        app.lab(name)
    from musclelab.ui.app import freeze_heap

    freeze_heap()  # as the app notebook and the class server do once the app is built
    print("update: the runs and the force-length plane; redraw: the other figures (a block "
          "of its own); total: both")
    print(f"{'lab':22s} {'control':16s} {'updates':>7s} {'update ms (median/p90/max)':>27s} "
          f"{'redraw ms (median/max)':>23s} {'total median':>12s} {'msgs':>5s} "
          f"{'kB':>6s} {'scrub ms':>9s} {'kept ms':>8s}")
    worst = 0.0
    comparison = app.comparison
    cases = [(name, app.lab(name), None) for name in ml.EXPERIMENTS]
    cases += [(f"comparison {name}", comparison, name) for name in ml.EXPERIMENTS]
    for name, lab, kind in cases:
        if kind is not None:
            lab.experiment_kind.value = kind  # with that experiment's default setting
        control = next(iter(lab.form.sliders.values()))  # the experiment's first input
        timer = timing.attach(lab)
        times, redraws, kb, messages, scrub = bench_lab(lab, timer, control, args.steps)
        kept = kept_run_ms(lab, timer, control, args.steps)
        timer.detach()
        median = statistics.median(times)
        worst = max(worst, median, statistics.median(redraws))
        total = statistics.median(times + redraws)
        print(f"{name:22s} {control._dom_classes[0]:16s} {len(times):7d} "
              f"{median:9.2f} /{np.percentile(times, 90):6.2f} /{times.max():6.2f} "
              f"{statistics.median(redraws):12.2f} /{redraws.max():7.2f} {total:12.2f} "
              f"{messages:5.1f} {kb:6.1f} {statistics.median(scrub):9.2f} {kept:8.2f}")
    times, redraws, kb, messages, scrub = bench_ankle(app.ankle, args.steps)
    median = statistics.median(times)
    worst = max(worst, median, statistics.median(redraws))
    print(f"{'ankle':22s} {'ml-tibialis-act':16s} {len(times):7d} "
          f"{median:9.2f} /{np.percentile(times, 90):6.2f} /{times.max():6.2f} "
          f"{statistics.median(redraws):12.2f} /{redraws.max():7.2f} "
          f"{statistics.median(np.concatenate([times, redraws])):12.2f} {messages:5.1f} "
          f"{kb:6.1f} {statistics.median(scrub):9.2f} {'-':>8s}")
    print("  (ankle: update = the run and its figures, redraw = the postures, the plane, the "
          "holding line and the words)")
    verdict = "within" if worst < BUDGET_MS else "OVER"
    print(f"worst median block {worst:.2f} ms: {verdict} the {BUDGET_MS:.0f} ms budget")
    print(f"load average (1, 5, 15 min): {load_average()}")


if __name__ == "__main__":
    with results.recorded():
        code = main()
    sys.exit(code)
