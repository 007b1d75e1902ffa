"""How an experiment loads the muscle–tendon unit (model.md §6).

A loading turns the muscle length ``LM`` at time ``t`` into the tendon force, the tendon length
and the total length. It says whether it prescribes a length (isometric, generic:
``controls == "length"``) or a force (isotonic: ``"force"``); it gives the kinks of the tendon
force in ``(t, LM)`` (where the tendon goes slack), the stops it imposes (the tendon force
limit, a tendon length of zero) and the times where its inputs are not smooth; and its load
line: the force the load puts on the muscle as a function of ``LM`` at one time, which the
equilibria (model.md §7) and the force–length plane use.

An experiment whose load changes its kind mid-run (the quick release: a length held, then a
constant load) is a :class:`PhasedLoading`, one simple loading per phase; every loading has
``phases``, so the solvers run phase by phase.
"""

from __future__ import annotations

import bisect
import math
from dataclasses import dataclass

import numpy as np

from .curves import Tendon
from .profiles import Profile
from .trajectory import Kink, Stop, StopReason


@dataclass(frozen=True)
class LoadLine:
    """A force on the muscle as a function of the muscle length, at one time (model.md §7).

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


def constant_load_line(load: float) -> LoadLine:
    """A constant load ``F`` [N] on the muscle, whatever its length."""
    return LoadLine(force=lambda LM: np.full(np.shape(LM), load), scalar=lambda LM: load,
                    total_length=None, upper=np.inf, kinks=())


@dataclass(frozen=True)
class Phase:
    """A simple loading in force from ``start`` [s] on (until the next phase starts); a phase
    after the first says what changes at its start: ``label`` for a figure, ``words`` for the
    run's events."""

    start: float
    loading: object
    label: str = ""
    words: str = ""


class _Simple:
    """What the simple loadings share: one phase, themselves; a load line that does not move
    unless the total length does."""

    time_dependent = False
    #: the constant load [N] of a force-controlled loading, None for a prescribed length
    load = None
    breakpoints: tuple[float, ...] = ()
    corners: tuple[float, ...] = ()

    @property
    def phases(self) -> tuple[Phase, ...]:
        return (Phase(0.0, self),)

    def stops(self, force_limit: float) -> tuple[Stop, ...]:
        """The stops of this loading for a tendon force limit ``force_limit`` [N]."""
        return ()


class _Length(_Simple):
    """A prescribed total length ``L(t)``: the tendon force ``FT(L(t) - LM)``, its kink where
    the tendon goes slack, its stop at the force limit."""

    controls = "length"

    def __init__(self, tendon: Tendon, length_scalar, length_rate_scalar, breakpoints=(),
                 corners=()):
        self.tendon = tendon
        slack = tendon.slack_length
        ft, slope = tendon.scalar, tendon.slope_scalar
        L = length_scalar
        self.total_length_scalar = L
        self.total_length_rate_scalar = length_rate_scalar
        self.breakpoints = tuple(breakpoints)
        self.corners = tuple(corners)
        # closures, not methods: the integrator calls them six times a step
        self.kinks = (Kink("tendon", lambda t, LM: L(t) - LM - slack),)
        self.tendon_force_scalar = lambda t, LM: ft(L(t) - LM)
        self.tendon_force_slope_scalar = lambda t, LM: -slope(L(t) - LM)

    def stops(self, force_limit: float) -> tuple[Stop, ...]:
        # FT(L - LM) reaches the limit where the tendon reaches its length at the limit (L(t)
        # and LM can both turn within a step: searched inside it near the limit)
        stretched, margin = self.tendon.limit_lengths(force_limit)
        L = self.total_length_scalar
        return (Stop(StopReason.FORCE_LIMIT, lambda t, LM: L(t) - LM - stretched, margin),)

    def tendon_length(self, t, LM):
        return self.total_length(t, LM) - np.asarray(LM)

    def tendon_force(self, t, LM):
        return self.tendon(self.tendon_length(t, LM))


