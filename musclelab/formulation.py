"""What a muscle formulation provides to :func:`musclelab.simulate` (its ``model=`` argument).

The evolution law (:class:`~musclelab.evolution_law.EvolutionLaw`, model.md §5) is the first;
the classic Hill models of model.md §9 (elastic and rigid tendon) are meant to slot in beside
it by implementing the same small interface on the same curves (:func:`~musclelab.curves.
curves_for`), so that the loadings, the integrator, the events and the results are shared.
"""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class Formulation(Protocol):
    """A muscle model with one state, the muscle length ``LM`` [m]."""

    name: str
    #: maximum contraction speed [m/s] (the speed-limit events refer to it)
    vmax: float
    #: functions ``g(t, LM)`` whose zeros are kinks of the right-hand side, and their names
    kinks: tuple
    kink_names: tuple

    def rhs(self, loading, activation):
        """Scalar ``f(t, LM) -> dLM/dt``; raises ``StateOutOfDomain`` outside the domain."""

    def domain_margin(self, loading, t: float, LM: float) -> float:
        """Positive where the formulation is valid at ``(t, LM)`` (``inf`` if everywhere)."""

    def outputs(self, t: np.ndarray, LM: np.ndarray, loading, activation) -> dict:
        """Every :data:`~musclelab.result.COLUMNS` array except ``t`` at the samples."""
