"""How each experiment loads the tendon (model.md §6).

A loading turns the muscle length ``LM`` at time ``t`` into the tendon force, the tendon length
and the total length, and lists the kinks of the tendon force in ``(t, LM)``: isometric and
generic loadings have one where the tendon goes slack, isotonic loading none (its tendon force is
the load).
"""

from __future__ import annotations

import numpy as np

from .curves import Tendon
from .profiles import Profile


class IsometricLoading:
    """Total length ``L`` constant: ``FT = FT(L - LM)``, ``dL/dt = 0``."""

    kind = "isometric"

    def __init__(self, total_length: float, tendon: Tendon):
        self.L = total_length
        self.tendon = tendon
        slack = tendon.slack_length
        self.kinks = (lambda t, LM: total_length - LM - slack,)
        self.kink_names = ("tendon",)
        self.breakpoints = ()
        ft = tendon.scalar
        # a closure, not a method: the integrator calls it six times a step
        self.tendon_force_scalar = lambda t, LM: ft(total_length - LM)

    def total_length(self, t, LM):
        return np.full(np.shape(LM), self.L)

    def tendon_length(self, t, LM):
        return self.L - np.asarray(LM)

    def tendon_force(self, t, LM):
        return self.tendon(self.tendon_length(t, LM))

    def total_length_rate(self, t, v):
        return np.zeros(np.shape(v))


class IsotonicLoading:
    """Constant load ``F``: the tendon length is ``LT(F)``, ``L = LM + LT(F)``."""

    kind = "isotonic"
    kinks = ()
    kink_names = ()
    breakpoints = ()

    def __init__(self, load: float, tendon: Tendon):
        self.load = load
        self.tendon = tendon
        self.LT = float(tendon.length(load))

    def tendon_force_scalar(self, t: float, LM: float) -> float:
        return self.load

    def tendon_force(self, t, LM):
        return np.full(np.shape(LM), self.load)

    def tendon_length(self, t, LM):
        return np.full(np.shape(LM), self.LT)

    def total_length(self, t, LM):
        return np.asarray(LM) + self.LT

    def total_length_rate(self, t, v):
        return np.asarray(v, dtype=float).copy()


class GenericLoading:
    """Prescribed total length ``L(t)``: ``FT = FT(L(t) - LM)``."""

    kind = "generic"

    def __init__(self, length: Profile, tendon: Tendon):
        self.length = length
        self.tendon = tendon
        slack = tendon.slack_length
        scalar = length.scalar
        self.kinks = (lambda t, LM: scalar(t) - LM - slack,)
        self.kink_names = ("tendon",)
        self.breakpoints = tuple(length.breakpoints)

    def tendon_force_scalar(self, t: float, LM: float) -> float:
        return self.tendon.scalar(self.length.scalar(t) - LM)

    def total_length(self, t, LM):
        return self.length(t)

    def tendon_length(self, t, LM):
        return self.length(t) - np.asarray(LM)

    def tendon_force(self, t, LM):
        return self.tendon(self.tendon_length(t, LM))

    def total_length_rate(self, t, v):
        return self.length.derivative(t)
