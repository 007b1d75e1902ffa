"""What a muscle formulation provides, and the base of those whose state follows an ODE.

:func:`musclelab.simulate` and the rest of the package use a formulation only through the two
protocols below. A :class:`Formulation` is a muscle model on one parameter set (its name, its
words for a student, its curves); ``formulation.for_loading(loading)`` gives the
:class:`Solver` that runs it under one simple loading (a prescribed length or a constant
force: a phase of an experiment). Every solver returns the declared solve contract,
:class:`musclelab.trajectory.Trajectory`.

:class:`OdeFormulation` is both for the formulations whose state, the muscle length, follows an
ODE ``dLM/dt = f(t, LM)`` (the evolution law, the classic Hill model with an elastic tendon):
it integrates ``f`` (:mod:`musclelab.integrator`) with the kinks of the loading and of the
parallel element, the loading's stops (tendon force limit, zero tendon length) and a stop at
zero muscle length. :func:`hill_rhs` is their shared right-hand side.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Protocol

import numpy as np

from ..curves import MAX_EXPONENT, curves_for
from ..domain import (
    MIN_ACTIVE_FRACTION,
    ModelDomainError,
    StateOutOfDomain,
    force_limit,
    force_limit_message,
    zero_length_message,
    zero_tendon_length_message,
)
from ..integrator import integrate
from ..profiles import ConstantActivation
from ..trajectory import Kink, Stop, StopReason, Trajectory

#: Integrator tolerances: every muscle length within 2e-6 m of an rtol = 1e-11 solve on every
#: in-range setting (tests/test_accuracy.py, tests/test_properties.py), with room to spare.
RTOL, ATOL = 1e-7, 1e-10
#: A step whose muscle lengths come within CHANGE_WINDOW_SIGMAS of the force-length Gaussian's
#: peak (model.md §4; fL = 4e-6 there), the narrowest feature of every right-hand side, moves
#: the muscle length by at most MAX_CHANGE_SIGMAS widths sigma: error control alone stepped
#: over a steep, narrow fL (sigma = 1.3 mm, tests/test_properties.py) in 7-mm steps where the
#: speed was constant on both sides of the equilibrium between them. Away from the peak no
#: step is held (a set whose sigma is microns would otherwise crawl everywhere).
MAX_CHANGE_SIGMAS, CHANGE_WINDOW_SIGMAS = 1.0, 5.0
#: An available force below this fraction of F0M counts as none for the virtual activation.
NO_FORCE = 1e-12


class Solver(Protocol):
    """Runs a formulation under one simple loading (a phase); the state is LM [m]."""

    def check_start(self, loading, activation, LM0: float, t0: float = 0.0) -> None:
        """Raise :class:`~musclelab.ModelDomainError` (in words) for a start outside the
        formulation's domain."""

    def solve(self, loading, activation, LM0: float, t_start: float, t_end: float,
              times: np.ndarray) -> Trajectory:
        """The muscle length over ``[t_start, t_end]`` (``times``: the sample times asked
        for in it)."""

    def speed_function(self, loading, activation, traj) -> Callable[[float], float]:
        """The contraction speed at one time along ``traj`` (for locating speed events)."""

    def stop_message(self, loading, activation, traj) -> str:
        """Why ``traj`` stopped before its end, in words a student understands."""

    def outputs(self, t: np.ndarray, LM: np.ndarray, loading, activation) -> dict:
        """Every :data:`~musclelab.result.COLUMNS` array except ``t`` at the samples."""


class Formulation(Protocol):
    """A muscle model on one parameter set: what :func:`musclelab.simulate` needs of it."""

    #: registry key ("evolution", ...) and words for a student ("evolution law", ...)
    name: str
    title: str
    parameters: object
    curves: object
    #: maximum contraction speed [m/s] (the speed-limit events refer to it)
    vmax: float
    #: False where equilibria (model.md §7) mean nothing for the formulation
    has_equilibria: bool

    def for_loading(self, loading) -> Solver:
        """The solver of this formulation under ``loading`` (a simple loading)."""


#: The members a formulation class must have (checked for a class a user passes).
FORMULATION_MEMBERS = ("name", "title", "parameters", "curves", "vmax", "has_equilibria",
                       "for_loading")
