"""What the rigid-versus-elastic lab shows, computed by the core before anything is drawn.

:func:`take_comparison` runs :func:`musclelab.compare` (the evolution law and the classic Hill
models with an elastic and with a rigid tendon, on one time grid) and
:func:`musclelab.energy_audit` of every run (and of the evolution law's without the clamp of
eq. 2.9); :func:`analyse` adds :func:`musclelab.rigid_tendon_analysis` (the thesis's
comparison: the activation a rigid-tendon model needs, the evolution law re-run with it, the
lag), which the lab computes with the figures that show it. Both give plain finite
arrays in display units (mm, N, m/s, W, s), as :mod:`.snapshot` does for one run, so that
drawing cannot fail half-way. No physics is done here beyond unit conversion and choosing what
to show.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field

import numpy as np

import musclelab as ml
from musclelab.formulations import NAMES

from .defaults import MM_PER_M
from .snapshot import Snapshot, finite, snapshot_of

#: The formulations, in drawing order, and their names for a student: short (legends,
#: tables) and in a sentence.
FORMULATIONS = NAMES
TITLES = {"evolution": "evolution law", "elastic_hill": "Hill, elastic tendon",
          "rigid_hill": "Hill, rigid tendon"}
WORDS = {"evolution": "the evolution law", "elastic_hill": "the elastic-tendon Hill model",
         "rigid_hill": "the rigid-tendon Hill model"}
#: The activation figure shows activations up to this value; a larger one (the rigid model
#: asking for more than full activation, or for an infinite one) is drawn at it, and its span
#: is shaded.
ACTIVATION_CAP = 2.0
ACTIVATION_FLOOR = -0.5


@dataclass(frozen=True)
class FormulationRun:
    """One formulation's run in display units (mm, N, m/s); empty arrays if it was refused."""

    name: str
    title: str
    ok: bool
    message: str
    t: np.ndarray
    muscle_length: np.ndarray
    tendon_force: np.ndarray
    contraction_speed: np.ndarray
    tendon_speed: np.ndarray
    audit: ml.EnergyAudit | None  # clamped (eq. 2.9); None if refused

    @property
    def refused(self) -> bool:
        """The formulation did not run at all (its domain excludes the start)."""
        return self.t.size == 0

    @property
    def stopped(self) -> bool:
        """It ran, but stopped before the end (``message`` says why)."""
        return not self.ok and not self.refused


@dataclass
class ComparisonSnapshot:
    """Everything one update of the rigid-versus-elastic lab draws.

    ``base`` is the evolution law's :class:`~.snapshot.Snapshot` (curves, load line,
    equilibria, its run); ``runs`` maps each formulation to its :class:`FormulationRun`;
    ``comparison`` is the core's :class:`musclelab.Comparison` (its ``summary`` holds the
    lags, rise times, final states, peak speeds and external work). The activation arrays
    are on the common time grid ``t``: the run's ``activation``, ``required_activation``
    (phi3E, clipped to [ACTIVATION_FLOOR, ACTIVATION_CAP], NaN where undefined) and
    ``virtual_activation`` (FT/FM, clipped alike); ``outside`` holds the time spans where
    phi3E leaves [0, 1]. ``analysis`` is None (``analysis_note`` says why) where the
    comparison could not be made, and until :func:`analyse` has run (``analysed``: the lab
    does it with the figures that show it, a block of work of its own after the force-length
    plane). ``free_audit``: the evolution law's energy audit without the clamp of eq. 2.9.
    """

    base: Snapshot
    comparison: ml.Comparison
    runs: dict
    analysis: ml.RigidTendonAnalysis | None
    analysis_note: str
    activation: np.ndarray
    required_activation: np.ndarray
    virtual_activation: np.ndarray
    outside: tuple
    rerun_force: np.ndarray | None
    free_audit: ml.EnergyAudit | None
    analysed: bool = False
    #: the activation the evolution law needs to follow the rigid-tendon model's run
    #: (``rigid_inverse``, :func:`musclelab.required_activation` of it, model.md §11), for
    #: the figure (clipped like phi3E; NaN where undefined and beyond where that run
    #: stopped); None where it could not be inverted; the sentence that says what it shows,
    #: or why it is missing
    rigid_inverse: ml.RequiredActivation | None = None
    evolution_activation: np.ndarray | None = None
    evolution_activation_note: str = ""
    #: what the figures derive from the runs, computed once (see ComparisonPlane.payload)
    prepared: dict = field(default_factory=dict, repr=False, compare=False)

    # what the lab's shared machinery reads (scrubber, export, status): the evolution law's
    @property
    def t(self) -> np.ndarray:
        return self.base.t

    @property
    def kind(self) -> str:
        return self.base.kind

    @property
    def experiment(self):
        return self.base.experiment

    @property
    def parameters(self):
        return self.base.parameters

    @property
    def duration(self) -> float:
        return self.base.duration

    @property
    def result(self) -> ml.Result:
        return self.base.result

    @property
    def summary(self) -> ml.ComparisonSummary:
        return self.comparison.summary

    def ran(self) -> list:
        """The runs with samples, in drawing order."""
        return [run for run in self.runs.values() if not run.refused]


