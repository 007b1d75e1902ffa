"""``Ankle``: the soleus and the tibialis anterior on a hinge (model.md §12).

A frozen dataclass of the joint's geometry and mechanics, SI units and radians, every default
with its source in model.md §12's table. Its methods are the joint's kinematics (each muscle's
total length and moment arm at an angle) and its passive torques (the range of motion's end,
gravity on the foot), vectorised.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from ..parameters import MuscleParameters, soleus, tibialis_anterior
from ..validation import check_range

#: Winter (2009), Table 4.1: the foot's mass as a fraction of the body's, its centre of mass
#: and radius of gyration (about the centre of mass) as fractions of the foot segment.
WINTER_FOOT = {"mass": 0.0145, "com": 0.5, "gyration": 0.475}
#: The body and foot segment model.md §12's defaults are computed for.
BODY_MASS, FOOT_SEGMENT = 70.0, 0.15  # kg, m


def winter_foot(body_mass: float = BODY_MASS, segment: float = FOOT_SEGMENT):
    """The foot's mass [kg], centre-of-mass distance from the ankle [m] and moment of inertia
    about the ankle [kg m^2] from Winter's proportions (model.md §12): ``I = m (k^2 + d^2)``."""
    mass = WINTER_FOOT["mass"] * body_mass
    com = WINTER_FOOT["com"] * segment
    gyration = WINTER_FOOT["gyration"] * segment
    return mass, com, mass * (gyration**2 + com**2)


_MASS, _COM, _INERTIA = winter_foot()
#: The largest moment arm, distance and inertia the checks accept: far beyond any human ankle,
#: but bounded so that a typo is refused.
MAX_ARM, MAX_DISTANCE, MAX_INERTIA = 0.5, 1.0, 10.0


