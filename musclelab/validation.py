"""Input checks shared by every entry point.

Each check raises :class:`ValueError` whose message names the quantity, the value given and the
allowed range, so the command line and the dashboard can show it to a user as it is.
"""

from __future__ import annotations

import math
import re
from numbers import Real

import numpy as np


def format_value(value: float, *others: float | None) -> str:
    """``value`` with 6 significant digits, or as many more as it takes to tell it apart from
    ``others`` (the bounds it is compared with): ``1.0000001``, not ``1``, next to a bound 1."""
    shown = {f"{float(o):.6g}" for o in others if o is not None}
    for digits in (6, 9, 12, 15, 17):
        text = f"{value:.{digits}g}"
        if text not in shown or value in [float(o) for o in others if o is not None]:
            return text
    return repr(value)


def _fmt(value, *others) -> str:
    if isinstance(value, float):
        return format_value(value, *others)
    return repr(value)


#: A number as people type it: ASCII digits, an optional sign, point and exponent. Python's
#: float() also takes "1_0" (10) and other scripts' digits ("\u0661" is 1): not here.
NUMBER = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")


def parse_number(text: str) -> float | None:
    """``text`` (stripped) as a float if it is a plain decimal number, else None.

    Parameters
    ----------
    text : str
        What a user typed or a file holds.

    Returns
    -------
    float or None
        None for anything else: words, "1_0", digits of other scripts, "inf" or "nan".
    """
    text = text.strip()
    return float(text) if NUMBER.fullmatch(text) else None


def check_real(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float; reject booleans, non-numbers and non-finite values."""
    if isinstance(value, bool) or not isinstance(value, (Real, np.floating, np.integer)):
        raise ValueError(f"{name} must be a number{_unit(unit)}, got {value!r}")
    value = float(value)
    if not math.isfinite(value):
        raise ValueError(f"{name} must be a finite number{_unit(unit)}, got {_fmt(value)}")
    return value


def check_range(
    name: str,
    value,
    low: float | None = None,
    high: float | None = None,
    *,
    unit: str = "",
    low_inclusive: bool = True,
    high_inclusive: bool = True,
) -> float:
    """Return ``value`` as a float after checking ``low <= value <= high`` (bounds optional)."""
    value = check_real(name, value, unit)
    too_low = low is not None and (value < low if low_inclusive else value <= low)
    too_high = high is not None and (value > high if high_inclusive else value >= high)
    if too_low or too_high:
        raise ValueError(
            f"{name} = {_fmt(value, low, high)}{_sp(unit)} is out of range: allowed "
            f"{describe_range(low, high, unit, low_inclusive, high_inclusive)}"
        )
    return value


def check_positive(name: str, value, unit: str = "") -> float:
    """Return ``value`` as a float after checking it is finite and strictly positive."""
    return check_range(name, value, 0.0, None, unit=unit, low_inclusive=False)


def describe_range(low, high, unit="", low_inclusive=True, high_inclusive=True) -> str:
    """Plain-words description of an interval, e.g. ``0 < x <= 1 N``."""
    u = _sp(unit)
    if low is not None and high is not None:
        lo = "<=" if low_inclusive else "<"
        hi = "<=" if high_inclusive else "<"
        return f"{_fmt(float(low))} {lo} value {hi} {_fmt(float(high))}{u}"
    if low is not None:
        return f"value {'>=' if low_inclusive else '>'} {_fmt(float(low))}{u}"
    if high is not None:
        return f"value {'<=' if high_inclusive else '<'} {_fmt(float(high))}{u}"
    return "any finite value"


def check_samples(name_t: str, t, name_y: str, y) -> tuple[np.ndarray, np.ndarray]:
    """Validate samples ``(t, y)``: 1-D, same length >= 2, finite, strictly increasing t."""
    t = _as_1d_float(name_t, t)
    y = _as_1d_float(name_y, y)
    if t.size < 2:
        raise ValueError(f"{name_t} needs at least 2 samples, got {t.size}")
    if y.size != t.size:
        raise ValueError(
            f"{name_y} has {y.size} samples but {name_t} has {t.size}; they must match"
        )
    steps = np.diff(t)
    if np.any(steps <= 0):
        i = int(np.argmax(steps <= 0))
        raise ValueError(
            f"{name_t} must be strictly increasing (sorted, no repeated times); "
            f"sample {i + 1} is {_fmt(float(t[i + 1]))} s after {_fmt(float(t[i]))} s"
        )
    return t, y


def _as_1d_float(name, values) -> np.ndarray:
    try:
        arr = np.asarray(values, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a sequence of numbers, got {values!r}") from None
    if arr.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        i = int(np.argmax(~np.isfinite(arr)))
        raise ValueError(f"{name} must be finite; sample {i} is {arr[i]}")
    return arr


def _unit(unit: str) -> str:
    return f" (in {unit})" if unit else ""


def _sp(unit: str) -> str:
    return f" {unit}" if unit else ""
