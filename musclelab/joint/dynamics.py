"""The four equations of the ankle (model.md §12) as a right-hand side for the integrator.

State ``y = (theta, omega, LM_sol, LM_ta)``: the joint angle [rad], its angular velocity
[rad/s] and the two muscle lengths [m]. Each muscle follows its own evolution law (model.md
§5) along its total length ``L_m(theta)``; the joint's equation of motion takes their tendon
forces through the moment arms. The kinks (a tendon or a parallel element going slack, the
range of motion's ends) and the stops (zero lengths, the force limit) are the integrator's
:class:`~musclelab.trajectory.Kink` and :class:`~musclelab.trajectory.Stop` of ``(t, y)``.
"""

from __future__ import annotations

import math

import numpy as np

from ..curves import MAX_EXPONENT, curves_for
from ..domain import StateOutOfDomain, force_limit
from ..profiles import ConstantActivation
from ..trajectory import Kink, Stop, StopReason

#: The two muscles in state order (y[2], y[3]): (key, words, Ankle field of the parameters).
MUSCLES = (("soleus", "soleus", "soleus"), ("tibialis", "tibialis anterior", "tibialis"))


class MuscleOnJoint:
    """One muscle–tendon unit of the joint: its curves, constants and activation."""

    def __init__(self, key: str, words: str, p, activation, length_of, arm_of):
        self.key, self.words, self.parameters = key, words, p
        self.curves = curves_for(p)
        self.a, self.b, self.F0M = p.hill_a, p.hill_b, p.max_isometric_force
        self.vmax = p.max_contraction_speed
        self.activation = activation
        self.length_of, self.arm_of = length_of, arm_of
        self.force_limit = force_limit(p)

    def terms(self, t: float, L: float, LM: float, phi: float | None = None):
        """``(FT, tau, tau0)`` at one state (model.md §5)."""
        c = self.curves
        FT = c.tendon.scalar(L - LM)
        tau = FT - c.parallel.scalar(LM)
        if phi is None:
            phi = self.activation.scalar(t)
        return FT, tau, phi * self.F0M * c.force_length.scalar(LM)

    def margin(self, t: float, L: float, LM: float) -> float:
        """``tau + a`` [N]: the law is valid where it is positive."""
        return self.terms(t, L, LM)[1] + self.a


def _inline_speed(m: MuscleOnJoint):
    """``(FT, dLM/dt)`` of one muscle at ``(t, L, LM)``, the evolution law (model.md §5) on
    :meth:`MuscleOnJoint.terms` with the tendon, the parallel element and the force-length
    curve written out (the formulas of :mod:`musclelab.curves`); raises StateOutOfDomain where
    ``tau + a <= 0``."""
    c = m.curves
    pe, fl, tendon = c.parallel, c.force_length, c.tendon
    L0M, inv_L0M, k_pe, c2 = pe.resting_length, 1.0 / pe.resting_length, pe._k, pe.c2
    mu, inv_two_var = fl.mu, fl._inv_two_var
    slack, ft_scale, ft_rate = tendon.slack_length, tendon._scale, tendon._rate
    a, b, F0M = m.a, m.b, m.F0M
    activation = m.activation
    constant = isinstance(activation, ConstantActivation)
    level = activation.level if constant else 0.0
    phi = activation.scalar
    exp, expm1 = math.exp, math.expm1

    def speed(t, L, LM):
        stretch = L - LM - slack
        FT = ft_scale * expm1(min(ft_rate * stretch, MAX_EXPONENT)) if stretch > 0.0 else 0.0
        tau = FT
        if LM > L0M:
            lam = LM * inv_L0M
            s = lam * lam - 1.0
            tau -= k_pe * lam * s * exp(min(c2 * s * s, MAX_EXPONENT))
        d = LM - mu
        tau0 = (level if constant else phi(t)) * F0M * exp(-d * d * inv_two_var)
        den = tau + a
        if not den > 0.0:
            raise StateOutOfDomain
        return FT, b * (tau - tau0) / den

    return speed


