"""Kernel-side time of an outcome map (musclelab/ui/outcome_grid.py) for the isometric lab's
starting setting: total length × activation, 50 × 50 and 100 × 100 cells, the outcome colour
(the sweep and each steady cell's equilibrium label). CPU time (time.process_time), median of a
few runs. ``python benchmarks/bench_map.py [runs]``."""

from __future__ import annotations

import statistics
import sys
import time

import musclelab.ui as mui
from musclelab.ui.map_panel import request_of
from musclelab.ui.outcome_grid import compute


def main(runs: int = 3) -> None:
    lab = mui.IsometricLab()
    for cells in (50, 100):
        request = request_of(lab, "total_length", "activation", cells, "outcome")
        times = []
        for _ in range(runs if cells == 50 else max(1, runs - 2)):
            start = time.process_time()
            compute(request)
            times.append(time.process_time() - start)
        print(f"{cells:>3} × {cells:<3} map ({cells * cells:>5} runs): "
              f"{1000 * statistics.median(times):8.0f} ms CPU (median of {len(times)})")


if __name__ == "__main__":
    main(int(sys.argv[1]) if len(sys.argv) > 1 else 3)
