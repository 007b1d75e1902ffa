"""The right-hand side of many lanes at once: the evolution law and the elastic-tendon Hill model.

:class:`LaneModel` holds, per lane, the constants of :func:`~musclelab.formulations.base.
hill_rhs` (the curves of its parameter set, its loading: a held total length ``L`` or a
constant load ``F``, its activation: constant, a step or a ramp) and evaluates ``f(t, LM)``
and ``df/dLM`` for all lanes in numpy, with the same formulas in the same order::

    tau  = FT - FPE(LM),   tau0 = phi F0M fL(LM)
    f    = b (tau - tau0) / (tau + a)          evolution law (model.md §5)
    f    = b (tau - tau0) / (tau + A tau0)     elastic-tendon Hill, A = a / F0M (model.md §9)

Where the scalar right-hand side raises :class:`~musclelab.domain.StateOutOfDomain` (a
denominator not positive; for the elastic Hill model ``tau0`` below
:data:`~musclelab.domain.MIN_ACTIVE_FRACTION` ``F0M``) or overflows, a lane's ``bad`` flag is
set. Its kinks and stops are linear in ``LM``: ``g = c0 + c1 LM``.
"""

from __future__ import annotations

import numpy as np

from ..curves import MAX_EXPONENT

#: The per-lane constants, in the order :class:`LaneModel` takes them.
CONSTANTS = ("held", "L", "load", "slack", "ft_scale", "ft_rate", "L0M", "inv_L0M", "k_pe",
             "c2", "mu", "inv_two_var", "a", "b", "A", "least", "steady", "scaled", "vmax",
             "F0M", "phi0", "phi1", "ts", "te", "clamp")
#: Kept apart: the flags (boolean per lane) and the clamp (the kernel sets it at each pass);
#: the others are the rows of one table, which :meth:`LaneModel.take` gathers in one call.
APART = ("held", "scaled", "clamp")
#: Rows of the table derived from the constants: a ramp's rise and its duration (1 where it
#: is a step or there is none), as the right-hand side divides by them.
DERIVED = ("rise", "span")
NUMBERS = tuple(name for name in CONSTANTS if name not in APART) + DERIVED


