"""The three experiments of model.md §6, as plain frozen dataclasses.

Checks that need only the experiment's own numbers run on construction; checks against a
parameter set (tendon must have positive length, the start must lie outside the singular region)
run in :func:`musclelab.simulate` and :func:`musclelab.equilibria`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from .profiles import Profile, as_activation, as_length
from .validation import check_positive, check_range


@dataclass(frozen=True)
class Isometric:
    """Total length ``L`` held constant [m]; initial muscle length [m]; activation."""

    total_length: float
    initial_muscle_length: float
    activation: float | Profile = 1.0
    kind: str = field(default="isometric", init=False, repr=False)

    def __post_init__(self):
        L = check_positive("total_length", self.total_length, "m")
        LM0 = check_range("initial_muscle_length", self.initial_muscle_length, 0.0, L, unit="m",
                          low_inclusive=False, high_inclusive=False)
        object.__setattr__(self, "total_length", L)
        object.__setattr__(self, "initial_muscle_length", LM0)
        _check_activation(self.activation)


@dataclass(frozen=True)
class Isotonic:
    """Constant load ``F`` [N] carried by the tendon; initial muscle length [m]; activation.

    ``load = 0`` is allowed: the unloaded muscle, which shortens at the speed limit.
    """

    load: float
    initial_muscle_length: float
    activation: float | Profile = 1.0
    kind: str = field(default="isotonic", init=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "load", check_range("load", self.load, 0.0, None, unit="N"))
        object.__setattr__(self, "initial_muscle_length",
                           check_positive("initial_muscle_length", self.initial_muscle_length,
                                          "m"))
        _check_activation(self.activation)


@dataclass(frozen=True)
class Generic:
    """Prescribed total length ``L(t)`` [m] (a profile or any callable ``t -> L``).

    ``initial_muscle_length`` defaults (``None``) to the passive equilibrium at ``L(0)``
    (model.md §6).
    """

    total_length: Profile
    activation: float | Profile = 1.0
    initial_muscle_length: float | None = None
    kind: str = field(default="generic", init=False, repr=False)

    def __post_init__(self):
        object.__setattr__(self, "total_length", as_length(self.total_length))
        if self.initial_muscle_length is not None:
            object.__setattr__(self, "initial_muscle_length",
                               check_positive("initial_muscle_length",
                                              self.initial_muscle_length, "m"))
        _check_activation(self.activation)


def _check_activation(value):
    as_activation(value)  # raises ValueError for a bad activation


def check_experiment(experiment) -> None:
    """Raise ValueError unless ``experiment`` is one of the three experiments."""
    if not isinstance(experiment, (Isometric, Isotonic, Generic)):
        raise ValueError(f"experiment must be ml.Isometric, ml.Isotonic or ml.Generic, "
                         f"got {type(experiment).__name__}")


def check_parameters(parameters) -> None:
    """Raise ValueError unless ``parameters`` is a MuscleParameters."""
    from .parameters import MuscleParameters

    if not isinstance(parameters, MuscleParameters):
        raise ValueError(f"parameters must be a MuscleParameters (e.g. ml.soleus()), "
                         f"got {type(parameters).__name__}")


def activation_profile(experiment) -> Profile:
    """The experiment's activation as a :class:`~musclelab.profiles.Profile`."""
    return as_activation(experiment.activation)


#: Any of the three experiments (the type ``simulate`` and ``equilibria`` take).
Experiment = Isometric | Isotonic | Generic
