"""The evolution law for the contractile element (model.md §5; thesis eqs. 2.9–2.15, 3.1).

    tau    = FT - FPE(LM)                   active force
    tau0   = phi F0M fL(LM)                 steady-state force
    dLM/dt = b (tau - tau0) / (tau + a)     Hill's equation written for the muscle speed

The law is singular at ``tau = -a``; for ``tau + a <= 0`` it has no physical speed (the
"singular region"). This module is the formulation only: the loading (which experiment) and the
integrator are separate, so other formulations (model.md §9) can sit beside it.
"""

from __future__ import annotations

import math

import numpy as np

from .curves import curves_for
from .integrator import StateOutOfDomain
from .parameters import MuscleParameters
from .profiles import ConstantActivation


class EvolutionLaw:
    """The evolution-law muscle model for one parameter set."""

    name = "evolution law"

    def __init__(self, p: MuscleParameters):
        self.parameters = p
        self.curves = curves_for(p)
        self.a = p.hill_a
        self.b = p.hill_b
        self.vmax = p.max_contraction_speed
        self.k_hat = p.damping_constant
        self.F0M = p.max_isometric_force
        #: kinks of the right-hand side in the muscle length alone: g(t, LM) = LM - L0M
        L0M = p.resting_muscle_length
        self.kinks = (lambda t, LM: LM - L0M,)
        self.kink_names = ("parallel",)

    # --- the law --------------------------------------------------------------------------
    def speed(self, active_force, steady_force):
        """``dLM/dt = b (tau - tau0) / (tau + a)`` (vectorised; needs ``tau + a > 0``)."""
        tau = np.asarray(active_force, dtype=float)
        return self.b * (tau - steady_force) / (tau + self.a)

    def rhs(self, loading, activation):
        """Scalar right-hand side ``f(t, LM)`` for the integrator.

        The parallel element and the force-length curve are written out inline (the formulas
        of :class:`~musclelab.curves.ParallelElement` and :class:`~musclelab.curves.ForceLength`;
        ``tests/test_evolution_law.py`` checks they agree): this is the innermost loop, run
        six times per step. Raises :class:`~musclelab.integrator.StateOutOfDomain` where
        ``tau + a <= 0``.
        """
        tendon_force = loading.tendon_force_scalar
        pe, fl = self.curves.parallel, self.curves.force_length
        L0M, inv_L0M, k_pe, c2 = pe.resting_length, 1.0 / pe.resting_length, pe._k, pe.c2
        mu, inv_two_var = fl.mu, fl._inv_two_var
        a, b, F0M = self.a, self.b, self.F0M
        exp = math.exp
        constant = isinstance(activation, ConstantActivation)
        steady = activation.level * F0M if constant else 0.0
        phi = activation.scalar

        def f(t, LM):
            if LM > L0M:
                lam = LM * inv_L0M
                s = lam * lam - 1.0
                tau = tendon_force(t, LM) - k_pe * lam * s * exp(c2 * s * s)
            else:
                tau = tendon_force(t, LM)
            den = tau + a
            if not den > 0.0:
                raise StateOutOfDomain
            d = LM - mu
            peak = steady if constant else phi(t) * F0M
            return b * (tau - peak * exp(-d * d * inv_two_var)) / den

        return f

    def domain_margin(self, loading, t: float, LM: float) -> float:
        """``tau + a`` in N at ``(t, LM)``: the law is valid where it is positive."""
        return loading.tendon_force_scalar(t, LM) - self.curves.parallel.scalar(LM) + self.a

    # --- outputs --------------------------------------------------------------------------
    def outputs(self, t, LM, loading, activation) -> dict:
        """Every output quantity at the samples ``(t, LM)`` (model.md §5), as numpy arrays."""
        c = self.curves
        LM = np.asarray(LM, dtype=float)
        FT = loading.tendon_force(t, LM)
        FPE = c.parallel(LM)
        phi = activation(t)
        fL = c.force_length(LM)
        tau = FT - FPE
        v = self.speed(tau, phi * self.F0M * fL)
        k = self.k_hat * fL * phi  # eq. 2.9: FCE = k (v + vmax) for v >= -vmax, else 0
        FCE = np.where(v >= -self.vmax, k * (v + self.vmax), 0.0)
        FM = FPE + FCE
        L = loading.total_length(t, LM)
        LT = loading.tendon_length(t, LM)
        with np.errstate(divide="ignore", invalid="ignore"):
            virtual = np.where(FM > 0.0, FT / np.where(FM > 0.0, FM, 1.0),
                               np.where(FT > 0.0, np.inf, 0.0))
        return {
            "muscle_length": LM,
            "tendon_length": LT,
            "total_length": L,
            "tendon_force": FT,
            "parallel_force": FPE,
            "contractile_force": FCE,
            "damper_force": FT - FCE - FPE,
            "available_force": FM,
            "contraction_speed": v,
            "tendon_speed": loading.total_length_rate(t, v) - v,
            "activation": phi,
            "virtual_activation": virtual,
        }

    def steady_muscle_force(self, LM, activation: float):
        """Muscle force at zero speed, ``FPE(LM) + phi F0M fL(LM)`` (model.md §7)."""
        return self.curves.parallel(LM) + activation * self.F0M * self.curves.force_length(LM)

    def singular_length(self, loading, t: float = 0.0) -> float | None:
        """The muscle length above which ``tau + a <= 0`` at time ``t`` (None if none < 10 L0M)."""
        from scipy.optimize import brentq

        lo = self.parameters.resting_muscle_length
        hi = 10.0 * lo

        def margin(LM):
            try:
                return self.domain_margin(loading, t, LM)
            except OverflowError:
                return -1e300

        if margin(lo) <= 0.0:
            return lo
        if margin(hi) > 0.0:
            return None
        return brentq(margin, lo, hi, xtol=1e-12)
