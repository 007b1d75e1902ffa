"""When to switch between Dormand–Prince and Radau IIA.

Dormand–Prince is stable for ``h |df/dy|`` up to about 3.3 on the negative real axis, and its
step controller settles near 2 where stability holds the step, or alternates accepted steps
around 4 and 1 with rejected ones around 6 (accuracy alone gives ``h |df/dy|`` well below 1 at
these tolerances). As in Hairer's DOPRI5, explicit steps (accepted or rejected) beyond
STIFF_BOUND count as evidence of stiffness, and only NONSTIFF_RESET accepted steps in a row
below it clear it; STIFF_STEPS of evidence switch to Radau IIA. Radau IIA switches back after
NONSTIFF_STEPS steps whose next step has ``h |df/dy|`` below NONSTIFF_BOUND (where
Dormand–Prince is stable with room to spare).
"""

from __future__ import annotations

STIFF_BOUND, STIFF_STEPS, NONSTIFF_RESET = 1.5, 5, 6
NONSTIFF_BOUND, NONSTIFF_STEPS = 1.0, 5


class StiffnessSwitch:
    """Which method the next step uses (``stiff``: Radau IIA), from the steps so far.

    ``can_switch`` is False without a Jacobian: the integrator then stays explicit.
    """

    __slots__ = ("stiff", "can_switch", "_count", "_calm")

    def __init__(self, can_switch: bool):
        self.stiff = False
        self.can_switch = can_switch
        self._count = 0  # Radau IIA: steps that could go back; Dormand-Prince: evidence
        self._calm = 0  # Dormand-Prince: accepted steps in a row without evidence

    def rejected(self, h_lambda: float) -> None:
        """A rejected step with Hairer's estimate ``h_lambda`` of ``h |df/dy|``."""
        if not self.stiff and h_lambda > STIFF_BOUND:
            self._count += 1
            self._calm = 0
            if self.can_switch and self._count >= STIFF_STEPS:
                self.stiff, self._count = True, 0

    def accepted_explicit(self, h_lambda: float) -> None:
        """An accepted Dormand–Prince step with Hairer's estimate ``h_lambda``."""
        if h_lambda > STIFF_BOUND:
            self._count += 1
            self._calm = 0
        else:
            self._calm += 1
            if self._calm >= NONSTIFF_RESET:
                self._count = 0
        if self.can_switch and self._count >= STIFF_STEPS:
            self.stiff, self._count, self._calm = True, 0, 0

    def accepted_implicit(self, next_h_lambda: float) -> None:
        """An accepted Radau IIA step whose next step will have ``h |df/dy| = next_h_lambda``."""
        self._count = self._count + 1 if next_h_lambda < NONSTIFF_BOUND else 0
        if self._count >= NONSTIFF_STEPS:
            self.stiff, self._count = False, 0