@dataclass(frozen=True)
class Ankle:
    """Two muscle–tendon units on a hinge: the soleus (plantarflexor) and the tibialis anterior
    (dorsiflexor), model.md §12. Angles in rad, plantarflexion positive; SI units.

    Parameters
    ----------
    soleus, tibialis : MuscleParameters
        The two units (default ``ml.soleus()`` and ``ml.tibialis_anterior()``).
    soleus_moment_arm, tibialis_moment_arm : float
        r0 [m] at ``theta = 0``: 0.05 and 0.04 (Maganaris et al. 1998, 1999).
    soleus_moment_arm_slope, tibialis_moment_arm_slope : float
        r1 [m/rad], ``r(theta) = r0 + r1 theta`` (default 0: constant arms).
    soleus_neutral_length, tibialis_neutral_length : float or None
        Each unit's total length at ``theta = 0`` [m]; None: ``L0M + LsT`` of its set.
    foot_mass, foot_com_distance, inertia : float
        m_f [kg], d [m] and I [kg m^2] about the joint (Winter 2009, 70 kg, 0.15 m foot).
    gravity : float
        g [m/s^2]; 0 switches gravity off.
    damping : float
        c [N m s/rad], the joint's own viscous damping.
    range_of_motion : tuple of float
        (theta_min, theta_max) [rad], default (-20 deg, 50 deg).
    limit_torque, limit_width : float
        k_p [N m] and w [rad] of the passive torque beyond the range (model.md §12).

    Examples
    --------
    >>> import musclelab as ml
    >>> ankle = ml.Ankle()
    >>> round(ankle.soleus_length(0.0), 4), round(ankle.tibialis_length(0.0), 4)
    (0.423, 0.3406)
    >>> round(float(ankle.gravity_torque(0.0)), 3)
    0.747
    """

    soleus: MuscleParameters = field(default_factory=soleus)
    tibialis: MuscleParameters = field(default_factory=tibialis_anterior)
    soleus_moment_arm: float = 0.05
    tibialis_moment_arm: float = 0.04
    soleus_moment_arm_slope: float = 0.0
    tibialis_moment_arm_slope: float = 0.0
    soleus_neutral_length: float | None = None
    tibialis_neutral_length: float | None = None
    foot_mass: float = _MASS
    foot_com_distance: float = _COM
    inertia: float = _INERTIA
    gravity: float = 9.81
    damping: float = 0.1
    range_of_motion: tuple[float, float] = (math.radians(-20.0), math.radians(50.0))
    limit_torque: float = 1.0
    limit_width: float = math.radians(5.0)

    def __post_init__(self):
        for name in ("soleus", "tibialis"):
            value = getattr(self, name)
            if not isinstance(value, MuscleParameters):
                raise ValueError(f"{name} must be a MuscleParameters (e.g. ml.{name}() or a "
                                 f"preset), got {type(value).__name__}")
        checks = {
            "soleus_moment_arm": (1e-4, MAX_ARM, "m"),
            "tibialis_moment_arm": (1e-4, MAX_ARM, "m"),
            "soleus_moment_arm_slope": (-MAX_ARM, MAX_ARM, "m/rad"),
            "tibialis_moment_arm_slope": (-MAX_ARM, MAX_ARM, "m/rad"),
            "foot_mass": (0.0, 100.0, "kg"),
            "foot_com_distance": (0.0, MAX_DISTANCE, "m"),
            "inertia": (1e-5, MAX_INERTIA, "kg m^2"),
            "gravity": (0.0, 100.0, "m/s^2"),
            "damping": (0.0, 1e3, "N m s/rad"),
            "limit_torque": (1e-3, 1e3, "N m"),
            "limit_width": (math.radians(0.1), math.radians(45.0), "rad"),
        }
        for name, (low, high, unit) in checks.items():
            object.__setattr__(self, name, check_range(name, getattr(self, name), low, high,
                                                       unit=unit))
        rom = self.range_of_motion
        if not isinstance(rom, (tuple, list)) or len(rom) != 2:
            raise ValueError(f"range_of_motion must be a pair (theta_min, theta_max) in rad, "
                             f"got {rom!r}")
        low = check_range("range_of_motion[0] (theta_min)", rom[0], -math.pi / 2, 0.0,
                          unit="rad")
        high = check_range("range_of_motion[1] (theta_max)", rom[1], 0.0, math.pi / 2,
                           unit="rad")
        object.__setattr__(self, "range_of_motion", (low, high))
        for name, p in (("soleus_neutral_length", self.soleus),
                        ("tibialis_neutral_length", self.tibialis)):
            value = getattr(self, name)
            if value is None:
                value = p.resting_muscle_length + p.tendon_slack_length
            object.__setattr__(self, name, check_range(name, value, 1e-3, 2.0, unit="m"))
        # every unit's total length stays positive within the range and its margins
        for theta in self.angle_span:
            for name, length in (("soleus", self.soleus_length(theta)),
                                 ("tibialis anterior", self.tibialis_length(theta))):
                if not length > 0.0:
                    raise ValueError(
                        f"the {name}'s total length would be {float(length):.4g} m at "
                        f"{math.degrees(theta):.1f} deg: moment arms and neutral lengths must "
                        f"keep it positive over the range of motion and 45 deg beyond")

    def replace(self, **changes) -> Ankle:
        """A copy with ``changes`` (checked as on construction)."""
        return dataclasses.replace(self, **changes)

    # --- kinematics (model.md §12) ----------------------------------------------------------
    @property
    def angle_span(self) -> tuple[float, float]:
        """The angles the joint can be at [rad]: the range of motion and 45 deg beyond it (the
        passive torque there exceeds any muscle's)."""
        low, high = self.range_of_motion
        return low - math.pi / 4, high + math.pi / 4

    def soleus_moment_arm_at(self, theta):
        """r_sol(theta) = r0 + r1 theta [m]."""
        return self.soleus_moment_arm + self.soleus_moment_arm_slope * _angle(theta)

    def tibialis_moment_arm_at(self, theta):
        """r_ta(theta) = r0 + r1 theta [m]."""
        return self.tibialis_moment_arm + self.tibialis_moment_arm_slope * _angle(theta)

    def soleus_length(self, theta):
        """L_sol(theta) = L_sol,0 - (r0 theta + r1 theta^2 / 2) [m]."""
        theta = _angle(theta)
        return self.soleus_neutral_length - theta * (
            self.soleus_moment_arm + 0.5 * self.soleus_moment_arm_slope * theta)

    def tibialis_length(self, theta):
        """L_ta(theta) = L_ta,0 + (r0 theta + r1 theta^2 / 2) [m]."""
        theta = _angle(theta)
        return self.tibialis_neutral_length + theta * (
            self.tibialis_moment_arm + 0.5 * self.tibialis_moment_arm_slope * theta)

    def angle_of_soleus_length(self, length):
        """The angle at which the soleus's total length is ``length`` (inverse of
        :meth:`soleus_length`; with a slope, the root nearest the neutral angle)."""
        return _angle_of(self.soleus_neutral_length - np.asarray(length, dtype=float),
                         self.soleus_moment_arm, self.soleus_moment_arm_slope)

    def angle_of_tibialis_length(self, length):
        """The angle at which the tibialis's total length is ``length``."""
        return _angle_of(np.asarray(length, dtype=float) - self.tibialis_neutral_length,
                         self.tibialis_moment_arm, self.tibialis_moment_arm_slope)

    # --- passive torques --------------------------------------------------------------------
    def passive_torque(self, theta):
        """tau_p(theta) [N m]: zero inside the range of motion, exponential beyond it."""
        theta = np.asarray(theta, dtype=float)
        low, high = self.range_of_motion
        k, w = self.limit_torque, self.limit_width
        with np.errstate(over="ignore"):
            beyond = -k * np.expm1(np.maximum(theta - high, 0.0) / w)
            below = k * np.expm1(np.maximum(low - theta, 0.0) / w)
        return beyond + below

    def gravity_torque(self, theta):
        """tau_g(theta) = m_f g d cos(theta) [N m] (toes down: plantarflexion)."""
        return self.foot_mass * self.gravity * self.foot_com_distance * np.cos(theta)


def _angle(theta):
    """A float as it is (the integrator's fast path), anything else as a float array."""
    return theta if isinstance(theta, float) else np.asarray(theta, dtype=float)


def _angle_of(excursion, r0, r1):
    """theta with ``r0 theta + r1 theta^2 / 2 = excursion`` (the root through 0)."""
    if r1 == 0.0:
        return excursion / r0
    disc = r0 * r0 + 2.0 * r1 * excursion
    with np.errstate(invalid="ignore"):
        # (sqrt(disc) - r0) / r1 written without cancellation
        return np.where(disc >= 0.0, 2.0 * excursion / (r0 + np.sqrt(np.maximum(disc, 0.0))),
                        np.nan)
