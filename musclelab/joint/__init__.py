"""Two muscles on a joint: the ankle of model.md §12.

:class:`Ankle` (:mod:`.ankle`) is the joint with its soleus and tibialis anterior;
:mod:`.dynamics` its four equations; :func:`simulate_joint` (:mod:`.run`) a run of them;
:mod:`.postures` its static postures and the activations that hold one; :mod:`.movement` the
activation a prescribed movement needs.
"""

from .ankle import Ankle
from .movement import MovementActivation, movement_activation
from .postures import (
    HoldingLine,
    Posture,
    TorqueCurves,
    holding_activations,
    static_postures,
    torque_curves,
)
from .run import JointResult, MuscleHistory, simulate_joint

__all__ = ["Ankle", "HoldingLine", "JointResult", "MovementActivation", "MuscleHistory",
           "Posture", "TorqueCurves", "holding_activations", "movement_activation",
           "simulate_joint", "static_postures", "torque_curves"]