def _run(name: str, res: ml.Result) -> FormulationRun:
    audit = ml.energy_audit(res) if res.t.size > 1 else None
    return FormulationRun(
        name=name, title=TITLES[name], ok=bool(res.ok), message=res.message, t=finite(res.t),
        muscle_length=finite(res.muscle_length * MM_PER_M), tendon_force=finite(res.tendon_force),
        contraction_speed=finite(res.contraction_speed), tendon_speed=finite(res.tendon_speed),
        audit=audit)


def shown_activation(values) -> np.ndarray:
    """An activation for the figure: +inf at the cap, -inf at the floor, NaN kept (a gap)."""
    a = np.asarray(values, dtype=float)
    return np.where(np.isnan(a), np.nan, np.clip(np.nan_to_num(
        a, nan=0.0, posinf=ACTIVATION_CAP, neginf=ACTIVATION_FLOOR), ACTIVATION_FLOOR,
        ACTIVATION_CAP))


def take_comparison(kind: str, experiment, p: ml.MuscleParameters, duration: float,
                    samples: int, level: float) -> ComparisonSnapshot:
    """Run the three formulations for one setting and collect what the lab's figures show,
    but for the rigid-tendon analysis (:func:`analyse`).

    Raises what :func:`musclelab.compare` raises: ValueError (ml.ModelDomainError) when the
    evolution law, the reference, cannot start (a classic formulation that cannot is a
    refused run with its reason), and any other exception a formulation raises (a bug).
    """
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        comparison = ml.compare(experiment, p, duration, samples)
        evolution = comparison.results["evolution"]
        base = snapshot_of(kind, evolution, duration, level)
        runs = {name: _run(name, res) for name, res in comparison.results.items()}
        free = ml.energy_audit(evolution, p, clamp=False) if evolution.t.size > 1 else None
        return ComparisonSnapshot(
            base=base, comparison=comparison, runs=runs, analysis=None, analysis_note="",
            activation=finite(evolution.activation),
            required_activation=np.full(evolution.t.shape, np.nan),
            virtual_activation=shown_activation(evolution.virtual_activation), outside=(),
            rerun_force=None, free_audit=free)


def analyse(snap: ComparisonSnapshot) -> ComparisonSnapshot:
    """Add the thesis's comparison to ``snap`` (once): :func:`musclelab.rigid_tendon_analysis`
    of the evolution law's run (phi3E, the virtual activation, the re-run with phi3E), or the
    sentence saying why it could not be made."""
    if snap.analysed:
        return snap
    evolution = snap.comparison.results["evolution"]
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        try:
            analysis = ml.rigid_tendon_analysis(evolution, snap.parameters)
        except (ValueError, ml.ModelDomainError) as exc:  # a run too short, a re-run refused
            snap.analysis_note = f"The rigid-tendon comparison could not be made: {exc}"
        else:
            snap.analysis = analysis
            snap.required_activation = shown_activation(analysis.required_activation)
            snap.virtual_activation = shown_activation(analysis.virtual_activation)
            snap.outside = analysis.outside
            rerun = analysis.rerun
            n = min(rerun.t.size, evolution.t.size)
            snap.rerun_force = finite(rerun.tendon_force[:n]) if n > 1 else None
        invert_rigid_run(snap)
    snap.analysed = True
    return snap


def invert_rigid_run(snap: ComparisonSnapshot) -> None:
    """Set ``snap.evolution_activation`` and its note: the activation the evolution law
    needs to follow the rigid-tendon model's run, beside phi3E (the one the rigid model
    needs to follow the evolution law's)."""
    rigid = snap.comparison.results["rigid_hill"]
    if rigid.t.size < 3:  # refused, or stopped at once: nothing to invert
        return
    try:
        inverse = ml.required_activation(rigid)
    except ValueError as exc:  # outside what the inverse takes (a force beyond the limit)
        snap.evolution_activation_note = (
            f"The rigid-tendon model's run could not be inverted for the evolution law: {exc}")
        return
    values = np.full(snap.t.shape, np.nan)
    n = min(values.size, inverse.t.size)
    values[:n] = shown_activation(inverse.activation[:n])
    snap.rigid_inverse, snap.evolution_activation = inverse, values
    snap.evolution_activation_note = (
        "For the rigid-tendon model's run (dotted activation line): " + inverse.message)
