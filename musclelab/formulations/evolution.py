"""The evolution law for the contractile element (model.md §5; thesis eqs. 2.9–2.15, 3.1).

    tau    = FT - FPE(LM)                   active force
    tau0   = phi F0M fL(LM)                 steady-state force
    dLM/dt = b (tau - tau0) / (tau + a)     Hill's equation written for the muscle speed

The law is singular at ``tau = -a``; for ``tau + a <= 0`` it has no physical speed (the
"singular region", :mod:`musclelab.domain`). This module is the formulation only: the loading
(which experiment) and the integrator are separate, and the classic Hill models of model.md §9
sit beside it (:mod:`.elastic_hill`, :mod:`.rigid_hill`).
"""

from __future__ import annotations

import numpy as np

from .. import domain
from .base import OdeFormulation, hill_rhs, hill_rhs_and_slope


class EvolutionLaw(OdeFormulation):
    """The evolution-law muscle model for one parameter set.

    Parameters
    ----------
    p : MuscleParameters
        The parameter set (its curves are shared, :func:`~musclelab.curves.curves_for`).
    """

    name = "evolution"
    title = "evolution law"

    # --- the law --------------------------------------------------------------------------
    def speed(self, active_force, steady_force):
        """``dLM/dt = b (tau - tau0) / (tau + a)`` (vectorised; needs ``tau + a > 0``)."""
        tau = np.asarray(active_force, dtype=float)
        return self.b * (tau - steady_force) / (tau + self.a)

    def rhs(self, loading, activation):
        """Scalar right-hand side ``f(t, LM)`` for the integrator
        (:func:`~musclelab.formulations.base.hill_rhs`); raises
        :class:`~musclelab.domain.StateOutOfDomain` where ``tau + a <= 0``."""
        return hill_rhs(self, loading, activation, scaled_a=False)

    def rhs_and_jacobian(self, loading, activation):
        """``(f, df/dLM)`` with ``df/dLM = b ((tau' - tau0')(tau + a) - (tau - tau0) tau') /
        (tau + a)^2``, ``tau' = -dFT/dLT - dFPE/dLM`` and ``tau0' = phi F0M dfL/dLM`` (for
        the stiff steps; :func:`~musclelab.formulations.base.hill_rhs_and_slope`)."""
        return hill_rhs_and_slope(self, loading, activation, scaled_a=False)

    def domain_margin(self, loading, activation, t: float, LM: float) -> float:
        """``tau + a`` in N at ``(t, LM)``: the law is valid where it is positive."""
        return domain.singular_margin(self.curves, self.a, loading, t, LM)

    def domain_message(self, loading, activation, LM: float, t: float, at_start: bool) -> str:
        return domain.singular_region_message(self.parameters, self.curves, loading, LM, t,
                                              at_start)

    def singular_length(self, loading, t: float = 0.0) -> float | None:
        """The muscle length above which ``tau + a <= 0`` at time ``t`` (None if none < 10 L0M)."""
        return domain.singular_length(self.curves, self.a, loading, t)

    # --- outputs --------------------------------------------------------------------------
    def outputs(self, t, LM, loading, activation) -> dict:
        """Every output quantity at the samples ``(t, LM)`` (model.md §5), as numpy arrays."""
        c = self.curves
        LM = np.asarray(LM, dtype=float)
        FT = loading.tendon_force(t, LM)
        FPE = c.parallel(LM)
        fL = c.force_length(LM)
        phi = activation(t)
        v = self.speed(FT - FPE, phi * self.F0M * fL)
        k = self.k_hat * fL * phi  # eq. 2.9: FCE = k (v + vmax) for v >= -vmax, else 0
        FCE = np.where(v >= -self.vmax, k * (v + self.vmax), 0.0)
        return self._outputs(t, LM, loading, activation, v, FCE, FT=FT, FPE=FPE, phi=phi)
