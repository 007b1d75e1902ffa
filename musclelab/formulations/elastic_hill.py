"""The classic Hill-type muscle with an elastic tendon, on the evolution law's curves (model.md §9).

It uses Hill's force–velocity relation ``fV`` (:class:`~musclelab.curves.ForceVelocity`) and the
equilibrium of the muscle with its tendon, ``FT = FPE(LM) + phi F0M fL(LM) fV(v)`` (OpenSim's
equilibrium muscles). The speed follows from the equilibrium by inverting Hill's relation, with
Hill's ``a`` scaled by ``phi fL`` as the hyperbola through the isometric force
``tau0 = phi F0M fL`` requires. With ``tau = FT - FPE(LM)`` the force the contractile element
must make and ``A = a / F0M``::

    tau = tau0 fV(v) = tau0 (b + A v) / (b - v)          (b = A vmax)
    tau (b - v) = tau0 (b + A v)
    v = b (tau - tau0) / (tau + A tau0) = b (tau - tau0) / (tau + a phi fL)

With ``phi fL = 1`` this is the evolution law's speed ``b (tau - tau0) / (tau + a)``; the two
differ only where the muscle is not fully active at its optimal length. As ``phi fL -> 0`` the
denominator tends to ``tau``: the speed tends to ``b``, Hill's eccentric asymptote, whatever
the load if ``tau > 0``, and has no limit if ``tau <= 0``; at ``phi fL = 0`` the balance
``FT = FPE + 0 fV(v)`` holds for no speed or for every speed; close to it the speed swings
between ``-vmax`` and ``b`` within a vanishing change of the force. Without active force Hill's
relation says nothing about the speed (the singularity of every equilibrium muscle model at
zero activation, which OpenSim avoids with a minimum activation or a damper). musclelab clamps
nothing: where ``tau + a phi fL <= 0`` or ``phi fL`` is below a millionth
(:data:`musclelab.domain.MIN_ACTIVE_FRACTION`) the run stops and says so
(:func:`musclelab.domain.activation_guard_message`), as the evolution law does at
``tau + a <= 0``. Below ``-vmax`` (``tau < 0``: the parallel element pulling a slack tendon)
the hyperbola continued asks a negative (pushing) contractile force; it is reported as it is
(``contractile_force = tau``).
"""

from __future__ import annotations

import numpy as np

from .. import domain
from .base import OdeFormulation, hill_rhs, hill_rhs_and_slope


class ElasticHill(OdeFormulation):
    """Classic Hill with an elastic tendon: ``v = b (tau - tau0) / (tau + a phi fL)``.

    Parameters
    ----------
    p : MuscleParameters
        The parameter set (its curves are shared, :func:`~musclelab.curves.curves_for`).
    """

    name = "elastic_hill"
    title = "classic Hill model with an elastic tendon"

    def speed(self, active_force, steady_force):
        """``v = b (tau - tau0) / (tau + A tau0)`` (vectorised; needs ``tau + A tau0 > 0``)."""
        tau = np.asarray(active_force, dtype=float)
        A = self.a / self.F0M
        return self.b * (tau - steady_force) / (tau + A * steady_force)

    def rhs(self, loading, activation):
        """Scalar ``f(t, LM) = b (tau - tau0) / (tau + A tau0)``
        (:func:`~musclelab.formulations.base.hill_rhs`)."""
        return hill_rhs(self, loading, activation, scaled_a=True)

    def rhs_and_jacobian(self, loading, activation):
        """``(f, df/dLM)`` with ``df/dLM = b ((tau' - tau0')(tau + A tau0) - (tau - tau0)
        (tau' + A tau0')) / (tau + A tau0)^2``
        (:func:`~musclelab.formulations.base.hill_rhs_and_slope`)."""
        return hill_rhs_and_slope(self, loading, activation, scaled_a=True)

    def domain_margin(self, loading, activation, t: float, LM: float) -> float:
        return domain.activation_margin(self.curves, self.a, loading, activation, t, LM)

    def domain_message(self, loading, activation, LM: float, t: float, at_start: bool) -> str:
        return domain.activation_guard_message(self.parameters, self.curves, loading,
                                               activation, LM, t, at_start)

    def outputs(self, t, LM, loading, activation) -> dict:
        """The outputs at ``(t, LM)``: no damper, the contractile force is ``tau``."""
        c = self.curves
        LM = np.asarray(LM, dtype=float)
        FT, FPE, phi = loading.tendon_force(t, LM), c.parallel(LM), activation(t)
        tau = FT - FPE
        v = self.speed(tau, phi * self.F0M * c.force_length(LM))
        return self._outputs(t, LM, loading, activation, v, tau, FT=FT, FPE=FPE, phi=phi)
