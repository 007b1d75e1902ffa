"""``movement_activation``: the soleus activation a prescribed ankle movement needs
(model.md §12, "The activation a movement needs").

The tibialis anterior follows its own law along ``L_ta(theta(t))`` (a generic experiment,
:func:`musclelab.simulate`); the equation of motion gives the soleus's tendon force, and
:func:`musclelab.required_activation` (model.md §11) the soleus's activation from it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.interpolate import CubicSpline

from ..experiments import Generic
from ..inverse import RequiredActivation, required_activation
from ..result import Result
from ..simulation import simulate
from ..validation import check_range
from .ankle import Ankle

#: A tendon force asked of the soleus below -PUSH_TOLERANCE F0M counts as a push.
PUSH_TOLERANCE = 1e-6


@dataclass(frozen=True)
class MovementActivation:
    """What a prescribed movement of the ankle needs (model.md §12).

    Parameters
    ----------
    t, angle, angular_velocity, angular_acceleration : numpy.ndarray
        Samples [s], theta [rad] and its spline's derivatives [rad/s, rad/s^2].
    tibialis : Result
        The tibialis anterior's run along ``L_ta(theta(t))``.
    soleus_force : numpy.ndarray
        The tendon force the equation of motion asks of the soleus [N] (negative: a push).
    soleus : RequiredActivation
        Its required activation (model.md §11), spans and words.
    pushing : tuple
        ``(start, end)`` spans [s] where the soleus would have to push (taken as 0 force).
    message : str
        All of it in words.
    """

    t: np.ndarray
    angle: np.ndarray
    angular_velocity: np.ndarray
    angular_acceleration: np.ndarray
    tibialis: Result
    soleus_force: np.ndarray
    soleus: RequiredActivation
    pushing: tuple
    message: str

    @property
    def ok(self) -> bool:
        """True if the soleus can make the movement with an activation in [0, 1]."""
        return self.soleus.ok and not self.pushing and self.tibialis.ok


def _spans(t, mask):
    edges = np.diff(np.concatenate([[0], mask.astype(np.int8), [0]]))
    return tuple((float(t[i]), float(t[j - 1]))
                 for i, j in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)))


def movement_activation(ankle, t, angle, tibialis_activation=0.0, *,
                        initial_tibialis_length=None) -> MovementActivation:
    """The soleus activation that moves the ankle along ``angle(t)`` while the tibialis
    anterior is activated with ``tibialis_activation`` (model.md §12).

    Parameters
    ----------
    ankle : Ankle
        The joint.
    t : array_like
        Sample times [s] from 0, strictly increasing, at least 4.
    angle : array_like
        theta on ``t`` [rad], within the joint's span; its derivatives are the not-a-knot
        cubic spline's (a smooth movement, sampled finely, gives them to the cube of the
        spacing).
    tibialis_activation : float, profile or callable
        The tibialis anterior's activation, as :func:`musclelab.simulate_joint` takes it.
    initial_tibialis_length : float, optional
        Its muscle length at t = 0 [m]; default: at rest with its tendon.

    Returns
    -------
    MovementActivation
        The soleus's required activation, the tibialis's run and the words.
    """
    if not isinstance(ankle, Ankle):
        raise ValueError(f"ankle must be an ml.Ankle, got {type(ankle).__name__}")
    t = np.asarray(t, dtype=float)
    theta = np.asarray(angle, dtype=float)
    if t.ndim != 1 or t.size < 4 or theta.shape != t.shape:
        raise ValueError(f"t and angle must be 1-d arrays of the same length, at least 4 "
                         f"samples; got shapes {t.shape} and {theta.shape}")
    if not (np.all(np.isfinite(t)) and np.all(np.isfinite(theta))):
        raise ValueError("t and angle must be finite numbers")
    if t[0] != 0.0 or not np.all(np.diff(t) > 0):
        raise ValueError(f"t must start at 0 s and increase strictly, got t[0] = {t[0]:.6g}")
    low, high = ankle.angle_span
    for value in (theta.min(), theta.max()):
        check_range("angle", float(value), low, high, unit="rad")
    spline = CubicSpline(t, theta)
    omega, alpha = spline(t, 1), spline(t, 2)

    def tibialis_length(tt):
        return ankle.tibialis_length(float(spline(tt)))

    run = simulate(Generic(tibialis_length, tibialis_activation, initial_tibialis_length),
                   ankle.tibialis, duration=float(t[-1]), samples=t.size)
    FT_ta = np.interp(t, run.t, run.tendon_force)
    torque_ta = ankle.tibialis_moment_arm_at(theta) * FT_ta
    needed = (ankle.inertia * alpha + ankle.damping * omega - ankle.passive_torque(theta)
              - ankle.gravity_torque(theta) + torque_ta)
    FT_sol = needed / ankle.soleus_moment_arm_at(theta)
    # below -PUSH_TOLERANCE F0M: a push, not the spline's rounding at a slack tendon's zero
    pushing = _spans(t, FT_sol < -PUSH_TOLERANCE * ankle.soleus.max_isometric_force)
    soleus = required_activation(ankle.soleus, t, tendon_force=np.maximum(FT_sol, 0.0),
                                 total_length=np.asarray(ankle.soleus_length(theta)))
    words = [soleus.message]
    if pushing:
        shown = ", ".join(f"{a:.3f}-{b:.3f} s" for a, b in pushing[:3])
        words.insert(0, f"The soleus would have to push ({shown}): the tibialis anterior, "
                        f"gravity and the joint already turn the foot more than the movement "
                        f"asks; there the soleus's force is taken as zero.")
    if not run.ok:
        words.insert(0, f"The tibialis anterior could not follow the movement: {run.message}")
    t_end = float(run.t[-1])
    if t_end < t[-1] - 1e-12:
        words.insert(0, f"(Only up to t = {t_end:.3f} s.)")
    return MovementActivation(t, theta, omega, alpha, run, FT_sol, soleus, pushing,
                              " ".join(words))

