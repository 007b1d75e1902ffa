"""The samples of each phase of a run's loading (a quick release: held, then loaded), shared by
the property tests and benchmarks/bench_solver.py."""

from __future__ import annotations

from musclelab.loading import phase_spans


def phase_samples(res, *, strict: bool = True):
    """``(mask of res.t, loading)`` for each phase of ``res``'s loading up to its last sample.

    ``strict``: the samples strictly inside each phase, and the run's first and last (a sample
    at a phase change may hold either side's state). Otherwise every sample of the phase as
    :func:`musclelab.simulate` assigns it: ``[start, end)``, the last phase ``[start, end]``.
    """
    t = res.t
    spans = phase_spans(res.experiment.loading(res.parameters), float(t[-1])) if t.size else []
    for k, (start, end, loading) in enumerate(spans):
        last = k == len(spans) - 1
        if strict:
            inside = ((t > start) | (k == 0)) & ((t < end) | last)
        else:
            inside = (t >= start) & ((t < end) | last)
        yield inside, loading
