"""The activation options phi(t) of every experiment command, and the profile they give.

A constant level, a step or a ramp from an initial level, or samples from a two-column file
(AnyBody's exported muscle activity): :func:`add_options` offers them, :func:`from_args`
turns what was given into a level or a profile and a few words for the summary.
"""

from __future__ import annotations

import musclelab as ml

from .. import io as mlio
from .argtypes import number
from .errors import CliError
from .files import read

LEVEL = number("activation", "", 0.0, 1.0)
TIME = number("time", "s", 0.0)


def add_options(parser) -> None:
    """The group "activation phi(t)" of an experiment command."""
    a = parser.add_argument_group(
        "activation phi(t) [1] (constant unless one of step, ramp, file)")
    a.add_argument("--activation", metavar="LEVEL", type=LEVEL,
                   help="activation level, 0 to 1 [1]: constant, or the level after "
                        "--activation-step/--activation-ramp (default: 1)")
    shape = a.add_mutually_exclusive_group()
    shape.add_argument("--activation-step", metavar="TIME", type=TIME,
                       help="step from --activation-initial to --activation at TIME [s]")
    shape.add_argument("--activation-ramp", metavar=("START", "END"), nargs=2, type=TIME,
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
    a.add_argument("--activation-initial", metavar="LEVEL", type=LEVEL,
                   help="activation before the step or ramp [1] (default: 0)")


def from_args(args):
    """The activation (a level or a profile) and a few words describing it."""
    if args.activation_file is not None:
        return _from_file(args)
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


def _from_file(args):
    if args.activation is not None or args.activation_initial is not None:
        raise CliError("--activation-file gives the whole activation; do not combine it "
                       "with --activation or --activation-initial")
    profile = read("--activation-file", args.activation_file,
                   lambda path: mlio.read_activation(path, clip=args.clip_activation))
    words = f"activation from {args.activation_file} ({len(profile.t)} samples"
    if profile.clipped_samples:
        words += f", {profile.clipped_samples} clipped to [0, 1]"
    return profile, words + ")"
