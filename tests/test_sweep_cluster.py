"""ml.sweep(..., client=) on a Dask LocalCluster of 2 worker processes (sweeps/cluster.py).

The cluster gives the numbers one process gives, lane by lane; a worker killed (SIGKILL) while
it runs chunks of a sweep loses no lane: the scheduler reruns them elsewhere, and the sweep
still matches one process. Without dask.distributed these tests skip, or fail when CI is set.
"""

from __future__ import annotations

import math
import os
import signal
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

import musclelab as ml
from musclelab.sweeps.cluster import sweep_on_cluster
from musclelab.sweeps.outcomes import ARRAY_FIELDS
from musclelab.sweeps.run import broadcast_lanes, run_lanes

try:
    from dask.distributed import Client, LocalCluster
except ImportError:  # the skip (or, when CI is set, the failure) is the fixture's
    Client = LocalCluster = None

#: How long one chunk of the killed-worker sweep runs in one process, at least [s]: long
#: against the few milliseconds between seeing a worker busy with a chunk and killing it.
KILL_CHUNK_S = 0.3
#: Chunks of the killed-worker sweep: a few per worker, so some are still to run at the kill.
KILL_CHUNKS = 10
#: Waits for the cluster (a worker busy, a worker back after the kill) [s].
TIMEOUT_S = 60


@pytest.fixture(scope="module")
def client():
    """A client of a LocalCluster of 2 worker processes, one thread each (nannies restart a
    worker that dies), its workers already importing this checkout's musclelab."""
    if Client is None:
        reason = "dask.distributed is not installed (pip install musclelab[cluster])"
        if "CI" in os.environ:
            pytest.fail(f"{reason}; CI is set, so the cluster tests must run", pytrace=False)
        pytest.skip(reason)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as c:
        where = c.run(lambda: __import__("musclelab").__file__)
        assert set(where.values()) == {ml.__file__}, where
        yield c


def mixed_lanes():
    """42 lanes: every experiment kind, the presets, the three models, and three refused lanes
    (an entry that is no experiment; a total length beyond the soleus's range; a start where
    the elastic-tendon Hill model has no speed)."""
    soleus = ml.soleus()
    experiments, parameters, models = [], [], []

    def add(experiment, p=soleus, model="evolution"):
        experiments.append(experiment)
        parameters.append(p)
        models.append(model)

    for k, L in enumerate(np.linspace(0.40, 0.44, 8)):
        add(ml.Isometric(float(L), 0.048), model=("evolution", "elastic_hill", "rigid_hill")[k % 3])
    for load in (0.0, 400.0, 1300.0, 2500.0):
        add(ml.Isotonic(load, 0.05))
        add(ml.Isotonic(load, 0.045, ml.step_activation(0.1, 0.8, 0.2)), model="elastic_hill")
    add(ml.Isotonic(400.0, 0.045), model="rigid_hill")
    # refused at its start: the elastic-tendon Hill model has no speed without activation
    add(ml.Isotonic(400.0, 0.045, ml.step_activation(0.1, 0.8)), model="elastic_hill")
    for release, load in ((0.1, 500.0), (0.2, 1000.0), (0.3, 2000.0), (0.05, 0.0)):
        add(ml.QuickRelease(0.423, 0.048, release, load))
    add(ml.Generic(ml.exponential_length(0.42, 0.43, 5.0), 1.0, 0.048))
    add(ml.Generic(ml.sampled_length([0.0, 0.5, 1.0], [0.42, 0.43, 0.425]), 0.6, 0.048),
        model="rigid_hill")
    add("not an experiment")
    add(ml.Isometric(5.0, 0.048))  # 5 m: beyond the soleus's total lengths
    for make in ml.PRESETS.values():
        p = make()
        LT, L0M = 1.02 * p.tendon_slack_length, p.optimal_muscle_length
        for LM in (0.8 * L0M, L0M, 1.2 * L0M):
            add(ml.Isometric(LT + LM, LM), p)
        add(ml.Isotonic(0.5 * p.max_isometric_force, L0M), p, "elastic_hill")
    return experiments, parameters, models


