"""The commands of ``musclelab``, in one table, and the parser built from it.

Each :class:`Command` says its name, its help line and page, how it adds its arguments and its
handler (``args.handler``, returning the exit status). The experiment commands add a
sub-command per registered experiment (:mod:`.subcommands`). ``serve`` and ``export-html``
keep their options beside their servers and are registered here by their own ``add_command``.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass

import musclelab as ml

from ..classroom.command import add_command as add_serve
from ..site.command import add_command as add_export_html
from . import notes
from .commands import compare, equilibria, export_anybody, presets, simulate
from .parser import Formatter, Parser, add_parser
from .subcommands import add_experiments


@dataclass(frozen=True)
class Command:
    """A command defined here: its words, its arguments and its handler."""

    name: str
    help: str
    description: str
    epilog: str
    add_arguments: Callable  # add_arguments(parser)
    handler: Callable  # handler(args) -> exit status

    def register(self, subparsers) -> None:
        """Add the command to the ``musclelab`` parser's ``subparsers``."""
        p = add_parser(subparsers, self.name, help=self.help, description=self.description,
                       epilog=self.epilog)
        self.add_arguments(p)
        p.set_defaults(handler=self.handler)


@dataclass(frozen=True)
class Registered:
    """A command that defines its own parser: ``register(subparsers)`` adds it."""

    name: str
    register: Callable


def _per_experiment(module, *, start: bool, exit_note: str) -> Callable:
    """``add_arguments`` of an experiment command: a sub-command per experiment."""
    return functools.partial(add_experiments, add_arguments=module.add_arguments, start=start,
                             exit_note=exit_note)


def _experiment_command(name: str, module, *, start: bool, exit_note: str) -> Command:
    return Command(name, module.HELP, module.DESCRIPTION, f"{notes.UNITS}\n\n{exit_note}",
                   _per_experiment(module, start=start, exit_note=exit_note), module.run)


COMMANDS = (
    _experiment_command("simulate", simulate, start=True, exit_note=notes.EXIT_RUN),
    _experiment_command("equilibria", equilibria, start=False, exit_note=notes.EXIT_CHECK),
    _experiment_command("compare", compare, start=True, exit_note=notes.EXIT_CHECK),
    _experiment_command("export-anybody", export_anybody, start=True, exit_note=notes.EXIT_RUN),
    Command("presets", presets.HELP, presets.DESCRIPTION, notes.UNITS, presets.add_arguments,
            presets.run),
    Registered("export-html", add_export_html),
    Registered("serve", functools.partial(add_serve, formatter_class=Formatter)),
)

DESCRIPTION = ("musclelab: a muscle-tendon model with an evolution law for the contractile "
               "element (Rodriguez Roca 2019). Simulate an experiment, find its equilibria (the "
               "points A, B, C), or list the parameter presets.")
EXAMPLES = ("Examples:\n"
            "  musclelab simulate isometric --total-length 0.423 --initial-length 0.048\n"
            "  musclelab simulate isotonic --load 1300 --initial-length 0.025 --out r.csv\n"
            "  musclelab equilibria isotonic --load 1300\n"
            "  musclelab presets")


def build_parser() -> Parser:
    """The full ``musclelab`` parser (each command's handler is ``args.handler``)."""
    top = Parser(prog="musclelab", formatter_class=Formatter, allow_abbrev=False,
                 description=DESCRIPTION,
                 epilog=f"{notes.UNITS}\n\n{notes.EXIT_RUN}\n\n{EXAMPLES}")
    top.add_argument("--version", action="version", version=f"musclelab {ml.__version__}")
    subparsers = top.add_subparsers(dest="command", metavar="COMMAND", required=True,
                                    title="commands")
    for command in COMMANDS:
        command.register(subparsers)
    return top
