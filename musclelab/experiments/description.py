"""What an experiment is, said once: its inputs and what it prescribes, measures and shows.

Each experiment module declares one :class:`ExperimentDescription`: its name and words, its
:class:`Input` s (symbol, unit, meaning, command-line option, lab control, the range a slider
offers and the default, the thesis's case scaled to the parameter set, all in SI units), what
it prescribes, the response a comparison measures, the words of its load line, and how to build
the experiment from the values of its inputs. The command line's options, the labs' controls,
the comparison lab's choice of experiment and the figures' labels are all built from it, so an
experiment is added by writing its module (and its loading), nothing else.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass


@dataclass(frozen=True)
class Input:
    """One input of an experiment (SI units).

    Attributes
    ----------
    name : str
        Its key among the experiment's values (the experiment's field where it has one).
    symbol, unit : str
        As in model.md ("L", "m"); ``unit`` "1" for a number without unit.
    label : str
        Words before the symbol in a control ("total length" in "total length L [mm]").
    meaning : str
        One line for a tooltip or an option's help.
    option : str
        The command line's option ("--total-length").
    control : str
        The lab's control: its attribute name, and its CSS class ``ml-<control>`` with
        hyphens ("initial_length" -> ``ml-initial-length``).
    default : callable
        ``default(parameters)``: the starting value, the thesis's case scaled to the set.
    range : callable
        ``range(parameters)``: ``(low, high)`` a slider offers.
    step : float
        A slider's step.
    optional : str
        Empty for a required input; else what it defaults to when it is not given ("the
        passive equilibrium at L(0)"): the experiment then takes None.
    start : bool
        True for the start state (the initial muscle length): not needed for equilibria.
    standard : bool
        True where the default is the experiment's own value, the same for every muscle (the
        thesis's rate C = 8 1/s): it is used where the input is not given (a command line
        without the option). Other defaults are the thesis's case scaled to the muscle: where
        a lab starts.
    """

    name: str
    symbol: str
    unit: str
    label: str
    meaning: str
    option: str
    control: str
    default: Callable
    range: Callable
    step: float
    optional: str = ""
    start: bool = False
    standard: bool = False

    @property
    def css(self) -> str:
        """The lab control's CSS class."""
        return "ml-" + self.control.replace("_", "-")


@dataclass(frozen=True)
class FileInput:
    """Samples from a two-column file that replace some inputs (the generic experiment's
    ``--length-file`` instead of the exponential L(t)).

    ``reads`` says what the file holds ("length": a total length L(t) in m, read by
    :func:`musclelab.io.read_length`); the profile read is the value of ``name``.
    """

    name: str
    option: str
    reads: str
    replaces: tuple[str, ...]
    meaning: str


@dataclass(frozen=True)
class ExperimentDescription:
    """One experiment, declared once (see the module docstring).

    Attributes
    ----------
    name, title : str
        Registry key ("isometric") and title ("Isometric").
    summary : str
        A few words ("total length held fixed"): tooltips, the command line's list.
    text : str
        A paragraph for a student: the command's description, the lab's introduction.
    prescribes : str
        What is held or prescribed ("the total length L = LM + LT").
    inputs : tuple of Input
        In the order a form shows them.
    files : tuple of FileInput
        Files that may replace some inputs.
    response : str
        The :class:`~musclelab.Result` column a comparison measures: what the experiment
        leaves free.
    load_label : str
        The load line in a legend ("tendon FT(L − LM)"); ``{load:.0f}`` is the load [N].
    build : callable
        ``build(values, activation)``: the experiment from its inputs' values (SI; None for
        an optional input not given) and an activation.
    panels : tuple of str
        Sections its lab shows besides the figures, by name (``"force_velocity"``: Hill's
        curve from releases to many loads; see ``musclelab.ui.labs.experiment.PANELS``).
    """

    name: str
    title: str
    summary: str
    text: str
    prescribes: str
    inputs: tuple[Input, ...]
    response: str
    load_label: str
    build: Callable
    files: tuple[FileInput, ...] = ()
    panels: tuple[str, ...] = ()

    def input(self, name: str) -> Input:
        """The input called ``name``."""
        for item in self.inputs:
            if item.name == name:
                return item
        raise KeyError(f"the {self.name} experiment has no input {name!r}")

    def defaults(self, parameters) -> dict:
        """Every input's default for ``parameters`` (SI)."""
        return {item.name: item.default(parameters) for item in self.inputs}

    def experiment(self, parameters=None, activation=1.0, **values):
        """The experiment with ``values`` (SI), the defaults of ``parameters`` for the rest."""
        if parameters is not None:
            values = {**{k: v for k, v in self.defaults(parameters).items()
                         if not self.input(k).optional}, **values}
        return self.build(values, activation)
