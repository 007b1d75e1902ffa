"""The isotonic experiment: a constant load on the tendon (model.md §6)."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ..curves import curves_for
from ..loading import IsotonicLoading
from ..profiles import Profile, as_activation
from ..validation import check_range
from .base import Experiment, check_against_limits, check_length
from .description import ExperimentDescription, Input
from .isometric import initial_muscle_length


@dataclass(frozen=True)
class Isotonic(Experiment):
    """Constant load ``F`` [N] carried by the tendon; initial muscle length [m]; activation.

    Parameters
    ----------
    load : float
        F [N], >= 0 (0: the unloaded muscle, which shortens at the speed limit).
    initial_muscle_length : float
        LM at t = 0 [m].
    activation : float or Profile, optional
        A level in [0, 1] or a time profile (default 1).
    """

    load: float
    initial_muscle_length: float
    activation: float | Profile = 1.0

    def __post_init__(self):
        object.__setattr__(self, "load", check_range("load", self.load, 0.0, None, unit="N"))
        object.__setattr__(self, "initial_muscle_length",
                           check_length("initial_muscle_length", self.initial_muscle_length))
        as_activation(self.activation)

    def loading(self, p) -> IsotonicLoading:
        """The load, checked against the limits of ``p``, on the tendon: ``LT = LT(F)``."""
        check_against_limits("load", self.load, p, "N")
        return IsotonicLoading(self.load, curves_for(p).tendon)


def load_range(p) -> tuple[float, float]:
    """Load F [N] a slider offers: 0 to 1.25 F0M (rounded up to 10 N)."""
    return 0.0, 10.0 * math.ceil(1.25 * p.max_isometric_force / 10.0)


def load_input(default, meaning: str) -> Input:
    """A constant load F on the tendon [N]."""
    return Input("load", "F", "N", "load", meaning, "--load", "load", default, load_range, 1.0)


DESCRIPTION = ExperimentDescription(
    name="isotonic", title="Isotonic", summary="a constant load on the tendon",
    text="A constant load F hangs on the tendon, so the tendon length is fixed and the muscle "
         "shortens or stretches until it holds the load (or cannot): it moves towards an "
         "equilibrium (A) or away from the unstable one (B).",
    prescribes="a constant load F on the tendon",
    inputs=(
        load_input(lambda p: float(round(1300.0 * p.max_isometric_force / 2830.0)),
                   "constant load F carried by the tendon, >= 0"),
        initial_muscle_length(lambda p: 0.625 * p.optimal_muscle_length),
    ),
    response="muscle_length",
    load_label="load F = {load:.0f} N",
    build=lambda values, activation: Isotonic(values["load"], values["initial_muscle_length"],
                                              activation),
)
Isotonic.description = DESCRIPTION
