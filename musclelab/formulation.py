"""What a muscle formulation provides, and the three that musclelab has (model.md §5, §9).

:func:`musclelab.simulate`, :func:`musclelab.equilibria`, :func:`musclelab.compare` and the
dashboard use a formulation only through :class:`Formulation`; a formulation that implements it
works everywhere the evolution law does. All of them share the parameter set's curves
(:func:`~musclelab.curves.curves_for`), so the only difference between them is the
formulation itself.

========================  ===========================================================
``"evolution"``           the evolution law (model.md §5), the default everywhere
``"elastic_hill"``        classic Hill with an elastic tendon (OpenSim's equilibrium muscle)
``"rigid_hill"``          classic Hill with a tendon rigid in speed (AnyBody's 3-element muscle)
========================  ===========================================================

:class:`OdeFormulation` is the shared base of the formulations whose state, the muscle
length, follows an ODE ``dLM/dt = f(t, LM)``: it integrates it (:mod:`.integrator`), with the
tendon-force limit of :mod:`.domain` as a stop.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from typing import Protocol, runtime_checkable

import numpy as np

from .curves import MAX_EXPONENT, curves_for
from .domain import (
    MIN_ACTIVE_FRACTION,
    ModelDomainError,
    StateOutOfDomain,
    force_limit,
    force_limit_message,
    zero_length_message,
)
from .integrator import Trajectory, integrate
from .profiles import ConstantActivation

#: Integrator tolerances: every muscle length within 2e-6 m of an rtol = 1e-11 solve on every
#: in-range setting (tests/test_accuracy.py, tests/test_properties.py), with room to spare.
RTOL, ATOL = 1e-7, 1e-10

NAMES = ("evolution", "elastic_hill", "rigid_hill")
#: An available force below this fraction of F0M counts as none for the virtual activation.
NO_FORCE = 1e-12


@runtime_checkable
class Formulation(Protocol):
    """A muscle model on one parameter set, whose state is the muscle length ``LM`` [m]."""

    #: registry key ("evolution", ...) and words for a student ("evolution law", ...)
    name: str
    title: str
    parameters: object
    curves: object
    #: maximum contraction speed [m/s] (the speed-limit events refer to it)
    vmax: float
    #: False where equilibria (model.md §7) mean nothing for the formulation
    has_equilibria: bool

    def check_start(self, loading, activation, LM0: float) -> None:
        """Raise :class:`~musclelab.ModelDomainError` (in words) for a start outside the
        formulation's domain."""

    def solve(self, loading, activation, LM0: float, duration: float,
              times: np.ndarray) -> Trajectory:
        """The muscle length over ``[0, duration]`` (``times``: the sample times asked for)."""

    def speed_function(self, loading, activation, traj) -> Callable[[float], float]:
        """The contraction speed at one time along ``traj`` (for locating speed events)."""

    def stop_message(self, loading, activation, traj) -> str:
        """Why ``traj`` stopped before its end, in words."""

    def outputs(self, t: np.ndarray, LM: np.ndarray, loading, activation) -> dict:
        """Every :data:`~musclelab.result.COLUMNS` array except ``t`` at the samples."""

    def steady_muscle_force(self, LM, level: float):
        """Muscle force at zero speed, ``FPE(LM) + phi F0M fL(LM)`` (model.md §7)."""


