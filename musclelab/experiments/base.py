"""What the experiments share: the activation, the checks against a parameter set's limits.

An experiment is a frozen dataclass of its inputs (SI units), checked on construction where a
check needs only its own numbers. For a parameter set it gives its loading
(:mod:`musclelab.loading`, checked against the set's input limits,
:func:`musclelab.domain.input_limits`) and its initial muscle length, so that
:func:`musclelab.simulate`, :func:`musclelab.equilibria` and the labs ask the experiment
instead of branching on its kind. ``description`` (a class attribute) is its
:class:`~.description.ExperimentDescription`.
"""

from __future__ import annotations

from typing import ClassVar

from ..domain import input_limits
from ..profiles import Profile, as_activation
from ..validation import check_range
from .description import ExperimentDescription

#: The shortest length any input accepts [m]: below a micrometre no muscle-tendon length
#: means anything (and 5e-324 m is a typo, not a muscle).
MIN_LENGTH = 1e-6


def check_length(name: str, value) -> float:
    """``value`` as a length of at least MIN_LENGTH [m]."""
    return check_range(name, value, MIN_LENGTH, None, unit="m")


def check_against_limits(name: str, value: float, p, unit: str, key: str | None = None) -> float:
    """``value`` checked against the input limit ``key`` (default ``name``) of ``p``."""
    try:
        return check_range(name, value, None, input_limits(p)[key or name], unit=unit)
    except ValueError as err:
        raise ValueError(f"{err} for {p.name} (see musclelab.domain.input_limits)") from None


class Experiment:
    """Base of the experiments: the activation as a profile, the description, no measures."""

    description: ClassVar[ExperimentDescription]

    @property
    def kind(self) -> str:
        """The experiment's name ("isometric", ...): its description's."""
        return self.description.name

    @property
    def activation_profile(self) -> Profile:
        """The activation as a :class:`~musclelab.profiles.Profile`."""
        return as_activation(self.activation)

    def check_duration(self, duration: float) -> None:
        """Raise ValueError where the experiment cannot run for ``duration`` [s]."""

    def initial_muscle_length_for(self, p) -> float:
        """The initial muscle length, checked against the limits of ``p``."""
        return check_against_limits("initial_muscle_length", self.initial_muscle_length, p, "m")

    def measures(self, phases) -> dict:
        """Figures of the run that the experiment defines (name ->
        :class:`~musclelab.result.Measure`), from its solved ``phases`` (see
        :func:`musclelab.simulate`); none by default."""
        return {}
