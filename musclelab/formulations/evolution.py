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
from .base import OdeFormulation, hill_rhs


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

    def jacobian(self, loading, activation):
        """``df/dLM = b ((tau' - tau0')(tau + a) - (tau - tau0) tau') / (tau + a)^2`` with
        ``tau' = dFT/dLM - dFPE/dLM`` and ``tau0' = phi F0M dfL/dLM`` (for the stiff steps)."""
        c = self.curves
        tendon_force, tendon_slope = loading.tendon_force_scalar, loading.tendon_force_slope_scalar
        pe, fl, phi = c.parallel, c.force_length, activation.scalar
        a, b, F0M = self.a, self.b, self.F0M

        def jac(t, LM):
            tau = tendon_force(t, LM) - pe.scalar(LM)
            dtau = tendon_slope(t, LM) - pe.slope_scalar(LM)
            level = phi(t) * F0M
            tau0, dtau0 = level * fl.scalar(LM), level * fl.slope_scalar(LM)
            den = tau + a
            return b * ((dtau - dtau0) * den - (tau - tau0) * dtau) / (den * den)

        return jac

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
        fL = c.force_length(LM)
        phi = activation(t)
        v = self.speed(FT - c.parallel(LM), phi * self.F0M * fL)
        k = self.k_hat * fL * phi  # eq. 2.9: FCE = k (v + vmax) for v >= -vmax, else 0
        FCE = np.where(v >= -self.vmax, k * (v + self.vmax), 0.0)
        return self._outputs(t, LM, loading, activation, v, FCE)
