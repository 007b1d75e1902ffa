"""Predict, then see: a student's prediction set against the run, in numbers and in words.

No widgets here (the lab's panel is :mod:`.predict_panel`). A :class:`Prediction` is where the
student says the muscle will settle on the force–length plane (muscle length in mm, force in
N) and, optionally, whether and when the contraction speed will reach −vmax. :func:`answer_of`
reads the same things off a run: its final state (the settling point), the equilibrium A, B,
C, ... nearest to it (``ml.equilibria``), and the first time it reaches −vmax (the run's
``speed_limit_reached`` event, or its start if it starts there). :func:`judge` compares the
two; the differences are those of the values as shown (lengths to 0.1 mm, forces to 1 N, times
to 1 ms), so that the words agree with the numbers on the screen: "You predicted 52.1 mm and
1200 N; the muscle settles at 55.3 mm and 1434 N, at A: 3.2 mm short, 234 N low."
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from musclelab.simulation import TOUCH_TOLERANCE

#: A run ends "at" an equilibrium when its final muscle length is this close to it [mm] (the
#: status line's rule, musclelab/ui/status.py).
AT_EQUILIBRIUM_MM = 0.5
#: Decimals shown: lengths [mm], forces [N], times [s].
LENGTH_DECIMALS, FORCE_DECIMALS, TIME_DECIMALS = 1, 0, 3
VMAX = "−vmax"


def _finite(name: str, value, low: float | None = None) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a number, got {value!r}") from None
    if not math.isfinite(number) or (low is not None and number < low):
        allowed = "a finite number" if low is None else f"a finite number >= {low:g}"
        raise ValueError(f"{name} must be {allowed}, got {value!r}")
    return number


@dataclass(frozen=True)
class Prediction:
    """Where the student says the muscle will settle, and when it will reach −vmax.

    Parameters
    ----------
    muscle_length_mm : float
        The muscle length it settles at [mm], finite and >= 0.
    force : float
        The tendon force there [N], finite and >= 0.
    reaches_vmax : bool or None, optional
        Whether the contraction speed will reach −vmax (None: not said).
    vmax_time : float or None, optional
        When it will [s], finite and >= 0; needed when ``reaches_vmax`` is True.
    """

    muscle_length_mm: float
    force: float
    reaches_vmax: bool | None = None
    vmax_time: float | None = None

    def __post_init__(self):
        object.__setattr__(self, "muscle_length_mm",
                           _finite("muscle_length_mm", self.muscle_length_mm, 0.0))
        object.__setattr__(self, "force", _finite("force", self.force, 0.0))
        if self.reaches_vmax not in (None, True, False):
            raise ValueError(f"reaches_vmax must be True, False or None, got "
                             f"{self.reaches_vmax!r}")
        if self.reaches_vmax:
            if self.vmax_time is None:
                raise ValueError("vmax_time must be given (a time >= 0 s) when reaches_vmax "
                                 "is True, got None")
            object.__setattr__(self, "vmax_time", _finite("vmax_time", self.vmax_time, 0.0))
        else:
            object.__setattr__(self, "vmax_time", None)


@dataclass(frozen=True)
class Answer:
    """What the run did, in the units a prediction is made in.

    Parameters
    ----------
    muscle_length_mm : float
        The final muscle length [mm] (the settling point).
    force : float
        The final tendon force [N].
    equilibrium : str or None
        The label of the equilibrium nearest to the final state ("A", "B", ...; None if the
        setting has none).
    equilibrium_mm : float or None
        That equilibrium's muscle length [mm] (None for none).
    at_equilibrium : bool
        True if the run reached a steady state within AT_EQUILIBRIUM_MM of it.
    ended : str
        "settled" (a steady state), "moving" (still on its way at the end of the run) or
        "stopped" (the run stopped early: it left the model).
    vmax_time : float or None
        The first time the contraction speed reaches −vmax [s] (None: never), the run's start
        if it starts there.
    """

    muscle_length_mm: float
    force: float
    equilibrium: str | None
    equilibrium_mm: float | None
    at_equilibrium: bool
    ended: str
    vmax_time: float | None


def _distance_mm(eq, length_mm: float) -> float:
    if eq.interval is not None:
        lo, hi = (x * 1e3 for x in eq.interval)
        return max(lo - length_mm, 0.0, length_mm - hi)
    return abs(eq.muscle_length * 1e3 - length_mm)


def answer_of(result, equilibria) -> Answer:
    """The answer of a run: its final state, the equilibrium nearest to it, when it reaches
    −vmax.

    Parameters
    ----------
    result : musclelab.Result
        The run (SI units), with at least one sample.
    equilibria : list of musclelab.Equilibrium
        Its experiment's equilibria (``ml.equilibria``).

    Returns
    -------
    Answer
    """
    if len(result.t) == 0:
        raise ValueError("result must have at least one sample, got 0")
    length_mm = float(result.muscle_length[-1]) * 1e3
    force = float(result.tendon_force[-1])
    candidates = [e for e in equilibria if math.isfinite(e.muscle_length)]
    nearest = min(candidates, key=lambda e: _distance_mm(e, length_mm), default=None)
    steady = any(e.name == "steady_state" for e in result.events)
    ended = "stopped" if not result.ok else ("settled" if steady else "moving")
    at = (nearest is not None and ended == "settled"
          and _distance_mm(nearest, length_mm) <= AT_EQUILIBRIUM_MM)
    times = result.event_times("speed_limit_reached")
    vmax = result.parameters.max_contraction_speed
    if float(result.contraction_speed[0]) + vmax <= TOUCH_TOLERANCE * vmax:
        times.append(float(result.t[0]))  # at -vmax from the start: no crossing to report
    return Answer(
        muscle_length_mm=length_mm, force=force,
        equilibrium=None if nearest is None else nearest.label,
        equilibrium_mm=None if nearest is None else float(nearest.muscle_length) * 1e3,
        at_equilibrium=bool(at), ended=ended,
        vmax_time=float(min(times)) if times else None)


def shown(value: float, decimals: int) -> float:
    """``value`` as it is shown, with ``decimals`` decimals.

    Parameters
    ----------
    value : float
        Any finite number.
    decimals : int
        Decimals shown.

    Returns
    -------
    float
        The value rounded as ``format(value, f".{decimals}f")`` writes it.
    """
    return float(f"{value:.{decimals}f}")


def difference(predicted: float, actual: float, decimals: int) -> float:
    """The prediction minus the answer, as the two are shown (``decimals`` decimals).

    Parameters
    ----------
    predicted : float
        The predicted value.
    actual : float
        The run's value.
    decimals : int
        Decimals both are shown with.

    Returns
    -------
    float
        ``shown(predicted) - shown(actual)``, itself rounded to ``decimals`` (0.0: equal as
        shown).
    """
    return shown(shown(predicted, decimals) - shown(actual, decimals), decimals) + 0.0


def _off(delta: float, decimals: int, unit: str, below: str, above: str) -> str:
    if delta == 0.0:
        return "spot on"
    return f"{abs(delta):.{decimals}f} {unit} {below if delta < 0 else above}"


def length_words(prediction: Prediction, answer: Answer) -> str:
    """The settling point against the prediction, in a sentence.

    Parameters
    ----------
    prediction : Prediction
        The student's prediction.
    answer : Answer
        The run's answer (:func:`answer_of`).

    Returns
    -------
    str
        E.g. "You predicted 52.1 mm and 1200 N; the muscle settles at 55.3 mm and 1434 N, at
        A: 3.2 mm short, 234 N low."
    """
    p, a = prediction, answer
    said = f"You predicted {p.muscle_length_mm:.1f} mm and {p.force:.0f} N"
    where = f"{a.muscle_length_mm:.1f} mm and {a.force:.0f} N"
    if a.ended == "settled" and a.at_equilibrium:
        run = f"the muscle settles at {where}, at {a.equilibrium}"
    elif a.ended == "settled":
        run = f"the muscle settles at {where}"
    elif a.ended == "stopped":
        run = f"the run stops early at {where}"
    else:
        run = f"at the end of the run the muscle is still moving, at {where}"
    if not a.at_equilibrium and a.equilibrium is not None:
        run += f" (nearest equilibrium: {a.equilibrium} at {a.equilibrium_mm:.1f} mm)"
    dl = difference(p.muscle_length_mm, a.muscle_length_mm, LENGTH_DECIMALS)
    df = difference(p.force, a.force, FORCE_DECIMALS)
    off = (f"{_off(dl, LENGTH_DECIMALS, 'mm', 'short', 'long')}, "
           f"{_off(df, FORCE_DECIMALS, 'N', 'low', 'high')}")
    if dl == 0.0 and df == 0.0:
        off = "spot on"
    return f"{said}; {run}: {off}."


def vmax_words(prediction: Prediction, answer: Answer) -> str:
    """When the run reaches −vmax against what the student said, in a sentence.

    Parameters
    ----------
    prediction : Prediction
        The student's prediction (``reaches_vmax`` None: nothing was said).
    answer : Answer
        The run's answer (:func:`answer_of`).

    Returns
    -------
    str
        E.g. "It reaches −vmax at 0.120 s; you said 0.200 s (0.080 s late)." or "It never
        reaches −vmax; you said it would."
    """
    t, said = answer.vmax_time, prediction.reaches_vmax
    if t is None:
        head = f"It never reaches {VMAX}"
        if said is None:
            return head + "."
        return head + ("; you said it would." if said else "; you said so too.")
    head = f"It reaches {VMAX} at {t:.3f} s"
    if said is None:
        return head + "."
    if not said:
        return head + "; you said it would not."
    dt = difference(prediction.vmax_time, t, TIME_DECIMALS)
    when = ("right on time" if dt == 0.0
            else f"{abs(dt):.3f} s {'early' if dt < 0 else 'late'}")
    return f"{head}; you said {prediction.vmax_time:.3f} s ({when})."


@dataclass(frozen=True)
class Verdict:
    """A prediction against the run's answer.

    Parameters
    ----------
    prediction : Prediction
        What the student said.
    answer : Answer
        What the run did.
    length_error_mm : float
        Predicted minus actual muscle length as shown [mm] (negative: short).
    force_error : float
        Predicted minus actual force as shown [N] (negative: low).
    vmax_error : float or None
        Predicted minus actual time of reaching −vmax as shown [s] (negative: early); None
        unless both say it is reached.
    words : tuple of str
        The sentences: the settling point, then −vmax.
    """

    prediction: Prediction
    answer: Answer
    length_error_mm: float
    force_error: float
    vmax_error: float | None
    words: tuple

    @property
    def text(self) -> str:
        """The sentences in one paragraph."""
        return " ".join(self.words)


def judge(prediction: Prediction, result, equilibria) -> Verdict:
    """Compare ``prediction`` with the run ``result``.

    Parameters
    ----------
    prediction : Prediction
        What the student said.
    result : musclelab.Result
        The run.
    equilibria : list of musclelab.Equilibrium
        The run's equilibria (``ml.equilibria`` of its experiment).

    Returns
    -------
    Verdict
    """
    answer = answer_of(result, equilibria)
    both = prediction.reaches_vmax and answer.vmax_time is not None
    return Verdict(
        prediction=prediction, answer=answer,
        length_error_mm=difference(prediction.muscle_length_mm, answer.muscle_length_mm,
                                   LENGTH_DECIMALS),
        force_error=difference(prediction.force, answer.force, FORCE_DECIMALS),
        vmax_error=(difference(prediction.vmax_time, answer.vmax_time, TIME_DECIMALS)
                    if both else None),
        words=(length_words(prediction, answer), vmax_words(prediction, answer)))
