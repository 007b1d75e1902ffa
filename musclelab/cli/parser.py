"""argparse as the command line uses it: errors as one line, help paragraphs wrapped.

argparse's own ``error`` prints the usage and calls ``sys.exit``; here it raises
:class:`~.errors.CliError`, so that :func:`~.entry.main` prints one line
``musclelab: error: ...`` and returns the exit status instead of exiting the interpreter.
"""

from __future__ import annotations

import argparse
import sys
import textwrap

from .errors import CliError, Exit


class Parser(argparse.ArgumentParser):
    """argparse without sys.exit and without a usage dump: errors become one line."""

    def error(self, message):
        raise CliError(f"{message} (see '{self.prog} --help')")

    def exit(self, status=0, message=None):
        if message:
            self._print_message(message, sys.stderr)
        raise Exit(status)


class Formatter(argparse.HelpFormatter):
    """Wraps description and epilog paragraphs; keeps indented lines (examples) as they are."""

    def __init__(self, prog):
        super().__init__(prog, max_help_position=34)

    def _fill_text(self, text, width, indent):
        out = []
        for para in text.split("\n\n"):
            if para.startswith("  ") or "\n  " in para:
                out.append("\n".join(indent + line for line in para.splitlines()))
            else:
                out.append(textwrap.fill(" ".join(para.split()), width, initial_indent=indent,
                                         subsequent_indent=indent))
        return "\n\n".join(out)


def add_parser(subparsers, name: str, *, help: str, description: str, epilog: str = ""):
    """A sub-command parser with the command line's formatter and no abbreviated options."""
    return subparsers.add_parser(name, help=help, description=description, epilog=epilog,
                                 formatter_class=Formatter, allow_abbrev=False)


def help_text(text: str) -> str:
    """``text`` as an argparse help string: argparse %-formats help, so '%' is doubled."""
    return text.replace("%", "%%")
