"""``Sweep``: the outcomes of many scenarios run together, one entry per lane.

A sweep keeps what a parameter study or an outcome map reads of each lane (how it ended, its
final state, when the speed first reached -vmax), not the lanes' sampled columns: 10,000 lanes
of 1001 samples and 13 columns would be a gigabyte. :meth:`Sweep.result` gives the full
:class:`~musclelab.result.Result` of one lane, by running it again through
:func:`musclelab.simulate` (the same numbers, model.md §5).
"""

from __future__ import annotations

import math
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from ..files import writing
from ..simulation import simulate

#: The outcome of a lane that did not settle: still moving at the end, stopped before it (the
#: message says why: the singular region, the force limit, ...), or refused at its start.
MOVING, STOPPED, REFUSED = "moving", "stopped", "refused"

#: The per-lane arrays of a sweep, with their units (the CSV's and the data frame's columns).
OUTCOME_COLUMNS = {
    "ok": "", "steady": "", "final_time": "s", "final_muscle_length": "m",
    "final_tendon_force": "N", "time_at_vmax": "s", "outcome": "", "message": "",
}


class Lane(NamedTuple):
    """What one lane runs: the experiment, the parameter set and the formulation (its name,
    or a class)."""

    experiment: object
    parameters: object
    model: object


class Deferred:
    """A lane's message put into words only when it is read (words that take a root solve,
    e.g. where the singular region begins, cost more than the lane's run): ``words(*args)``."""

    __slots__ = ("words", "args")

    def __init__(self, words, *args):
        self.words, self.args = words, args

    def __call__(self) -> str:
        return self.words(*self.args)


class Sweep:
    """The outcomes of ``len(sweep)`` scenarios (lanes), arrays indexed by lane.

    Parameters
    ----------
    lanes : tuple of Lane
        What each lane ran.
    duration : float
        The run's length [s].
    samples : int
        The sample times each lane's :meth:`result` has.
    ok : numpy.ndarray of bool
        The lane reached the end of the run (False: refused or stopped early).
    message : numpy.ndarray of str
        How the lane ended, in the words :func:`musclelab.simulate` gives (a refused lane's
        starts with its index); an entry may be a :class:`Deferred`, put into words when the
        messages are first read.
    refused : numpy.ndarray of bool
        The lane could not start (an input out of range, a start outside the domain).
    steady : numpy.ndarray of bool
        The lane reached its end in a steady state (speed below 1e-3 vmax).
    final_time, final_muscle_length, final_tendon_force : numpy.ndarray
        Where the lane ended [s, m, N]: its last sample (NaN for a refused lane).
    time_at_vmax : numpy.ndarray
        The first time the contraction speed reached -vmax [s]; NaN where it never did.
    measures, measure_units : dict, optional
        Name -> array of the figures the lanes' experiments define (:attr:`musclelab.Result.
        measures`, e.g. the quick release's ``release_speed``; NaN for a lane without it),
        and name -> unit.
    """

    def __init__(self, lanes, duration, samples, ok, message, refused, steady, final_time,
                 final_muscle_length, final_tendon_force, time_at_vmax, measures=None,
                 measure_units=None):
        self.lanes = tuple(lanes)
        self.duration, self.samples = duration, samples
        self.ok, self._message, self.refused, self.steady = ok, message, refused, steady
        self.final_time, self.final_muscle_length = final_time, final_muscle_length
        self.final_tendon_force, self.time_at_vmax = final_tendon_force, time_at_vmax
        self._equilibrium = None
        self._resolved = False
        self.measures = MappingProxyType(dict(measures or {}))
        self.measure_units = MappingProxyType(dict(measure_units or {}))

    @property
    def message(self) -> np.ndarray:
        """How each lane ended, in words (an array of str)."""
        words = self._message
        if not self._resolved:
            for i, entry in enumerate(words):
                if not isinstance(entry, str):
                    words[i] = entry()
            self._resolved = True
        return words

    def __len__(self) -> int:
        return len(self.lanes)

    def __repr__(self) -> str:
        n = len(self)
        return (f"<Sweep of {n} lane{'s' * (n != 1)} over {self.duration:g} s: "
                f"{int(self.ok.sum())} reached the end, {int(self.refused.sum())} refused>")

    @property
    def equilibrium(self) -> np.ndarray:
        """The label ("A", "B", "C", ...) of the equilibrium each steady lane settles at
        (model.md §7: the stable one of :func:`musclelab.equilibria` at the run's end that
        holds its final muscle length); "" for a lane that did not settle. Computed on first
        use (:mod:`.labels`)."""
        if self._equilibrium is None:
            from .labels import labels

            self._equilibrium = labels(self.lanes, self.final_muscle_length, self.steady,
                                       self.duration)
        return self._equilibrium

    @property
    def outcome(self) -> np.ndarray:
        """Per lane: the label of the equilibrium it settles at, or "moving" (still moving
        at the end), "stopped" (it left its domain before the end: the message says where)
        or "refused" (it could not start)."""
        labels = self.equilibrium
        out = np.where(self.refused, REFUSED, np.where(~self.ok, STOPPED, MOVING)).astype(object)
        settled = self.steady & (labels != "")
        out[settled] = labels[settled]
        return out

    def result(self, i: int):
        """The full :class:`~musclelab.result.Result` of lane ``i`` (run again by
        :func:`musclelab.simulate`: the same numbers).

        Raises
        ------
        IndexError
            ``i`` is not a lane.
        ValueError
            The lane was refused (its message says why).
        """
        if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
            raise TypeError(f"a lane is chosen by an integer, got {i!r}")
        n = len(self)
        if not -n <= i < n:
            raise IndexError(f"lane {i} is out of range: the sweep has {n} lanes (0 to {n - 1})")
        i = int(i) % n
        if self.refused[i]:
            raise ValueError(self.message[i])
        lane = self.lanes[i]
        return simulate(lane.experiment, lane.parameters, self.duration, self.samples,
                        model=lane.model)

    def as_dict(self) -> dict:
        """The per-lane arrays by name (:data:`OUTCOME_COLUMNS`), and each lane's experiment
        kind and model."""
        out = {"experiment": np.array([type(lane.experiment).__name__ for lane in self.lanes],
                                      dtype=object),
               "model": np.array([_model_name(lane.model) for lane in self.lanes], dtype=object)}
        out.update({name: getattr(self, name) for name in OUTCOME_COLUMNS})
        out.update(self.measures)
        return out

    def to_dataframe(self):
        """The per-lane arrays as a :class:`pandas.DataFrame`, one row per lane.

        Raises
        ------
        ImportError
            pandas is not installed (``pip install pandas``).
        """
        try:
            import pandas
        except ImportError as err:  # pragma: no cover - pandas is in the test environment
            raise ImportError("Sweep.to_dataframe needs pandas: pip install pandas") from err
        return pandas.DataFrame(self.as_dict())

    def to_csv(self, path) -> None:
        """Write one row per lane: its experiment kind, model and every per-lane array.

        Parameters
        ----------
        path : str, os.PathLike or text file
            The file (replaced), or a text file open for writing.
        """
        columns = self.as_dict()
        units = {**OUTCOME_COLUMNS, **self.measure_units}
        header = ",".join(f"{name} [{units[name]}]" if units.get(name) else name
                          for name in columns)
        with writing(path, "CSV file") as fh:
            fh.write(header + "\n")
            for row in zip(*columns.values()):
                fh.write(",".join(_cell(v) for v in row) + "\n")