class IsometricLoading(_Length):
    """Total length ``L`` constant: ``FT = FT(L - LM)``, ``dL/dt = 0``."""

    def __init__(self, total_length: float, tendon: Tendon):
        self.L = total_length
        super().__init__(tendon, lambda t: total_length, lambda t: 0.0)
        slack = tendon.slack_length
        ft, slope = tendon.scalar, tendon.slope_scalar
        # without the call of L(t): the innermost loop
        self.kinks = (Kink("tendon", lambda t, LM: total_length - LM - slack),)
        self.tendon_force_scalar = lambda t, LM: ft(total_length - LM)
        self.tendon_force_slope_scalar = lambda t, LM: -slope(total_length - LM)

    def tendon_terms(self):
        """``(load, L, L(t))`` for a right-hand side that writes the tendon force out: here
        the constant total length."""
        return None, self.L, None

    def total_length(self, t, LM):
        return np.full(np.shape(LM), self.L)

    def tendon_length(self, t, LM):
        return self.L - np.asarray(LM)

    def total_length_rate(self, t, v):
        return np.zeros(np.shape(v))

    def load_line(self, time: float | None = None) -> LoadLine:
        return tendon_load_line(self.tendon, self.L)


class GenericLoading(_Length):
    """Prescribed total length ``L(t)``: ``FT = FT(L(t) - LM)``; the run stops where the
    total length falls to the muscle's (a tendon of zero length)."""

    time_dependent = True

    def __init__(self, length: Profile, tendon: Tendon):
        self.length = length
        super().__init__(tendon, length.scalar, length.derivative_scalar, length.breakpoints,
                         length.corners)

    def stops(self, force_limit: float) -> tuple[Stop, ...]:
        L = self.total_length_scalar
        return (*super().stops(force_limit),
                Stop(StopReason.ZERO_TENDON_LENGTH, lambda t, LM: LM - L(t)))

    def tendon_terms(self):
        """``(load, L, L(t))`` for a right-hand side that writes the tendon force out: here
        the total length's scalar function of time."""
        return None, None, self.length.scalar

    def total_length(self, t, LM):
        return np.broadcast_to(self.length(t), np.shape(LM)).astype(float)

    def total_length_rate(self, t, v):
        return np.broadcast_to(self.length.derivative(t), np.shape(v)).astype(float)

    def load_line(self, time: float | None = None) -> LoadLine:
        """The tendon curve at ``L(time)``; ``None``: at the long-run length ``L∞``."""
        if time is None:
            if self.length.final is None:
                raise ValueError("this total-length profile has no long-run value; pass time= "
                                 "(in s)")
            return tendon_load_line(self.tendon, self.length.final)
        return tendon_load_line(self.tendon, self.length.scalar(time))


class IsotonicLoading(_Simple):
    """Constant load ``F``: the tendon length is ``LT(F)``, ``L = LM + LT(F)``."""

    controls = "force"
    kinks = ()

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
        return constant_load_line(self.load)


class PhasedLoading:
    """Simple loadings one after the other: ``phases[k].loading`` from ``phases[k].start`` on.

    The load line at a time is the line of the phase in force then (``None``: the last
    phase's, the long run). ``load`` is the largest constant load of its phases (None if none
    has one).
    """

    time_dependent = True

    def __init__(self, phases):
        self.phases = tuple(phases)
        if not self.phases or self.phases[0].start != 0.0 or any(
                b.start <= a.start for a, b in zip(self.phases, self.phases[1:])):
            raise ValueError("phases must start at t = 0 and follow each other in time")
        self._starts = [phase.start for phase in self.phases]
        loads = [phase.loading.load for phase in self.phases if phase.loading.load is not None]
        self.load = max(loads) if loads else None
        self.tendon = self.phases[0].loading.tendon

    def phase_at(self, time: float) -> Phase:
        """The phase in force at ``time`` [s] (a phase's start belongs to it)."""
        return self.phases[max(bisect.bisect_right(self._starts, time) - 1, 0)]

    def load_line(self, time: float | None = None) -> LoadLine:
        if time is None:
            return self.phases[-1].loading.load_line(None)
        return self.phase_at(time).loading.load_line(time)


def phase_spans(loading, duration: float) -> list[tuple[float, float, object]]:
    """``(start, end, loading)`` of the phases of ``loading`` that begin before ``duration``
    [s] (the first always), each ending where the next begins or at ``duration``."""
    phases = loading.phases
    out = []
    for k, phase in enumerate(phases):
        if k > 0 and phase.start >= duration:
            break
        end = phases[k + 1].start if k + 1 < len(phases) else math.inf
        out.append((phase.start, min(end, duration), phase.loading))
    return out
