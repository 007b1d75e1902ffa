"""The isometric experiment: the total length held fixed (model.md §6)."""

from __future__ import annotations

from dataclasses import dataclass

from ..curves import curves_for
from ..loading import IsometricLoading
from ..profiles import Profile, as_activation
from ..validation import check_range
from .base import Experiment, check_against_limits, check_length
from .description import ExperimentDescription, Input


@dataclass(frozen=True)
class Isometric(Experiment):
    """Total length ``L`` held constant [m]; initial muscle length [m]; activation.

    Parameters
    ----------
    total_length : float
        L = LM + LT [m], at least 1 um.
    initial_muscle_length : float
        LM at t = 0 [m], shorter than the total length.
    activation : float or Profile, optional
        A level in [0, 1] or a time profile (default 1).
    """

    total_length: float
    initial_muscle_length: float
    activation: float | Profile = 1.0

    def __post_init__(self):
        check_held_lengths(self)
        as_activation(self.activation)  # raises ValueError for a bad activation

    def loading(self, p) -> IsometricLoading:
        """``FT = FT(L - LM)`` with ``L`` checked against the limits of ``p``."""
        check_against_limits("total_length", self.total_length, p, "m")
        return IsometricLoading(self.total_length, curves_for(p).tendon)


def check_held_lengths(experiment) -> None:
    """Check (and store as floats) a held experiment's ``total_length``, at least 1 um, and
    its ``initial_muscle_length``, between 0 and it (the isometric one's, the quick
    release's)."""
    L = check_length("total_length", experiment.total_length)
    LM0 = check_range("initial_muscle_length", experiment.initial_muscle_length, 0.0, L,
                      unit="m", low_inclusive=False, high_inclusive=False)
    object.__setattr__(experiment, "total_length", L)
    object.__setattr__(experiment, "initial_muscle_length", LM0)


def total_length_range(p) -> tuple[float, float]:
    """Total length L [m] a slider offers: from a tendon slack down to LM_min, up to
    L0T + LM_max."""
    return (p.tendon_slack_length + p.min_muscle_length,
            p.tendon_length_at_max_force + p.max_muscle_length)


def muscle_length_range(p) -> tuple[float, float]:
    """Initial muscle length [m] a slider offers: 0.75 LM_min to a little beyond LM_max (the
    singular region)."""
    span = p.max_muscle_length - p.min_muscle_length
    return 0.75 * p.min_muscle_length, p.max_muscle_length + 0.1 * span


#: A slider's step for a length [m]: a tenth of a millimetre.
LENGTH_STEP = 1e-4


def initial_muscle_length(default, meaning: str = "muscle length LM at t = 0") -> Input:
    """The initial muscle length LM0, an input of every experiment that starts at rest."""
    return Input("initial_muscle_length", "LM0", "m", "initial muscle length", meaning,
                 "--initial-length", "initial_length", default, muscle_length_range,
                 LENGTH_STEP, start=True)


DESCRIPTION = ExperimentDescription(
    name="isometric", title="Isometric", summary="total length held fixed",
    text="The total length L = LM + LT of muscle and tendon is held fixed; the activated "
         "muscle shortens and stretches the tendon until the forces balance.",
    prescribes="the total length L = LM + LT",
    inputs=(
        Input("total_length", "L", "m", "total length",
              "total length L = LM + LT of muscle plus tendon, held fixed", "--total-length",
              "total_length", lambda p: p.tendon_slack_length + 0.8 * p.optimal_muscle_length,
              total_length_range, LENGTH_STEP),
        initial_muscle_length(lambda p: 1.3 * p.optimal_muscle_length,
                              "muscle length LM at t = 0, shorter than the total length"),
    ),
    response="tendon_force",
    load_label="tendon FT(L − LM)",
    build=lambda values, activation: Isometric(values["total_length"],
                                               values["initial_muscle_length"], activation),
)
Isometric.description = DESCRIPTION