class OdeFormulation:
    """Shared base of the formulations with ``dLM/dt = f(t, LM)``.

    Subclasses give ``rhs``, ``jacobian`` (``df/dLM``), ``domain_margin`` (positive inside
    the domain), ``domain_message`` and the ``outputs`` that differ.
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
        #: kinks of the right-hand side in the muscle length alone: g(t, LM) = LM - L0M
        L0M = p.resting_muscle_length
        self.kinks = (lambda t, LM: LM - L0M,)
        self.kink_names = ("parallel",)

    def __repr__(self):
        return f"{type(self).__name__}({self.parameters.name!r})"

    # --- hooks ----------------------------------------------------------------------------
    def rhs(self, loading, activation):
        raise NotImplementedError

    def jacobian(self, loading, activation):
        raise NotImplementedError

    def domain_margin(self, loading, activation, t: float, LM: float) -> float:
        raise NotImplementedError

    def domain_message(self, loading, activation, LM: float, t: float, at_start: bool) -> str:
        raise NotImplementedError

    # --- the protocol ---------------------------------------------------------------------
    def check_start(self, loading, activation, LM0: float) -> None:
        p = self.parameters
        FT = loading.tendon_force_scalar(0.0, LM0)
        if FT > force_limit(p):
            raise ModelDomainError(force_limit_message(p, FT, 0.0, at_start=True))
        if not self.domain_margin(loading, activation, 0.0, LM0) > 0.0:
            raise ModelDomainError(self.domain_message(loading, activation, LM0, 0.0, True))

    def solve(self, loading, activation, LM0: float, duration: float, times=None) -> Trajectory:
        # physical stops: the muscle length reaching 0; a tendon force reaching the limit
        stops = (lambda t, LM: -LM,)
        if loading.controls == "length":
            # FT(L - LM) reaches the limit where the tendon reaches its length at the limit
            stretched = float(loading.tendon.length(force_limit(self.parameters)))
            total_length = loading.total_length_scalar
            stops += (lambda t, LM: total_length(t) - LM - stretched,)
        traj = integrate(
            self.rhs(loading, activation), 0.0, LM0, duration, rtol=RTOL, atol=ATOL,
            jac=self.jacobian(loading, activation), kinks=loading.kinks + self.kinks,
            breakpoints=tuple(activation.breakpoints) + tuple(loading.breakpoints),
            stops=stops,
        )
        traj.kink_names = loading.kink_names + self.kink_names
        return traj

    def speed_function(self, loading, activation, traj):
        f = self.rhs(loading, activation)
        return lambda t: f(t, traj.scalar(t))

    def stop_message(self, loading, activation, traj) -> str:
        p = self.parameters
        if traj.reason == "stop" and traj.stop_index == 0:
            return zero_length_message(self.title, traj.t_end)
        if traj.reason == "stop":
            FT = loading.tendon_force_scalar(traj.t_end, traj.y_end)
            return force_limit_message(p, FT, traj.t_end, at_start=False)
        if traj.reason == "max_steps":
            return ("The simulation needed too many steps and was stopped at "
                    f"t = {traj.t_end:.3f} s.")
        # no step of the integrator stays inside the domain: the state is at its edge
        try:
            return "Stopped. " + self.domain_message(loading, activation, traj.y_end,
                                                     traj.t_end, False)
        except (ValueError, OverflowError):
            return (f"Stopped at t = {traj.t_end:.3f} s: the state left the domain of the "
                    f"{self.title} (no step of the integrator stays inside it).")

    def steady_muscle_force(self, LM, level: float):
        return self.curves.parallel(LM) + level * self.F0M * self.curves.force_length(LM)

    # --- shared outputs -------------------------------------------------------------------
    def _outputs(self, t, LM, loading, activation, v, FCE) -> dict:
        """The output columns from the speed ``v`` and contractile force ``FCE``."""
        c = self.curves
        FT = loading.tendon_force(t, LM)
        FPE = c.parallel(LM)
        FM = FPE + FCE
        # virtual activation FT/FM; where the muscle delivers (almost) nothing, FM below
        # NO_FORCE F0M, it is inf if the tendon carries force and 0 if not (result.Result)
        some = FM > NO_FORCE * self.F0M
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
            "activation": activation(t),
            "virtual_activation": virtual,
        }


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
            tau = ft_scale * expm1(min(ft_rate * stretch, MAX_EXPONENT)) if stretch > 0.0 \
                else 0.0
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


@functools.cache
def _classes() -> dict:
    from .evolution_law import EvolutionLaw
    from .hill import ElasticHill, RigidHill

    return {"evolution": EvolutionLaw, "elastic_hill": ElasticHill, "rigid_hill": RigidHill}


def formulation_class(model):
    """The class of ``model``: one of :data:`NAMES`, or a formulation class itself."""
    if isinstance(model, str):
        try:
            return _classes()[model]
        except KeyError:
            raise ValueError(f"model must be one of {', '.join(repr(n) for n in NAMES)} or a "
                             f"formulation class; got {model!r}") from None
    if isinstance(model, type):
        return model
    raise ValueError(f"model must be one of {', '.join(repr(n) for n in NAMES)} or a "
                     f"formulation class; got {model!r}")


def get_formulation(model, parameters):
    """``model`` (a name or a class) built for ``parameters``."""
    cls = formulation_class(model)
    law = cls(parameters)
    if cls not in _classes().values() and not isinstance(law, Formulation):
        raise ValueError(f"{type(law).__name__} does not implement the Formulation protocol "
                         "(musclelab.formulation.Formulation)")
    return law
