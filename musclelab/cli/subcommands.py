"""One sub-command per registered experiment under simulate, equilibria, compare and
export-anybody, and what each of them reads from its options.

The experiments are read from :data:`musclelab.EXPERIMENTS` when the parser is built, so an
experiment registered there (a new module, or a test's) has its sub-command
(``musclelab simulate quick-release ...``) without a change here. A sub-command's parser
carries its description in ``args.description``.
"""

from __future__ import annotations

from dataclasses import dataclass

import musclelab as ml

from . import activation, experiment, muscle, notes
from .argtypes import number, samples
from .messages import Options
from .parser import add_parser, help_text


def add_experiments(parser, add_arguments, *, start: bool, exit_note: str) -> None:
    """Under ``parser``, a sub-command per experiment with its options, the activation, the
    muscle parameters and the command's own (``add_arguments(sub_parser)``); ``start=False``
    leaves out the start state."""
    sub = parser.add_subparsers(dest="experiment", metavar="EXPERIMENT", required=True,
                                title="experiments")
    for description in ml.EXPERIMENTS.values():
        p = add_parser(sub, experiment.command_name(description),
                       help=help_text(description.summary),
                       description=f"{description.title} experiment ({description.summary}). "
                                   f"{description.text}",
                       epilog=f"{notes.UNITS}\n\n{notes.FILE}\n\n{exit_note}")
        experiment.add_options(p, description, start=start)
        activation.add_options(p)
        muscle.add_options(p)
        add_arguments(p)
        p.set_defaults(description=description)


def add_run_options(parser):
    """The group "simulation and output" with --duration and --samples (returned, for the
    command's own output options)."""
    s = parser.add_argument_group("simulation and output")
    s.add_argument("--duration", metavar="T", default=1.0,
                   type=number("duration", "s", 0.0, low_inclusive=False),
                   help="simulated time [s] (default: 1)")
    s.add_argument("--samples", metavar="N", type=samples, default=1001,
                   help="number of equally spaced output samples from 0 to T, both "
                        "included (default: 1001)")
    return s


@dataclass(frozen=True)
class Chosen:
    """What the options of an experiment sub-command chose."""

    parameters: ml.MuscleParameters
    experiment: object
    title: str
    words: str  # the experiment's inputs and the activation, for a summary
    options: Options  # which option set which quantity


def chosen(args, *, start: bool = True) -> Chosen:
    """The parameter set, the activation and the experiment the options give (errors as
    :class:`~.errors.CliError` naming the option)."""
    parameters = muscle.from_args(args)
    level, activation_words = activation.from_args(args)
    setup = experiment.from_args(args, args.description, parameters, level, start=start)
    if start:
        setup.options.set("duration", "--duration")
        setup.options.set("samples", "--samples")
    return Chosen(parameters, setup.experiment, args.description.title,
                  f"{setup.words}; {activation_words}", setup.options)
