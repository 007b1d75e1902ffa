"""The classic Hill muscle with a tendon rigid in speed (AnyBody's 3-element muscle, model.md §9).

The assumption ``dLT/dt = 0`` gives all of ``dL/dt`` to the muscle, ``v = dL/dt``; the tendon
keeps its elastic length ``LT(FT)`` and the force comes from the muscle side. The model is
built by composition, one solver per kind of loading:

* where the total length is prescribed (isometric, generic) there is no ODE left: at each time
  the muscle length solves the balance ``FT(L(t) - LM) = FPE(LM) + phi(t) F0M fL(LM) fV(dL/dt)``
  (the equilibria of model.md §7 with the activation scaled by ``fV``), followed continuously
  in time from the equilibrium the muscle starts towards (:mod:`musclelab.continuation`); the
  response to a change of activation is instantaneous. Hill's hyperbola has no finite force
  for ``v >= b``: a total length growing that fast stops the run
  (:func:`musclelab.domain.eccentric_message`). This is :class:`PrescribedLength`;
* under a constant load (isotonic, and a quick release after the release) the tendon length is
  constant anyway: the rigid and the elastic tendon are the same model, and the solver is
  :class:`~musclelab.formulations.elastic_hill.ElasticHill`.
"""

from __future__ import annotations

import numpy as np

from .. import domain
from ..continuation import Balance, NoBalance, choose_root, follow, sign_crossings
from ..curves import curves_for
from ..domain import ModelDomainError, force_limit, force_limit_message
from ..trajectory import SampledTrajectory, StopReason
from .base import output_columns
from .elastic_hill import ElasticHill


class RigidHill:
    """Classic Hill with a tendon rigid in speed (``dLT/dt = 0``): see the module docstring.

    ``for_loading`` gives :class:`PrescribedLength` where the total length is prescribed and
    the elastic-tendon model under a constant load.

    Parameters
    ----------
    p : MuscleParameters
        The parameter set.
    """

    name = "rigid_hill"
    title = "classic Hill model with a rigid tendon"
    has_equilibria = False

    def __init__(self, p):
        self.parameters = p
        self.curves = curves_for(p)
        self.vmax = p.max_contraction_speed
        self.under_load = ElasticHill(p)
        self.prescribed_length = PrescribedLength(p, self.title)

    def __repr__(self):
        return f"RigidHill({self.parameters.name!r})"

    def for_loading(self, loading):
        """:class:`PrescribedLength` where the loading prescribes the total length, else the
        elastic-tendon model (the tendon length is constant under a constant load)."""
        return self.prescribed_length if loading.controls == "length" else self.under_load


