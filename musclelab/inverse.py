"""The activation a history needs: the evolution law solved for phi (model.md §11).

Once the muscle length ``LM(t)`` is known, the evolution law of model.md §5,
``dLM/dt = b (tau - tau0) / (tau + a)`` with ``tau0 = phi F0M fL(LM)``, is algebraic in the
activation:

    phi = (tau - v (tau + a) / b) / (F0M fL(LM)),   v = dLM/dt,   tau = FT - FPE(LM).

:func:`required_activation` evaluates it on a time grid, from a run (the round trip: the run's
own lengths, force and speed), from a prescribed muscle length with the total length (the
tendon's force from its curve) or with the tendon force, or from a tendon-force history with
the total length (the muscle length from the tendon's inverse, ``LM = L - LT(FT)``). Where
phi leaves [0, 1] no activation of a real muscle produces the history: those spans are
reported (never clipped in silence). Where the law gives phi no meaning (``fL`` negligible,
``tau + a <= 0``) phi is NaN and the span is reported with the reason.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .curves import curves_for
from .domain import FORCE_LIMIT_FACTOR, force_limit
from .parameters import MuscleParameters
from .profiles import Profile, SampledProfile, as_length, sampled_activation
from .response import spans
from .result import Result
from .validation import check_range, check_samples, format_value

#: phi this close outside [0, 1] counts as inside (the default ``tolerance`` where v is exact:
#: a run's own speed, a profile's derivative): a run at full activation inverts to 1 within
#: rounding, not exactly.
ACTIVATION_ROUNDING = 1e-6
#: The same where v is the derivative of a cubic spline through samples: on a run's samples
#: 1 ms apart it is within about 1e-5 to 1e-4 of the law's (tests/test_inverse.py), phi as
#: much times (tau + a) / (b F0M fL); this keeps that noise about phi = 1 or 0 from counting.
SAMPLED_ROUNDING = 1e-3
#: The message lists this many spans at most (then how many more).
MAX_LISTED = 4
#: Where v comes from samples, ``speed_from`` says so with these words.
SPLINE = "cubic spline"
#: Where fL(LM) is below this, the contractile element makes less than this fraction of F0M at
#: full activation: phi is divided by (almost) nothing and is left undefined (NaN).
MIN_FORCE_LENGTH = 1e-6
#: Formulations whose run's contraction_speed is dLM/dt itself (the rigid-tendon model's is
#: dL/dt: its v is taken from the derivative of its muscle-length samples instead).
SPEED_IS_RATE = ("evolution", "elastic_hill")


@dataclass(frozen=True)
class RequiredActivation:
    """The activation the evolution law needs for a history (model.md §11).

    Arrays on the samples ``t`` [s]: ``activation`` (phi, NaN where undefined),
    ``muscle_length`` [m], ``contraction_speed`` (v = dLM/dt) [m/s] and ``tendon_force`` [N]
    it was computed from. Spans are tuples of ``(start, end)`` times [s] (the first and last
    sample of each run of samples): ``below_zero`` (phi < 0: the law would need a muscle that
    pushes), ``above_one`` (phi > 1: more than full activation), ``undefined`` (phi NaN: no
    active force at that length, or ``tau + a <= 0``, outside the law's domain),
    ``beyond_vmax`` (v < -vmax: the contractile element makes no force there, eq. 2.9; phi
    still sets the speed through ``tau0``). ``ok``: phi is defined and within ``tolerance`` of
    [0, 1] everywhere. ``message`` says all this in words; ``speed_from`` says where v came
    from.

    Parameters
    ----------
    t, activation, muscle_length, contraction_speed, tendon_force : numpy.ndarray
        As above, on the same samples.
    below_zero, above_one, undefined, beyond_vmax : tuple
        ``(start, end)`` spans [s].
    ok : bool
        True if the law follows the history with an activation in [0, 1].
    message : str
        The result in words.
    speed_from : str
        How v = dLM/dt was obtained, in words.
    tolerance : float
        phi this close outside [0, 1] counted as inside.
    """

    t: np.ndarray
    activation: np.ndarray
    muscle_length: np.ndarray
    contraction_speed: np.ndarray
    tendon_force: np.ndarray
    below_zero: tuple
    above_one: tuple
    undefined: tuple
    beyond_vmax: tuple
    ok: bool
    message: str
    speed_from: str
    tolerance: float

    def __post_init__(self):
        for name in ("t", "activation", "muscle_length", "contraction_speed", "tendon_force"):
            array = np.array(getattr(self, name), dtype=float)
            array.setflags(write=False)
            object.__setattr__(self, name, array)

    def as_profile(self, clip: bool = False) -> SampledProfile:
        """phi as an activation input (:func:`musclelab.sampled_activation` through the samples).

        Values within ``tolerance`` of [0, 1] (counted inside) are rounded onto it.

        Parameters
        ----------
        clip : bool, optional
            False (default): a phi outside [0, 1] is refused. True: the profile is clipped to
            [0, 1] (its ``clipped_samples`` counts the samples outside, and a run with it says
            so).

        Returns
        -------
        SampledProfile
            The activation profile.

        Raises
        ------
        ValueError
            Where phi is undefined (NaN), or outside [0, 1] without ``clip``; the message
            names the spans.
        """
        if self.undefined:
            raise ValueError("the required activation is undefined (NaN) "
                             f"{_list_spans(self.undefined)}: it is no activation input")
        if not clip and (self.below_zero or self.above_one):
            raise ValueError("the required activation leaves [0, 1] "
                             f"{_list_spans(self.below_zero + self.above_one)}; pass "
                             "clip=True to clip it to [0, 1] there")
        phi = self.activation.copy()
        inside = (phi >= -self.tolerance) & (phi <= 1.0 + self.tolerance)
        phi[inside] = np.clip(phi[inside], 0.0, 1.0)
        return sampled_activation(self.t, phi, clip=clip)


def required_activation(source, t=None, *, muscle_length=None, tendon_force=None,
                        total_length=None,
                        tolerance: float | None = None) -> RequiredActivation:
    """The activation the evolution law needs for a history (model.md §11).

    ``phi = (tau - v (tau + a) / b) / (F0M fL(LM))`` with ``tau = FT - FPE(LM)`` and
    ``v = dLM/dt``, on the samples ``t``. Three forms:

    * ``required_activation(result)``: a run's muscle length, tendon force and speed (the
      round trip: for an evolution-law run, its own activation to rounding). The speed is the
      run's ``contraction_speed`` for the evolution law and the elastic Hill model (their v is
      dLM/dt); for another formulation (the rigid-tendon model's v is dL/dt) it is the
      derivative of the muscle-length samples, as below.
    * ``required_activation(p, t, muscle_length=LM, total_length=L)``: a prescribed muscle
      length; the tendon force is ``FT(L - LM)``. ``muscle_length=LM, tendon_force=F``: the
      force given (an isotonic load, a measured force).
    * ``required_activation(p, t, tendon_force=FT, total_length=L)``: a tendon-force history;
      ``LM = L - LT(FT)`` through the tendon's inverse (model.md §4). Where ``FT = 0`` that
      takes the tendon just taut (a slack tendon could be shorter); the message says so.

    ``v`` from samples (arrays) is the derivative of the not-a-knot cubic spline through them
    (``scipy.interpolate.CubicSpline``; for a smooth history its error shrinks with the cube
    of the spacing, which need not be uniform); from a length profile
    (:func:`musclelab.exponential_length`, :func:`musclelab.sampled_length`) it is the
    profile's own derivative (exact for the exponential). A corner of the history (a step of
    the activation makes one in LM) spoils a spline's derivative on a few samples beside it.

    Parameters
    ----------
    source : Result or MuscleParameters
        A run of ``ml.simulate``, or the parameter set of a prescribed history.
    t : array_like, optional
        Sample times [s], strictly increasing, finite, at least 3 where v comes from samples
        (not with a Result).
    muscle_length : float, array_like or Profile, optional
        LM [m] > 0: a number (held), values on ``t``, or a length profile.
    tendon_force : float or array_like, optional
        FT [N], 0 <= FT <= 10 F0M (the force limit): a number (held) or values on ``t``.
    total_length : float, array_like, Profile or callable, optional
        L [m] > 0: a number (isometric), values on ``t``, or a length profile or a callable
        ``t -> L`` as :class:`musclelab.Generic` takes (its derivative is used for v).
    tolerance : float, optional
        phi this close outside [0, 1] still counts as inside, 0 <= tolerance <= 0.1. Default:
        1e-6 where v is exact (a run's own speed, a profile's derivative), 1e-3 where it is a
        spline's derivative of samples (its error about a phi of 1 or 0).

    Returns
    -------
    RequiredActivation
        phi on ``t``, the lengths, speed and force it came from, the spans where it leaves
        [0, 1] or is undefined, and the message.

    Raises
    ------
    ValueError
        For bad input, naming the parameter, its value and the allowed range: not exactly two
        of ``muscle_length``, ``tendon_force``, ``total_length``; times not strictly
        increasing; a length mismatch; NaN or infinite values; ``muscle_length`` not shorter
        than ``total_length`` (or a total length not longer than the tendon's at the force
        given); a negative tendon force or one beyond the force limit; a source that is
        neither a Result nor a MuscleParameters.

    Examples
    --------
    >>> import musclelab as ml
    >>> res = ml.simulate(ml.Isometric(0.423, 0.048, ml.step_activation(0.1, 0.8)), ml.soleus())
    >>> q = ml.required_activation(res)
    >>> bool(abs(q.activation - res.activation).max() < 1e-9), q.ok
    (True, True)
    """
    if tolerance is not None:
        tolerance = check_range("tolerance", tolerance, 0.0, 0.1)
    given = {"muscle_length": muscle_length, "tendon_force": tendon_force,
             "total_length": total_length}
    notes = []
    if isinstance(source, Result):
        extra = [name for name, value in (("t", t), *given.items()) if value is not None]
        if extra:
            raise ValueError(f"required_activation(result) takes the run's own times, lengths "
                             f"and force; got {', '.join(extra)} as well: give a run alone, or a "
                             "parameter set with t and two of muscle_length, tendon_force, "
                             "total_length")
        p = source.parameters
        if not isinstance(p, MuscleParameters):
            raise ValueError(f"the run's parameters must be a MuscleParameters, got {p!r:.60}")
        times, LM, FT = source.t, source.muscle_length, source.tendon_force
        if times.size == 0:
            raise ValueError("the run has no samples: there is no history to invert")
        if source.model in SPEED_IS_RATE:
            v, speed_from = source.contraction_speed, f"the run's own speed ({source.model})"
        else:
            _enough(times, "the run's t")
            v = _spline_rate(times, LM)
            speed_from = (f"the derivative of the {SPLINE} through the run's muscle-length "
                          f"samples (the {source.model} run's contraction_speed is not dLM/dt)")
        if not source.ok:
            notes.append("The run stopped early; this covers its samples up to the stop.")
    elif isinstance(source, MuscleParameters):
        p = source
        if t is None:
            raise ValueError("required_activation(parameters, t, ...) needs the sample times t "
                             "[s] (strictly increasing)")
        times = _times(t)
        chosen = sorted(name for name, value in given.items() if value is not None)
        if len(chosen) != 2:
            raise ValueError("required_activation needs exactly two of muscle_length, "
                             "tendon_force, total_length (the third follows from the tendon's "
                             f"curve); got {len(chosen)}: {', '.join(chosen) or 'none'}")
        c = curves_for(p)
        if muscle_length is not None:
            LM, v, speed_from = _length_on_grid("muscle_length", muscle_length, times)
            if tendon_force is not None:
                FT = _force_on_grid(tendon_force, times, p)
            else:
                L, _, _ = _length_on_grid("total_length", total_length, times)
                _shorter(LM, L, times)
                FT = c.tendon(L - LM)
                _within_force_limit(FT, L - LM, times, p)
        else:
            FT = _force_on_grid(tendon_force, times, p)
            L, rate, speed_from = _length_on_grid("total_length", total_length, times)
            LT = c.tendon.length(FT)
            LM = L - LT
            _longer(L, LT, FT, times)
            if rate is None:  # L on the samples: differentiate LM = L - LT(FT) itself
                _enough(times, "t")
                v = _spline_rate(times, LM)
                speed_from = f"the derivative of the {SPLINE} through LM = L - LT(FT)"
            elif np.ndim(tendon_force) == 0:  # a held force: LT is constant, v = dL/dt
                v = rate
            else:
                _enough(times, "t")
                v = rate - _spline_rate(times, LT)
                speed_from = (f"dL/dt ({speed_from}) minus the derivative of the {SPLINE} "
                              "through LT(FT)")
            if np.any(FT == 0.0):
                notes.append(f"Where the tendon force is 0 ({_list_spans(spans(times, FT == 0.0))}"
                             ") the tendon is taken just taut, LT = LsT: a slack tendon could be "
                             "shorter, and the muscle length is not determined by the force.")
    else:
        raise ValueError("required_activation needs a run (the Result of ml.simulate) or a "
                         "parameter set (ml.MuscleParameters) with t and two of muscle_length, "
                         f"tendon_force, total_length; got {type(source).__name__}: "
                         f"{source!r:.60}")
    if tolerance is None:
        tolerance = SAMPLED_ROUNDING if SPLINE in speed_from else ACTIVATION_ROUNDING
    return _evaluate(p, times, LM, FT, np.asarray(v, dtype=float), tolerance, speed_from,
                     notes)


def _evaluate(p, t, LM, FT, v, tolerance, speed_from, notes) -> RequiredActivation:
    """phi on the samples, its spans and the message."""
    c = curves_for(p)
    a, b = p.hill_a, p.hill_b
    tau = FT - c.parallel(LM)
    fL = c.force_length(LM)
    no_force = fL < MIN_FORCE_LENGTH
    singular = tau + a <= 0.0
    undefined = no_force | singular
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        phi = (tau - v * (tau + a) / b) / (p.max_isometric_force * fL)
    phi = np.where(undefined, np.nan, phi)
    below = ~undefined & (phi < -tolerance)
    above = ~undefined & (phi > 1.0 + tolerance)
    fast = v < -p.max_contraction_speed
    result = dict(below_zero=spans(t, below), above_one=spans(t, above),
                  undefined=spans(t, undefined), beyond_vmax=spans(t, fast))
    ok = not (result["below_zero"] or result["above_one"] or result["undefined"])
    message = _words(t, phi, result, ok, singular, p) + "".join(
        " " + n for n in notes)
    return RequiredActivation(t=t, activation=phi, muscle_length=LM, contraction_speed=v,
                              tendon_force=FT, ok=ok, message=message, speed_from=speed_from,
                              tolerance=tolerance, **result)


def _words(t, phi, found, ok, singular, p) -> str:
    finite = phi[np.isfinite(phi)]
    if ok:
        low, high = float(finite.min()), float(finite.max())
        held = f"{low:.3g} throughout" if f"{low:.3g}" == f"{high:.3g}" else (
            f"{low:.3g} to {high:.3g}")
        text = ("The evolution law follows this history with an activation between 0 and 1 "
                f"({held}).")
    else:
        parts = []
        for start, end in found["above_one"]:
            top = np.nanmax(phi[(t >= start) & (t <= end)])
            parts.append((start, f"{_span(start, end)} it needs more than full activation "
                                 f"(up to {top:.3g}): the muscle cannot shorten that fast, or "
                                 "hold that much force"))
        for start, end in found["below_zero"]:
            low = np.nanmin(phi[(t >= start) & (t <= end)])
            parts.append((start, f"{_span(start, end)} it needs a negative activation (down "
                                 f"to {low:.3g}): the muscle would have to push"))
        for start, end in found["undefined"]:
            inside = (t >= start) & (t <= end)
            if np.any(singular & inside):
                why = ("the parallel element pulls harder than the tendon by Hill's a or more "
                       "(tau + a <= 0): outside the law's domain (model.md §5)")
            else:
                why = ("the contractile element makes no force at that muscle length (fL < "
                       f"{MIN_FORCE_LENGTH:g}): no activation moves it")
            parts.append((start, f"{_span(start, end)} no activation is defined: {why}"))
        shown = [words for _, words in sorted(parts)[:MAX_LISTED]]
        if len(parts) > MAX_LISTED:
            shown.append(f"and {len(parts) - MAX_LISTED} more spans")
        text = ("The evolution law cannot follow this history with an activation in [0, 1]: "
                + "; ".join(shown) + ". Nothing is clipped.")
    if found["beyond_vmax"]:
        where = _list_spans(found["beyond_vmax"])
        text += (f" {where[0].upper() + where[1:]} the muscle shortens faster "
                 f"than vmax = {p.max_contraction_speed * 1e3:.0f} mm/s: its contractile element "
                 "makes no force there (eq. 2.9, FCE = 0) and the activation acts on the speed "
                 "only through tau0 = phi F0M fL, the damper carrying the force.")
    return text


def _span(start: float, end: float) -> str:
    return f"at {start:.3f} s" if start == end else f"from {start:.3f} to {end:.3f} s"


def _list_spans(found) -> str:
    words = [_span(start, end) for start, end in found[:MAX_LISTED]]
    if len(found) > MAX_LISTED:
        words.append(f"and {len(found) - MAX_LISTED} more spans")
    return ", ".join(words)


# --- inputs ---------------------------------------------------------------------------------


def _times(t) -> np.ndarray:
    if np.ndim(t) == 0:
        raise ValueError(f"t must be an array of sample times [s], got {t!r:.60}")
    _no_booleans("t", t)
    times, _ = check_samples("t", t, "t", t)
    return times


def _enough(times, name: str) -> None:
    if times.size < 3:
        raise ValueError(f"{name} needs at least 3 samples where v = dLM/dt comes from the "
                         f"samples (a cubic spline through them), got {times.size}")


def _no_booleans(name: str, values) -> None:
    if isinstance(values, np.ndarray) and values.dtype != object:
        booleans = values.dtype == bool
    else:
        booleans = any(isinstance(x, (bool, np.bool_))
                       for x in np.asarray(values, dtype=object).ravel())
    if booleans:
        raise ValueError(f"{name} must be numbers, got booleans: {values!r:.60}")


def _values(name: str, values, times, unit: str) -> np.ndarray:
    """Values on the grid: finite, one per sample."""
    _no_booleans(name, values)
    try:
        array = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number or an array of numbers [{unit}], got "
                         f"{values!r:.60}") from None
    if array.ndim == 0:
        check_range(name, float(array), unit=unit)
        return np.full(times.shape, float(array))
    if array.shape != times.shape:
        raise ValueError(f"{name} has {array.size} samples (shape {array.shape}) but t has "
                         f"{times.size}; they must match")
    bad = np.flatnonzero(~np.isfinite(array))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{name} must be finite; sample {i} (t = {times[i]:.6g} s) is "
                         f"{array[i]}")
    return array


def _length_on_grid(name: str, value, times):
    """(values [m], rate [m/s] or None, where the rate came from) of a length input."""
    if isinstance(value, Profile) or (callable(value) and name == "total_length"):
        profile = as_length(value) if name == "total_length" else value
        if profile.quantity == "activation":
            raise ValueError(f"{name} must be a length [m] (a number, values on t or a length "
                             f"profile); got an activation profile {profile!r:.60}")
        values = np.asarray(profile(times), dtype=float)
        _positive(name, values, times)
        rate = np.asarray(profile.derivative(times), dtype=float)
        return values, rate, f"the derivative of the {name} profile"
    values = _values(name, value, times, "m")
    _positive(name, values, times)
    if np.ndim(value) == 0:
        return values, np.zeros_like(values), f"{name} held: its rate is 0"
    if name == "muscle_length":
        _enough(times, "t")
        return values, _spline_rate(times, values), (f"the derivative of the {SPLINE} "
                                                     "through the muscle-length samples")
    return values, None, ""


def _positive(name, values, times) -> None:
    bad = np.flatnonzero(values <= 0.0)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{name} = {format_value(float(values[i]), 0.0)} m at t = "
                         f"{times[i]:.6g} s (sample {i}) is out of range: allowed value > 0 m")


def _force_on_grid(value, times, p) -> np.ndarray:
    if isinstance(value, Profile) or callable(value):
        raise ValueError(f"tendon_force must be a number or values on t [N], got "
                         f"{value!r:.60}")
    force = _values("tendon_force", value, times, "N")
    limit = force_limit(p)
    bad = np.flatnonzero((force < 0.0) | (force > limit))
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"tendon_force = {format_value(float(force[i]), 0.0, limit)} N at t = "
                         f"{times[i]:.6g} s (sample {i}) is out of range: allowed 0 <= value <= "
                         f"{limit:.6g} N ({FORCE_LIMIT_FACTOR:g} F0M, the force limit; a tendon "
                         "cannot push)")
    return force


def _shorter(LM, L, times) -> None:
    bad = np.flatnonzero(LM >= L)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"muscle_length = {LM[i]:.6g} m at t = {times[i]:.6g} s (sample {i}) is "
                         f"out of range: allowed 0 < value < total_length = {L[i]:.6g} m there "
                         "(the tendon needs a positive length)")


def _longer(L, LT, FT, times) -> None:
    bad = np.flatnonzero(L <= LT)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"total_length = {L[i]:.6g} m at t = {times[i]:.6g} s (sample {i}) is "
                         f"out of range: allowed value > {LT[i]:.6g} m, the tendon's length at "
                         f"tendon_force = {FT[i]:.6g} N (the muscle needs a positive length)")


def _within_force_limit(FT, LT, times, p) -> None:
    limit = force_limit(p)
    bad = np.flatnonzero(FT > limit)
    if bad.size:
        i = int(bad[0])
        longest, _ = curves_for(p).tendon.limit_lengths(limit)
        raise ValueError(f"total_length - muscle_length = {LT[i]:.6g} m at t = {times[i]:.6g} s "
                         f"(sample {i}) is out of range: allowed value <= {longest:.6g} m, the "
                         f"tendon's length at the force limit {limit:.6g} N "
                         f"({FORCE_LIMIT_FACTOR:g} F0M); this one would carry {FT[i]:.4g} N")


def _spline_rate(times, values) -> np.ndarray:
    """d/dt of the not-a-knot cubic spline through the samples, at the samples."""
    from scipy.interpolate import CubicSpline  # here: ``import musclelab`` stays scipy-free

    return CubicSpline(times, values)(times, 1)
