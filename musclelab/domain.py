"""Where the formulations are valid, and what a student is told when a setting leaves it.

One module for every domain rule (model.md §5 and §9), so that the words are written once:

* the **singular region** of the evolution law: ``tau + a <= 0`` (model.md §5);
* the **activation guard** of the classic Hill model with an elastic tendon: its inverted
  force–velocity relation divides by ``tau + a phi fL``, which vanishes as ``phi fL -> 0``;
* the **eccentric limit** of the classic rigid-tendon Hill model: its muscle speed is
  ``dL/dt``, and Hill's hyperbola has no finite force once it reaches ``b``;
* the **force limit** of every formulation: a tendon force beyond ``FORCE_LIMIT_FACTOR``
  F0M (10, the largest load the inputs accept) is a state no real tendon survives, so a run
  that gets there stops and says so.

* the **input limits**: the largest loads and lengths the inputs accept for a parameter set
  (:func:`input_limits`).

A start outside the domain raises :class:`ModelDomainError`; a run that leaves it mid-way
returns ``ok=False`` with the samples so far and one of these messages.
"""

from __future__ import annotations

import functools
from types import MappingProxyType

from .curves import curves_for
from .roots import brentq

#: Tendon forces above this multiple of F0M stop a run (loads above it are refused at input).
FORCE_LIMIT_FACTOR = 10.0


class ModelDomainError(ValueError):
    """The setting lies outside the formulation's domain at the start (model.md §5): in the
    singular region of the evolution law (``tau + a <= 0``), beyond the force limit, or where a
    classic Hill model has no speed. The message says what to change."""


class StateOutOfDomain(Exception):
    """Raised by a right-hand side whose state is outside the formulation's domain."""


@functools.lru_cache(maxsize=64)
def input_limits(p) -> MappingProxyType:
    """Largest inputs the model is meant for, for parameter set ``p`` (SI units).

    ``load``: 10 F0M (the force limit). ``total_length``: 2 LM_max plus the tendon length at
    10 F0M. ``initial_muscle_length``: 2 LM_max. Beyond them the curves are far outside the
    range they were fitted for (and forces grow like exp(exp(.)) towards overflow).
    """
    max_force = FORCE_LIMIT_FACTOR * p.max_isometric_force
    return MappingProxyType({  # cached per parameter set, so read-only
        "load": max_force,
        "total_length": 2.0 * p.max_muscle_length + float(curves_for(p).tendon.length(max_force)),
        "initial_muscle_length": 2.0 * p.max_muscle_length,
    })


def force_limit(p) -> float:
    """The largest tendon force a run may reach, ``FORCE_LIMIT_FACTOR F0M`` [N]."""
    return FORCE_LIMIT_FACTOR * p.max_isometric_force


def force_limit_message(p, force: float, t: float, at_start: bool) -> str:
    """Why a run starting at, or arriving at, tendon force ``force`` [N] is not computed on."""
    limit = force_limit(p)
    if at_start:
        return (f"At the start the tendon would carry {force:.4g} N, more than "
                f"{FORCE_LIMIT_FACTOR:g} times the muscle's maximum isometric force "
                f"({limit:.4g} N). No real tendon survives such a load, and the model is not "
                "meant for it. Shorten the total length or lengthen the initial muscle length "
                "(the tendon is stretched too far).")
    return (f"Stopped at t = {t:.3f} s: the tendon force reached {limit:.4g} N, "
            f"{FORCE_LIMIT_FACTOR:g} times the muscle's maximum isometric force. No real "
            "tendon survives such a load, and the model is not meant for it. Shorten the total "
            "length, or make its change slower or smaller.")


def zero_tendon_length_message(muscle_length: float, t: float) -> str:
    """Why a run whose prescribed total length fell to the muscle's length [m] stops."""
    return (f"Stopped at t = {t:.3f} s: the prescribed total length fell to the muscle's own "
            f"length ({muscle_length * 1e3:.1f} mm): the tendon's length would reach 0 mm, "
            "which no tendon can have. Keep the total length longer than the muscle (a total "
            "length below the tendon's slack length already leaves the tendon slack).")


def zero_length_message(title: str, t: float) -> str:
    """Why a run whose muscle length reached zero stops."""
    return (f"Stopped at t = {t:.3f} s: the muscle length reached 0 mm, which no muscle can "
            f"reach; the {title} gives no state beyond it. (With a slack tendon and a slack "
            "parallel element the classic Hill model shortens at -vmax whatever its length, "
            "where the evolution law slows down as the active force fades.) Lengthen the total "
            "length so that the tendon takes up the slack, or lower the activation.")


# --- the evolution law: the singular region (model.md §5) --------------------------------

def singular_margin(curves, a: float, loading, t: float, LM: float) -> float:
    """``tau + a`` in N at ``(t, LM)``: the evolution law is valid where it is positive."""
    return loading.tendon_force_scalar(t, LM) - curves.parallel.scalar(LM) + a


def singular_length(curves, a: float, loading, t: float = 0.0) -> float | None:
    """The muscle length above which ``tau + a <= 0`` at time ``t`` (None if none below
    10 L0M)."""
    lo = curves.parallel.resting_length
    hi = 10.0 * lo

    def margin(LM):
        try:
            return singular_margin(curves, a, loading, t, LM)
        except OverflowError:
            return -1e300

    if margin(lo) <= 0.0:
        return lo
    if margin(hi) > 0.0:
        return None
    return brentq(margin, lo, hi, xtol=1e-12)