class JointDynamics:
    """The ankle's right-hand side, kinks and stops for given activations.

    Parameters
    ----------
    ankle : Ankle
        The joint.
    soleus_activation, tibialis_activation : Profile
        Each muscle's activation.
    """

    def __init__(self, ankle, soleus_activation, tibialis_activation):
        self.ankle = ankle
        self.muscles = (
            MuscleOnJoint("soleus", "soleus", ankle.soleus, soleus_activation,
                          ankle.soleus_length, ankle.soleus_moment_arm_at),
            MuscleOnJoint("tibialis", "tibialis anterior", ankle.tibialis, tibialis_activation,
                          ankle.tibialis_length, ankle.tibialis_moment_arm_at),
        )
        self._stops = None

    def rhs(self):
        """``f(t, y)`` for :func:`~musclelab.integrator.vector.integrate_vector`: model.md
        §12's four equations, the curves of model.md §4 written out inline (this is the
        innermost loop; ``tests/test_joint.py`` checks the runs against an independent
        statement of the same equations)."""
        j = self.ankle
        Ls0, rs0, rs1 = j.soleus_neutral_length, j.soleus_moment_arm, j.soleus_moment_arm_slope
        Lt0, rt0, rt1 = (j.tibialis_neutral_length, j.tibialis_moment_arm,
                         j.tibialis_moment_arm_slope)
        inv_I, c = 1.0 / j.inertia, j.damping
        weight = j.foot_mass * j.gravity * j.foot_com_distance
        low, high = j.range_of_motion
        k_p, inv_w = j.limit_torque, 1.0 / j.limit_width
        sol_speed, ta_speed = (_inline_speed(m) for m in self.muscles)
        cos, expm1 = math.cos, math.expm1

        def f(t, y):
            theta, omega, ls, lt = y
            FTs, vs = sol_speed(t, Ls0 - theta * (rs0 + 0.5 * rs1 * theta), ls)
            FTt, vt = ta_speed(t, Lt0 + theta * (rt0 + 0.5 * rt1 * theta), lt)
            torque = (rs0 + rs1 * theta) * FTs - (rt0 + rt1 * theta) * FTt - c * omega \
                + weight * cos(theta)
            if theta > high:
                torque -= k_p * expm1(min((theta - high) * inv_w, MAX_EXPONENT))
            elif theta < low:
                torque += k_p * expm1(min((low - theta) * inv_w, MAX_EXPONENT))
            return (omega, torque * inv_I, vs, vt)

        return f

    def _tendon_lengths(self):
        """``(i, m, LT)`` per muscle: its state index, the muscle and ``LT(t, y) = L_m(theta)
        - LM`` [m] written out (the float path of Ankle.soleus_length/tibialis_length)."""
        j = self.ankle
        lengths = ((j.soleus_neutral_length, -j.soleus_moment_arm,
                    -0.5 * j.soleus_moment_arm_slope),
                   (j.tibialis_neutral_length, j.tibialis_moment_arm,
                    0.5 * j.tibialis_moment_arm_slope))
        return [(i, m, lambda t, y, i=i, L0=L0, r0=r0, r1=r1: L0 + y[0] * (r0 + r1 * y[0]) - y[i])
                for i, (m, (L0, r0, r1)) in enumerate(zip(self.muscles, lengths), start=2)]

    def kinks(self) -> tuple[Kink, ...]:
        """Where the right-hand side has a kink: each tendon and parallel element going taut
        or slack, and the ends of the range of motion."""
        out = []
        for i, m, LT in self._tendon_lengths():
            slack, L0M = m.parameters.tendon_slack_length, m.parameters.resting_muscle_length
            out.append(Kink(f"{m.key}:tendon", lambda t, y, LT=LT, s=slack: LT(t, y) - s))
            out.append(Kink(f"{m.key}:parallel", lambda t, y, i=i, r=L0M: y[i] - r))
        low, high = self.ankle.range_of_motion
        out.append(Kink("joint:plantarflexion_end", lambda t, y, h=high: y[0] - h))
        out.append(Kink("joint:dorsiflexion_end", lambda t, y, lo=low: lo - y[0]))
        return tuple(out)

    def stops(self) -> tuple[Stop, ...]:
        """What ends a run: a muscle or tendon length reaching zero, a tendon force reaching
        the force limit (model.md §5; met where the tendon reaches the length that carries it,
        the tendon's force being monotonic in its length). The same objects on every call
        (:meth:`muscle_of_stop` finds a run's stop among them)."""
        if self._stops is None:
            out = []
            for i, m, LT in self._tendon_lengths():
                # searched inside a step near the limit (the foot rings: the force can pass
                # the limit and fall back within a step)
                LT_limit, margin = m.curves.tendon.limit_lengths(m.force_limit)
                out.append(Stop(StopReason.ZERO_MUSCLE_LENGTH, lambda t, y, i=i: -y[i]))
                out.append(Stop(StopReason.ZERO_TENDON_LENGTH, lambda t, y, LT=LT: -LT(t, y)))
                out.append(Stop(StopReason.FORCE_LIMIT,
                                lambda t, y, LT=LT, lim=LT_limit: LT(t, y) - lim, margin))
            self._stops = tuple(out)
        return self._stops

    def muscle_of_stop(self, stop: Stop):
        """The muscle a stop of :meth:`stops` belongs to."""
        return self.muscles[self.stops().index(stop) // 3]

    def jacobian(self, y, t: float = 0.0, step: float = 1e-7) -> np.ndarray:
        """``df/dy`` at ``(t, y)`` by central differences (relative step ``step``), 4 x 4."""
        f = self.rhs()
        y = np.asarray(y, dtype=float)
        scale = np.array([1.0, 1.0, max(abs(y[2]), 1e-3), max(abs(y[3]), 1e-3)])
        J = np.empty((4, 4))
        for k in range(4):
            d = step * scale[k]
            up, down = y.copy(), y.copy()
            up[k] += d
            down[k] -= d
            J[:, k] = (np.asarray(f(t, up)) - np.asarray(f(t, down))) / (2.0 * d)
        return J
