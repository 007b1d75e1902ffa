"""Adaptive integrator for one scalar state: Dormand–Prince 5(4), RODAS4 where it is stiff.

The formulations have a single state (the muscle length), so a pure-Python step on floats costs
a few microseconds where a general vector solver pays numpy overhead on every call.

* Non-stiff stretches: the explicit Dormand–Prince 5(4) pair and its 4th-order continuous
  extension, as in ``scipy.integrate.RK45`` (Hairer, Nørsett & Wanner, *Solving ODEs I*,
  §II.4–II.6).
* Stiff stretches (a very stiff tendon or parallel element, the state near the singular
  region): an explicit step is limited by stability, not accuracy (``h |df/dy| <= 3.3``), and
  needs thousands of steps. Where the Dormand–Prince steps show it the integrator switches to
  RODAS4, an L-stable Rosenbrock method of order 4(3) (Hairer & Wanner, *Solving ODEs II*,
  §IV.7), which needs ``df/dy`` (the formulation's analytic derivative) and ``df/dt`` (a finite
  difference), and back once ``h |df/dy|`` is small again. For a scalar state every linear
  solve of the method is one division; its samples come from the cubic Hermite interpolant of
  each step.

Kinks of the right-hand side (a slack tendon, a slack parallel element) are located on the
dense output and no step straddles one; stops end the run where they reach zero; time
breakpoints (activation steps, ramp corners, sampled knots) are segment ends.

Modules: :mod:`.tableaux` (the coefficients), :mod:`.steps` (one step of each method),
:mod:`.stiffness` (when to switch), :mod:`.crossings` (kinks and stops on the dense output),
:mod:`.assembly` (the trajectory of the accepted steps) and :mod:`.driver` (``integrate``).
"""

from .driver import MAX_STEPS, integrate

__all__ = ["MAX_STEPS", "integrate"]
