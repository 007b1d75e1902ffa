"""``sweep``: many scenarios (lanes) run at once, each refused or run on its own.

The inputs are broadcast to lanes (a single experiment, parameter set or model shared by all).
Each lane is checked on its own: a bad entry refuses that lane, in words that name it, and
the others run. The lanes the vectorised kernel covers (:mod:`.lanes`: the ODE formulations on
the built-in experiments) are integrated together; any other lane (a formulation class of
one's own, a total length given as an arbitrary function) runs on its own as
:func:`musclelab.simulate` runs it (:func:`~musclelab.simulation.run_end`: how it ends,
without its samples). With a Dask ``client`` the lanes are split into chunks run on
the cluster (:mod:`.cluster`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..domain import ModelDomainError
from ..experiments import Experiment, check_experiment
from ..formulations import formulation_class
from ..parameters import MuscleParameters, check_parameters
from ..simulation import check_time_grid, run_end
from .outcomes import Lane, Sweep

#: Most lanes one call takes in one process (a cluster takes more, chunk by chunk).
MAX_LANES = 10_000_000
#: Fewer lanes of the kernel's than this run one by one: a pass of the kernel has a fixed
#: cost, and below about 250 lanes running them one by one is faster
#: (benchmarks/bench_sweep.py).
KERNEL_LANES = 250


def sweep(experiments, parameters, duration: float = 1.0, samples: int = 1001, *,
          model="evolution", client=None, chunk_size: int | None = None) -> Sweep:
    """Run many scenarios together: lane ``i`` is ``experiments[i]`` on ``parameters[i]``
    with ``model[i]``, as :func:`musclelab.simulate` would run it.

    Parameters
    ----------
    experiments : experiment or sequence of experiments
        One experiment per lane, or one for all.
    parameters : MuscleParameters or sequence of MuscleParameters
        One parameter set per lane, or one for all.
    duration : float
        Simulated time in s, ``0 < duration <= 1e4``, the same for every lane.
    samples : int
        The sample times of a lane's :meth:`Sweep.result` (``2 <= samples <= 1e6``); the
        speed limit counts as reached where :func:`musclelab.simulate` on these samples finds
        it.
    model : str, class or sequence of them, optional
        The formulation of each lane, or one for all (default ``"evolution"``).
    client : dask.distributed.Client, optional
        Run the lanes in chunks on this Dask cluster (needs ``musclelab[cluster]``).
    chunk_size : int, optional
        Lanes per chunk on a cluster (default: about four chunks per worker thread).

    Returns
    -------
    Sweep
        Per lane: ``ok``, ``message``, the final state, ``time_at_vmax``, the outcome, and
        ``result(i)``.

    Raises
    ------
    ValueError
        ``duration`` or ``samples`` out of range, or sequences of different lengths. A bad
        entry of a sequence refuses its lane only (``Sweep.refused``, ``Sweep.message``).

    Examples
    --------
    >>> import musclelab as ml
    >>> runs = ml.sweep([ml.Isometric(L, 0.048) for L in (0.41, 0.423)], ml.soleus())
    >>> [round(float(F)) for F in runs.final_tendon_force]
    [370, 1434]
    """
    duration, samples = check_time_grid(duration, samples)
    if chunk_size is not None and client is None:
        raise ValueError(f"chunk_size = {chunk_size!r} needs a cluster: it is the number of "
                         "lanes per task on client= (one process runs all lanes together)")
    lanes = broadcast_lanes(experiments, parameters, model)
    if client is not None:
        from .cluster import sweep_on_cluster

        return sweep_on_cluster(client, lanes, duration, int(samples), chunk_size)
    return run_lanes(lanes, duration, int(samples))


def broadcast_lanes(experiments, parameters, model) -> tuple:
    """The lanes of :func:`sweep`'s inputs: each a sequence of one length n, or one value."""
    columns = {"experiments": _as_column(experiments, Experiment),
               "parameters": _as_column(parameters, MuscleParameters),
               "model": _as_column(model, (str, type))}
    lengths = {name: len(c) for name, c in columns.items() if c is not None}
    n = max(lengths.values(), default=1)
    if any(length not in (1, n) for length in lengths.values()):
        others = ", ".join(f"{k} has {v}" for k, v in lengths.items())
        raise ValueError(f"the sequences given to sweep must have one length (or one "
                         f"entry each): {others}")
    if n > MAX_LANES:
        raise ValueError(f"{n} lanes are too many for one process (at most {MAX_LANES}); "
                         "run them on a cluster (client=) or in parts")
    if n == 0:
        raise ValueError("sweep needs at least one lane: the sequences given are empty")

    def full(name, single):
        column = columns[name]
        if column is None:
            return [single] * n
        return column * n if len(column) == 1 else column

    return tuple(map(Lane, full("experiments", experiments), full("parameters", parameters),
                     full("model", model)))