def concatenate(parts) -> Sweep:
    """One :class:`Sweep` of the lanes of ``parts`` in order (all of one duration and
    sample count): the chunks of a sweep run apart (a Dask cluster) merged."""
    parts = list(parts)
    if not parts:
        raise ValueError("concatenate needs at least one sweep")
    first = parts[0]
    for part in parts[1:]:
        if (part.duration, part.samples) != (first.duration, first.samples):
            raise ValueError("the sweeps concatenated must share duration and samples, got "
                             f"{first.duration:g} s/{first.samples} and "
                             f"{part.duration:g} s/{part.samples}")
    arrays = {name: np.concatenate([getattr(p, name) for p in parts])
              for name in ARRAY_FIELDS}
    units = {name: unit for p in parts for name, unit in p.measure_units.items()}
    measures = {name: np.concatenate([p.measures.get(name, np.full(len(p), np.nan))
                                      for p in parts]) for name in units}
    lanes = tuple(lane for p in parts for lane in p.lanes)
    return Sweep(lanes, first.duration, first.samples, **arrays, measures=measures,
                 measure_units=units)


#: The per-lane array fields of :class:`Sweep`, in order.
ARRAY_FIELDS = ("ok", "message", "refused", "steady", "final_time", "final_muscle_length",
                "final_tendon_force", "time_at_vmax")


def _model_name(model) -> str:
    return model if isinstance(model, str) else getattr(model, "name", type(model).__name__)


def _cell(value) -> str:
    if isinstance(value, (bool, np.bool_)):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace('"', '""') + '"'
    value = float(value)
    return "" if math.isnan(value) else f"{value:.10g}"