SOLVER_MEMBERS = ("check_start", "solve", "speed_function", "stop_message", "outputs")


class OdeFormulation:
    """Shared base of the formulations with ``dLM/dt = f(t, LM)``: a formulation that is its
    own solver under every loading.

    Subclasses give ``rhs``, ``rhs_and_jacobian`` (``(f, df/dLM)`` at once),
    ``domain_margin`` (positive inside the domain), ``domain_message`` and ``outputs``.
    """

    name = ""
    title = ""
    has_equilibria = True

    def __init__(self, p):
        self.parameters = p
        self.curves = curves_for(p)
        self.a = p.hill_a
        self.b = p.hill_b
        self.vmax = p.max_contraction_speed
        self.k_hat = p.damping_constant
        self.F0M = p.max_isometric_force
        L0M = p.resting_muscle_length
        #: the kink of the right-hand side in the muscle length alone
        self.kinks = (Kink("parallel", lambda t, LM: LM - L0M),)
        self.stops = (Stop(StopReason.ZERO_MUSCLE_LENGTH, lambda t, LM: -LM),)

    def __repr__(self):
        return f"{type(self).__name__}({self.parameters.name!r})"

    def for_loading(self, loading):
        return self

    # --- hooks ----------------------------------------------------------------------------
    def rhs(self, loading, activation):
        raise NotImplementedError

    def rhs_and_jacobian(self, loading, activation):
        raise NotImplementedError

    def jacobian(self, loading, activation):
        """Scalar ``df/dLM(t, LM)`` (for the stiff steps), from :meth:`rhs_and_jacobian`."""
        fj = self.rhs_and_jacobian(loading, activation)
        return lambda t, LM: fj(t, LM)[1]

    def domain_margin(self, loading, activation, t: float, LM: float) -> float:
        raise NotImplementedError

    def domain_message(self, loading, activation, LM: float, t: float, at_start: bool) -> str:
        raise NotImplementedError

    # --- the solver -----------------------------------------------------------------------
    def check_start(self, loading, activation, LM0: float, t0: float = 0.0) -> None:
        p = self.parameters
        at_start = t0 == 0.0
        FT = loading.tendon_force_scalar(t0, LM0)
        if FT > force_limit(p):
            raise ModelDomainError(force_limit_message(p, FT, t0, at_start=at_start))
        if not self.domain_margin(loading, activation, t0, LM0) > 0.0:
            raise ModelDomainError(self.domain_message(loading, activation, LM0, t0, at_start))

    def solve(self, loading, activation, LM0: float, t_start: float, t_end: float,
              times=None) -> Trajectory:
        fj = self.rhs_and_jacobian(loading, activation)
        return integrate(
            self.rhs(loading, activation), t_start, LM0, t_end, rtol=RTOL, atol=ATOL,
            jac=lambda t, LM: fj(t, LM)[1], f_and_jac=fj, kinks=loading.kinks + self.kinks,
            breakpoints=tuple(activation.breakpoints) + tuple(loading.breakpoints),
            corners=tuple(activation.corners) + tuple(loading.corners),
            stops=self.stops + loading.stops(force_limit(self.parameters)),
            max_change=MAX_CHANGE_SIGMAS * self.curves.force_length.sigma,
            change_window=change_window(self.curves.force_length),
        )

    def speed_function(self, loading, activation, traj):
        f = self.rhs(loading, activation)
        return lambda t: f(t, traj.scalar(t))

    def stop_message(self, loading, activation, traj) -> str:
        p, t, reason = self.parameters, traj.t_end, traj.reason
        if reason is StopReason.ZERO_MUSCLE_LENGTH:
            return zero_length_message(self.title, t)
        if reason is StopReason.FORCE_LIMIT:
            return force_limit_message(p, loading.tendon_force_scalar(t, traj.y_end), t,
                                       at_start=False)
        if reason is StopReason.ZERO_TENDON_LENGTH:
            return zero_tendon_length_message(traj.y_end, t)
        if reason is StopReason.MAX_STEPS:
            return f"The simulation needed too many steps and was stopped at t = {t:.3f} s."
        # no step of the integrator stays inside the domain: the state is at its edge
        try:
            return "Stopped. " + self.domain_message(loading, activation, traj.y_end, t, False)
        except (ValueError, OverflowError):
            return (f"Stopped at t = {t:.3f} s: the state left the domain of the "
                    f"{self.title} (no step of the integrator stays inside it).")

    # --- shared outputs -------------------------------------------------------------------
    def _outputs(self, t, LM, loading, activation, v, FCE, **known) -> dict:
        """The output columns from the speed ``v`` and contractile force ``FCE``
        (:func:`output_columns`)."""
        return output_columns(self.curves, self.F0M, t, LM, loading, activation, v, FCE,
                              **known)


