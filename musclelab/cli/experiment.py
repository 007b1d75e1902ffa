"""An experiment's options, built from its description, and the experiment they give.

Every registered experiment (:data:`musclelab.EXPERIMENTS`) is offered the same way, so a new
experiment module appears on the command line with nothing written here:

- each :class:`~musclelab.experiments.Input` is an option (``Input.option``) with its meaning
  and unit as help, an example value from the soleus preset, and ``required`` unless it is
  optional (``Input.optional`` says what it then is), replaced by a file, or has a standard
  default (``Input.standard``: the generic experiment's rate C = 8 1/s, the thesis's); a
  default scaled to the muscle is only an example;
- each :class:`~musclelab.experiments.FileInput` is an option ``FILE`` that replaces some
  inputs: given, none of them may be; not given, those it replaces are needed;
- ``start=False`` (equilibria) leaves out the start state (``Input.start``); the experiment is
  then built with the preset's defaults for it, which equilibria do not use.
"""

from __future__ import annotations

from dataclasses import dataclass

import musclelab as ml

from .argtypes import number
from .errors import CliError
from .files import read, reader_of
from .messages import Options
from .parser import help_text


@dataclass(frozen=True)
class Setup:
    """The experiment built from the options, a few words for a summary, and which option
    set which of its quantities (for error messages)."""

    experiment: object
    words: str
    options: Options


def command_name(description) -> str:
    """The sub-command of an experiment: its name with '-' for '_' ("quick-release")."""
    return description.name.replace("_", "-")


def _dest(item) -> str:
    return f"experiment_{item.name}"


def _file_dest(item) -> str:
    return f"experiment_file_{item.name}"


def _replaced_by(description) -> dict:
    """Input name -> the FileInput that replaces it."""
    return {name: f for f in description.files for name in f.replaces}


def standard_default(item):
    """The standard default of ``item`` (``Input.standard``), else None."""
    return item.default(ml.soleus()) if item.standard else None


def _offered(description, start: bool):
    return [item for item in description.inputs if start or not item.start]


def _and(words, last="and") -> str:
    words = list(words)
    return words[0] if len(words) == 1 else f"{', '.join(words[:-1])} {last} {words[-1]}"


def _input_help(item, example, constant, file) -> str:
    notes = []
    if item.optional:
        notes.append(f"default: {item.optional}")
    elif constant is not None:
        notes.append(f"default: {constant:g}")
    else:
        notes.append(f"e.g. {example} for soleus")
        if file is not None:
            notes.append(f"required unless {file.option}")
    if file is not None and (item.optional or constant is not None):
        notes.append(f"not with {file.option}")
    return f"{item.meaning} [{item.unit}] ({'; '.join(notes)})"


def add_options(parser, description, *, start: bool = True) -> None:
    """The group "experiment": an option per input (without the start if not ``start``) and
    per file that may replace inputs."""
    group = parser.add_argument_group("experiment")
    replaced_by = _replaced_by(description)
    soleus = ml.soleus()
    for item in _offered(description, start):
        example = f"{item.default(soleus):.4g}"
        constant = standard_default(item)
        file = replaced_by.get(item.name)
        group.add_argument(
            item.option, dest=_dest(item), metavar=item.symbol,
            type=number(item.label, item.unit, example=example),
            required=not item.optional and constant is None and file is None,
            help=help_text(_input_help(item, example, constant, file)))
    for file in description.files:
        replaced = [description.input(name).option for name in file.replaces]
        group.add_argument(file.option, dest=_file_dest(file), metavar="FILE",
                           help=help_text(f"instead of {_and(replaced)}: {file.meaning}"))


def _value_words(item, value) -> str:
    if item.unit == "m":
        return f"{item.label} {value * 1e3:.1f} mm"
    return f"{item.label} {value:g}" + ("" if item.unit == "1" else f" {item.unit}")


def _read_files(args, description, options: Options) -> tuple[dict, dict]:
    """The profiles of the files given (by FileInput name) and their words (by the name of the
    first input each replaces); an error for a file combined with what it replaces, or for
    neither given."""
    profiles, words = {}, {}
    for file in description.files:
        replaced = [description.input(name) for name in file.replaces]
        path = getattr(args, _file_dest(file))
        quantity = file.name.replace("_", " ")
        if path is None:
            needed = [i.option for i in replaced
                      if not i.optional and standard_default(i) is None]
            missing = [i.option for i in replaced
                       if i.option in needed and getattr(args, _dest(i)) is None]
            if missing:
                raise CliError(f"{command_name(description)} needs the {quantity}: give "
                               f"{_and(needed)} (missing: {', '.join(missing)}), or "
                               f"{file.option}")
            options.set(file.name, replaced[0].option)  # the profile starts at the first
            continue
        combined = [i.option for i in replaced if getattr(args, _dest(i)) is not None]
        if combined:
            raise CliError(f"{file.option} gives the whole {quantity}; do not combine it "
                           f"with {_and([i.option for i in replaced], 'or')}")
        profile = read(file.option, path, reader_of(file.reads))
        profiles[file.name] = profile
        words[replaced[0].name] = f"{quantity} from {path} ({len(profile.t)} samples)"
        options.set(file.name, file.option)
        options.mention(quantity, file.option)
    return profiles, words


def from_args(args, description, parameters, activation, *, start: bool = True) -> Setup:
    """The experiment ``description`` builds from the options in ``args``, with
    ``activation`` (a level or a profile); without ``start``, the start state is the
    preset's default."""
    options = Options()
    values, file_words = _read_files(args, description, options)
    replaced = {name for f in description.files if f.name in values for name in f.replaces}
    words = []
    for item in description.inputs:
        if item.name in file_words:
            words.append(file_words[item.name])
        if item.name in replaced:
            continue
        if item.start and not start:
            if not item.optional:
                options.note(item.name, f"equilibria leave out the start: {item.option} is "
                                        f"{parameters.name}'s default here")
            continue
        value = getattr(args, _dest(item))
        if value is None and not item.optional:
            value = standard_default(item)
        values[item.name] = value
        options.set(item.name, item.option)
        options.set(item.label, item.option)
        if value is not None:
            words.append(_value_words(item, value))
    if start:
        experiment = options.call(description.build, values, activation)
    else:
        experiment = options.call(description.experiment, parameters, activation, **values)
    return Setup(experiment, ", ".join(words), options)