def singular_region_message(p, curves, loading, LM: float, t: float, at_start: bool) -> str:
    """Plain-words explanation of the singular region, with the limit and what to change."""
    FPE = curves.parallel.scalar(LM)
    FT = loading.tendon_force_scalar(t, LM)
    limit = singular_length(curves, p.hill_a, loading, t)
    where = "The start" if at_start else f"At t = {t:.3f} s the state"
    text = (
        f"{where} is in the singular region of the model: at a muscle length of "
        f"{LM * 1e3:.1f} mm the parallel element pulls with {FPE:.4g} N while the tendon "
        f"carries only {FT:.4g} N, so the active force tau = FT - FPE is at or below -a = "
        f"{-p.hill_a:.0f} N and the evolution law gives no physical speed."
    )
    if limit is not None:
        text += f" Keep the muscle length below {limit * 1e3:.1f} mm"
        if at_start:
            text += (" (lower the initial muscle length, or give the tendon more load or a "
                     "longer total length).")
        else:
            text += " (give the tendon more load or a longer total length)."
    return text


# --- classic Hill, elastic tendon: the activation guard (model.md §9) ---------------------

#: The elastic-tendon Hill model needs at least this fraction of F0M of active force
#: (phi fL >= MIN_ACTIVE_FRACTION): as phi fL -> 0 its speed swings between -vmax and +b within
#: a vanishing change of the tendon force (1e-12 m of tendon stretch at phi fL ~ 1e-13), which
#: no integrator follows and no muscle means.
MIN_ACTIVE_FRACTION = 1e-6


def activation_margin(curves, a: float, loading, activation, t: float, LM: float) -> float:
    """``min(tau + a phi fL, a (phi fL - MIN_ACTIVE_FRACTION))`` in N: the elastic-tendon Hill
    model has a speed where it is positive. Its speed ``b (tau - tau0) / (tau + a phi fL)``
    needs a positive denominator, and at ``phi fL = 0`` (no active force) the balance
    ``FT = FPE + 0 * fV(v)`` holds for no speed or for any: the relation says nothing about the
    speed; below MIN_ACTIVE_FRACTION it says nothing a muscle or an integrator can use."""
    tau = loading.tendon_force_scalar(t, LM) - curves.parallel.scalar(LM)
    level = activation.scalar(t) * curves.force_length.scalar(LM)
    return min(tau + a * level, a * (level - MIN_ACTIVE_FRACTION))


def activation_guard_message(p, curves, loading, activation, LM: float, t: float,
                             at_start: bool) -> str:
    """Why the elastic-tendon Hill model has no speed here (``tau + a phi fL <= 0``)."""
    phi = activation.scalar(t)
    fl = curves.force_length.scalar(LM)
    tau = loading.tendon_force_scalar(t, LM) - curves.parallel.scalar(LM)
    where = "At the start" if at_start else f"At t = {t:.3f} s"
    return (
        f"{where} the classic Hill model with an elastic tendon has no muscle speed: it "
        f"finds the speed from the force the contractile element must make, tau = FT - FPE "
        f"= {tau:.4g} N, and what it can make, phi F0M fL = {phi * p.max_isometric_force * fl:.4g}"
        f" N (phi = {phi:.3g}, fL = {fl:.3g} at {LM * 1e3:.1f} mm). Without active force (less "
        f"than {MIN_ACTIVE_FRACTION:g} F0M), or with a parallel element pulling harder than the "
        "tendon, Hill's relation says nothing about the speed (its denominator tau + a phi fL "
        "is not positive). The evolution law has no such gap: its damper sets the speed. "
        "Raise the activation above 0, or keep the muscle nearer its optimal length with the "
        "tendon taut."
    )


# --- classic Hill, rigid tendon: the eccentric limit (model.md §9) ------------------------

def eccentric_message(p, speed: float, t: float, at_start: bool) -> str:
    """Why the rigid-tendon Hill model has no force when the muscle lengthens at ``speed``."""
    where = "At the start" if at_start else f"Stopped at t = {t:.3f} s:"
    return (
        f"{where} the total length grows at {speed * 1e3:.1f} mm/s. With a tendon rigid in "
        "speed the muscle lengthens just as fast, and Hill's force–velocity relation gives no "
        f"finite force beyond b = {p.hill_b * 1e3:.1f} mm/s of lengthening. Make the change of "
        "the total length slower."
    )


def no_balance_message(p, total_length: float, t: float, at_start: bool) -> str:
    """Why the rigid-tendon Hill model has no state: no muscle length balances its muscle and
    its tendon at the total length ``total_length`` [m]."""
    where = "At the start" if at_start else f"Stopped at t = {t:.3f} s:"
    text = (f"{where} the classic Hill model with a rigid tendon finds no muscle length at "
            f"which tendon and muscle balance at the total length {total_length * 1e3:.1f} mm.")
    if total_length <= p.tendon_slack_length:
        text += (f" The tendon is slack below {p.tendon_slack_length * 1e3:.1f} mm whatever "
                 "the muscle length, so nothing holds the active muscle, and a tendon rigid in "
                 "speed leaves it no speed to shorten at. Make the total length longer than "
                 "the tendon's slack length LsT, or LsT shorter.")
    return text
