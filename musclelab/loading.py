"""How each experiment loads the muscle–tendon unit (model.md §6).

A loading turns the muscle length ``LM`` at time ``t`` into the tendon force, the tendon length
and the total length; it says whether the experiment prescribes a length (isometric, generic:
``controls == "length"``) or a force (isotonic: ``"force"``), lists the kinks of the tendon force
in ``(t, LM)`` (where the tendon goes slack) and the times where its inputs are not smooth, and
gives its load line: the force the load puts on the muscle as a function of ``LM`` at one time,
which the equilibria (model.md §7) and the force–length plane of the dashboard use.

Every experiment builds its loading (``experiment.loading(parameters)``), so a new experiment
touches one place and a new formulation none.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .curves import Tendon
from .profiles import Profile


@dataclass(frozen=True)
class LoadLine:
    """The load on the muscle at one time, as a function of the muscle length (model.md §7).

    ``force(LM)`` is vectorised, ``scalar(LM)`` takes one float. ``total_length`` is the total
    length it belongs to (None for a constant load), ``upper`` the largest muscle length it is
    defined for (the tendon keeps a positive length) and ``kinks`` the muscle lengths where it
    has a kink (the tendon just slack).
    """

    force: object
    scalar: object
    total_length: float | None
    upper: float
    kinks: tuple[float, ...]


def tendon_load_line(tendon: Tendon, total_length: float) -> LoadLine:
    """The tendon curve seen from the muscle at total length ``L``: ``FT(L - LM)``."""
    ft = tendon.scalar
    return LoadLine(
        force=lambda LM: tendon(total_length - np.asarray(LM, dtype=float)),
        scalar=lambda LM: ft(total_length - LM),
        total_length=total_length,
        upper=total_length,
        kinks=(total_length - tendon.slack_length,),
    )


class IsometricLoading:
    """Total length ``L`` constant: ``FT = FT(L - LM)``, ``dL/dt = 0``."""

    kind = "isometric"
    controls = "length"

    def __init__(self, total_length: float, tendon: Tendon):
        self.L = total_length
        self.tendon = tendon
        slack = tendon.slack_length
        self.kinks = (lambda t, LM: total_length - LM - slack,)
        self.kink_names = ("tendon",)
        self.breakpoints = ()
        ft, slope = tendon.scalar, tendon.slope_scalar
        # closures, not methods: the integrator calls them six times a step
        self.tendon_force_scalar = lambda t, LM: ft(total_length - LM)
        self.tendon_force_slope_scalar = lambda t, LM: -slope(total_length - LM)
        self.total_length_scalar = lambda t: total_length
        self.total_length_rate_scalar = lambda t: 0.0

    def tendon_terms(self):
        """``(load, L, L(t))`` for a right-hand side that writes the tendon force out: here
        the constant total length."""
        return None, self.L, None

    def total_length(self, t, LM):
        return np.full(np.shape(LM), self.L)

    def tendon_length(self, t, LM):
        return self.L - np.asarray(LM)

    def tendon_force(self, t, LM):
        return self.tendon(self.tendon_length(t, LM))

    def total_length_rate(self, t, v):
        return np.zeros(np.shape(v))

    def load_line(self, time: float | None = None) -> LoadLine:
        return tendon_load_line(self.tendon, self.L)


class IsotonicLoading:
    """Constant load ``F``: the tendon length is ``LT(F)``, ``L = LM + LT(F)``."""

    kind = "isotonic"
    controls = "force"
    kinks = ()
    kink_names = ()
    breakpoints = ()

    def __init__(self, load: float, tendon: Tendon):
        self.load = load
        self.tendon = tendon
        self.LT = float(tendon.length(load))

    def tendon_terms(self):
        """``(load, L, L(t))`` for a right-hand side that writes the tendon force out: here
        the load."""
        return self.load, None, None

    def tendon_force_scalar(self, t: float, LM: float) -> float:
        return self.load

    def tendon_force_slope_scalar(self, t: float, LM: float) -> float:
        return 0.0

    def tendon_force(self, t, LM):
        return np.full(np.shape(LM), self.load)

    def tendon_length(self, t, LM):
        return np.full(np.shape(LM), self.LT)

    def total_length(self, t, LM):
        return np.asarray(LM) + self.LT

    def total_length_rate(self, t, v):
        return np.asarray(v, dtype=float).copy()

    def load_line(self, time: float | None = None) -> LoadLine:
        load = self.load
        return LoadLine(force=lambda LM: np.full(np.shape(LM), load), scalar=lambda LM: load,
                        total_length=None, upper=np.inf, kinks=())


class GenericLoading:
    """Prescribed total length ``L(t)``: ``FT = FT(L(t) - LM)``."""

    kind = "generic"
    controls = "length"

    def __init__(self, length: Profile, tendon: Tendon):
        self.length = length
        self.tendon = tendon
        slack = tendon.slack_length
        scalar = length.scalar
        ft, slope = tendon.scalar, tendon.slope_scalar
        self.kinks = (lambda t, LM: scalar(t) - LM - slack,)
        self.kink_names = ("tendon",)
        self.breakpoints = tuple(length.breakpoints)
        self.tendon_force_scalar = lambda t, LM: ft(scalar(t) - LM)
        self.tendon_force_slope_scalar = lambda t, LM: -slope(scalar(t) - LM)
        self.total_length_scalar = scalar
        self.total_length_rate_scalar = length.derivative_scalar

    def tendon_terms(self):
        """``(load, L, L(t))`` for a right-hand side that writes the tendon force out: here
        the total length's scalar function of time."""
        return None, None, self.length.scalar

    def total_length(self, t, LM):
        return self.length(t)

    def tendon_length(self, t, LM):
        return self.length(t) - np.asarray(LM)

    def tendon_force(self, t, LM):
        return self.tendon(self.tendon_length(t, LM))

    def total_length_rate(self, t, v):
        return self.length.derivative(t)

    def load_line(self, time: float | None = None) -> LoadLine:
        """The tendon curve at ``L(time)``; ``None``: at the long-run length ``L∞``."""
        if time is None:
            if self.length.final is None:
                raise ValueError("this total-length profile has no long-run value; pass time= "
                                 "(in s)")
            return tendon_load_line(self.tendon, self.length.final)
        return tendon_load_line(self.tendon, self.length.scalar(time))
