"""Reading the two-column files an option names, with the option in every error."""

from __future__ import annotations

from .. import io as mlio
from .errors import CliError

#: What a :class:`~musclelab.experiments.FileInput` ``reads`` -> the reader of such a file.
READERS = {"length": mlio.read_length}


def read(option: str, path, reader):
    """``reader(path)``; a file that cannot be read or parsed is a CliError naming ``option``."""
    try:
        return reader(path)
    except ValueError as err:  # ml.io.FileAccessError too: the path and what to do
        raise CliError(f"{option}: {err}") from None
    except OSError as err:
        raise CliError(f"{option}: cannot read {path!r}: {err.strerror or err}") from None


def reader_of(reads: str):
    """The reader of the files a FileInput ``reads`` (a clear error for a kind not known)."""
    try:
        return READERS[reads]
    except KeyError:
        raise CliError(f"the command line cannot read files of {reads!r} yet (known: "
                       f"{', '.join(READERS)})") from None