class LaneModel:
    """The right-hand sides of ``n`` lanes (each constant an array of length ``n``).

    ``held`` is True where the total length ``L`` is held (the tendon force ``FT(L - LM)``),
    False where the constant ``load`` is; ``scaled`` is True for the elastic-tendon Hill
    model; ``vmax`` is the maximum contraction speed (the kernel flags the lanes that come
    near it). The activation is ``steady / F0M`` where it is constant; where it is a ramp or
    a step (:class:`~musclelab.profiles.RampActivation`: ``phi0`` until ``ts``, linear to
    ``phi1`` at ``te``; ``ts = te = inf`` for a constant) it is taken at ``min(t, clamp)``:
    the kernel sets ``clamp`` just left of the end of a lane's segment at a breakpoint, as
    :func:`musclelab.integrator.driver._left_of` does, so that a step acts only after it.
    ``kinks`` and ``stops`` are ``(c0, c1)`` pairs of arrays of shape ``(n, k)``, with
    ``c1 = 0`` for a kink or stop a lane does not have (``c0 = 1`` for a kink, ``-1`` for a
    stop: never crossed, never reached); ``stops`` has a third array, each stop's margin
    (:class:`~musclelab.trajectory.Stop`; NaN: none). The numeric constants are views of the
    rows of one table (:meth:`take` gathers that): change their values in place, do not
    rebind them; only the flags and ``clamp`` are arrays of their own.
    """

    def __init__(self, constants: dict, kinks, stops):
        self.held = np.asarray(constants["held"], dtype=bool)
        self.scaled = np.asarray(constants["scaled"], dtype=bool)
        self.clamp = np.asarray(constants["clamp"], dtype=float)
        given = {name: np.asarray(constants[name], dtype=float) for name in CONSTANTS
                 if name not in APART}
        with np.errstate(invalid="ignore"):  # inf - inf where there is no ramp: NaN
            span = given["te"] - given["ts"]
        given.update(rise=given["phi1"] - given["phi0"],
                     span=np.where(span > 0.0, span, 1.0))
        self._set_numbers(np.array([given[name] for name in NUMBERS]).reshape(
            len(NUMBERS), -1))
        self._kinks, self._stops = kinks, stops
        self._kinds(None)

    def _set_numbers(self, table):
        """The numeric constants as views of the rows of ``table``."""
        self._table = table
        self.__dict__.update(zip(NUMBERS, table))

    def _kinds(self, parent):
        """Whether all lanes, or none, hold a length, or are the elastic Hill model (the
        right-hand side then skips the branch no lane takes), and whether any has a ramp or
        a step (never where no lane of the ``parent`` model has one)."""
        n = self.held.size
        held, scaled = np.count_nonzero(self.held), np.count_nonzero(self.scaled)
        self.all_held, self.none_held = held == n, held == 0
        self.all_scaled, self.none_scaled = scaled == n, scaled == 0
        self.ramped = (parent is None or parent.ramped) and bool(np.isfinite(self.ts).any())

    @property
    def kinks(self):
        """The kinks' ``(c0, c1)``, shape ``(n, k)`` each (a model taken from another gathers
        its rows when first asked: the kernel's passes never ask)."""
        if self._kinks is None:
            self._kinks = tuple(np.take(c, self._rows_of, axis=0) for c in self._parent.kinks)
        return self._kinks

    @property
    def stops(self):
        """The stops' ``(c0, c1, margin)``, shape ``(n, k)`` each (gathered as :attr:`kinks`)."""
        if self._stops is None:
            self._stops = tuple(np.take(c, self._rows_of, axis=0) for c in self._parent.stops)
        return self._stops

    def active_force(self, t):
        """``phi F0M`` at ``t`` per lane (:meth:`~musclelab.profiles.RampActivation.scalar`
        at ``min(t, clamp)``)."""
        if not self.ramped:
            return self.steady
        tc = np.minimum(t, self.clamp)
        rising = self.phi0 + self.rise * (tc - self.ts) / self.span
        phi = np.where(tc < self.ts, self.phi0, np.where(tc >= self.te, self.phi1, rising))
        return phi * self.F0M

    def __len__(self) -> int:
        return len(self.L)

    def take(self, idx) -> LaneModel:
        """The model of the lanes ``idx`` (an index array or a boolean mask)."""
        if isinstance(idx, np.ndarray) and idx.dtype == np.bool_:
            idx = np.flatnonzero(idx)
        sub = object.__new__(LaneModel)
        for name in APART:
            setattr(sub, name, getattr(self, name)[idx])
        sub._set_numbers(np.take(self._table, idx, axis=1))
        sub._kinks = sub._stops = None
        sub._parent, sub._rows_of = self, idx
        sub._kinds(self)
        return sub

    def rhs(self, t, LM):
        """``(f, bad)`` at ``(t, LM)`` (arrays; the loading does not depend on time: a
        held length or a constant load)."""
        if self.none_held:
            tau = self.load
        else:
            stretch = self.L - LM - self.slack
            tau = np.where(stretch > 0.0, self.ft_scale * np.expm1(
                np.minimum(self.ft_rate * stretch, MAX_EXPONENT)), 0.0)
            if not self.all_held:
                tau = np.where(self.held, tau, self.load)
        lam = LM * self.inv_L0M
        s = lam * lam - 1.0
        tau = tau - np.where(LM > self.L0M, self.k_pe * lam * s * np.exp(self.c2 * s * s), 0.0)
        d = LM - self.mu
        tau0 = self.active_force(t) * np.exp(-d * d * self.inv_two_var)
        if self.none_scaled:
            den = tau + self.a
            bad = ~(den > 0.0)
        else:
            den = tau + np.where(self.scaled, self.A * tau0, self.a) if not self.all_scaled \
                else tau + self.A * tau0
            bad = ~(den > 0.0) | (self.scaled & ~(tau0 > self.least))
        return self.b * (tau - tau0) / den, bad

    def rhs_and_slope(self, t, LM):
        """``(f, df/dLM, bad)`` at ``(t, LM)``: the formulas of
        :func:`~musclelab.formulations.base.hill_rhs_and_slope`."""
        stretch = self.L - LM - self.slack
        taut = self.held & (stretch > 0.0)
        grown = np.expm1(np.minimum(self.ft_rate * stretch, MAX_EXPONENT))
        tau = np.where(taut, self.ft_scale * grown, np.where(self.held, 0.0, self.load))
        dtau = np.where(taut, -self.ft_scale * self.ft_rate * (grown + 1.0), 0.0)
        lam = LM * self.inv_L0M
        lam2 = lam * lam
        s = lam2 - 1.0
        e = np.exp(np.minimum(self.c2 * s * s, MAX_EXPONENT))
        stretched = LM > self.L0M
        tau = tau - np.where(stretched, self.k_pe * lam * s * e, 0.0)
        dtau = dtau - np.where(stretched, self.k_pe * self.inv_L0M
                               * (s + 2.0 * lam2 * (1.0 + 2.0 * self.c2 * s * s)) * e, 0.0)
        d = LM - self.mu
        tau0 = self.active_force(t) * np.exp(-d * d * self.inv_two_var)
        dtau0 = -2.0 * d * self.inv_two_var * tau0
        den = tau + np.where(self.scaled, self.A * tau0, self.a)
        dden = dtau + np.where(self.scaled, self.A * dtau0, 0.0)
        bad = ~(den > 0.0) | (self.scaled & ~(tau0 > self.least))
        gap = tau - tau0
        return (self.b * gap / den, self.b * ((dtau - dtau0) * den - gap * dden) / (den * den),
                bad)
