"""Runs already computed, kept for the moment a slider comes back to them or steps onto them.

A snapshot is a pure function of its inputs (:func:`.snapshot.take_snapshot`: the kind of lab,
the experiment, the parameters, the duration, the samples and the activation level drawn), so a
run found under the same inputs is the run that would be computed. After a slider move the lab
computes, while the student looks, the runs one slider step either side (:func:`neighbours`):
an arrow key then finds its run ready, and the kernel answers before the browser's next frame
instead of a frame later (README, "Dashboard, in Chromium").
"""

from __future__ import annotations

from collections import OrderedDict

#: Runs kept per lab (a run of 401 samples is about 60 kB).
CACHE_SIZE = 64


def snapshot_key(kind: str, experiment, parameters, duration: float, samples: int,
                 level: float):
    """The inputs of one snapshot as a dictionary key, or None if one of them cannot be a key
    (a sampled activation holds arrays: such a run is simply not kept)."""
    key = (kind, experiment, parameters, float(duration), int(samples), float(level))
    try:
        hash(key)
    except TypeError:
        return None
    return key


class SnapshotCache:
    """The last ``size`` snapshots by their inputs, least recently used out first."""

    def __init__(self, size: int = CACHE_SIZE):
        self.size = int(size)
        self._runs: OrderedDict = OrderedDict()
        self.hits = 0
        self.misses = 0

    def __len__(self) -> int:
        return len(self._runs)

    def __contains__(self, key) -> bool:
        return key is not None and key in self._runs

    def get(self, key):
        """The snapshot kept under ``key``, or None (counted as a hit or a miss)."""
        snap = None if key is None else self._runs.get(key)
        if snap is None:
            self.misses += 1
            return None
        self._runs.move_to_end(key)
        self.hits += 1
        return snap

    def put(self, key, snap) -> None:
        if key is None:
            return
        self._runs[key] = snap
        self._runs.move_to_end(key)
        while len(self._runs) > self.size:
            self._runs.popitem(last=False)

    def clear(self) -> None:
        self._runs.clear()


def _decimals(step: float) -> int:
    text = repr(float(step))
    if "e" in text or "E" in text:
        return 12
    return len(text.split(".")[1].rstrip("0")) if "." in text else 0


def neighbours(slider) -> list[float]:
    """The values one step below and above a slider's value, inside its range, rounded to the
    step's decimals as the browser's slider rounds them (so that they are the values an arrow
    key sends)."""
    step = float(slider.step or 0.0)
    if not step > 0.0:
        return []
    digits = _decimals(step)
    out = []
    for value in (slider.value - step, slider.value + step):
        value = round(value, digits)
        if slider.min <= value <= slider.max and value != slider.value:
            out.append(value)
    return out