#: A lane may run in the vectorised kernel in one batch and through ml.simulate in another
#: (the kernel leaves a batch's last few lanes to it): the two agree to rounding, grown over
#: a run's steps (7e-13 m seen on a 21 mm muscle).
ROUNDING = 1e-9


def assert_same_lanes(got: ml.Sweep, expected: ml.Sweep) -> None:
    """Every per-lane array equal to rounding (NaN where NaN), every message the same, the
    lanes too."""
    assert len(got) == len(expected)
    assert got.lanes == expected.lanes
    for name in ARRAY_FIELDS:
        a, b = getattr(got, name), getattr(expected, name)
        assert a.dtype == b.dtype, name
        if name == "message":
            differ = [i for i in range(len(a)) if a[i] != b[i]]
        elif a.dtype.kind == "f":
            same = np.isclose(a, b, rtol=ROUNDING, atol=0.0) | (np.isnan(a) & np.isnan(b))
            differ = np.flatnonzero(~same).tolist()
        else:
            differ = np.flatnonzero(a != b).tolist()
        assert not differ, f"{name} differs at lanes {differ[:10]}: {a[differ[:3]]} vs " \
                           f"{b[differ[:3]]}"


def test_the_cluster_gives_the_numbers_of_one_process(client):
    experiments, parameters, models = mixed_lanes()
    one = ml.sweep(experiments, parameters, 0.5, 201, model=models)
    assert len(one) == 42
    refused = np.flatnonzero(one.refused).tolist()
    assert len(refused) == 3 and one.ok.sum() >= 30, one.message  # the batch is mixed
    assert len(set(one.outcome)) >= 4, set(one.outcome)
    for chunk_size in (None, 1, 5, 100):
        got = ml.sweep(experiments, parameters, 0.5, 201, model=models, client=client,
                       chunk_size=chunk_size)
        assert_same_lanes(got, one)
    # the refused lanes name their index in the whole sweep, whichever chunk ran them
    assert min(refused) >= 5
    for i, why in zip(refused, ("At the start", "experiment must be", "total_length = 5 m")):
        assert got.message[i].startswith(f"Lane {i} refused: {why}"), got.message[i]


def test_the_default_chunk_size_is_about_four_chunks_per_worker_thread(client, monkeypatch):
    submitted = []
    submit = Client.submit

    def counting(self, func, lanes, *args, **kwargs):
        submitted.append(len(lanes))
        return submit(self, func, lanes, *args, **kwargs)

    monkeypatch.setattr(Client, "submit", counting)
    lanes = broadcast_lanes([ml.Isometric(0.423, 0.048)] * 21, ml.soleus(), "evolution")
    got = sweep_on_cluster(client, lanes, 0.05, 11)
    assert submitted == [3] * 7  # 2 threads: ceil(21 / 8) = 3 lanes a chunk
    assert len(got) == 21 and got.ok.all()


def _victim(client, prefix: str):
    """A worker and the sweep's chunks it runs now, once there is one (polled)."""
    deadline = time.monotonic() + TIMEOUT_S
    while time.monotonic() < deadline:
        for worker, keys in client.processing().items():
            ours = [k for k in keys if str(k).startswith(prefix)]
            if ours:
                return worker, ours
        time.sleep(0.005)
    raise AssertionError(f"no worker ran a chunk of the sweep within {TIMEOUT_S} s")


