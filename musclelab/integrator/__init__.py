"""Adaptive integrator for one scalar state: Dormand–Prince 5(4), Radau IIA where it is stiff.

The formulations have a single state (the muscle length), so a pure-Python step on floats costs
a few microseconds where a general vector solver pays numpy overhead on every call.

* Non-stiff stretches: the explicit Dormand–Prince 5(4) pair and its 4th-order continuous
  extension, as in ``scipy.integrate.RK45`` (Hairer, Nørsett & Wanner, *Solving ODEs I*,
  §II.4–II.6).
* Stiff stretches (a very stiff tendon or parallel element, the state near the singular
  region): an explicit step is limited by stability, not accuracy (``h |df/dy| <= 3.3``), and
  needs thousands of steps. Where the Dormand–Prince steps show it the integrator switches to
  Radau IIA of order 5, fully implicit and L-stable (Hairer & Wanner, *Solving ODEs II*,
  §IV.8), with full Newton iterations on the formulation's analytic ``df/dy`` (:mod:`.radau`),
  and back once ``h |df/dy|`` is small again. Fully implicit, it follows a state that is stiff
  and strongly nonlinear at once (``df/dy`` changing several times within a step) with long
  steps, where a linearly implicit method's one Jacobian per step holds the step short.

Kinks of the right-hand side (a slack tendon, a slack parallel element) are located on the
dense output and no step straddles one; stops end the run where they reach zero; time
breakpoints (activation steps, ramp corners, sampled knots) are segment ends.

Modules: :mod:`.tableaux` (the coefficients), :mod:`.steps` (the explicit steps),
:mod:`.radau` (the implicit steps), :mod:`.stiffness` (when to switch), :mod:`.crossings`
(kinks and stops on the dense output), :mod:`.assembly` (the trajectory of the accepted
steps) and :mod:`.driver` (``integrate``).

A state of a few components (the ankle's four, model.md §12) has its own driver,
:func:`.vector.integrate_vector`: the same Dormand–Prince pair per component, with kinks,
stops and breakpoints, and no stiff switch (the joint's modes are oscillatory, not stiff: its
steps are set by accuracy).
"""

from .driver import MAX_STEPS, integrate
from .vector import integrate_vector

__all__ = ["MAX_STEPS", "integrate", "integrate_vector"]
