"""The labs: one per experiment, built from its description, and the rigid-versus-elastic lab.

:mod:`.base`: :class:`Lab`, a form, a view and a scheduler wired together;
:mod:`.experiment`: :class:`ExperimentLab`, the lab of one experiment of ``ml.EXPERIMENTS``,
and :func:`lab_class`, its subclass per experiment; :mod:`.comparison`: the three formulations
(evolution law, classic Hill with an elastic and with a rigid tendon) on one experiment.

Every registered experiment's lab class is also a name here, ``<Name>Lab`` after its
registry name (``IsometricLab``, ``IsotonicLab``, ``GenericLab``, ...).
"""

from __future__ import annotations

import musclelab as ml

from .. import lab_class_name
from .base import Lab
from .comparison import ComparisonLab
from .experiment import ExperimentLab, lab_class

__all__ = ["ComparisonLab", "ExperimentLab", "Lab", "lab_class"]


def __getattr__(name):
    for experiment in ml.EXPERIMENTS:
        if lab_class_name(experiment) == name:
            return lab_class(experiment)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted({*globals(), *(lab_class_name(name) for name in ml.EXPERIMENTS)})
