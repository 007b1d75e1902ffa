"""The accepted steps of a run, assembled into a :class:`~musclelab.trajectory.DenseTrajectory`.

Dormand–Prince steps keep their stages, whose dense-output coefficients are computed for all of
them at once at the end (one matrix product); Radau IIA steps keep the coefficients of their
collocation polynomial.
"""

from __future__ import annotations

import numpy as np

from ..trajectory import DenseTrajectory
from .tableaux import DENSE_P

_DENSE_P_ARRAY = np.array(DENSE_P)
_NO_STAGES = (0.0,) * 7


class StepLog:
    """Accepted steps in order: start time, length, start state, and how to interpolate
    (one tuple per step: the loop appends it with a single call)."""

    __slots__ = ("steps", "implicit")

    def __init__(self):
        self.steps: list[tuple] = []  # (t, h, y, Dormand-Prince stages or None)
        self.implicit: dict[int, tuple] = {}  # step index -> Radau IIA dense coefficients

    def __len__(self) -> int:
        return len(self.steps)

    def explicit(self, t: float, h: float, y: float, stages) -> None:
        """An accepted Dormand–Prince step with its seven stages."""
        self.steps.append((t, h, y, stages))

    def implicit_step(self, t: float, h: float, y: float, q) -> None:
        """An accepted Radau IIA step with its dense coefficients ``q``."""
        self.implicit[len(self.steps)] = q
        self.steps.append((t, h, y, _NO_STAGES))

    def trajectory(self, t_start, y_start, t_end, y_end, reason, crossings,
                   n_rhs) -> DenseTrajectory:
        """The trajectory of the steps logged (a zero-length step at the start if none)."""
        if not self.steps:
            self.explicit(t_start, 1.0, y_start, _NO_STAGES)
        starts, lengths, states, stages = zip(*self.steps)
        q = np.array(stages) @ _DENSE_P_ARRAY
        for i, coefficients in self.implicit.items():
            q[i] = coefficients
        return DenseTrajectory(
            t0=np.array(starts), h=np.array(lengths), y0=np.array(states), q=q,
            t_end=t_end, y_end=y_end, reason=reason, crossings=crossings, n_rhs=n_rhs,
            stiff_steps=len(self.implicit))
