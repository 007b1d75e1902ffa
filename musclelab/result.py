"""Results of a simulation: a frozen dataclass of numpy arrays plus events (api.md)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from .files import writing

#: Output arrays of a :class:`Result`, in column order, with their units.
COLUMNS = {
    "t": "s",
    "muscle_length": "m",
    "tendon_length": "m",
    "total_length": "m",
    "tendon_force": "N",
    "parallel_force": "N",
    "contractile_force": "N",
    "damper_force": "N",
    "available_force": "N",
    "contraction_speed": "m/s",
    "tendon_speed": "m/s",
    "activation": "1",
    "virtual_activation": "1",
}


#: Every event a run reports: name -> (short label for a figure, what happened in words).
EVENTS = {
    "tendon_taut": ("tendon taut", "the tendon becomes taut and starts to carry force"),
    "tendon_slack": ("tendon slack", "the tendon goes slack (no force)"),
    "parallel_taut": ("parallel element taut", "the muscle passes its resting length: the "
                      "parallel element starts to pull"),
    "parallel_slack": ("parallel element slack", "the muscle falls below its resting length: "
                       "the parallel element goes slack"),
    "speed_limit_reached": ("v = −vmax", "the muscle shortens at the speed limit -vmax: the "
                            "contractile element cannot provide any force"),
    "speed_limit_left": ("v > −vmax", "the muscle shortens slower than -vmax again"),
    "steady_state": ("steady state", "the muscle speed stays below {threshold} mm/s: steady "
                     "state"),
    "domain_reached": ("outside the model", "the state left the domain of the formulation"),
    "force_limit_reached": ("force limit", "the tendon force reached 10 F0M"),
    "load_changed": ("{label}", "{words}"),
}


@dataclass(frozen=True)
class Measure:
    """A figure of a run with its unit and what it means (``str``: all three in a line).

    Parameters
    ----------
    value : float
        The figure, in ``unit``.
    unit : str
        Its unit ("J", "N·s", "m", ...).
    meaning : str
        What it is, in words.
    """

    value: float
    unit: str
    meaning: str

    def __str__(self):
        return f"{self.value:.4g} {self.unit}: {self.meaning}"


@dataclass(frozen=True)
class Event:
    """Something a student cares about happened at ``time`` [s].

    Parameters
    ----------
    name : str
        A key of :data:`EVENTS` ("tendon_taut", "speed_limit_reached", ...).
    time : float
        When [s].
    description : str
        What happened, in words, with the time.
    short : str, optional
        A label for a figure where the event's own differs (default: the one of EVENTS).
    """

    name: str
    time: float
    description: str

    #: short label for a figure, e.g. "tendon taut" (default: the one of EVENTS)
    short: str = ""

    @property
    def label(self) -> str:
        """Short label for a figure, e.g. "tendon taut"."""
        return self.short or EVENTS[self.name][0]

    @classmethod
    def make(cls, name: str, time: float, **words) -> Event:
        """The event ``name`` at ``time``, described as "at t = 0.080 s the tendon ..."."""
        label, text = EVENTS[name]
        prefix = "from" if name == "steady_state" else "at"
        return cls(name, time, f"{prefix} t = {time:.3f} s {text.format(**words)}",
                   label.format(**words) if "{" in label else "")


@dataclass(frozen=True)
class PhaseChange:
    """The state on both sides of an instant where the loading changes (a quick release's).

    The muscle length is continuous there; the tendon's length, the total length and the
    forces may jump (a massless tendon recoils at once).

    Parameters
    ----------
    time : float
        When the new phase starts [s].
    before, after : mapping
        Column name -> value (SI units, as :data:`COLUMNS` but ``t``) just before and just
        after.
    controls : str
        What the new phase prescribes: ``"force"`` (a load on the tendon) or ``"length"``.
    """

    time: float
    before: MappingProxyType
    after: MappingProxyType
    controls: str


@dataclass(frozen=True)
class Result:
    """Sampled trajectory of one simulation (SI units; every array has the same length).

    ``ok`` is False when the run had to stop early (``message`` says why in plain words); the
    arrays then hold the samples up to that point. ``events`` lists what happened and when;
    ``model`` names the formulation (``"evolution"``, ``"elastic_hill"``, ``"rigid_hill"``);
    ``measures`` holds the figures the experiment defines (name -> :class:`Measure`, e.g. the
    quick release's length step).

    Every array is finite except ``virtual_activation``, which is ``inf`` where the tendon
    carries force but the muscle can deliver none (``FM`` below 1e-12 F0M while ``FT > 0``: e.g.
    a passive muscle below its resting length on a taut tendon) and 0 where both are zero; the
    CSV writes ``inf``.

    Parameters
    ----------
    t : numpy.ndarray
        The sample times [s].
    muscle_length, tendon_length, total_length : numpy.ndarray
        LM, LT, L = LM + LT [m].
    tendon_force, parallel_force, contractile_force, damper_force, available_force : \
numpy.ndarray
        FT, FPE, FCE, FD = FT - FCE - FPE, FM = FPE + FCE [N].
    contraction_speed, tendon_speed : numpy.ndarray
        v = dLM/dt, vT = dL/dt - v [m/s].
    activation, virtual_activation : numpy.ndarray
        phi, and FT / FM (force needed over force available) [1].
    ok : bool, optional
        False if the run stopped early.
    message : str, optional
        How the run ended, in words.
    events : tuple of Event, optional
        What happened, in time order.
    experiment, parameters : object, optional
        What was run.
    stats : dict, optional
        Steps, right-hand-side evaluations and implicit steps of the solver.
    model : str, optional
        The formulation.
    measures : mapping, optional
        Name -> :class:`Measure`: the figures the experiment defines.
    phase_changes : tuple of PhaseChange, optional
        The states on both sides of each instant the run passed where its loading changes
        (none for a single phase).
    """

    t: np.ndarray
    muscle_length: np.ndarray
    tendon_length: np.ndarray
    total_length: np.ndarray
    tendon_force: np.ndarray
    parallel_force: np.ndarray
    contractile_force: np.ndarray
    damper_force: np.ndarray
    available_force: np.ndarray
    contraction_speed: np.ndarray
    tendon_speed: np.ndarray
    activation: np.ndarray
    virtual_activation: np.ndarray
    ok: bool = True
    message: str = ""
    events: tuple[Event, ...] = ()
    experiment: object = field(default=None, repr=False)
    parameters: object = field(default=None, repr=False)
    stats: dict = field(default_factory=dict, repr=False)
    model: str = "evolution"
    measures: MappingProxyType = field(default_factory=lambda: MappingProxyType({}),
                                       repr=False)
    phase_changes: tuple[PhaseChange, ...] = field(default=(), repr=False)

    def __post_init__(self):
        for name in COLUMNS:
            arr = np.asarray(getattr(self, name), dtype=float)
            arr.setflags(write=False)
            object.__setattr__(self, name, arr)

    @property
    def status(self) -> int:
        """0 if the run reached the requested duration, 1 if it stopped early."""
        return 0 if self.ok else 1

    def event_times(self, name: str) -> list[float]:
        """Times [s] of all events called ``name``."""
        return [e.time for e in self.events if e.name == name]

    def as_dict(self) -> dict[str, np.ndarray]:
        """The output arrays by name, in :data:`COLUMNS` order."""
        return {name: getattr(self, name) for name in COLUMNS}

    def to_csv(self, path) -> None:
        """Write every output array as a CSV column (header ``name [unit]``).

        Parameters
        ----------
        path : str, os.PathLike or text file
            The file (replaced), or a text file open for writing.

        Raises
        ------
        ValueError
            If ``path`` is not a path or open file (:mod:`musclelab.files`);
            :class:`~musclelab.io.FileAccessError` if the system refuses the file.
        """
        header = ",".join(f"{n} [{u}]" for n, u in COLUMNS.items())
        table = np.column_stack([getattr(self, n) for n in COLUMNS])
        with writing(path, "CSV file") as fh:
            np.savetxt(fh, table, delimiter=",", header=header, comments="", fmt="%.10g")

    def to_anybody(self, path, quantity: str = "activation") -> None:
        """Write ``t`` and one quantity as AnyBody's two-column text (no header).

        Parameters
        ----------
        path : str, os.PathLike or text file
            The file (replaced), or a text file open for writing.
        quantity : str
            An output column other than ``t``.

        Raises
        ------
        ValueError
            If ``quantity`` is unknown or ``path`` not a path or open file;
            :class:`~musclelab.io.FileAccessError` if the system refuses the file.
        """
        if quantity not in COLUMNS or quantity == "t":
            raise ValueError(
                f"quantity must be one of {', '.join(n for n in COLUMNS if n != 't')}; "
                f"got {quantity!r}"
            )
        with writing(path, "two-column file") as fh:
            np.savetxt(fh, np.column_stack([self.t, getattr(self, quantity)]), fmt="%.10g")

    def replace(self, **changes) -> Result:
        return dataclasses.replace(self, **changes)


def run_parameters(result, parameters=None, *, what: str = "this analysis"):
    """The parameter set of the run ``result``, checked: ``result`` must be a :class:`Result`
    and ``parameters``, if given, the run's own (another set's energies or curves applied to
    this run's lengths mean nothing).

    Parameters
    ----------
    result : Result
        A run, as :func:`musclelab.simulate` returns it.
    parameters : MuscleParameters, optional
        The run's parameter set (default: ``result.parameters``).
    what : str
        Words for the caller, in the messages.

    Returns
    -------
    MuscleParameters
        ``result.parameters``.
    """
    if not isinstance(result, Result):
        raise ValueError(f"{what} needs a run of musclelab (the Result that ml.simulate "
                         f"returns), got {type(result).__name__}: {result!r:.60}")
    if parameters is not None and parameters != result.parameters:
        theirs = getattr(result.parameters, "name", "its own")
        name = getattr(parameters, "name", None)
        given = repr(name) if isinstance(name, str) else repr(parameters)[:60]
        raise ValueError(f"parameters = {given} are not the run's ({theirs}): {what} "
                         "must use the parameter set the run was made with; leave parameters "
                         "out to use it")
    return result.parameters
