"""Hill's quick release: the unit held at its length, then released to a constant load.

Hill (1950) measured the series elastic element this way: the active muscle is held isometric
at the total length ``L``; at ``release_time`` the load on the tendon becomes the constant
``load`` ``F``. The tendon is massless, so it recoils at once from ``LT(FT)`` to ``LT(F)``: the
total length steps by their difference, the step that measures the tendon's stiffness. The
muscle's length does not jump; after the release it shortens (or, for a load above the
isometric force, lengthens) at the speed its formulation gives for that load. Two phases, one
loading each (model.md §6): :class:`~musclelab.loading.IsometricLoading` until the release,
:class:`~musclelab.loading.IsotonicLoading` from it on.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..curves import curves_for
from ..loading import IsometricLoading, IsotonicLoading, Phase, PhasedLoading
from ..profiles import Profile, as_activation
from ..result import Measure
from ..validation import check_range, format_value
from .base import Experiment, check_against_limits
from .description import ExperimentDescription, Input
from .isometric import LENGTH_STEP, check_held_lengths, initial_muscle_length, total_length_range
from .isotonic import load_input


@dataclass(frozen=True)
class QuickRelease(Experiment):
    """Held at the total length ``L`` until ``release_time``, then a constant ``load``.

    Parameters
    ----------
    total_length : float
        L = LM + LT [m] while held, at least 1 um.
    initial_muscle_length : float
        LM at t = 0 [m], shorter than the total length.
    release_time : float
        t_r [s], >= 0: from it on the tendon carries ``load``; before the end of the run.
    load : float
        F [N], >= 0, after the release.
    activation : float or Profile, optional
        A level in [0, 1] or a time profile (default 1).
    """

    total_length: float
    initial_muscle_length: float
    release_time: float
    load: float
    activation: float | Profile = 1.0

    def __post_init__(self):
        check_held_lengths(self)
        object.__setattr__(self, "release_time",
                           check_range("release_time", self.release_time, 0.0, None, unit="s"))
        object.__setattr__(self, "load", check_range("load", self.load, 0.0, None, unit="N"))
        as_activation(self.activation)

    def check_duration(self, duration: float) -> None:
        """The release must come before the end of the run (else the run is isometric)."""
        if not self.release_time < duration:
            raise ValueError(
                f"release_time = {format_value(self.release_time, duration)} s is not before "
                f"the end of the run (duration = {format_value(duration, self.release_time)} "
                "s): the release would not happen; choose a release time below the duration")

    def loading(self, p) -> PhasedLoading:
        """Held (``FT = FT(L - LM)``) until the release, the load from it on; ``L`` and the
        load checked against the limits of ``p``."""
        check_against_limits("total_length", self.total_length, p, "m")
        check_against_limits("load", self.load, p, "N")
        tendon = curves_for(p).tendon
        released = Phase(self.release_time, IsotonicLoading(self.load, tendon),
                         label="release", words=f"the load on the tendon becomes "
                                                f"{self.load:.0f} N: the quick release")
        if self.release_time == 0.0:
            return PhasedLoading((Phase(0.0, released.loading),))
        return PhasedLoading((Phase(0.0, IsometricLoading(self.total_length, tendon)),
                              released))

    def measures(self, phases) -> dict:
        """The release's figures, where the run reached it: the step in total length, the
        tendon force just before and the muscle's speed just after."""
        after = [phase for phase in phases if phase.start == self.release_time
                 and phase.loading.controls == "force"]
        if not after:
            return {}
        released = after[0]
        LM = float(released.trajectory.scalar(self.release_time))
        held_tendon = self.total_length - LM  # the tendon just before the release
        tendon = released.loading.tendon
        return {
            "length_step": Measure(held_tendon - released.loading.LT, "m",
                                   "the step in total length at the release (the tendon "
                                   "recoils at once from LT(FT) to LT(F))"),
            "force_before_release": Measure(float(tendon.scalar(held_tendon)), "N",
                                            "the tendon force just before the release"),
            "release_speed": Measure(float(released.speed(self.release_time)), "m/s",
                                     "the muscle's speed just after the release, under the "
                                     "load F"),
        }


def _build(values, activation) -> QuickRelease:
    return QuickRelease(values["total_length"], values["initial_muscle_length"],
                        values["release_time"], values["load"], activation)


DESCRIPTION = ExperimentDescription(
    name="quick_release", title="Quick release", summary="held, then released to a load",
    text="Hill's quick release: the active muscle is held at the total length L; at the "
         "release time the load on the tendon becomes F. The tendon recoils at once from "
         "LT(FT) to LT(F): the total length steps (Hill's measure of the series elastic "
         "element), then the muscle shortens, or lengthens under a load above its isometric "
         "force, at the speed the law gives for the load.",
    prescribes="the total length L until the release time t_r, then a constant load F",
    inputs=(
        Input("total_length", "L", "m", "total length",
              "total length L = LM + LT of muscle plus tendon, held until the release",
              "--total-length", "total_length",
              lambda p: round(p.tendon_length_at_max_force + p.optimal_muscle_length, 4),
              total_length_range, LENGTH_STEP),
        initial_muscle_length(lambda p: p.optimal_muscle_length,
                              "muscle length LM at t = 0, shorter than the total length"),
        Input("release_time", "t_r", "s", "release time",
              "when the load on the tendon becomes F", "--release-time", "release_time",
              lambda p: 0.3, lambda p: (0.0, 1.0), 0.01),
        load_input(lambda p: float(round(0.3 * p.max_isometric_force)),
                   "the constant load F on the tendon after the release, >= 0"),
    ),
    response="muscle_length",
    load_label="tendon FT(L − LM) until the release, then F = {load:.0f} N",
    build=_build,
    panels=("force_velocity",),
)
QuickRelease.description = DESCRIPTION
