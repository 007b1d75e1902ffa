"""The ``musclelab`` command: simulate an experiment, list its equilibria, show the presets.

Run ``musclelab --help`` (or ``python -m musclelab.cli --help``). Every quantity is in SI
units (lengths m, forces N, times s, activation 1); the printed summaries show mm.

Exit status: 0 success; 1 the simulation stopped early (its message is printed); 2 invalid
input: one line ``musclelab: error: ...`` on stderr, never a traceback.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import re
import shlex
import sys
import textwrap
from pathlib import Path

import musclelab as ml

from . import io as mlio
from .classroom.command import add_command as add_serve_command
from .formulations import NAMES as FORMULATION_NAMES
from .parameters import PARAMETER_NAMES, parameter_info
from .result import COLUMNS
from .site.command import add_command as add_export_html
from .validation import check_range, check_real

EXPERIMENTS = ("isometric", "isotonic", "generic")
QUANTITIES = tuple(name for name in COLUMNS if name != "t")

UNITS_NOTE = ("Units: lengths in m, forces in N, times in s, activation in 1 (a fraction of full "
              "activation, 0 to 1); the printed summaries show lengths in mm.")
EXIT_NOTE = ("Exit status: 0 success; 1 the simulation stopped early (its message is printed and "
             "--out gets the samples up to that point); 2 invalid input (one line "
             "'musclelab: error: ...' on stderr).")
FILE_NOTE = ("FILE: two columns, time [s] and value, separated by spaces, tabs, commas or "
             "semicolons; '#' starts a comment; a text header line before the numbers is "
             "skipped; times strictly increasing. AnyBody's exported vectors and "
             "'--format anybody' output are in this format.")


class CliError(Exception):
    """An error already phrased for the user (one line, usually naming the option)."""


class _Exit(Exception):
    def __init__(self, status: int):
        super().__init__(status)
        self.status = status


class _Parser(argparse.ArgumentParser):
    """argparse without sys.exit and without a usage dump: errors become one line."""

    def error(self, message):
        raise CliError(f"{message} (see '{self.prog} --help')")

    def exit(self, status=0, message=None):
        if message:
            self._print_message(message, sys.stderr)
        raise _Exit(status)


class _Formatter(argparse.HelpFormatter):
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


# --- argument types -----------------------------------------------------------------------


def _number(quantity: str, unit: str = "", low=None, high=None, *, low_inclusive=True,
            high_inclusive=True):
    """argparse type: a finite float in a range; errors name the quantity and its unit."""

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            unit_words = f" (in {unit})" if unit else ""
            raise argparse.ArgumentTypeError(
                f"{quantity} must be a number{unit_words}, got {text!r}") from None
        try:
            return check_range(quantity, value, low, high, unit=unit,
                               low_inclusive=low_inclusive, high_inclusive=high_inclusive)
        except ValueError as err:
            raise argparse.ArgumentTypeError(str(err)) from None

    parse.__name__ = quantity
    return parse


def _samples(text: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"number of samples must be a whole number >= 2, got {text!r}") from None
    if n < 2:
        raise argparse.ArgumentTypeError(f"number of samples must be >= 2, got {n}")
    return n


def _normalise(name: str) -> str:
    return re.sub(r"[^a-z0-9]+", "", name.lower())


_PRESET_KEYS = {_normalise(name): name for name in ml.PRESETS}


def _preset(text: str) -> str:
    name = _PRESET_KEYS.get(_normalise(text))
    if name is None:
        raise argparse.ArgumentTypeError(
            f"unknown preset {text!r}; choose one of: "
            + ", ".join(shlex.quote(n) for n in ml.PRESETS))
    return name


def _param_aliases() -> dict[str, str]:
    aliases = {name: name for name in PARAMETER_NAMES}
    for name in PARAMETER_NAMES:
        aliases.setdefault(parameter_info(name)["symbol"], name)
    return aliases


_PARAM_ALIASES = _param_aliases()


def _param(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    name, value = name.strip(), value.strip()
    if not sep or not name or not value:
        raise argparse.ArgumentTypeError(
            f"expected NAME=VALUE (e.g. max_isometric_force=3000), got {text!r}")
    field = _PARAM_ALIASES.get(name)
    if field is None:
        raise argparse.ArgumentTypeError(
            f"unknown muscle parameter {name!r}; known: {', '.join(PARAMETER_NAMES)}")
    unit = parameter_info(field)["unit"]
    try:
        number = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{field} must be a number (in {unit}), got {value!r}") from None
    try:
        check_real(field, number, unit)
    except ValueError as err:
        raise argparse.ArgumentTypeError(str(err)) from None
    return field, number


# --- the parser ---------------------------------------------------------------------------

_LENGTH = _number("total length", "m", 0.0, low_inclusive=False)
_MUSCLE_LENGTH = _number("initial muscle length", "m", 0.0, low_inclusive=False)
_LEVEL = _number("activation", "", 0.0, 1.0)
_TIME = _number("time", "s", 0.0)

_DESCRIPTIONS = {
    "isometric": "Isometric experiment: the total length L = LM + LT of the muscle-tendon "
                 "unit is held constant; the muscle shortens while the tendon stretches, "
                 "until the evolution law reaches a steady state.",
    "isotonic": "Isotonic experiment: the tendon carries a constant load F, so its length "
                "LT(F) is constant; the muscle length moves towards an equilibrium (A) or "
                "away from the unstable one (B).",
    "generic": "Generic experiment: the total length L(t) is prescribed, either "
               "L(t) = (L0 - Linf) exp(-C t) + Linf (the thesis uses C = 8 1/s) or samples "
               "from --length-file.",
}


def build_parser() -> argparse.ArgumentParser:
    """The full ``musclelab`` parser (handlers are stored as ``args.handler``)."""
    top = _Parser(
        prog="musclelab", formatter_class=_Formatter, allow_abbrev=False,
        description="musclelab: a muscle-tendon model with an evolution law for the "
                    "contractile element (Rodriguez Roca 2019). Simulate an experiment, find "
                    "its equilibria (the points A, B, C), or list the parameter presets.",
        epilog=f"{UNITS_NOTE}\n\n{EXIT_NOTE}\n\n"
               "Examples:\n"
               "  musclelab simulate isometric --total-length 0.423 --initial-length 0.048\n"
               "  musclelab simulate isotonic --load 1300 --initial-length 0.025 --out r.csv\n"
               "  musclelab equilibria isotonic --load 1300\n"
               "  musclelab presets",
    )
    top.add_argument("--version", action="version", version=f"musclelab {ml.__version__}")
    commands = top.add_subparsers(dest="command", metavar="COMMAND", required=True,
                                  title="commands")

    sim = commands.add_parser(
        "simulate", help="simulate an experiment over time", formatter_class=_Formatter,
        allow_abbrev=False,
        description="Simulate one experiment with a formulation (the evolution law unless "
                    "--model says otherwise) and write the samples (--out) or print a summary "
                    "of the final state and the events.",
        epilog=f"{UNITS_NOTE}\n\n{EXIT_NOTE}")
    _experiment_commands(sim, "simulate", run_simulate, EXIT_NOTE)
    eq = commands.add_parser(
        "equilibria", help="list the steady states (points A, B, C) of an experiment",
        formatter_class=_Formatter, allow_abbrev=False,
        description="List the steady states of an experiment: where the muscle curve at zero "
                    "speed, FPE(LM) + phi F0M fL(LM), meets the load line (the tendon curve or "
                    "the constant load). One line each: label, muscle length [mm], force [N], "
                    "stable/unstable/neutral, physical or beyond [LM_min, LM_max].",
        epilog=f"{UNITS_NOTE}\n\nExit status: 0 success; 2 invalid input.")
    _experiment_commands(eq, "equilibria", run_equilibria,
                         "Exit status: 0 success; 2 invalid input.")
    cmp_ = commands.add_parser(
        "compare", help="the evolution law against the classic Hill models (model.md §9)",
        formatter_class=_Formatter, allow_abbrev=False,
        description="Run one experiment with the three formulations on the same curves: the "
                    "evolution law, the classic Hill model with an elastic tendon and with a "
                    "tendon rigid in speed (AnyBody's 3-element muscle). Prints their final "
                    "states, rise times, lags, peak speeds and work; the activation the "
                    "rigid-tendon model needs to follow the evolution law's run, and the lag "
                    "of the evolution law re-run with it (the thesis's comparison); and the "
                    "energy audit. --out DIR writes the three runs as CSV files.",
        epilog=f"{UNITS_NOTE}\n\nExit status: 0 success; 2 invalid input.")
    _experiment_commands(cmp_, "compare", run_compare, "Exit status: 0 success; 2 invalid input.")
    any_ = commands.add_parser(
        "export-anybody", help="write AnyBody's input files of a run (timepos.txt, "
                               "timeforce.txt)",
        formatter_class=_Formatter, allow_abbrev=False,
        description="Simulate one experiment with the evolution law and write AnyBody's two "
                    "input files into --out DIR: timepos.txt (time [s], total length [m]) and "
                    "timeforce.txt (time [s], tendon force [N]), two ASCII columns, one row per "
                    "sample: the histories the thesis gave AnyBody's 3-element muscle.",
        epilog=f"{UNITS_NOTE}\n\n{EXIT_NOTE}")
    _experiment_commands(any_, "export-anybody", run_export_anybody, EXIT_NOTE)

    pr = commands.add_parser(
        "presets", help="list the muscle parameter presets and their values",
        formatter_class=_Formatter, allow_abbrev=False,
        description="List the parameter presets (--preset NAME) with every value, its symbol "
                    "and its unit, and the derived constants.",
        epilog=UNITS_NOTE)
    pr.set_defaults(handler=run_presets)
    add_export_html(commands)
    add_serve_command(commands, formatter_class=_Formatter)
    return top


def _experiment_commands(parser, command: str, handler, exit_note: str) -> None:
    """One sub-command per experiment kind under ``parser``, with the options of ``command``."""
    sub = parser.add_subparsers(dest="experiment", metavar="EXPERIMENT", required=True,
                                title="experiments")
    for kind in EXPERIMENTS:
        p = sub.add_parser(kind, help=_DESCRIPTIONS[kind].split(":")[0],
                           formatter_class=_Formatter, allow_abbrev=False,
                           description=_DESCRIPTIONS[kind],
                           epilog=f"{UNITS_NOTE}\n\n{FILE_NOTE}\n\n{exit_note}")
        _add_experiment_options(p, kind, command=command)
        p.set_defaults(handler=handler)


def _add_experiment_options(p, kind: str, *, command: str) -> None:
    simulate = command != "equilibria"  # every command but equilibria runs the experiment
    g = p.add_argument_group("experiment")
    if kind == "isometric":
        g.add_argument("--total-length", metavar="L", type=_LENGTH, required=True,
                       help="total length L = LM + LT, held constant [m] (e.g. 0.423)")
    if kind == "isotonic":
        g.add_argument("--load", metavar="F", required=True,
                       type=_number("load", "N", 0.0),
                       help="constant load F carried by the tendon [N], >= 0 (e.g. 1300)")
    if kind == "generic":
        g.add_argument("--initial-total-length", metavar="L0", type=_LENGTH,
                       help="total length at t = 0 of L(t) = (L0 - Linf) exp(-C t) + Linf [m]")
        g.add_argument("--final-total-length", metavar="Linf", type=_LENGTH,
                       help="total length Linf that L(t) relaxes to [m]")
        g.add_argument("--rate", metavar="C", type=_number("rate C", "1/s", 0.0,
                                                           low_inclusive=False),
                       help="rate C of the exponential [1/s] (default: 8, as in the thesis)")
        g.add_argument("--length-file", metavar="FILE",
                       help="instead of the exponential: samples of L(t) from a two-column file "
                            "(t [s], L [m]), PCHIP-interpolated")
    if simulate:
        if kind == "generic":
            g.add_argument("--initial-length", metavar="LM0", type=_MUSCLE_LENGTH,
                           help="muscle length LM at t = 0 [m] (default: the passive "
                                "equilibrium at L(0), where FT = FPE)")
        else:
            g.add_argument("--initial-length", metavar="LM0", type=_MUSCLE_LENGTH,
                           required=True,
                           help="muscle length LM at t = 0 [m]"
                                + (", below the total length" if kind == "isometric" else ""))

    a = p.add_argument_group("activation phi(t) [1] (constant unless one of step, ramp, file)")
    a.add_argument("--activation", metavar="LEVEL", type=_LEVEL,
                   help="activation level, 0 to 1 [1]: constant, or the level after "
                        "--activation-step/--activation-ramp (default: 1)")
    shape = a.add_mutually_exclusive_group()
    shape.add_argument("--activation-step", metavar="TIME", type=_TIME,
                       help="step from --activation-initial to --activation at TIME [s]")
    shape.add_argument("--activation-ramp", metavar=("START", "END"), nargs=2, type=_TIME,
                       help="linear ramp from --activation-initial at START to --activation at "
                            "END [s]")
    shape.add_argument("--activation-file", metavar="FILE",
                       help="samples of phi(t) from a two-column file (t [s], phi [1]), e.g. "
                            "exported from AnyBody; PCHIP-interpolated (no overshoot), held "
                            "constant outside the sampled times; values outside [0, 1] are "
                            "refused unless --clip-activation")
    a.add_argument("--clip-activation", action="store_true",
                   help="clip the values of --activation-file to [0, 1] (AnyBody's muscle "
                        "activity exceeds 1 where the muscle is too weak for the motion)")
    a.add_argument("--activation-initial", metavar="LEVEL", type=_LEVEL,
                   help="activation before the step or ramp [1] (default: 0)")

    m = p.add_argument_group("muscle parameters")
    m.add_argument("--preset", metavar="NAME", type=_preset, default="soleus",
                   help="parameter set, one of: "
                        + ", ".join(shlex.quote(n) for n in ml.PRESETS)
                        + " (default: soleus; see 'musclelab presets')")
    m.add_argument("--param", metavar="NAME=VALUE", type=_param, action="append", default=[],
                   help="override one parameter of the preset, in SI units (m, N, 1, N m, "
                        "1/s as listed by 'musclelab presets'), e.g. "
                        "max_isometric_force=3000; repeatable. NAME is a field name or its "
                        "symbol (F0M, LM_opt, ...)")

    if simulate:
        s = p.add_argument_group("simulation and output")
        s.add_argument("--duration", metavar="T", default=1.0,
                       type=_number("duration", "s", 0.0, low_inclusive=False),
                       help="simulated time [s] (default: 1)")
        s.add_argument("--samples", metavar="N", type=_samples, default=1001,
                       help="number of equally spaced output samples from 0 to T, both "
                            "included (default: 1001)")
    if command == "simulate":
        s.add_argument("--model", choices=FORMULATION_NAMES, default="evolution",
                       help="the formulation: evolution (the evolution law, default), "
                            "elastic_hill or rigid_hill (the classic Hill models, model.md §9)")
        s.add_argument("--out", metavar="FILE",
                       help="write the samples to FILE ('-' for standard output) instead of "
                            "printing a summary")
        s.add_argument("--format", choices=("csv", "anybody"), default=None,
                       help="csv (default): every output column, header 'name [unit]'; "
                            "anybody: two columns t [s] and --quantity, no header")
        s.add_argument("--quantity", choices=QUANTITIES, metavar="NAME",
                       help="the column written by --format anybody, one of: "
                            + ", ".join(f"{n} [{COLUMNS[n]}]" for n in QUANTITIES))
    elif command == "compare":
        s.add_argument("--out", metavar="DIR",
                       help="also write each formulation's run as DIR/<name>.csv and the "
                            "rigid-tendon model's required activation as "
                            "DIR/required_activation.csv")
    elif command == "export-anybody":
        s.add_argument("--out", metavar="DIR", required=True,
                       help="folder for timepos.txt and timeforce.txt (created if needed)")
    else:
        s = p.add_argument_group("evaluation")
        s.add_argument("--at-time", metavar="T", type=_TIME,
                       help="use the activation (and for generic the total length) at time T "
                            "[s] (default: their long-run values, e.g. the level after a "
                            "step, the last sample of a file)")


# --- building the model from the arguments ------------------------------------------------


def _parameters(args) -> ml.MuscleParameters:
    p = ml.preset(args.preset)
    if args.param:
        overrides = dict(args.param)
        try:
            p = dataclasses.replace(p, **overrides, name=f"{p.name} (modified)")
        except ValueError as err:
            raise CliError(f"--param: {err}") from None
    return p


def _read_file(option: str, reader, path):
    try:
        return reader(path)
    except OSError as err:
        raise CliError(f"{option}: cannot read {path!r}: {err.strerror or err}") from None
    except ValueError as err:
        raise CliError(f"{option}: {err}") from None


def _activation(args):
    """The activation profile and a few words describing it."""
    if args.activation_file is not None:
        if args.activation is not None or args.activation_initial is not None:
            raise CliError("--activation-file gives the whole activation; do not combine it "
                           "with --activation or --activation-initial")
        profile = _read_file("--activation-file",
                             lambda path: mlio.read_activation(path, clip=args.clip_activation),
                             args.activation_file)
        words = f"activation from {args.activation_file} ({len(profile.t)} samples"
        if profile.clipped_samples:
            words += f", {profile.clipped_samples} clipped to [0, 1]"
        return profile, words + ")"
    if args.clip_activation:
        raise CliError("--clip-activation applies to --activation-file only")
    level = 1.0 if args.activation is None else args.activation
    initial = args.activation_initial
    if args.activation_step is not None:
        start = args.activation_step
        initial = 0.0 if initial is None else initial
        return (ml.step_activation(start, level, initial),
                f"activation {initial:g} then {level:g} from t = {start:g} s")
    if args.activation_ramp is not None:
        start, end = args.activation_ramp
        initial = 0.0 if initial is None else initial
        try:
            profile = ml.ramp_activation(start, end, level, initial)
        except ValueError as err:
            raise CliError(f"--activation-ramp: {err}") from None
        return profile, (f"activation {initial:g} ramped to {level:g} from t = {start:g} "
                         f"to {end:g} s")
    if initial is not None:
        raise CliError("--activation-initial needs --activation-step or --activation-ramp")
    return level, f"activation {level:g}"


def _experiment(args, *, simulate: bool):
    """The experiment, a description, and the option names of its fields (for messages)."""
    activation, act_words = _activation(args)
    kind = args.experiment
    options = {"initial_muscle_length": "--initial-length"}
    if kind == "isometric":
        options["total_length"] = "--total-length"
        L = args.total_length
        LM0 = args.initial_length if simulate else 0.5 * L  # equilibria ignore the start
        exp = _construct(ml.Isometric, options, L, LM0, activation=activation)
        words = f"total length {L * 1e3:.1f} mm"
    elif kind == "isotonic":
        options["load"] = "--load"
        LM0 = args.initial_length if simulate else 0.04
        exp = _construct(ml.Isotonic, options, args.load, LM0, activation=activation)
        words = f"load {args.load:g} N"
    else:
        length, words, length_options = _length_profile(args)
        options.update(length_options)
        LM0 = args.initial_length if simulate else None
        exp = _construct(ml.Generic, options, length, activation=activation,
                         initial_muscle_length=LM0)
    if simulate and LM0 is not None:
        words += f", initial muscle length {LM0 * 1e3:.1f} mm"
    return exp, f"{words}; {act_words}", options


def _length_profile(args):
    exponential = (args.initial_total_length, args.final_total_length, args.rate)
    if args.length_file is not None:
        if any(x is not None for x in exponential):
            raise CliError("--length-file gives the whole total length L(t); do not combine it "
                           "with --initial-total-length, --final-total-length or --rate")
        profile = _read_file("--length-file", mlio.read_length, args.length_file)
        return (profile, f"total length from {args.length_file} ({len(profile.t)} samples)",
                {"largest total length sample": "--length-file"})
    L0, Linf, rate = exponential
    if L0 is None or Linf is None:
        missing = [opt for opt, v in (("--initial-total-length", L0),
                                      ("--final-total-length", Linf)) if v is None]
        raise CliError(f"generic needs the total length L(t): give --initial-total-length and "
                       f"--final-total-length (missing: {', '.join(missing)}), or --length-file")
    rate = 8.0 if rate is None else rate
    profile = ml.exponential_length(L0, Linf, rate)
    return (profile, f"total length {L0 * 1e3:.1f} mm -> {Linf * 1e3:.1f} mm at C = {rate:g} 1/s",
            {"initial total length L0": "--initial-total-length",
             "final total length Linf": "--final-total-length", "total_length":
             "--initial-total-length"})


def _construct(cls, options, *a, **kw):
    try:
        return cls(*a, **kw)
    except ValueError as err:
        raise CliError(_name_option(str(err), options)) from None


def _name_option(message: str, options: dict) -> str:
    """Prefix a core message that starts with a field name with the option that set it."""
    for field, option in options.items():
        if re.match(rf"{field}\b", message):
            return f"{option}: {message}"
    return message


# --- commands -----------------------------------------------------------------------------


def run_simulate(args) -> int:
    if args.format is not None or args.quantity is not None:
        if args.out is None:
            raise CliError("--format and --quantity need --out FILE ('-' for standard output)")
        if args.format != "anybody" and args.quantity is not None:
            raise CliError("--quantity only applies with --format anybody")
        if args.format == "anybody" and args.quantity is None:
            raise CliError("--format anybody needs --quantity NAME, one of: "
                           + ", ".join(QUANTITIES))
    params = _parameters(args)
    exp, words, options = _experiment(args, simulate=True)
    options.update(duration="--duration", samples="--samples")
    res = _run(lambda: ml.simulate(exp, params, duration=args.duration, samples=args.samples,
                                   model=args.model), options)

    if args.out is None:
        print(_summary(res, args, params, words))
    else:
        _write(res, args)
        if args.out != "-":
            print(f"Wrote {res.t.size} samples to {args.out}. {res.message}")
        elif not res.ok:
            print(f"musclelab: stopped early: {_one_line(res.message)}", file=sys.stderr)
    return 0 if res.ok else 1


def _write(res, args) -> None:
    target = sys.stdout if args.out == "-" else args.out
    try:
        if args.format == "anybody":
            mlio.write_two_column(res, target, args.quantity)
        else:
            mlio.write_csv(res, target)
    except BrokenPipeError:
        raise
    except OSError as err:
        raise CliError(f"--out: cannot write {args.out!r}: {err.strerror or err}") from None


def _summary(res, args, params, words) -> str:
    lines = [f"{args.experiment.capitalize()} experiment with {params.name}: {words}; "
             f"{res.t[-1] if res.t.size else 0:g} s, {res.t.size} samples.",
             _one_line(res.message)]
    if res.t.size:
        end = "" if res.ok else " (the run stopped early)"
        v = res.contraction_speed[-1]
        moving = abs(v) >= 5e-7  # m/s: what the 3 decimals in mm/s show
        lines += [
            f"Final state at t = {res.t[-1]:.3f} s{end}:",
            f"  muscle length      {res.muscle_length[-1] * 1e3:9.2f} mm",
            f"  tendon length      {res.tendon_length[-1] * 1e3:9.2f} mm",
            f"  total length       {res.total_length[-1] * 1e3:9.2f} mm",
            f"  tendon force       {_force(res.tendon_force[-1])} N",
            f"  parallel force     {_force(res.parallel_force[-1])} N",
            f"  muscle speed       {(v if moving else 0.0) * 1e3:9.3f} mm/s"
            + ("" if not moving else " (shortening)" if v < 0 else " (lengthening)"),
            f"  activation         {res.activation[-1]:9.3f}",
        ]
    if res.events:
        lines.append("Events:")
        for e in res.events:
            text = _one_line(e.description)
            if f"{e.time:.3f} s" not in text:
                text = f"at t = {e.time:.3f} s: {text}"
            lines.append(f"  {text}")
    else:
        lines.append("Events: none.")
    return "\n".join(lines)


def _force(value: float) -> str:
    return f"{value:9.1f}" if abs(value) < 1e7 else f"{value:9.3g}"


def _run(call, options):
    """``call()`` with its errors as one line naming the option that set the bad value."""
    try:
        return call()
    except ml.ModelDomainError as err:
        raise CliError(str(err)) from None
    except ValueError as err:
        raise CliError(_name_option(str(err), options)) from None


def _ms(value, scale=1e3, fmt="{:.1f}") -> str:
    """``value`` in display units, or "-" where there is none (no "-0.0")."""
    if value is None:
        return "-"
    text = fmt.format(value * scale)
    return text[1:] if text.startswith("-") and float(text) == 0.0 else text


def run_compare(args) -> int:
    params = _parameters(args)
    exp, words, options = _experiment(args, simulate=True)
    options.update(duration="--duration", samples="--samples")
    c = _run(lambda: ml.compare(exp, params, duration=args.duration, samples=args.samples),
             options)
    s = c.summary
    free = "tendon force" if s.response == "tendon_force" else "muscle length"
    lines = [f"{args.experiment.capitalize()} experiment with {params.name}: {words}; "
             f"{args.duration:g} s, {args.samples} samples.",
             f"Response: the {free} (rise time 10-90 %; lag: how much later the evolution "
             "law reaches half of its change).",
             f"{'formulation':14s} {'LM end':>9s} {'FT end':>9s} {'rise':>8s} {'lag':>8s} "
             f"{'v min':>9s} {'v max':>9s} {'work':>9s}",
             f"{'':14s} {'[mm]':>9s} {'[N]':>9s} {'[ms]':>8s} {'[ms]':>8s} {'[mm/s]':>9s} "
             f"{'[mm/s]':>9s} {'[J]':>9s}"]
    for name in c.results:
        if name in c.refused:
            lines.append(f"{name:14s} not run: {_one_line(c.refused[name])}")
            continue
        lines.append(
            f"{name:14s} {_ms(s.final_muscle_length[name]):>9s} "
            f"{_ms(s.final_tendon_force[name], 1, '{:.0f}'):>9s} {_ms(s.rise_time[name]):>8s} "
            f"{_ms(s.lag[name]):>8s} {_ms(s.peak_shortening_speed[name]):>9s} "
            f"{_ms(s.peak_lengthening_speed[name]):>9s} "
            f"{_ms(s.external_work[name], 1, '{:.3g}'):>9s}")
        if not c.results[name].ok:
            lines.append(f"{'':14s} stopped early: {_one_line(c.results[name].message)}")
    evolution = c.results["evolution"]
    if evolution.t.size > 1:
        a = ml.rigid_tendon_analysis(evolution, params)
        lag_words = ("lags by " + _ms(a.lag) + " ms" if a.lag is not None
                     else "has no lag to measure (its response does not change)")
        lines += ["Rigid-tendon model on the evolution law's histories (model.md §9):",
                  f"  {_one_line(a.message)}",
                  f"  the evolution law re-run with its activation {lag_words}"]
        lines += [f"  {name}: {figure}" for name, figure in a.figures.items()]
        audit = ml.energy_audit(evolution, params)
        lines += ["Energy audit of the evolution law (model.md §10):",
                  f"  work in {audit.work_in:.4g} J = stored {audit.stored_change:.4g} J + "
                  f"dissipated {audit.dissipated:.4g} J (residual {audit.residual:.2g} J); "
                  + ("the second law holds at every sample" if not audit.violated.any()
                     else f"the second law fails at {int(audit.violated.sum())} samples")]
        if args.out is not None:
            _write_comparison(c, a, args.out)
            lines.append(f"Wrote {', '.join(f'{n}.csv' for n in c.results if n not in c.refused)}"
                         f" and required_activation.csv to {args.out}.")
    print("\n".join(lines))
    return 0


def _write_comparison(c, analysis, folder) -> None:
    import numpy as np

    path = Path(folder)
    try:
        path.mkdir(parents=True, exist_ok=True)
        for name, res in c.results.items():
            if name not in c.refused:
                res.to_csv(path / f"{name}.csv")
        table = np.column_stack([analysis.t, analysis.activation,
                                 analysis.required_activation, analysis.virtual_activation])
        np.savetxt(path / "required_activation.csv", table, delimiter=",", fmt="%.10g",
                   header="t [s],activation [1],required_activation [1],"
                          "virtual_activation [1]", comments="")
    except OSError as err:
        raise CliError(f"--out: cannot write to {folder!r}: {err.strerror or err}") from None


def run_export_anybody(args) -> int:
    params = _parameters(args)
    exp, _words, options = _experiment(args, simulate=True)
    options.update(duration="--duration", samples="--samples")
    res = _run(lambda: ml.simulate(exp, params, duration=args.duration, samples=args.samples),
               options)
    try:
        written = mlio.write_anybody(res, args.out)
    except OSError as err:
        raise CliError(f"--out: cannot write to {args.out!r}: {err.strerror or err}") from None
    print(f"Wrote {res.t.size} samples to {', '.join(str(p) for p in written.values())}. "
          f"{res.message}")
    return 0 if res.ok else 1


def run_equilibria(args) -> int:
    params = _parameters(args)
    exp, _words, options = _experiment(args, simulate=False)
    try:
        found = ml.equilibria(exp, params, time=args.at_time)
    except ValueError as err:
        raise CliError(_name_option(str(err), options)) from None
    if not found:
        print("no equilibrium: the muscle curve at zero speed never meets the load line")
    for e in found:
        print(equilibrium_line(e, params))
    return 0


def equilibrium_line(e, params) -> str:
    """``A: muscle length 31.8 mm, force 1300 N, stable, physical``."""
    if e.interval is not None:
        lo, hi = e.interval
        where = f"muscle length {lo * 1e3:.1f} mm to {hi * 1e3:.1f} mm (a whole interval)"
    else:
        where = f"muscle length {e.muscle_length * 1e3:.1f} mm"
    if e.physical:
        physical = "physical"
    else:
        physical = (f"beyond [LM_min, LM_max] = [{params.min_muscle_length * 1e3:.1f}, "
                    f"{params.max_muscle_length * 1e3:.1f}] mm (not physical)")
    force = f"{e.force:.0f}" if abs(e.force) < 1e7 else f"{e.force:.3g}"
    return f"{e.label}: {where}, force {force} N, {e.kind}, {physical}"


def run_presets(args) -> int:
    blocks = []
    for name, make in ml.PRESETS.items():
        p = make()
        blocks.append(
            f"{p.describe()}\n"
            f"  derived: vmax = {p.max_contraction_speed:.6g} m/s, a = {p.hill_a:.6g} N, "
            f"b = {p.hill_b:.6g} m/s, L0T = {p.tendon_length_at_max_force:.6g} m\n"
            f"  use: --preset {shlex.quote(name)}"
        )
    print("\n\n".join(blocks))
    return 0


# --- entry point --------------------------------------------------------------------------


def _one_line(text) -> str:
    return re.sub(r"\s*\n\s*", " ", str(text)).strip()


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def _fail(message: str) -> int:
    print(f"musclelab: error: {_one_line(message)}", file=sys.stderr)
    return 2


def main(argv=None) -> int:
    """Run the command line with ``argv`` (default ``sys.argv[1:]``); return the exit status."""
    parser = build_parser()
    try:
        args, extra = parser.parse_known_args(argv)
        if extra:
            prog = " ".join(["musclelab", args.command, getattr(args, "experiment", None) or ""])
            raise CliError(f"unrecognized arguments: {' '.join(extra)} "
                           f"(see '{prog.strip()} --help')")
        return args.handler(args)
    except BrokenPipeError:  # e.g. `musclelab simulate ... --out - | head`: the reader left
        _silence_stdout()
        return 141  # 128 + SIGPIPE, what the shell reports for a writer killed by the pipe
    except _Exit as stop:
        return stop.status if isinstance(stop.status, int) else 2
    except CliError as err:
        return _fail(str(err))
    except ValueError as err:  # incl. ml.ModelDomainError
        return _fail(str(err))
    except OSError as err:
        return _fail(str(err))
    except KeyboardInterrupt:
        print("musclelab: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    raise SystemExit(main())