def _as_column(value, single_types):
    """``value`` as a list of lane entries, or None where it is one value for all lanes."""
    if isinstance(value, single_types) or isinstance(value, (str, bytes)):
        return None
    if isinstance(value, np.ndarray):
        return list(value.ravel())
    if isinstance(value, Sequence) or hasattr(value, "__iter__") and \
            not hasattr(value, "__dataclass_fields__"):
        return list(value)
    return None


def check_lane(i: int, lane: Lane) -> str | None:
    """None if lane ``i`` can start; else why not, in words that name the lane (the
    experiment against the parameter set's limits, the model, the start's domain)."""
    try:
        check_experiment(lane.experiment)
        check_parameters(lane.parameters)
        formulation_class(lane.model)
    except ValueError as err:
        return f"Lane {i} refused: {err}"
    return None


def run_lanes(lanes, duration: float, samples: int, first: int = 0) -> Sweep:
    """The :class:`Sweep` of ``lanes`` in this process: the kernel's lanes together, the
    others one by one (:func:`run_one`); a refusal names the lane ``first + i`` (the
    lanes may be a part of a sweep that starts at its lane ``first``)."""
    from .lanes import covered, run_kernel

    n = len(lanes)
    out = empty_outcomes(n)
    in_kernel = []
    kinds = {}  # what the checks found of a kind of lane (they read only the kinds)
    for i, lane in enumerate(lanes):
        e = lane.experiment
        try:
            kind = (type(e), type(lane.parameters), lane.model, type(e.activation))
            known = kinds.get(kind)
        except (AttributeError, TypeError):  # not an experiment, an unhashable model
            kind = known = None
        if known is None:
            why = check_lane(first + i, lane)
            known = "refused" if why is not None else "kernel" if covered(lane) else "one"
            if kind is not None and why is None:
                kinds[kind] = known
        if known == "refused":
            _refuse(out, i, why)
        elif known == "kernel":
            in_kernel.append(i)
        else:
            run_one(out, i, lane, duration, samples, first)
    if len(in_kernel) < KERNEL_LANES:  # too few to gain from running together
        for i in in_kernel:
            run_one(out, i, lanes[i], duration, samples, first)
    elif in_kernel:
        run_kernel(out, in_kernel, [lanes[i] for i in in_kernel], duration, samples, first)
    return Sweep(tuple(lanes), duration, samples, **out)


def empty_outcomes(n: int) -> dict:
    """The per-lane arrays of :class:`Sweep`, for ``n`` lanes not yet run."""
    nan = np.full(n, np.nan)
    return {"ok": np.zeros(n, bool), "message": np.full(n, "", dtype=object),
            "refused": np.zeros(n, bool), "steady": np.zeros(n, bool),
            "final_time": nan.copy(), "final_muscle_length": nan.copy(),
            "final_tendon_force": nan.copy(), "time_at_vmax": nan.copy(), "measures": {},
            "measure_units": {}}


def _refuse(out: dict, i: int, why: str) -> None:
    out["refused"][i] = True
    out["message"][i] = why


def run_one(out: dict, i: int, lane: Lane, duration: float, samples: int,
            first: int = 0) -> None:
    """Lane ``i`` run as :func:`musclelab.simulate` runs it (:func:`~musclelab.simulation.
    run_end`: how it ends, without its samples), its outcomes written into ``out`` (a
    refusal names it ``first + i``)."""
    try:
        end = run_end(lane.experiment, lane.parameters, duration, samples, model=lane.model)
    except (ModelDomainError, ValueError) as err:
        _refuse(out, i, f"Lane {first + i} refused: {err}")
        return
    out["ok"][i] = end.ok
    out["message"][i] = end.message
    out["steady"][i] = end.steady
    out["final_time"][i] = end.final_time
    out["final_muscle_length"][i] = end.final_muscle_length
    out["final_tendon_force"][i] = end.final_tendon_force
    out["time_at_vmax"][i] = end.time_at_vmax
    for name, measure in end.measures.items():
        write_measure(out, name, measure.unit, i, measure.value)


def write_measure(out: dict, name: str, unit: str, i, value) -> None:
    """Lane(s) ``i``'s value of the measure ``name`` [``unit``] (NaN for the others)."""
    if name not in out["measures"]:
        out["measures"][name] = np.full(len(out["ok"]), np.nan)
        out["measure_units"][name] = unit
    out["measures"][name][i] = value