def test_a_worker_killed_mid_sweep_loses_no_lane(client):
    experiments, parameters, models = mixed_lanes()
    # lanes enough that one chunk runs KILL_CHUNK_S in one process (the kernel may get faster)
    size = len(experiments)
    while True:
        lanes = broadcast_lanes(experiments * math.ceil(size / len(experiments)),
                                parameters * math.ceil(size / len(experiments)),
                                models * math.ceil(size / len(experiments)))[:size]
        start = time.perf_counter()
        run_lanes(lanes, 0.5, 201)
        took = time.perf_counter() - start
        if took >= KILL_CHUNK_S or size >= 100_000:
            break
        size = math.ceil(size * max(2.0, 1.2 * KILL_CHUNK_S / took))
    chunk_size = size
    n = KILL_CHUNKS * chunk_size
    reps = math.ceil(n / len(experiments))
    experiments, parameters, models = ((column * reps)[:n]
                                       for column in (experiments, parameters, models))
    one = ml.sweep(experiments, parameters, 0.5, 201, model=models)

    client.wait_for_workers(2, timeout=TIMEOUT_S)
    pids = client.run(os.getpid)
    known = set(client.scheduler_info()["workers"])
    with ThreadPoolExecutor(1) as pool:
        running = pool.submit(ml.sweep, experiments, parameters, 0.5, 201, model=models,
                              client=client, chunk_size=chunk_size)
        worker, keys = _victim(client, "musclelab-sweep-")
        os.kill(pids[worker], signal.SIGKILL)
        got = running.result(timeout=TIMEOUT_S * 4)
    assert_same_lanes(got, one)
    # the kill took: the scheduler lost the worker, and reran a chunk it was running
    client.wait_for_workers(2, timeout=TIMEOUT_S)  # its nanny started a new one
    now = set(client.scheduler_info()["workers"])
    assert worker not in now and len(now - known) == 1
    reran = [key for key in keys
             if sum(event[3] == "processing" for event in client.story(key)
                    if event[0] == "scheduler") >= 2]
    assert reran, f"none of the chunks {keys} of the killed worker ran again"


@pytest.mark.parametrize("chunk_size", [0, -1, 2.5, True, "4"])
def test_a_bad_chunk_size_is_refused_in_words(client, chunk_size):
    with pytest.raises(ValueError, match=r"chunk_size") as info:
        ml.sweep(ml.Isometric(0.423, 0.048), ml.soleus(), 0.05, 11, client=client,
                 chunk_size=chunk_size)
    message = str(info.value)
    assert repr(chunk_size) in message or f"= {chunk_size}" in message
    assert ">= 1" in message


def test_something_else_than_a_client_is_refused(client):
    with pytest.raises(ValueError, match=r"client must be a dask.distributed.Client, got 'x'"):
        ml.sweep(ml.Isometric(0.423, 0.048), ml.soleus(), 0.05, 11, client="x")


def test_without_dask_the_error_says_what_to_install(monkeypatch):
    monkeypatch.setitem(sys.modules, "dask.distributed", None)  # import fails
    with pytest.raises(ImportError, match=r"pip install musclelab\[cluster\]"):
        ml.sweep(ml.Isometric(0.423, 0.048), ml.soleus(), 0.05, 11, client=object())


def test_docs_cluster_md_names_what_exists():
    """docs/cluster.md: the extra it installs is pyproject's, and the names it writes exist
    (ml.X, the dotted musclelab.sweeps names, ml.sweep's keywords, the files it cites)."""
    import importlib
    import inspect
    import re
    from pathlib import Path

    repo = Path(__file__).resolve().parents[1]
    text = (repo / "docs" / "cluster.md").read_text(encoding="utf-8")
    tomllib = pytest.importorskip("tomllib")  # Python 3.11+
    extras = tomllib.loads((repo / "pyproject.toml").read_text())["project"][
        "optional-dependencies"]
    assert 'pip install "musclelab[cluster]"' in text
    assert extras["cluster"] == ["dask[distributed]>=2024.1"]
    assert "dask[distributed]>=2024.1" in extras["test"]
    for name in set(re.findall(r"(?<![\w.])ml\.(\w+)", text)):
        assert hasattr(ml, name), f"docs/cluster.md writes ml.{name}"
    for dotted in set(re.findall(r"musclelab\.sweeps(?:\.\w+)+", text)):
        module, _, name = dotted.rpartition(".")
        assert hasattr(importlib.import_module(module), name), dotted
    keywords = set(inspect.signature(ml.sweep).parameters)
    code = "\n".join(re.findall(r"```python\n(.*?)```", text, flags=re.S))
    calls = re.findall(r"ml\.sweep\((.*?)\)\n", code, flags=re.S)
    assert len(calls) >= 2, calls  # the existing cluster's and the LocalCluster's
    for call in calls:
        used = set(re.findall(r"(\w+)=", call))
        assert used and used <= keywords, used - keywords
    for path in re.findall(r"(tests/\w+\.py)", text):
        assert (repo / path).is_file(), path
