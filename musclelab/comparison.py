"""``compare``: the three formulations on one experiment, one parameter set, one time grid.

The evolution law (model.md §5) and the classic Hill models with an elastic and with a rigid
tendon (model.md §9) share the curves of the parameter set, so the differences
:class:`Comparison` shows are those of the formulations alone.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from .domain import ModelDomainError
from .formulations import NAMES, get_formulation
from .response import integral, lag, rise_time
from .result import COLUMNS, Result
from .simulation import simulate


@dataclass(frozen=True)
class ComparisonSummary:
    """Named figures of a comparison; each field maps a formulation name to its value (SI).

    ``final_muscle_length`` [m] and ``final_tendon_force`` [N]: the last sample (the steady
    state where ``steady`` is True). The *response* is the quantity the experiment leaves
    free (``response``): the tendon force where it prescribes the total length, the muscle
    length under a constant load; every formulation's is measured from the common start
    state (the evolution law's first sample) to its own last sample
    (:mod:`musclelab.response`). ``rise_time`` [s]: from 10 % to 90 % of that change.
    ``lag`` [s]: how much later the evolution law's response reaches half of its change than
    the formulation's (positive: the evolution law comes later; 0 for itself; the
    rigid-tendon model answers a change of activation at once, so its lag is about the
    evolution law's own half-response time). ``peak_shortening_speed`` and
    ``peak_lengthening_speed`` [m/s]: the most negative and the most positive contraction
    speed. ``external_work`` [J]: ``∫ FT dL``, the work done on the muscle–tendon unit by
    whatever moves or loads it. A value is None where it cannot be measured (the force does
    not change, or the formulation could not run).

    Parameters
    ----------
    response : str
        The Result column measured.
    final_muscle_length, final_tendon_force, steady, rise_time, lag, peak_shortening_speed, \
peak_lengthening_speed, external_work : mapping
        Formulation name -> the figure (see above), read-only.
    """

    response: str
    final_muscle_length: MappingProxyType
    final_tendon_force: MappingProxyType
    steady: MappingProxyType
    rise_time: MappingProxyType
    lag: MappingProxyType
    peak_shortening_speed: MappingProxyType
    peak_lengthening_speed: MappingProxyType
    external_work: MappingProxyType


@dataclass(frozen=True)
class Comparison:
    """The runs of the three formulations (:data:`~musclelab.formulations.NAMES`).

    ``results`` maps ``"evolution"``, ``"elastic_hill"`` and ``"rigid_hill"`` to their
    :class:`~musclelab.Result` on one time grid. A formulation whose domain excludes the start
    (the elastic-tendon Hill model without active force, say) has a Result with ``ok=False``,
    no samples and the reason in ``message``; one that stopped mid-way has the samples up to
    that point. ``summary`` holds the figures of :class:`ComparisonSummary`.

    Parameters
    ----------
    results : mapping
        Formulation name -> :class:`~musclelab.Result`.
    summary : ComparisonSummary
        The figures of how they differ.
    experiment, parameters : object, optional
        What was run.
    """

    results: MappingProxyType
    summary: ComparisonSummary
    experiment: object = field(repr=False, default=None)
    parameters: object = field(repr=False, default=None)

    @property
    def refused(self) -> dict:
        """Formulation name -> the reason it did not run, for those that did not."""
        return {name: r.message for name, r in self.results.items() if r.t.size == 0}


def compare(experiment, parameters, duration: float = 1.0, samples: int = 1001) -> Comparison:
    """Run ``experiment`` with every formulation and summarise how they differ.

    Parameters
    ----------
    experiment : Isometric, Isotonic, Generic or another experiment of ``ml.EXPERIMENTS``
        What is held or prescribed.
    parameters : MuscleParameters
        The muscle–tendon unit.
    duration : float
        Simulated time in s.
    samples : int
        Number of equally spaced samples from 0 to ``duration`` (the one grid of all runs).

    Returns
    -------
    Comparison
        The three runs and the :class:`ComparisonSummary` of how they differ.

    Raises
    ------
    ModelDomainError
        The start lies outside the evolution law's domain (the reference of the comparison).
    ValueError
        Any input out of range, as :func:`musclelab.simulate` says.

    Examples
    --------
    >>> import musclelab as ml
    >>> c = ml.compare(ml.Isometric(0.423, 0.048, 1.0), ml.soleus())
    >>> sorted(c.results)
    ['elastic_hill', 'evolution', 'rigid_hill']
    >>> round(c.summary.final_tendon_force["rigid_hill"]), c.summary.lag["rigid_hill"] > 0
    (1434, True)
    """
    results = {"evolution": simulate(experiment, parameters, duration, samples)}
    for name in NAMES[1:]:
        try:
            results[name] = simulate(experiment, parameters, duration, samples, model=name)
        except ModelDomainError as err:
            results[name] = refused_result(experiment, parameters, name, str(err))
    return Comparison(results=MappingProxyType(results), summary=summarise(results),
                      experiment=experiment, parameters=parameters)


def refused_result(experiment, parameters, name: str, message: str) -> Result:
    """The Result of formulation ``name`` that did not run: no samples, ``message`` why."""
    empty = {column: np.zeros(0) for column in COLUMNS}
    return Result(**empty, ok=False, message=message, experiment=experiment,
                  parameters=parameters, model=get_formulation(name, parameters).name)


def summarise(results) -> ComparisonSummary:
    """The :class:`ComparisonSummary` of runs by formulation name (the response: what the
    experiment's description says a comparison measures)."""
    reference = results["evolution"]
    response = reference.experiment.description.response
    y_ref = getattr(reference, response)
    start = float(y_ref[0])
    fields = {name: {} for name in ComparisonSummary.__dataclass_fields__ if name != "response"}
    for name, r in results.items():
        ran = r.t.size > 1
        y = getattr(r, response)
        n = min(r.t.size, reference.t.size)
        values = {
            "final_muscle_length": float(r.muscle_length[-1]) if ran else None,
            "final_tendon_force": float(r.tendon_force[-1]) if ran else None,
            "steady": any(e.name == "steady_state" for e in r.events),
            "rise_time": rise_time(r.t, y, start) if ran else None,
            "lag": lag(r.t[:n], y_ref[:n], y[:n], start) if ran and n > 1 else None,
            "peak_shortening_speed": float(r.contraction_speed.min()) if ran else None,
            "peak_lengthening_speed": float(r.contraction_speed.max()) if ran else None,
            "external_work": external_work(r) if ran else None,
        }
        for key, value in values.items():
            fields[key][name] = value
    return ComparisonSummary(response=response,
                             **{k: MappingProxyType(v) for k, v in fields.items()})


def external_work(result) -> float:
    """``∫ FT dL`` [J] over the run (trapezoidal rule on the samples)."""
    return integral(result.tendon_force, result.total_length)