class PrescribedLength:
    """The rigid-tendon model where the total length ``L(t)`` is prescribed: the balance at
    ``v = dL/dt``, solved on a grid of times and followed continuously."""

    #: The balance is solved on at least this many times over a phase (and at the samples).
    MIN_GRID = 1001

    def __init__(self, p, title: str):
        self.parameters = p
        self.title = title
        self.curves = curves_for(p)
        self.F0M = p.max_isometric_force
        self.b = p.hill_b
        self.balance = Balance(self.curves)
        self._last_choice = None

    def _level(self, loading, activation):
        """``c(t) = phi(t) F0M fV(dL/dt)``, the active level of the balance at one time."""
        rate, phi, fv = (loading.total_length_rate_scalar, activation.scalar,
                         self.curves.force_velocity)
        return lambda t: phi(t) * self.F0M * fv.scalar(rate(t))

    def _choose(self, loading, activation, t: float, ref: float) -> float:
        """The solution at ``t`` the muscle goes to from ``ref`` (:func:`~musclelab.
        continuation.choose_root`); the last answer is kept (``check_start`` and ``solve``
        both choose the start)."""
        key = (loading, activation, t, ref)
        last = self._last_choice
        if last is not None and all(a is b or a == b for a, b in zip(last[0], key)):
            return last[1]
        choice = choose_root(self.balance, loading.load_line(t),
                             loading.total_length_scalar(t), self._level(loading, activation)(t),
                             ref)
        self._last_choice = (key, choice)
        return choice

    def check_start(self, loading, activation, LM0: float, t0: float = 0.0) -> None:
        p = self.parameters
        v0 = loading.total_length_rate_scalar(t0)
        if not v0 < self.b:
            raise ModelDomainError(domain.eccentric_message(p, v0, t0, True))
        try:
            start = self._choose(loading, activation, t0, LM0)
        except NoBalance:
            raise ModelDomainError(domain.no_balance_message(
                p, loading.total_length_scalar(t0), t0, True)) from None
        FT = self.curves.tendon.scalar(loading.total_length_scalar(t0) - start)
        if FT > force_limit(p):
            raise ModelDomainError(force_limit_message(p, FT, t0, True))

    def solve(self, loading, activation, LM0: float, t_start: float, t_end: float,
              times=None) -> SampledTrajectory:
        """The balance at the sample times (the inputs' corners among them) and at least
        MIN_GRID times in all, followed in time stretch by stretch between the times where an
        input may jump: a stretch starts at the solution the muscle goes to
        (:func:`~musclelab.continuation.choose_root`); a corner, where the inputs are
        continuous, does not end one (:func:`~musclelab.continuation.follow` checks every
        time's solution against its predecessor's all the same). The run stops,
        with the samples so far, where the balance has no solution, the total length grows
        at ``b`` or faster, or the tendon force reaches the force limit."""
        uniform = np.linspace(t_start, t_end, self.MIN_GRID)
        times = uniform if times is None else np.asarray(times, dtype=float)
        breaks = sorted({b for b in (*activation.breakpoints, *activation.corners,
                                     *loading.breakpoints) if t_start < b < t_end})
        grid = np.unique(np.concatenate([times, uniform, breaks]))
        L = np.asarray(loading.total_length(grid, grid), dtype=float)
        rate = np.asarray(loading.total_length_rate(grid, grid), dtype=float)
        c = (activation(grid) * self.F0M
             * self.curves.force_velocity(np.minimum(rate, 0.999 * self.b)))
        # each stretch starts at t_start or where an input may jump (the value just after
        # it); across an activation's corner the inputs are continuous, and so is the
        # balance's solution: the stretch goes on (follow's jump check still holds)
        jumps = [b for b in (*activation.breakpoints, *loading.breakpoints)
                 if t_start < b < t_end]
        starts = np.unique(np.searchsorted(grid, [t_start, *jumps]))
        y = np.empty_like(grid)
        prev = LM0
        jump = 0.05 * self.parameters.resting_muscle_length
        no_balance = grid.size  # the first time without a balance, if any
        try:
            for k, i0 in enumerate(starts):
                i1 = starts[k + 1] if k + 1 < len(starts) else grid.size

                def choose(i, ref, _i0=i0):
                    try:
                        return self._choose(loading, activation, float(grid[_i0 + i]), ref)
                    except NoBalance:
                        raise NoBalance(_i0 + i) from None

                first = choose(0, prev)
                prev = follow(self.balance, L[i0:i1], c[i0:i1], first, jump, choose,
                              y[i0:i1])
        except NoBalance as stop:
            no_balance = stop.index
        # where the run must stop: no balance, lengthening at b or faster, a tendon beyond
        # the force limit, a total length down to the muscle's (a tendon of zero length)
        tendon = L[:no_balance] - y[:no_balance]
        beyond = np.flatnonzero((rate[:no_balance] >= self.b) | (tendon <= 0.0)
                                | (self.curves.tendon(tendon) > force_limit(self.parameters)))
        i = int(beyond[0]) if beyond.size else no_balance
        reason = StopReason.COMPLETED
        if i < grid.size:
            reason = (StopReason.NO_BALANCE if i == no_balance and not beyond.size
                      else StopReason.ECCENTRIC_LIMIT if rate[i] >= self.b
                      else StopReason.ZERO_TENDON_LENGTH if L[i] - y[i] <= 0.0
                      else StopReason.FORCE_LIMIT)
            t_stop = float(grid[i]) if i == 0 else float(grid[i - 1])
            grid, y, L = grid[:max(i, 1)], y[:max(i, 1)], L[:max(i, 1)]
        else:
            t_stop = float(grid[-1])
        slack, L0M = self.parameters.tendon_slack_length, self.parameters.resting_muscle_length
        return SampledTrajectory(
            t=grid, y=y, t_end=t_stop, y_end=float(y[-1]), reason=reason,
            crossings=sign_crossings(grid, {"tendon": L - y - slack, "parallel": y - L0M}))

    def speed_function(self, loading, activation, traj):
        return loading.total_length_rate_scalar

    def stop_message(self, loading, activation, traj) -> str:
        p, t = self.parameters, traj.t_end
        if traj.reason is StopReason.FORCE_LIMIT:
            FT = self.curves.tendon.scalar(loading.total_length_scalar(t) - traj.y_end)
            return force_limit_message(p, max(FT, force_limit(p)), t, False)
        if traj.reason is StopReason.NO_BALANCE:
            return domain.no_balance_message(p, loading.total_length_scalar(t), t, False)
        if traj.reason is StopReason.ZERO_TENDON_LENGTH:
            return domain.zero_tendon_length_message(traj.y_end, t)
        return domain.eccentric_message(p, loading.total_length_rate_scalar(t), t, False)

    def outputs(self, t, LM, loading, activation) -> dict:
        c = self.curves
        LM = np.asarray(LM, dtype=float)
        v = np.asarray(loading.total_length_rate(t, np.zeros_like(LM)), dtype=float)
        FCE = activation(t) * self.F0M * c.force_length(LM) * c.force_velocity(v)
        return output_columns(c, self.F0M, t, LM, loading, activation, v, FCE)
