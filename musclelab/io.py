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
- times strictly increasing; every value finite; at least 2 rows;
- at most :data:`MAX_FILE_BYTES` bytes and :data:`~musclelab.profiles.MAX_KNOTS` rows.

Nothing in a file is evaluated: every field is parsed as a number by :func:`float` or rejected.

Errors, of every reader and writer here and of :meth:`musclelab.Result.to_csv` and
:meth:`~musclelab.Result.to_anybody` (:mod:`musclelab.files`): each refusal is a
:class:`ValueError` whose message starts with the file's path (and the line number, for what is
in it) or names the argument and the value given, and says what is wrong and what to do, so the
command line and the dashboard can show it as it is. A path is a ``str`` or a
:class:`pathlib.Path` (an int is not a file descriptor, bytes are not a path; the writers also
take a text file open for writing); the contents given to ``parse_*`` are bytes; what is written
is a :class:`musclelab.Result`. When the system refuses the file (missing, a folder, under a
file, no permission), the error is a :class:`FileAccessError`, also an :class:`OSError` with the
system's ``errno`` and the path as ``filename``.

Writing: :func:`write_anybody` writes AnyBody's two input files of a run, ``timepos.txt`` (time,
total length) and ``timeforce.txt`` (time, tendon force); :meth:`musclelab.Result.to_csv`
(:func:`write_csv`) every output column with a ``name [unit]`` header;
:meth:`musclelab.Result.to_anybody` (:func:`write_two_column`) ``t`` and one quantity as two
columns without header, the format this module reads.
"""

from __future__ import annotations

import math
import os

import numpy as np

from .files import FileAccessError, as_path, making_folder, open_to_read
from .profiles import MAX_KNOTS, SampledProfile, sampled_activation, sampled_length
from .result import Result
from .validation import check_samples, parse_number

__all__ = ["FileAccessError", "parse_activation", "parse_two_column", "read_activation",
           "read_length", "read_two_column", "write_anybody", "write_csv", "write_two_column"]

COMMENT = "#"
#: The largest file read (a 100 000-row two-column export is about 3 MB).
MAX_FILE_BYTES = 10_000_000
#: AnyBody's input files of a run: the total length and the tendon force against time.
ANYBODY_FILES = {"timepos.txt": "total_length", "timeforce.txt": "tendon_force"}


def read_two_column(path, *, names: tuple[str, str] = ("time", "value")):
    """Read ``(t, values)`` as two float arrays from a two-column text file (layout above).

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    names : tuple of str
        The words used for the two columns in error messages.

    Returns
    -------
    t, values : numpy.ndarray
        The two columns, ``t`` strictly increasing.

    Raises
    ------
    ValueError
        If ``path`` is not a path or the file breaks the layout (the message names the line);
        :class:`FileAccessError` if the system refuses the file.
    """
    t, y, _ = _read(path, names, "two-column file")
    return t, y


def read_activation(path, *, clip: bool = False) -> SampledProfile:
    """Activation profile ``phi(t)`` from a two-column file (``t`` [s], ``phi`` [1]).

    The samples are interpolated with PCHIP (no overshoot) and held constant before the first
    and after the last time, as :func:`musclelab.sampled_activation` does.

    Parameters
    ----------
    path : str or os.PathLike
        The file (layout above).
    clip : bool
        Clip values outside [0, 1] to it instead of refusing them: AnyBody's muscle activity
        exceeds 1 where the muscle is too weak for the motion, and the model then works at full
        activation (the profile's ``clipped_samples`` counts them).

    Returns
    -------
    SampledProfile
        The activation, for an experiment's ``activation``.

    Raises
    ------
    ValueError
        If ``path`` is not a path, the file breaks the layout, or a value is outside [0, 1]
        and ``clip`` is false (the message names the line); :class:`FileAccessError` if the
        system refuses the file.
    """
    t, phi, lines = _read(path, ("time", "activation"), "activation file",
                           "parse_activation")
    return _activation(t, phi, lines, os.fspath(path), clip)


def parse_activation(data: bytes, name: str, *, clip: bool = False) -> SampledProfile:
    """:func:`read_activation` for the contents ``data`` of an uploaded file called ``name``.

    Parameters
    ----------
    data : bytes
        The file's contents.
    name : str
        Its name, in the messages.
    clip : bool, optional
        As for :func:`read_activation`.

    Returns
    -------
    SampledProfile
        The activation, for an experiment's ``activation``.

    Raises
    ------
    ValueError
        If ``data`` is not bytes, ``name`` not a str, or the contents are refused.
    """
    t, phi, lines = _parse(_contents(data, name), name, ("time", "activation"))
    return _activation(t, phi, lines, name, clip)


def _activation(t, phi, lines, label, clip):
    outside = np.flatnonzero((phi < 0.0) | (phi > 1.0))
    if outside.size and not clip:
        i = int(outside[0])
        more = f" (and {outside.size - 1} more)" if outside.size > 1 else ""
        raise ValueError(f"{label}, line {lines[i]}: activation {phi[i]:.6g} is outside "
                         f"[0, 1]{more}; clip it to [0, 1] if the file means full activation "
                         "there (clip=True; on the command line --clip-activation)")
    return sampled_activation(t, phi, clip=clip)


def read_length(path) -> SampledProfile:
    """Total-length profile ``L(t)`` from a two-column file (``t`` [s], ``L`` [m], all > 0).

    PCHIP-interpolated (no overshoot), held constant outside the sampled times, as
    :func:`musclelab.sampled_length` does.

    Parameters
    ----------
    path : str or os.PathLike
        The file (layout above).

    Returns
    -------
    SampledProfile
        The total length, for ``ml.Generic(total_length=...)``.

    Raises
    ------
    ValueError
        If ``path`` is not a path, the file breaks the layout or a length is not > 0 (the
        message names the line); :class:`FileAccessError` if the system refuses the file.
    """
    t, L, lines = _read(path, ("time", "total length"), "total-length file")
    bad = np.flatnonzero(L <= 0.0)
    if bad.size:
        i = int(bad[0])
        raise ValueError(f"{os.fspath(path)}, line {lines[i]}: total length {L[i]:.6g} m must "
                         "be > 0 m (lengths are in metres)")
    return sampled_length(t, L)


def write_csv(result, path) -> None:
    """Write every output array of ``result`` as a CSV column (same as ``result.to_csv``).

    Parameters
    ----------
    result : Result
        The run.
    path : str, os.PathLike or text file
        The file (replaced), or a text file open for writing.

    Raises
    ------
    ValueError
        If ``result`` is not a :class:`~musclelab.Result` or ``path`` not a path or open file;
        :class:`FileAccessError` if the system refuses the file.
    """
    _check_result(result).to_csv(path)


def write_two_column(result, path, quantity: str = "activation") -> None:
    """Write ``t`` and one quantity of ``result`` as two columns, no header.

    Same as ``result.to_anybody(path, quantity)``; :func:`read_two_column` reads it back.

    Parameters
    ----------
    result : Result
        The run.
    path : str, os.PathLike or text file
        The file (replaced), or a text file open for writing.
    quantity : str
        An output column of ``result`` other than ``t``.

    Raises
    ------
    ValueError
        If ``result`` is not a :class:`~musclelab.Result`, ``path`` not a path or open file,
        or ``quantity`` unknown; :class:`FileAccessError` if the system refuses the file.
    """
    _check_result(result).to_anybody(path, quantity)


def write_anybody(result, folder) -> dict:
    """Write AnyBody's input files of ``result`` into ``folder`` (created if needed).

    ``timepos.txt`` (time [s], total length [m]) and ``timeforce.txt`` (time [s], tendon
    force [N]): ASCII, two columns, one row per sample.

    Parameters
    ----------
    result : Result
        The run.
    folder : str or os.PathLike
        The folder; files of those names in it are replaced.

    Returns
    -------
    dict
        File name -> :class:`pathlib.Path` written.

    Raises
    ------
    ValueError
        If ``result`` is not a :class:`~musclelab.Result` or ``folder`` not a path;
        :class:`FileAccessError` if ``folder`` is a file, lies under a file or the system
        refuses to create it or its files.
    """
    _check_result(result)
    folder = making_folder(folder, "AnyBody's files")
    written = {}
    for name, quantity in ANYBODY_FILES.items():
        written[name] = folder / name
        result.to_anybody(written[name], quantity)
    return written


def _check_result(result) -> Result:
    if not isinstance(result, Result):
        raise ValueError(f"result must be a musclelab.Result (what ml.simulate returns), got "
                         f"{result!r}")
    return result


# --- parsing ------------------------------------------------------------------------------


def _read(path, names, what, parser="parse_two_column"):
    label = as_path(path, what, instead=f"; for the contents of a file use {parser}(data, name)")
    with open_to_read(label, what) as fh:
        size = os.fstat(fh.fileno()).st_size
        if size > MAX_FILE_BYTES:
            raise ValueError(f"{label}: the file has {size} bytes; at most {MAX_FILE_BYTES} "
                             "are read (resample the data more coarsely)")
        try:
            raw = fh.read(MAX_FILE_BYTES + 1)
        except OSError as err:
            raise FileAccessError(f"{label}: cannot read the {what}: "
                                  f"{err.strerror or err}", err, label) from err
    return _parse(raw, label, names)


def parse_two_column(data: bytes, name: str, names: tuple[str, str] = ("time", "value")):
    """:func:`read_two_column` for the contents ``data`` of a file called ``name``.

    Parameters
    ----------
    data : bytes
        The file's contents.
    name : str
        Its name, in the messages.
    names : tuple of str, optional
        The words for the two columns in the messages.

    Returns
    -------
    tuple of numpy.ndarray
        ``(t, values)``.

    Raises
    ------
    ValueError
        If ``data`` is not bytes, ``name`` not a str, or the contents are refused.
    """
    t, y, _ = _parse(_contents(data, name), name, names)
    return t, y


def _contents(data, name) -> bytes:
    if not isinstance(name, str):
        raise ValueError(f"name must be the file's name (a str), got {name!r}")
    if isinstance(data, (bytearray, memoryview)):
        return bytes(data)
    if not isinstance(data, bytes):
        hint = ("; encode the text (text.encode()), or read a file by its path with read_*"
                if isinstance(data, str) else "")
        raise ValueError(f"the contents of {name} must be bytes, got {type(data).__name__}"
                         f"{hint}")
    return data


def _parse(raw: bytes, label: str, names):
    if len(raw) > MAX_FILE_BYTES:
        raise ValueError(f"{label}: the file has more than {MAX_FILE_BYTES} bytes; at most "
                         f"{MAX_FILE_BYTES} are read (resample the data more coarsely)")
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
        if len(t) > MAX_KNOTS:
            raise ValueError(f"{label}, line {n}: more than {MAX_KNOTS} data rows; at most "
                             f"{MAX_KNOTS} are read (resample the data more coarsely)")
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


#: Words float() reads as a non-finite number: kept, so that the message says "finite".
NON_FINITE = {"inf", "infinity", "nan"}


def _number(field: str) -> float | None:
    """The field as a float if it is a plain decimal number (validation.parse_number: no
    underscores, no digits of other scripts), inf or nan; else None."""
    value = parse_number(field)
    if value is None and field.strip().lstrip("+-").lower() in NON_FINITE:
        return float(field)
    return value
