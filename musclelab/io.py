"""Two-column text files: what AnyBody exports and reads (model.md §6).

The thesis feeds the model activation vectors exported from AnyBody, and prescribed total
lengths are tabulated the same way: one sample per line, time [s] first, the value second.

Accepted layout (:func:`read_two_column`):

- columns separated by whitespace, by commas or by semicolons (one kind per line; a single
  trailing separator is allowed);
- ``#`` starts a comment, on its own line or after the numbers;
- blank lines are ignored;
- lines before the first number row whose fields are all text (a header such as
  ``t [s], activation``) are skipped;
- times strictly increasing; every value finite; at least 2 rows.

Every error is a :class:`ValueError` whose message starts with the file name and the line number
and says what is wrong, so the command line can show it as it is. A missing file raises the
usual :class:`FileNotFoundError` (an :class:`OSError`).

Writing: :meth:`musclelab.Result.to_csv` writes every output column with a ``name [unit]`` header,
:meth:`musclelab.Result.to_anybody` writes ``t`` and one quantity as two columns without header,
the format this module reads; :func:`write_csv` and :func:`write_anybody` are the same as
functions.
"""

from __future__ import annotations

import math
import os

import numpy as np

from .profiles import SampledProfile, sampled_activation, sampled_length
from .validation import check_samples

__all__ = ["read_activation", "read_length", "read_two_column", "write_anybody", "write_csv"]

COMMENT = "#"


def read_two_column(path, *, names: tuple[str, str] = ("time", "value")):
    """Read ``(t, values)`` as two float arrays from a two-column text file (layout above).

    ``names`` are the words used for the two columns in error messages.
    """
    t, y, _ = _read(path, names)
    return t, y


def read_activation(path) -> SampledProfile:
    """Activation profile ``phi(t)`` from a two-column file (``t`` [s], ``phi`` [1]).

    The samples are interpolated with PCHIP (no overshoot), held constant before the first and
    after the last time, and clipped to [0, 1], as :func:`musclelab.sampled_activation` does:
    AnyBody's muscle activity exceeds 1 when the muscle is too weak for the motion.
    """
    t, phi, _ = _read(path, ("time", "activation"))
    return sampled_activation(t, phi)


def read_length(path) -> SampledProfile:
    """Total-length profile ``L(t)`` from a two-column file (``t`` [s], ``L`` [m], all > 0).

    PCHIP-interpolated (no overshoot), held constant outside the sampled times, as
    :func:`musclelab.sampled_length` does.
    """
    t, L, lines = _read(path, ("time", "total length"))
    bad = np.flatnonzero(L <= 0.0)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{_label(path)}, line {lines[i]}: total length {L[i]:.6g} m must be "
                         "> 0 m (lengths are in metres)")
    return sampled_length(t, L)


def write_csv(result, path) -> None:
    """Write every output array of ``result`` as a CSV column (same as ``result.to_csv``)."""
    result.to_csv(path)


def write_anybody(result, path, quantity: str = "activation") -> None:
    """Write ``t`` and one quantity of ``result`` as AnyBody's two-column text, no header.

    Same as ``result.to_anybody(path, quantity)``; :func:`read_two_column` reads it back.
    """
    result.to_anybody(path, quantity)


# --- parsing ------------------------------------------------------------------------------


def _label(path) -> str:
    return os.fspath(path) if isinstance(path, (str, os.PathLike)) else repr(path)


def _read(path, names):
    label = _label(path)
    with open(path, "rb") as fh:
        raw = fh.read()
    try:
        text = raw.decode("utf-8-sig")
    except UnicodeDecodeError:
        text = raw.decode("latin-1")  # e.g. a Windows export with a degree sign in the header
    if "\x00" in text:
        raise ValueError(f"{label}: not a text file (it contains NUL bytes); expected two "
                         f"columns of numbers ({names[0]}, {names[1]})")
    t, y, lines = [], [], []
    n_lines = 0
    for n, line in enumerate(text.splitlines(), start=1):
        n_lines = n
        content = line.split(COMMENT, 1)[0].strip()
        if not content:
            continue
        fields = _split(content)
        numbers = [_number(f) for f in fields]
        if all(x is None for x in numbers):
            if not t:
                continue  # header row
            raise ValueError(f"{label}, line {n}: expected two numbers ({names[0]}, {names[1]}) "
                             f"but found text {content!r}; header lines must come before the "
                             "data")
        if len(fields) != 2:
            raise ValueError(f"{label}, line {n}: expected 2 columns ({names[0]}, {names[1]}), "
                             f"found {len(fields)}: {content!r}")
        for col, (field, x) in enumerate(zip(fields, numbers, strict=True)):
            if x is None:
                what = "an empty field" if not field else repr(field)
                raise ValueError(f"{label}, line {n}, column {col + 1}: {what} is not a number "
                                 f"({names[col]})")
            if not math.isfinite(x):
                raise ValueError(f"{label}, line {n}, column {col + 1}: {names[col]} must be a "
                                 f"finite number, got {field!r}")
        t.append(numbers[0])
        y.append(numbers[1])
        lines.append(n)
    if len(t) < 2:
        where = (f"only line {lines[0]}" if lines
                 else f"none in {n_lines} line{'s' if n_lines != 1 else ''}")
        raise ValueError(f"{label}: needs at least 2 data rows ({names[0]}, {names[1]}), "
                         f"found {len(t)} ({where})")
    t_arr, y_arr = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    try:
        check_samples(f"times in {label}", t_arr, f"{names[1]} values in {label}", y_arr)
    except ValueError as err:
        steps = np.diff(t_arr)
        if not np.any(steps <= 0):
            raise ValueError(f"{label}: {err}") from None
        i = int(np.argmax(steps <= 0))
        raise ValueError(
            f"{label}, line {lines[i + 1]}: time {t_arr[i + 1]:.6g} s does not come after "
            f"{t_arr[i]:.6g} s on line {lines[i]}; times must be strictly increasing "
            "(sorted, no repeated times)"
        ) from None
    return t_arr, y_arr, lines


def _split(content: str) -> list[str]:
    for sep in (",", ";"):
        if sep in content:
            fields = [f.strip() for f in content.split(sep)]
            if len(fields) > 1 and not fields[-1]:
                fields.pop()  # one trailing separator
            return fields
    return content.split()


def _number(field: str) -> float | None:
    """The field as a float, or None if it is not a number (underscores are not numbers)."""
    if not field or "_" in field:
        return None
    try:
        return float(field)
    except ValueError:
        return None
