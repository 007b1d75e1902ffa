"""A sweep's lanes run in chunks on a Dask distributed cluster (``musclelab[cluster]``).

:func:`musclelab.sweep` with ``client=`` comes here: the lanes are cut into chunks of
consecutive lanes, each chunk is one task that runs :func:`~musclelab.sweeps.run.run_lanes` on
a worker, and the chunks' outcomes are merged in lane order into one :class:`Sweep`, the same
numbers as one process gives (docs/cluster.md). A task sends its chunk's lanes (the
experiments, parameter sets and models) and gets back the per-lane arrays only; nothing is
scattered. Dask reruns the tasks of a worker that is lost on the workers that remain.
"""

from __future__ import annotations

import math
import uuid
from numbers import Integral

from .outcomes import ARRAY_FIELDS, Sweep, concatenate
from .run import run_lanes

#: Chunks per worker thread when ``chunk_size`` is not given: a few, so that the chunks of a
#: lost worker (or a slow one) are spread over the others rather than waited for.
CHUNKS_PER_THREAD = 4


def sweep_on_cluster(client, lanes, duration: float, samples: int,
                     chunk_size: int | None = None) -> Sweep:
    """Run ``lanes`` in chunks on the Dask cluster of ``client`` and merge them into a Sweep.

    Parameters
    ----------
    client : dask.distributed.Client
        A client connected to the cluster (a ``LocalCluster`` or a scheduler's address).
    lanes : tuple of Lane
        The lanes, as :func:`musclelab.sweep` broadcasts its inputs.
    duration : float
        Simulated time of every lane [s], already checked.
    samples : int
        The sample times of a lane's result, already checked.
    chunk_size : int, optional
        Lanes per task, an integer >= 1. Default: ``ceil(n / (4 x worker threads))`` (at
        least 1), about four tasks per thread the cluster has now.

    Returns
    -------
    Sweep
        The lanes in their order, with the same outcomes (and messages: a refused lane's
        names its index among all the lanes) as :func:`~musclelab.sweeps.run.run_lanes` gives
        in one process.

    Raises
    ------
    ValueError
        ``chunk_size`` is not an integer >= 1, or ``client`` is not a Dask client.
    ImportError
        ``dask.distributed`` is not installed (``pip install musclelab[cluster]``).
    distributed.KilledWorker
        A task's worker died more often than the scheduler allows
        (``distributed.scheduler.allowed-failures``, 3 by default): Dask's own error.
    """
    chunk_size = check_chunk_size(chunk_size)
    try:
        from dask.distributed import Client
    except ImportError as err:
        raise ImportError("sweep(client=...) runs on a Dask cluster, which needs "
                          "dask.distributed: pip install musclelab[cluster]") from err
    if not isinstance(client, Client):
        raise ValueError(f"client must be a dask.distributed.Client, got {client!r}")
    lanes = tuple(lanes)
    n = len(lanes)
    if chunk_size is None:
        threads = sum(client.nthreads().values())
        chunk_size = max(1, math.ceil(n / (CHUNKS_PER_THREAD * max(threads, 1))))
    run_id = uuid.uuid4().hex
    starts = range(0, n, chunk_size)
    futures = [client.submit(run_chunk, lanes[start:start + chunk_size], start, duration,
                             samples, key=f"musclelab-sweep-{run_id}-{k}")
               for k, start in enumerate(starts)]
    try:
        outcomes = client.gather(futures)
    finally:
        client.cancel(futures)
    return concatenate(Sweep(lanes[start:start + chunk_size], duration, samples, **arrays)
                       for start, arrays in zip(starts, outcomes))


def check_chunk_size(chunk_size) -> int | None:
    """``chunk_size`` as an int (None stays None); a ValueError that names it otherwise."""
    if chunk_size is None:
        return None
    if isinstance(chunk_size, bool) or not isinstance(chunk_size, Integral):
        raise ValueError(f"chunk_size must be an integer >= 1 (lanes per task), got "
                         f"{chunk_size!r}")
    if chunk_size < 1:
        raise ValueError(f"chunk_size = {int(chunk_size)} is out of range: allowed "
                         "chunk_size >= 1 (lanes per task)")
    return int(chunk_size)


def run_chunk(lanes, start: int, duration: float, samples: int) -> dict:
    """Run one chunk of a sweep in this process: what a task of :func:`sweep_on_cluster`
    runs on a worker.

    Parameters
    ----------
    lanes : tuple of Lane
        The chunk: lanes ``start``, ``start + 1``, ... of the sweep.
    start : int
        The sweep's index of the chunk's first lane.
    duration : float
        Simulated time [s].
    samples : int
        The sample times of a lane's result.

    Returns
    -------
    dict
        The per-lane arrays of :class:`Sweep` by name (not the lanes: the caller has them),
        a refused lane's message naming its index in the whole sweep.
    """
    part = run_lanes(lanes, duration, samples, first=start)
    arrays = {name: getattr(part, name) for name in ARRAY_FIELDS}
    arrays["measures"] = dict(part.measures)
    arrays["measure_units"] = dict(part.measure_units)
    return arrays
