"""The experiments of model.md §6, one module each, and their registry.

Each module holds the experiment (a frozen dataclass of its inputs, SI units) and its
description (:class:`~.description.ExperimentDescription`); :data:`EXPERIMENTS` maps each name
to its description, in the order the app's tabs and the command line list them. To add an
experiment, write its module (with its loading in :mod:`musclelab.loading`) and list it here.
"""

from __future__ import annotations

from .base import MIN_LENGTH, Experiment
from .description import ExperimentDescription, FileInput, Input
from .generic import Generic
from .isometric import Isometric
from .isotonic import Isotonic
from .quick_release import QuickRelease

#: The experiment classes (what ``simulate`` and ``equilibria`` take), in the order shown.
EXPERIMENT_CLASSES = (Isometric, Isotonic, Generic, QuickRelease)
#: Name -> description of every experiment.
EXPERIMENTS = {cls.description.name: cls.description for cls in EXPERIMENT_CLASSES}


def check_experiment(experiment) -> Experiment:
    """Return ``experiment`` if it is one of the experiments; else raise ValueError.

    Parameters
    ----------
    experiment : object
        What a caller passed as the experiment.

    Returns
    -------
    Experiment
    """
    if not isinstance(experiment, EXPERIMENT_CLASSES):
        names = [f"ml.{cls.__name__}" for cls in EXPERIMENT_CLASSES]
        kinds = f"{', '.join(names[:-1])} or {names[-1]}"
        raise ValueError(f"experiment must be {kinds}, got {type(experiment).__name__}")
    return experiment


__all__ = ["EXPERIMENTS", "EXPERIMENT_CLASSES", "MIN_LENGTH", "Experiment",
           "ExperimentDescription", "FileInput", "Generic", "Input", "Isometric", "Isotonic",
           "QuickRelease", "check_experiment"]
