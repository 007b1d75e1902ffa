"""The classic Hill-type formulations on the same curves as the evolution law (model.md §9).

Both use Hill's force–velocity relation ``fV`` (:class:`~musclelab.curves.ForceVelocity`) and the
equilibrium of the muscle with its tendon, ``FT = FPE(LM) + phi F0M fL(LM) fV(v)``; they differ
in what they take the muscle speed ``v`` to be.

**Elastic tendon** (:class:`ElasticHill`, OpenSim's equilibrium muscles). The speed follows from
the equilibrium by inverting Hill's relation, with Hill's ``a`` scaled by ``phi fL`` as the
hyperbola through the isometric force ``tau0 = phi F0M fL`` requires. With
``tau = FT - FPE(LM)`` the force the contractile element must make and ``A = a / F0M``::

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
``tau + a <= 0``. Below ``-vmax`` (``tau < 0``: the parallel
element pulling a slack tendon) the hyperbola continued asks a negative (pushing) contractile
force; it is reported as it is (``contractile_force = tau``).

**Tendon rigid in speed** (:class:`RigidHill`, AnyBody's 3-element muscle, the assumption
``dLT/dt = 0``). All of ``dL/dt`` goes to the muscle, ``v = dL/dt``; the tendon keeps its
elastic length ``LT(FT)`` and the force comes from the muscle side. Where the total length is
prescribed (isometric, generic) there is then no ODE left: at each time the muscle length solves

    FT(L(t) - LM) = FPE(LM) + phi(t) F0M fL(LM) fV(dL/dt)

(the equilibria of model.md §7 with the activation scaled by ``fV``), followed continuously in
time from the equilibrium the muscle starts towards; the response to a change of activation is
instantaneous. Under a constant load (isotonic) the tendon length is constant anyway, so the
rigid and the elastic tendon are the same model. Hill's hyperbola has no finite force for
``v >= b``: a total length growing that fast stops the run
(:func:`musclelab.domain.eccentric_message`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import domain
from .domain import (
    ModelDomainError,
    StateOutOfDomain,
    force_limit,
    force_limit_message,
)
from .formulation import OdeFormulation, hill_rhs
from .integrator import Crossing


class ElasticHill(OdeFormulation):
    """Classic Hill with an elastic tendon: ``v = b (tau - tau0) / (tau + a phi fL)``."""

    name = "elastic_hill"
    title = "classic Hill model with an elastic tendon"

    def speed(self, active_force, steady_force):
        """``v = b (tau - tau0) / (tau + A tau0)`` (vectorised; needs ``tau + A tau0 > 0``)."""
        tau = np.asarray(active_force, dtype=float)
        A = self.a / self.F0M
        return self.b * (tau - steady_force) / (tau + A * steady_force)

    def rhs(self, loading, activation):
        """Scalar ``f(t, LM) = b (tau - tau0) / (tau + A tau0)``
        (:func:`~musclelab.formulation.hill_rhs`)."""
        return hill_rhs(self, loading, activation, scaled_a=True)

    def jacobian(self, loading, activation):
        """``df/dLM = b ((tau' - tau0')(tau + A tau0) - (tau - tau0)(tau' + A tau0')) /
        (tau + A tau0)^2``."""
        tendon_force, tendon_slope = loading.tendon_force_scalar, loading.tendon_force_slope_scalar
        pe, fl, phi = self.curves.parallel, self.curves.force_length, activation.scalar
        b, F0M, A = self.b, self.F0M, self.a / self.F0M

        def jac(t, LM):
            tau = tendon_force(t, LM) - pe.scalar(LM)
            dtau = tendon_slope(t, LM) - pe.slope_scalar(LM)
            level = phi(t) * F0M
            tau0, dtau0 = level * fl.scalar(LM), level * fl.slope_scalar(LM)
            den = tau + A * tau0
            return b * ((dtau - dtau0) * den - (tau - tau0) * (dtau + A * dtau0)) / (den * den)

        return jac

    def domain_margin(self, loading, activation, t: float, LM: float) -> float:
        return domain.activation_margin(self.curves, self.a, loading, activation, t, LM)

    def domain_message(self, loading, activation, LM: float, t: float, at_start: bool) -> str:
        return domain.activation_guard_message(self.parameters, self.curves, loading,
                                               activation, LM, t, at_start)

    def outputs(self, t, LM, loading, activation) -> dict:
        """The outputs at ``(t, LM)``: no damper, the contractile force is ``tau``."""
        c = self.curves
        LM = np.asarray(LM, dtype=float)
        tau = loading.tendon_force(t, LM) - c.parallel(LM)
        v = self.speed(tau, activation(t) * self.F0M * c.force_length(LM))
        return self._outputs(t, LM, loading, activation, v, tau)


@dataclass
class AlgebraicTrajectory:
    """The muscle length of the rigid-tendon model at the times it was solved for.

    Same interface as :class:`~musclelab.integrator.Trajectory` where ``simulate`` uses it;
    between solved times it interpolates linearly (``simulate`` asks for the solved times).
    """

    t: np.ndarray
    y: np.ndarray
    t_end: float
    y_end: float
    ok: bool
    reason: str
    crossings: list = field(default_factory=list)
    n_rhs: int = 0
    stop_index: int | None = None
    stiff_steps: int = 0
    kink_names: tuple = ()

    @property
    def steps(self) -> int:
        return int(self.t.size)

    def __call__(self, t) -> np.ndarray:
        return np.interp(np.asarray(t, dtype=float), self.t, self.y)

    def scalar(self, t: float) -> float:
        return float(np.interp(t, self.t, self.y))


class RigidHill(ElasticHill):
    """Classic Hill with a tendon rigid in speed (``dLT/dt = 0``): see the module docstring.

    Under a constant load it is :class:`ElasticHill` (the tendon length is constant anyway);
    with a prescribed total length the muscle length solves the equilibrium with
    ``v = dL/dt`` at each time.
    """

    name = "rigid_hill"
    title = "classic Hill model with a rigid tendon"
    has_equilibria = False
    #: The balance is solved on at least this many times over a run (and at the samples).
    MIN_GRID = 1001

    def _balance(self, loading, activation):
        """``level(t)``, the active level ``c = phi F0M fV(dL/dt)``; ``g(L, c, LM)``, the
        tendon force minus the muscle's force at the total length ``L`` and level ``c``, and
        ``g_and_slope(L, c, LM)``: ``(g, dg/dLM)`` (both vectorised)."""
        cv = self.curves
        ft, pe, fl, fv = cv.tendon, cv.parallel, cv.force_length, cv.force_velocity
        rate, phi, F0M = loading.total_length_rate_scalar, activation.scalar, self.F0M

        def level(t):
            return phi(t) * F0M * fv.scalar(rate(t))

        def g(L, c, LM):
            return ft(L - LM) - pe(LM) - c * fl(LM)

        def g_and_slope(L, c, LM):
            (FT, dFT), (FPE, dFPE), (fL, dfL) = (ft.value_and_slope(L - LM),
                                                 pe.value_and_slope(LM), fl.value_and_slope(LM))
            return FT - FPE - c * fL, -dFT - dFPE - c * dfL

        return level, g, g_and_slope

    def check_start(self, loading, activation, LM0: float) -> None:
        if loading.controls != "length":
            return super().check_start(loading, activation, LM0)
        v0 = loading.total_length_rate_scalar(0.0)
        if not v0 < self.b:
            raise ModelDomainError(domain.eccentric_message(self.parameters, v0, 0.0, True))
        try:
            start = self._choose(loading, activation, 0.0, LM0)
        except StateOutOfDomain:
            raise ModelDomainError(domain.no_balance_message(
                self.parameters, loading.total_length_scalar(0.0), 0.0, True)) from None
        FT = self.curves.tendon.scalar(loading.total_length_scalar(0.0) - start)
        if FT > force_limit(self.parameters):
            raise ModelDomainError(force_limit_message(self.parameters, FT, 0.0, True))

    def _choose(self, loading, activation, t: float, ref: float) -> float:
        """The solution at time ``t`` the muscle goes to from ``ref``: in the direction the
        balance pushes it (lengthening where the tendon pulls harder than the muscle holds),
        the nearest; ``ref`` itself inside an interval of rest. The last answer is kept:
        ``check_start`` and ``solve`` both choose the start."""
        last = getattr(self, "_last_choice", None)
        if (last is not None and last[0] is loading and last[1] is activation
                and last[2] == t and last[3] == ref):
            return last[4]
        choice = self._choose_anew(loading, activation, t, ref)
        self._last_choice = (loading, activation, t, ref, choice)
        return choice

    def _choose_anew(self, loading, activation, t: float, ref: float) -> float:
        from .equilibria import intersections

        level, g, _ = self._balance(loading, activation)
        c = level(t)
        roots = []
        for e in intersections(loading.load_line(t), self, c / self.F0M):
            roots.extend(e.interval if e.interval is not None else (e.muscle_length,))
        if not roots:
            raise StateOutOfDomain
        push = float(g(loading.total_length_scalar(t), c, np.asarray(ref)))
        if abs(push) <= 1e-9 * self.F0M:
            return ref
        ahead = [r for r in roots if (r - ref) * push > 0]
        return min(ahead or roots, key=lambda r: abs(r - ref))

    def solve(self, loading, activation, LM0: float, duration: float, times=None):
        """The balance at the sample times and at least MIN_GRID times in all, followed in
        time (see the class docstring) stretch by stretch between the breakpoints of the
        inputs (:meth:`_follow`). The run stops, with the samples so far, where the balance
        has no solution, the total length grows at ``b`` or faster, or the tendon force
        reaches the force limit."""
        if loading.controls != "length":
            return super().solve(loading, activation, LM0, duration, times)
        times = np.linspace(0.0, duration, self.MIN_GRID) if times is None else times
        breaks = sorted({b for b in tuple(activation.breakpoints)
                         + tuple(loading.breakpoints) if 0.0 < b < duration})
        grid = np.unique(np.concatenate([times, np.linspace(0.0, duration, self.MIN_GRID),
                                         breaks]))
        level, _, g_and_slope = self._balance(loading, activation)
        L = np.asarray(loading.total_length(grid, grid), dtype=float)
        rate = np.asarray(loading.total_length_rate(grid, grid), dtype=float)
        c = (activation(grid) * self.F0M
             * self.curves.force_velocity(np.minimum(rate, 0.999 * self.b)))
        # each stretch starts at t = 0 or at a breakpoint (the value just after it)
        starts = np.searchsorted(grid, [0.0, *breaks])
        y = np.empty_like(grid)
        prev = LM0
        jump = 0.05 * self.parameters.resting_muscle_length
        no_balance = grid.size  # the first time without a balance, if any

        def choose(index, ref):
            try:
                return self._choose(loading, activation, float(grid[index]), ref)
            except StateOutOfDomain:
                raise _NoBalance(index) from None

        try:
            for k, i0 in enumerate(starts):
                i1 = starts[k + 1] if k + 1 < len(starts) else grid.size
                prev = self._follow(g_and_slope, L, c, i0, i1, prev, jump, choose, y)
        except _NoBalance as stop:
            no_balance = stop.index
        # where the run must stop: no balance, lengthening at b or faster, a tendon beyond
        # the force limit
        force = self.curves.tendon(L[:no_balance] - y[:no_balance])
        beyond = np.flatnonzero((rate[:no_balance] >= self.b)
                                | (force > force_limit(self.parameters)))
        i = int(beyond[0]) if beyond.size else no_balance
        reason = ""
        if i < grid.size:
            reason = ("no_balance" if i == no_balance and not beyond.size
                      else "domain" if rate[i] >= self.b else "stop")
            t_end = float(grid[i]) if i == 0 else float(grid[i - 1])
            grid, y = grid[:max(i, 1)], y[:max(i, 1)]
        else:
            t_end = float(grid[-1])
        traj = AlgebraicTrajectory(
            t=grid, y=y, t_end=t_end, y_end=float(y[-1]), ok=not reason, reason=reason,
            n_rhs=0, stop_index=1 if reason == "stop" else None,  # 1: the force limit
            kink_names=loading.kink_names + self.kink_names)
        slack, L0M = self.parameters.tendon_slack_length, self.parameters.resting_muscle_length
        traj.crossings = _crossings(grid, (L[:grid.size] - y - slack, y - L0M))
        return traj

    def _near_root(self, L: float, c: float, ref: float, reach: float) -> float | None:
        """The solution of the balance at ``(L, c)`` nearest ``ref`` on the side the balance
        pushes it to, within ``reach`` (a bracket widened from 1 um, then Brent's method);
        None if there is none that near. Robust where Newton's method is not: at the kink of
        the tendon going slack, and where the balance is flat."""
        from scipy.optimize import brentq

        cv = self.curves
        ft, pe, fl = cv.tendon.scalar, cv.parallel.scalar, cv.force_length.scalar

        def g(LM):
            return ft(L - LM) - pe(LM) - c * fl(LM)

        g_ref = g(ref)
        if abs(g_ref) <= 1e-9 * self.F0M:
            return ref
        direction = 1.0 if g_ref > 0.0 else -1.0  # the tendon pulls harder: lengthening
        width = 1e-6
        while width <= reach:
            end = min(max(ref + direction * width, 1e-9), L - 1e-9)
            if g(end) * g_ref <= 0.0:
                lo, hi = sorted((ref, end))
                return brentq(g, lo, hi, xtol=1e-14)
            width *= 2.0
        return None

    def _follow(self, g_and_slope, L, c, i0, i1, prev, jump, choose, y) -> float:
        """Solve the balance on the stretch ``i0:i1`` of the grid into ``y``, starting from the
        solution chosen from ``prev``: Newton's method on all the stretch's times at once, from
        it on every eighth time and from those solutions in between (:func:`_coarse_start`);
        at the first time whose solution jumps (another branch) or does not converge, the
        solution nearest its predecessor (:meth:`_near_root`, or :meth:`_choose` if none is
        near), then the rest of the stretch at once again from there. Returns the stretch's
        last muscle length."""
        first = choose(i0, prev)
        part = slice(i0, i1)
        slack = self.parameters.tendon_slack_length
        y[part], ok = _newton(g_and_slope, L[part], c[part],
                               _coarse_start(g_and_slope, L[part], c[part], first, self.F0M,
                                             slack), self.F0M, slack)
        r = y[part]  # a view: what follows writes into y
        steps = np.abs(np.diff(np.concatenate([[first], r])))
        bad = np.flatnonzero(~ok | (steps > jump))
        while bad.size:
            i = int(bad[0])
            ref = first if i == 0 else r[i - 1]
            near = self._near_root(float(L[i0 + i]), float(c[i0 + i]), ref, jump)
            r[i] = near if near is not None else choose(i0 + i, ref)
            if i + 1 == i1 - i0:
                break
            rest = slice(i0 + i + 1, i1)
            r[i + 1:], ok_rest = _newton(g_and_slope, L[rest], c[rest],
                                         _coarse_start(g_and_slope, L[rest], c[rest], r[i],
                                                       self.F0M, slack), self.F0M, slack)
            steps = np.abs(np.diff(r[i:]))
            bad = i + 1 + np.flatnonzero(~ok_rest | (steps > jump))
        return float(r[-1])

    def speed_function(self, loading, activation, traj):
        if loading.controls != "length":
            return super().speed_function(loading, activation, traj)
        return loading.total_length_rate_scalar

    def stop_message(self, loading, activation, traj) -> str:
        if loading.controls != "length":
            return super().stop_message(loading, activation, traj)
        p = self.parameters
        if traj.reason == "stop":
            FT = self.curves.tendon.scalar(loading.total_length_scalar(traj.t_end)
                                           - traj.y_end)
            return force_limit_message(p, max(FT, force_limit(p)), traj.t_end, False)
        if traj.reason == "no_balance":
            return domain.no_balance_message(p, loading.total_length_scalar(traj.t_end),
                                             traj.t_end, False)
        v = loading.total_length_rate_scalar(traj.t_end)
        return domain.eccentric_message(p, v, traj.t_end, False)

    def outputs(self, t, LM, loading, activation) -> dict:
        if loading.controls != "length":
            return super().outputs(t, LM, loading, activation)
        c = self.curves
        LM = np.asarray(LM, dtype=float)
        v = np.asarray(loading.total_length_rate(t, np.zeros_like(LM)), dtype=float)
        FCE = activation(t) * self.F0M * c.force_length(LM) * c.force_velocity(v)
        return self._outputs(t, LM, loading, activation, v, FCE)


class _NoBalance(Exception):
    """No solution of the rigid-tendon balance at grid index ``index``."""

    def __init__(self, index: int):
        super().__init__(index)
        self.index = index


def _coarse_start(g_and_slope, L, c, first, F0M, slack, stride=8):
    """Starting values for :func:`_newton` on a stretch of times: the solution on every
    ``stride``-th time (and the last), each from ``first``, interpolated linearly in between
    from the times where it converged (Newton's method then needs a few steps at the other
    times, not a dozen)."""
    n = L.size
    if n <= 2 * stride:
        return np.full(n, first)
    coarse = np.unique(np.append(np.arange(0, n, stride), n - 1))
    x, ok = _newton(g_and_slope, L[coarse], c[coarse], np.full(coarse.size, first), F0M, slack)
    if not ok.any():
        return np.full(n, first)
    return np.interp(np.arange(n), coarse[ok], x[ok])  # from the times it solved


def _newton(g_and_slope, L, c, x, F0M, slack, iterations=15):
    """Newton's method on ``g(L, c, x) = 0`` for arrays of times at once: (roots, converged);
    ``g_and_slope(L, c, x)`` gives ``(g, dg/dx)``.

    Each step is at most a tenth of the root's size (so it does not leap to another branch);
    a zero within 1e-9 F0M is a root, a flat zero (a rest interval) included. Only the times
    not converged yet are iterated on. A muscle length where the tendon is slack (beyond
    ``L - slack``) and the balance negative holds no root (nothing but the muscle's own
    forces, which do not vanish there): it moves to the tendon's kink, where Newton's method
    on the flat side would only drift away. Fifteen steps reach a root from any muscle length
    within a factor 2 of it; a time that needs more is left to the caller's bracket."""
    x = np.array(x, dtype=float)
    L, c = np.broadcast_to(L, x.shape), np.broadcast_to(c, x.shape)
    tol = 1e-9 * F0M
    done = np.zeros(x.shape, dtype=bool)
    active = np.arange(x.size)
    for _ in range(iterations):
        La, ca, xa = L[active], c[active], x[active]
        with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
            gx, slope = g_and_slope(La, ca, xa)
            close = np.abs(gx) <= tol
            done[active[close]] = True
            keep = ~close
            active, La, xa, gx, slope = (active[keep], La[keep], xa[keep], gx[keep],
                                         slope[keep])
            if not active.size:
                break
            step = np.where(slope == 0.0, 0.0, -gx / slope)
        cap = 0.1 * np.abs(xa) + 1e-6
        step = np.minimum(np.maximum(step, -cap), cap)  # an infinite step too
        step[np.isnan(step)] = 0.0
        kink = La - slack
        x[active] = np.where((xa >= kink) & (gx < 0.0), kink * (1.0 - 1e-12),
                             np.clip(xa + step, 1e-9, La - 1e-9))
    return x, done


def _crossings(t, values) -> list:
    """Sign changes of the kink functions' ``values`` (one array per kink) along the times
    ``t``, at linearly interpolated times (a kink exactly at zero at the start counts as
    crossed towards its first sign, as the integrator counts it)."""
    out = []
    for i, v in enumerate(values):
        signs = np.sign(v)
        nonzero = np.flatnonzero(signs)
        if nonzero.size == 0:
            continue
        if nonzero[0] > 0:
            out.append(Crossing(i, float(t[0]), int(signs[nonzero[0]])))
        change = np.flatnonzero(signs[nonzero[:-1]] != signs[nonzero[1:]])
        for j, k in zip(nonzero[change], nonzero[change + 1]):
            frac = v[j] / (v[j] - v[k])
            out.append(Crossing(i, float(t[j] + frac * (t[k] - t[j])), int(signs[k])))
    return out