def output_columns(curves, F0M, t, LM, loading, activation, v, FCE, *, FT=None, FPE=None,
                   phi=None) -> dict:
    """Every output column at ``(t, LM)`` from the speed ``v`` and the contractile force
    ``FCE`` of a formulation (model.md §5): the forces, lengths and speeds of the loading, the
    damper as the remainder ``FT - FCE - FPE`` and the virtual activation ``FT / FM`` (where
    the muscle delivers almost nothing, FM below NO_FORCE F0M, it is inf if the tendon carries
    force and 0 if not). ``FT``, ``FPE`` and the activation ``phi`` at the samples, where the
    formulation has them already, are not computed again."""
    FT = loading.tendon_force(t, LM) if FT is None else FT
    FPE = curves.parallel(LM) if FPE is None else FPE
    FM = FPE + FCE
    some = FM > NO_FORCE * F0M
    if some.all():  # the muscle delivers force at every sample (the common case)
        virtual = FT / FM
    else:
        virtual = np.where(some, FT / np.where(some, FM, 1.0), np.where(FT > 0.0, np.inf, 0.0))
    return {
        "muscle_length": LM,
        "tendon_length": loading.tendon_length(t, LM),
        "total_length": loading.total_length(t, LM),
        "tendon_force": FT,
        "parallel_force": FPE,
        "contractile_force": FCE,
        "damper_force": FT - FCE - FPE,
        "available_force": FM,
        "contraction_speed": v,
        "tendon_speed": loading.total_length_rate(t, v) - v,
        "activation": activation(t) if phi is None else phi,
        "virtual_activation": virtual,
    }


def change_window(fl) -> tuple[float, float]:
    """The muscle lengths within CHANGE_WINDOW_SIGMAS widths of the force-length peak."""
    half = CHANGE_WINDOW_SIGMAS * fl.sigma
    return fl.mu - half, fl.mu + half


def hill_rhs(formulation, loading, activation, *, scaled_a: bool):
    """Scalar ``f(t, LM) = b (tau - tau0) / den`` for the integrator, with ``tau = FT - FPE(LM)``,
    ``tau0 = phi F0M fL(LM)`` and ``den = tau + a`` (the evolution law, model.md §5) or, with
    ``scaled_a``, ``den = tau + A tau0``, ``A = a / F0M`` (classic Hill with an elastic tendon,
    model.md §9).

    The tendon, the parallel element and the force-length curve are written out inline (the
    formulas of :class:`~musclelab.curves.Tendon`, :class:`~musclelab.curves.ParallelElement`
    and :class:`~musclelab.curves.ForceLength`; ``tests/test_evolution_law.py`` checks they
    agree): this is the innermost loop, run six times per step. Raises
    :class:`~musclelab.domain.StateOutOfDomain` where ``den <= 0`` and, with ``scaled_a``,
    where ``tau0`` is below :data:`~musclelab.domain.MIN_ACTIVE_FRACTION` ``F0M``.
    """
    c = formulation.curves
    pe, fl, tendon = c.parallel, c.force_length, loading.tendon
    L0M, inv_L0M, k_pe, c2 = pe.resting_length, 1.0 / pe.resting_length, pe._k, pe.c2
    mu, inv_two_var = fl.mu, fl._inv_two_var
    slack, ft_scale, ft_rate = tendon.slack_length, tendon._scale, tendon._rate
    load, fixed_length, length_of_t = loading.tendon_terms()
    a, b, F0M = formulation.a, formulation.b, formulation.F0M
    A, least = a / F0M, MIN_ACTIVE_FRACTION * F0M
    exp, expm1 = math.exp, math.expm1
    constant = isinstance(activation, ConstantActivation)
    steady = activation.level * F0M if constant else 0.0
    phi = activation.scalar

    def f(t, LM):
        if load is None:
            stretch = (fixed_length if length_of_t is None else length_of_t(t)) - LM - slack
            if stretch > 0.0:
                x = ft_rate * stretch  # min(x, MAX_EXPONENT) without the call
                tau = ft_scale * expm1(x if x <= MAX_EXPONENT else MAX_EXPONENT)
            else:
                tau = 0.0
        else:
            tau = load
        if LM > L0M:
            lam = LM * inv_L0M
            s = lam * lam - 1.0
            tau -= k_pe * lam * s * exp(c2 * s * s)
        d = LM - mu
        tau0 = (steady if constant else phi(t) * F0M) * exp(-d * d * inv_two_var)
        if scaled_a:
            den = tau + A * tau0
            if not (den > 0.0 and tau0 > least):  # domain.activation_margin
                raise StateOutOfDomain
        else:
            den = tau + a
            if not den > 0.0:  # domain.singular_margin
                raise StateOutOfDomain
        return b * (tau - tau0) / den

    return f


