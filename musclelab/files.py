"""The paths that the readers and writers of :mod:`musclelab.io` and :class:`musclelab.Result`
are given: checked before anything is opened, and the system's refusals said in words.

The rule: every refusal is a :class:`ValueError` whose message starts with the path and names
the file (the activation file, the CSV file, ...), or, for a value that is no path, names the
argument and the value, and says what is wrong and what to do. A path must
be a ``str`` or an :class:`os.PathLike` (an int is not taken as a file descriptor, bytes not as
a path); an empty path is refused; a reader reads regular files only (not a folder, a pipe or a
device). When the system refuses the file (missing, a folder, under a file, no permission, disk
full), the error is a :class:`FileAccessError`: a ValueError that is also an :class:`OSError`
(as :class:`io.UnsupportedOperation` is both) with the system's ``errno``, ``strerror`` and the
path as ``filename``, so that ``except OSError`` keeps working.
"""

from __future__ import annotations

import contextlib
import errno
import os
import stat
from pathlib import Path

__all__ = ["FileAccessError", "as_path", "open_to_read", "writing", "making_folder"]


class FileAccessError(OSError, ValueError):
    """A file that the system does not let musclelab read or write, in words.

    Both a :class:`ValueError` (bad input: the path) and an :class:`OSError` with the system's
    ``errno`` and ``strerror``; ``filename`` is the path as given (a ``str``).

    Parameters
    ----------
    message : str
        What is wrong and what to do, starting with the path.
    cause : OSError, optional
        The system's error (its ``errno`` and ``strerror`` are kept).
    path : str, optional
        The path as given.
    """

    def __init__(self, message: str, cause: OSError | None = None, path: str | None = None):
        super().__init__(message)
        if cause is not None:
            self.errno, self.strerror = cause.errno, cause.strerror
        self.filename = path

    def __str__(self) -> str:
        return self.args[0]


def as_path(path, what: str, *, instead: str = "") -> str:
    """``path`` as a ``str``, if it names a file.

    Parameters
    ----------
    path
        What was given as the path.
    what : str
        What the file is, for messages ("activation file").
    instead : str
        Added to the message about a value that is not a path (what to use instead).

    Returns
    -------
    str
        ``os.fspath(path)``.

    Raises
    ------
    ValueError
        If ``path`` is not a ``str`` or :class:`os.PathLike` of a ``str`` (an int, a bool,
        None, bytes, ...), or is empty.
    """
    text = os.fspath(path) if isinstance(path, os.PathLike) else path
    if not isinstance(text, str):
        raise ValueError(f"{what} must be a path (a str or pathlib.Path), got {path!r} "
                         f"({type(path).__name__}){instead}")
    if not text:
        raise ValueError(f"{what}: the path is empty; give the path of the file")
    return text


def open_to_read(path: str, what: str):
    """``open(path, "rb")`` for a regular file; :class:`FileAccessError` (or, for a pipe or a
    device, a :class:`ValueError`) in words otherwise. ``path`` comes from :func:`as_path`."""
    try:
        info = os.stat(path)
        if stat.S_ISDIR(info.st_mode):
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), path)
        if not stat.S_ISREG(info.st_mode):
            raise ValueError(f"{path}: cannot read the {what}: it is not a regular file (a "
                             f"pipe, device or socket); give the path of {_a(what)}")
        return open(path, "rb")
    except OSError as err:
        raise _refusal(err, path, f"cannot read the {what}", what, reading=True) from err


@contextlib.contextmanager
def writing(target, what: str):
    """A text file to write ``what`` to: ``target`` itself if it is an open file (anything with
    ``write``; its errors are left as they are, e.g. a closed pipe), else the file at the path
    ``target``, replaced, whose every :class:`OSError` becomes a :class:`FileAccessError`.

    Raises
    ------
    ValueError
        If ``target`` is neither an open file nor a path (see :func:`as_path`).
    FileAccessError
        If the system refuses to create or write the file.
    """
    if hasattr(target, "write") and not isinstance(target, (str, os.PathLike)):
        yield target
        return
    path = as_path(target, what, instead="; or give a text file open for writing")
    try:
        with open(path, "w", encoding="utf-8") as fh:
            yield fh
    except OSError as err:
        if isinstance(err, FileAccessError):
            raise
        raise _refusal(err, path, f"cannot write the {what}", what, reading=False) from err


def making_folder(folder, what: str) -> Path:
    """The folder ``folder``, created with its parents if missing.

    Raises
    ------
    ValueError
        If ``folder`` is not a path (see :func:`as_path`).
    FileAccessError
        If it is a file, lies under a file, or cannot be created.
    """
    path = as_path(folder, "folder", instead=f" (the folder for {what})")
    try:
        Path(path).mkdir(parents=True, exist_ok=True)
    except FileExistsError as err:  # exist_ok=True: a file of that name is in the way
        raise FileAccessError(f"{path}: cannot write {what}: it is a file, not a folder; give "
                              "the path of a folder (it is created if missing)", err, path
                              ) from err
    except OSError as err:
        raise _refusal(err, path, f"cannot write {what}", "folder", reading=False) from err
    return Path(path)


def _refusal(err: OSError, path: str, doing: str, what: str, *, reading: bool
             ) -> FileAccessError:
    """The system's refusal ``err`` for ``path`` in words: what is wrong and what to do."""
    folder = os.path.dirname(path)
    if isinstance(err, FileNotFoundError) and reading:
        where = ("" if os.path.isabs(path)
                 else f" (a relative path starts in the current folder, {os.getcwd()})")
        why = f"no such file; check the name and the folder{where}"
    elif isinstance(err, FileNotFoundError) and folder and not os.path.isdir(folder):
        why = (f"the folder {folder} does not exist; create it or choose a path in a folder "
               "that exists")
    elif isinstance(err, NotADirectoryError):
        in_the_way = _file_in_the_way(path)
        why = (f"{in_the_way} is a file, not a folder; choose a path in a folder"
               if in_the_way else "a part of the path is a file, not a folder; check the path")
    elif isinstance(err, IsADirectoryError):
        why = (f"it is a folder, not a file; give the path of the {what} in it" if reading
               else f"it is a folder; give the path of a file in it (the {what})")
    elif isinstance(err, PermissionError):
        why = (f"permission denied; check the permissions of the file and its folder, or "
               f"choose a folder you may {'read' if reading else 'write to'}")
    else:
        why = err.strerror or str(err)
    return FileAccessError(f"{path}: {doing}: {why}", err, path)


def _file_in_the_way(path: str) -> str | None:
    """The first part of ``path`` that is a file where a folder should be."""
    for parent in reversed(Path(path).parents):
        if parent.exists() and not parent.is_dir():
            return str(parent)
    return None


def _a(what: str) -> str:
    return f"an {what}" if what[:1] in "aeiou" else f"a {what}"
