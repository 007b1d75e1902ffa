"""The generic experiment: a prescribed total length L(t) (model.md §6)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from ..curves import curves_for
from ..domain import input_limits
from ..loading import GenericLoading
from ..profiles import (
    ExponentialLength,
    FunctionLength,
    Profile,
    as_activation,
    as_length,
    exponential_length,
)
from ..statics import passive_equilibrium
from ..validation import check_range
from .base import MIN_LENGTH, Experiment, check_against_limits, check_length
from .description import ExperimentDescription, FileInput, Input
from .isometric import LENGTH_STEP, initial_muscle_length, total_length_range


@dataclass(frozen=True)
class Generic(Experiment):
    """Prescribed total length ``L(t)`` [m] (a profile or any callable ``t -> L``).

    Parameters
    ----------
    total_length : Profile or callable
        ``ml.exponential_length``, ``ml.sampled_length`` or any callable ``t -> L`` [m].
    activation : float or Profile, optional
        A level in [0, 1] or a time profile (default 1).
    initial_muscle_length : float, optional
        LM at t = 0 [m]; None (default): the passive equilibrium at ``L(0)`` (model.md §6).
    """

    total_length: Profile
    activation: float | Profile = 1.0
    initial_muscle_length: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "total_length", as_length(self.total_length))
        if self.initial_muscle_length is not None:
            object.__setattr__(self, "initial_muscle_length",
                               check_length("initial_muscle_length",
                                            self.initial_muscle_length))
        as_activation(self.activation)

    def loading(self, p) -> GenericLoading:
        """``FT = FT(L(t) - LM)``; ``L(t)`` checked against the limits of ``p`` (a callable as
        it is evaluated, other profiles over their whole range)."""
        profile = self.total_length
        top = input_limits(p)["total_length"]
        if isinstance(profile, FunctionLength):
            profile = profile.bounded(top, f" for {p.name} (see musclelab.domain."
                                           "input_limits)")
        elif isinstance(profile, ExponentialLength):
            check_against_limits("initial total length L0", profile.initial, p, "m",
                                 "total_length")
            check_against_limits("final total length Linf", profile.final, p, "m",
                                 "total_length")
        elif profile.value_range() is not None:  # sampled: PCHIP never exceeds its samples
            check_against_limits("largest total length sample", profile.value_range()[1], p,
                                 "m", "total_length")
        else:  # a profile of the user's own: its start (the force limit guards the rest)
            check_against_limits("total length L(0)", profile.scalar(0.0), p, "m",
                                 "total_length")
        return GenericLoading(profile, curves_for(p).tendon)

    def initial_muscle_length_for(self, p) -> float:
        """The given initial muscle length, or the passive equilibrium at ``L(0)``."""
        L0 = self.loading(p).total_length_scalar(0.0)
        top = input_limits(p)["initial_muscle_length"]
        if self.initial_muscle_length is None:
            return passive_equilibrium(L0, p)
        return check_range("initial_muscle_length", self.initial_muscle_length, MIN_LENGTH,
                           min(L0, top), unit="m", high_inclusive=L0 > top)


def _build(values, activation) -> Generic:
    length = values.get("total_length")
    if length is None:
        length = exponential_length(values["initial_total_length"],
                                    values["final_total_length"], values["rate"])
    return Generic(length, activation, values.get("initial_muscle_length"))


DESCRIPTION = ExperimentDescription(
    name="generic", title="Generic", summary="a prescribed total length L(t)",
    text="The total length is moved: L(t) = (L0 − L∞)·exp(−C·t) + L∞ (the thesis uses "
         "C = 8 1/s), or samples of L(t). The muscle starts at rest, at its passive "
         "equilibrium at L0, unless its initial length is given.",
    prescribes="the total length L(t) = (L0 − L∞)·exp(−C·t) + L∞",
    inputs=(
        Input("initial_total_length", "L0", "m", "initial total length",
              "total length at t = 0 of L(t) = (L0 - Linf) exp(-C t) + Linf",
              "--initial-total-length", "total_length",
              lambda p: p.tendon_slack_length + p.optimal_muscle_length, total_length_range,
              LENGTH_STEP),
        Input("final_total_length", "L∞", "m", "final total length",
              "total length Linf that L(t) relaxes to", "--final-total-length", "final_length",
              lambda p: p.tendon_slack_length + 0.75 * p.optimal_muscle_length,
              total_length_range, LENGTH_STEP),
        Input("rate", "C", "1/s", "rate", "how fast L(t) moves from L0 to Linf", "--rate",
              "rate", lambda p: 8.0, lambda p: (0.5, 40.0), 0.5, standard=True),
        dataclasses.replace(initial_muscle_length(lambda p: 1.3 * p.optimal_muscle_length),
                            optional="the passive equilibrium at L(0), where FT = FPE"),
    ),
    files=(FileInput("total_length", "--length-file", "length",
                     ("initial_total_length", "final_total_length", "rate"),
                     "samples of L(t) from a two-column file (t [s], L [m]), "
                     "PCHIP-interpolated"),),
    response="tendon_force",
    load_label="tendon FT(L(t) − LM) at the state's time",
    build=_build,
)
Generic.description = DESCRIPTION
