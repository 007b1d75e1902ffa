"""``musclelab equilibria``: the steady states (points A, B, C) of an experiment."""

from __future__ import annotations

import musclelab as ml

from ..activation import TIME
from ..subcommands import chosen

HELP = "list the steady states (points A, B, C) of an experiment"
DESCRIPTION = ("List the steady states of an experiment: where the muscle curve at zero speed, "
               "FPE(LM) + phi F0M fL(LM), meets the load line (the tendon curve or the "
               "constant load). One line each: label, muscle length [mm], force [N], "
               "stable/unstable/neutral, physical or beyond [LM_min, LM_max].")


def add_arguments(parser) -> None:
    """--at-time."""
    s = parser.add_argument_group("evaluation")
    s.add_argument("--at-time", metavar="T", type=TIME,
                   help="use the activation (and a prescribed total length) at time T [s] "
                        "(default: their long-run values, e.g. the level after a step, the "
                        "last sample of a file)")


def run(args) -> int:
    c = chosen(args, start=False)
    found = c.options.call(ml.equilibria, c.experiment, c.parameters, time=args.at_time)
    if not found:
        print("no equilibrium: the muscle curve at zero speed never meets the load line")
    for e in found:
        print(line(e, c.parameters))
    return 0


def line(e, parameters) -> str:
    """``A: muscle length 31.8 mm, force 1300 N, stable, physical``."""
    if e.interval is not None:
        lo, hi = e.interval
        where = f"muscle length {lo * 1e3:.1f} mm to {hi * 1e3:.1f} mm (a whole interval)"
    else:
        where = f"muscle length {e.muscle_length * 1e3:.1f} mm"
    if e.physical:
        physical = "physical"
    else:
        physical = (f"beyond [LM_min, LM_max] = [{parameters.min_muscle_length * 1e3:.1f}, "
                    f"{parameters.max_muscle_length * 1e3:.1f}] mm (not physical)")
    force = f"{e.force:.0f}" if abs(e.force) < 1e7 else f"{e.force:.3g}"
    return f"{e.label}: {where}, force {force} N, {e.kind}, {physical}"
