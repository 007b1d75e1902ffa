"""``musclelab simulate``: run an experiment, print a summary or write the samples."""

from __future__ import annotations

import sys

import musclelab as ml

from ... import io as mlio
from ...formulations import NAMES as FORMULATION_NAMES
from ...result import COLUMNS
from ..errors import CliError
from ..messages import one_line
from ..subcommands import add_run_options, chosen

QUANTITIES = tuple(name for name in COLUMNS if name != "t")

HELP = "simulate an experiment over time"
DESCRIPTION = ("Simulate one experiment with a formulation (the evolution law unless --model "
               "says otherwise) and write the samples (--out) or print a summary of the final "
               "state and the events.")


def add_arguments(parser) -> None:
    """--duration, --samples and the output options."""
    s = add_run_options(parser)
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


def _check_output_options(args) -> None:
    if args.format is None and args.quantity is None:
        return
    if args.out is None:
        raise CliError("--format and --quantity need --out FILE ('-' for standard output)")
    if args.format != "anybody" and args.quantity is not None:
        raise CliError("--quantity only applies with --format anybody")
    if args.format == "anybody" and args.quantity is None:
        raise CliError("--format anybody needs --quantity NAME, one of: "
                       + ", ".join(QUANTITIES))


def run(args) -> int:
    _check_output_options(args)
    c = chosen(args)
    res = c.options.call(ml.simulate, c.experiment, c.parameters, duration=args.duration,
                         samples=args.samples, model=args.model)
    if args.out is None:
        print(summary(res, c))
    else:
        _write(res, args)
        if args.out != "-":
            print(f"Wrote {res.t.size} samples to {args.out}. {res.message}")
        elif not res.ok:
            print(f"musclelab: stopped early: {one_line(res.message)}", file=sys.stderr)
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
    except ValueError as err:  # ml.io.FileAccessError too: the path and what to do
        raise CliError(f"--out: {err}") from None
    except OSError as err:
        raise CliError(f"--out: cannot write {args.out!r}: {err.strerror or err}") from None


def _force(value: float) -> str:
    return f"{value:9.1f}" if abs(value) < 1e7 else f"{value:9.3g}"


def _measure(m) -> str:
    """A measure in the units the summaries show (lengths in mm, speeds in mm/s)."""
    scale, unit = {"m": (1e3, "mm"), "m/s": (1e3, "mm/s")}.get(m.unit, (1.0, m.unit))
    return f"{m.value * scale:9.2f} {unit}: {m.meaning}"


def summary(res, c) -> str:
    """The run in words: the setting, the message, the final state, the figures the experiment
    defines (its measures) and the events."""
    lines = [f"{c.title} experiment with {c.parameters.name}: {c.words}; "
             f"{res.t[-1] if res.t.size else 0:g} s, {res.t.size} samples.",
             one_line(res.message)]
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
    if res.measures:
        lines.append("Measures:")
        lines += [f"  {name.replace('_', ' '):18s} {_measure(m)}" for name, m in
                  res.measures.items()]
    if res.events:
        lines.append("Events:")
        for e in res.events:
            text = one_line(e.description)
            if f"{e.time:.3f} s" not in text:
                text = f"at t = {e.time:.3f} s: {text}"
            lines.append(f"  {text}")
    else:
        lines.append("Events: none.")
    return "\n".join(lines)
