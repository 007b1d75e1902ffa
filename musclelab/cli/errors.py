"""The command line's two exceptions, in a module that imports nothing of musclelab.

Any module may raise them (the option groups, the handlers, the parser) without importing the
command line's entry point, so no import circle can form around an error type again.
"""

from __future__ import annotations


class CliError(Exception):
    """An error already phrased for the user (one line, usually naming the option)."""


class Exit(Exception):
    """argparse wants to stop (``--help``, ``--version``) with this exit status."""

    def __init__(self, status: int):
        super().__init__(status)
        self.status = status
