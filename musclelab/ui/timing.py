"""Kernel-side durations of a lab's two blocks of work, recorded from outside the lab.

A change gives a lab an update (the runs and the force-length plane) and a redraw of the other
figures (:mod:`.schedule`). :func:`attach` wraps the two blocks of the lab's scheduler and
records how long each call took, for the benchmarks (benchmarks/bench_ui_kernel.py,
benchmarks/bench_ui_sweep.py); the labs themselves keep no clock.
"""

from __future__ import annotations

import math
import time
from collections import deque
from functools import wraps

#: Durations kept per block.
KEPT = 2000


class BlockTimes:
    """The durations [s] of a scheduler's blocks since it was attached: ``updates`` and
    ``redraws`` (most recent last)."""

    def __init__(self, scheduler, size: int = KEPT):
        self.scheduler = scheduler
        self.updates: deque = deque(maxlen=size)
        self.redraws: deque = deque(maxlen=size)
        self._blocks = (scheduler.update_block, scheduler.redraw_block)
        scheduler.update_block = _timed(scheduler.update_block, self.updates)
        scheduler.redraw_block = _timed(scheduler.redraw_block, self.redraws)

    @property
    def last_update(self) -> float:
        """Seconds of the most recent update (NaN before the first)."""
        return self.updates[-1] if self.updates else math.nan

    @property
    def last_redraw(self) -> float:
        """Seconds of the most recent redraw (NaN before the first)."""
        return self.redraws[-1] if self.redraws else math.nan

    def clear(self) -> None:
        self.updates.clear()
        self.redraws.clear()

    def detach(self) -> None:
        """Give the scheduler its own blocks back."""
        self.scheduler.update_block, self.scheduler.redraw_block = self._blocks


def _timed(block, record: deque):
    @wraps(block)
    def timed(*args):
        start = time.perf_counter()
        try:
            return block(*args)
        finally:
            record.append(time.perf_counter() - start)

    return timed


def attach(lab, size: int = KEPT) -> BlockTimes:
    """Start recording the durations of ``lab``'s update and redraw."""
    return BlockTimes(lab.scheduler, size)
