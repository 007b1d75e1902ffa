"""What the Ankle lab shows for one setting: the run, the postures, the torque–angle plane and
the line of activation pairs that hold the posture the run settles at (model.md §12)."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

import musclelab as ml

#: Samples of a live run (the figures' resolution; the integrator's steps do not depend on it).
LIVE_SAMPLES = 301
#: A run "comes to rest at" a posture when its final angle is this close to it [deg] and the
#: foot turns slower than REST_SPEED_DEG [deg/s].
AT_POSTURE_DEG, REST_SPEED_DEG = 1.0, 5.0
#: The events the status line names (the parallel elements' are in the run's events).
SAID_EVENTS = ("tendon_slack", "tendon_taut", "speed_limit_reached", "range_end_reached",
               "domain_reached", "force_limit_reached")


@dataclass(frozen=True)
class AnkleSetting:
    """One setting of the lab: each muscle's activation (a level, and the time of its step
    from 0, or None for a constant), gravity on or off, the starting angle [deg] and the
    simulated time [s]."""

    soleus_level: float = 0.3
    tibialis_level: float = 0.1
    soleus_step: float | None = None
    tibialis_step: float | None = None
    gravity: bool = True
    initial_angle_deg: float = 0.0
    duration: float = 1.0

    def activation(self, level: float, step: float | None):
        return level if step is None else ml.step_activation(step, level)

    def describe(self) -> str:
        """The setting in words (the status line's first line)."""
        def one(name, level, step):
            return f"{name} φ = {level:.2f}" if step is None else \
                f"{name} φ: step to {level:.2f} at {step:.2f} s"
        return (f"Ankle: {one('soleus', self.soleus_level, self.soleus_step)}, "
                f"{one('tibialis', self.tibialis_level, self.tibialis_step)}, start "
                f"{self.initial_angle_deg:.0f}°, gravity {'on' if self.gravity else 'off'}")


@dataclass(frozen=True)
class AnkleSnapshot:
    """A setting computed: the run, the postures and plane at the final activations, the
    posture the run ends at (or None) and the line of pairs that hold its angle."""

    setting: AnkleSetting
    ankle: ml.Ankle
    run: ml.JointResult
    postures: list
    curves: ml.TorqueCurves
    settled: ml.Posture | None
    holding: ml.HoldingLine

    @property
    def final_activations(self) -> tuple[float, float]:
        return (float(self.run.soleus.activation[-1]), float(self.run.tibialis.activation[-1]))

    def status_text(self) -> tuple[str, str]:
        """(level, words) for the status line."""
        run = self.run
        end = math.degrees(float(run.angle[-1]))
        said = [e.description for e in run.events if e.name in SAID_EVENTS]
        events = "; ".join(said[:3])
        if not run.ok:
            return "warning", f"{run.message} {events}".strip()
        if self.settled is not None:
            p = self.settled
            words = (f"The foot comes to rest at {math.degrees(p.angle):.1f}° "
                     f"({'plantarflexion' if p.angle > 0 else 'dorsiflexion'}), a "
                     f"{p.kind} posture: soleus {p.soleus_force:.0f} N, tibialis anterior "
                     f"{p.tibialis_force:.0f} N.")
        else:
            words = (f"After {run.t[-1]:.2f} s the foot is at {end:.1f}° and still moving "
                     f"({math.degrees(float(run.angular_velocity[-1])):.0f}°/s).")
        return "ok", f"{words} {self.holding.message}" + (f" Events: {events}." if events
                                                           else "")


def run_setting(setting: AnkleSetting, samples: int = LIVE_SAMPLES):
    """The joint and its run for ``setting`` (raises ValueError in words for a bad one): what
    the lab's first block draws."""
    ankle = ml.Ankle(gravity=9.81 if setting.gravity else 0.0)
    soleus = setting.activation(setting.soleus_level, setting.soleus_step)
    tibialis = setting.activation(setting.tibialis_level, setting.tibialis_step)
    run = ml.simulate_joint(ankle, soleus, tibialis, duration=setting.duration,
                            samples=samples,
                            initial_angle=math.radians(setting.initial_angle_deg))
    return ankle, run


def complete(setting: AnkleSetting, ankle, run) -> AnkleSnapshot:
    """The statics of a run: the postures and the plane at its final activations, the posture
    it comes to rest at, the line that holds it (the lab's second block)."""
    phi_s, phi_t = float(run.soleus.activation[-1]), float(run.tibialis.activation[-1])
    postures = ml.static_postures(ankle, phi_s, phi_t)
    curves = ml.torque_curves(ankle, phi_s, phi_t)
    end = float(run.angle[-1])
    near = [p for p in postures if abs(math.degrees(p.angle - end)) <= AT_POSTURE_DEG]
    settled = min(near, key=lambda p: abs(p.angle - end)) if near and run.ok and \
        abs(float(run.angular_velocity[-1])) < math.radians(REST_SPEED_DEG) else None
    angle = settled.angle if settled is not None else float(np.clip(end, *ankle.angle_span))
    holding = ml.holding_activations(ankle, angle, points=120)
    return AnkleSnapshot(setting, ankle, run, postures, curves, settled, holding)


def take_ankle(setting: AnkleSetting, samples: int = LIVE_SAMPLES) -> AnkleSnapshot:
    """Compute the snapshot of ``setting`` (raises ValueError in words for a bad one)."""
    return complete(setting, *run_setting(setting, samples))