def hill_rhs_and_slope(formulation, loading, activation, *, scaled_a: bool):
    """Scalar ``(f, df/dLM)`` at ``(t, LM)`` in one call, for the implicit steps' Newton
    iterations (which need both at every stage): :func:`hill_rhs`'s formulas and their
    derivatives written out inline, one exponential per curve::

        df/dLM = b ((tau' - tau0') den - (tau - tau0) den') / den^2,
        tau' = -dFT/dLT - dFPE/dLM,   tau0' = -tau0 (LM - mu) / sigma^2,
        den' = tau' (evolution law) or tau' + A tau0' (elastic Hill)

    (the slopes of :class:`~musclelab.curves.Tendon`, :class:`~musclelab.curves.
    ParallelElement` and the force-length Gaussian). Raises where :func:`hill_rhs` raises.
    """
    c = formulation.curves
    pe, fl, tendon = c.parallel, c.force_length, loading.tendon
    L0M, inv_L0M, k_pe, c2 = pe.resting_length, 1.0 / pe.resting_length, pe._k, pe.c2
    mu, inv_two_var = fl.mu, fl._inv_two_var
    slack, ft_scale, ft_rate = tendon.slack_length, tendon._scale, tendon._rate
    load, fixed_length, length_of_t = loading.tendon_terms()
    a, b, F0M = formulation.a, formulation.b, formulation.F0M
    A, least = a / F0M, MIN_ACTIVE_FRACTION * F0M
    exp, expm1 = math.exp, math.expm1
    constant = isinstance(activation, ConstantActivation)
    steady = activation.level * F0M if constant else 0.0
    phi = activation.scalar

    def fj(t, LM):
        if load is None:
            stretch = (fixed_length if length_of_t is None else length_of_t(t)) - LM - slack
            if stretch > 0.0:
                grown = expm1(min(ft_rate * stretch, MAX_EXPONENT))
                tau, dtau = ft_scale * grown, -ft_scale * ft_rate * (grown + 1.0)
            else:
                tau = dtau = 0.0
        else:
            tau, dtau = load, 0.0
        if LM > L0M:
            lam = LM * inv_L0M
            lam2 = lam * lam
            s = lam2 - 1.0
            e = exp(min(c2 * s * s, MAX_EXPONENT))
            tau -= k_pe * lam * s * e
            dtau -= k_pe * inv_L0M * (s + 2.0 * lam2 * (1.0 + 2.0 * c2 * s * s)) * e
        d = LM - mu
        tau0 = (steady if constant else phi(t) * F0M) * exp(-d * d * inv_two_var)
        dtau0 = -2.0 * d * inv_two_var * tau0
        if scaled_a:
            den, dden = tau + A * tau0, dtau + A * dtau0
            if not (den > 0.0 and tau0 > least):
                raise StateOutOfDomain
        else:
            den, dden = tau + a, dtau
            if not den > 0.0:
                raise StateOutOfDomain
        gap = tau - tau0
        return b * gap / den, b * ((dtau - dtau0) * den - gap * dden) / (den * den)

    return fj
