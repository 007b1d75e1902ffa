"""The core's error messages said on the command line: one line, with the option in front.

The core's checks name the quantity ("initial_muscle_length = 0.5 m is out of range ...");
a user typed an option. :class:`Options` maps the quantities a message may start with to the
options that set them, so the line reads ``--initial-length: initial_muscle_length = ...``.
"""

from __future__ import annotations

import re

import musclelab as ml

from .errors import CliError


def one_line(text) -> str:
    """``text`` with its line breaks (and the spaces around them) as single spaces."""
    return re.sub(r"\s*\n\s*", " ", str(text)).strip()


class Options:
    """Which option set which quantity, for messages that start with the quantity's name."""

    def __init__(self, starts: dict[str, str] | None = None):
        self.starts = dict(starts or {})
        self.mentions: dict[str, str] = {}
        self.notes: dict[str, str] = {}

    def set(self, word: str, option: str) -> None:
        """A message starting with ``word`` is about ``option``."""
        self.starts[word] = option

    def mention(self, words: str, option: str) -> None:
        """A message no start matches but that mentions ``words`` is about ``option``."""
        self.mentions[words] = option

    def note(self, word: str, note: str) -> None:
        """A message starting with ``word`` (no option set it) gets ``note`` at its end."""
        self.notes[word] = note

    def name(self, message: str) -> str:
        """``message`` with the option that set its quantity in front (or its note after)."""
        for word, option in self.starts.items():
            if re.match(rf"{re.escape(word)}\b", message):
                return f"{option}: {message}"
        for word, note in self.notes.items():
            if re.match(rf"{re.escape(word)}\b", message):
                return f"{message} ({note})"
        for words, option in self.mentions.items():
            if re.search(rf"\b{re.escape(words)}\b", message):
                return f"{option}: {message}"
        return message

    def call(self, function, *args, **kwargs):
        """``function(*args, **kwargs)``, its ValueError as a :class:`CliError` naming the
        option (a start outside the model's domain is said as it is: no option is wrong)."""
        try:
            return function(*args, **kwargs)
        except ml.ModelDomainError as err:
            raise CliError(str(err)) from None
        except ValueError as err:
            raise CliError(self.name(str(err))) from None
