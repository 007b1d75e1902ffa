"""argparse types: text from the command line to a checked value, or a message in words.

Numbers are read by :func:`musclelab.validation.parse_number`, plain decimal numbers only:
Python's ``float()`` would also read ``1_0`` as 10, an Arabic-Indic digit as 1 and ``1e400``
as infinity. A refused value gets one line with the quantity, what was typed and the allowed
range where the command line knows it (argparse puts the option in front of it). The range of
an experiment's input depends on the experiment and the parameter set, so its message shows
an example instead; the experiment checks the range when it is built.
"""

from __future__ import annotations

import argparse
import math
import re
import shlex

import musclelab as ml

from ..parameters import PARAMETER_NAMES, parameter_info
from ..validation import check_range, describe_range, parse_number


def _what_is_wrong(text: str) -> tuple[str, str]:
    """What a number ``parse_number`` refused must be instead, and a note on how to write it."""
    try:
        value = float(text)
    except ValueError:
        return "a number", ""
    if not math.isfinite(value):
        return "a finite number", ""
    return "a plain decimal number", "the digits 0-9, no '_'"


def refusal(quantity: str, unit: str, text: str, hint: str = "") -> str:
    """Why ``text`` is not a number for ``quantity``, or "" if it is a finite decimal number;
    ``hint`` (the allowed range, or an example) ends the message."""
    value = parse_number(text)
    if value is not None and math.isfinite(value):
        return ""
    kind, note = _what_is_wrong(text)
    notes = [f"in {unit}"] if unit and unit != "1" else []
    notes += [note] if note else []
    return (f"{quantity} must be {kind}" + (f" ({'; '.join(notes)})" if notes else "")
            + f", got {text!r}" + (f"; {hint}" if hint else ""))


def number(quantity: str, unit: str = "", low=None, high=None, *, low_inclusive=True,
           high_inclusive=True, example: str = ""):
    """argparse type: a finite decimal number in ``[low, high]`` (bounds optional).

    ``example`` (e.g. "0.407") is shown with a refused value where no range is known.
    """
    shown_unit = "" if unit == "1" else unit
    if low is None and high is None:
        hint = f"e.g. {example}" if example else ""
    else:
        hint = "allowed " + describe_range(low, high, shown_unit, low_inclusive, high_inclusive)

    def parse(text: str) -> float:
        problem = refusal(quantity, unit, text, hint)
        if problem:
            raise argparse.ArgumentTypeError(problem)
        try:
            return check_range(quantity, parse_number(text), low, high, unit=shown_unit,
                               low_inclusive=low_inclusive, high_inclusive=high_inclusive)
        except ValueError as err:
            raise argparse.ArgumentTypeError(str(err)) from None

    parse.__name__ = quantity
    return parse


def samples(text: str) -> int:
    """argparse type: a number of samples, a whole number >= 2 in the digits 0-9."""
    if not re.fullmatch(r"[0-9]+", text.strip()):
        raise argparse.ArgumentTypeError(
            f"number of samples must be a whole number >= 2, got {text!r}")
    n = int(text)
    if n < 2:
        raise argparse.ArgumentTypeError(f"number of samples must be >= 2, got {n}")
    return n


def _normalise(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "", name.lower())


def preset(text: str) -> str:
    """argparse type: a preset's name, forgiving case, spaces and punctuation."""
    for name in ml.PRESETS:
        if _normalise(name) == _normalise(text):
            return name
    raise argparse.ArgumentTypeError(
        f"unknown preset {text!r}; choose one of: "
        + ", ".join(shlex.quote(n) for n in ml.PRESETS))


def _parameter_field(name: str) -> str | None:
    """The field called ``name`` or with the symbol ``name`` (F0M, LM_opt, ...)."""
    if name in PARAMETER_NAMES:
        return name
    for field in PARAMETER_NAMES:
        if parameter_info(field)["symbol"] == name:
            return field
    return None


def param(text: str) -> tuple[str, float]:
    """argparse type: ``NAME=VALUE``, one parameter of the preset (its range is checked when
    the parameter set is built, with the other fields)."""
    name, sep, value = text.partition("=")
    name, value = name.strip(), value.strip()
    if not sep or not name or not value:
        raise argparse.ArgumentTypeError(
            f"expected NAME=VALUE (e.g. max_isometric_force=3000), got {text!r}")
    field = _parameter_field(name)
    if field is None:
        raise argparse.ArgumentTypeError(
            f"unknown muscle parameter {name!r}; known: {', '.join(PARAMETER_NAMES)}")
    info = parameter_info(field)
    unit = "" if info["unit"] == "1" else info["unit"]
    low, high = info["allowed"]
    problem = refusal(field, info["unit"], value,
                      "allowed " + describe_range(low, high, unit, info["low_inclusive"]))
    if problem:
        raise argparse.ArgumentTypeError(problem)
    return field, parse_number(value)
