"""``musclelab export-anybody``: AnyBody's two input files of a run of the evolution law."""

from __future__ import annotations

import musclelab as ml

from ... import io as mlio
from ..errors import CliError
from ..subcommands import add_run_options, chosen

HELP = "write AnyBody's input files of a run (timepos.txt, timeforce.txt)"
DESCRIPTION = ("Simulate one experiment with the evolution law and write AnyBody's two input "
               "files into --out DIR: timepos.txt (time [s], total length [m]) and "
               "timeforce.txt (time [s], tendon force [N]), two ASCII columns, one row per "
               "sample: the histories the thesis gave AnyBody's 3-element muscle.")


def add_arguments(parser) -> None:
    """--duration, --samples and --out DIR (required)."""
    s = add_run_options(parser)
    s.add_argument("--out", metavar="DIR", required=True,
                   help="folder for timepos.txt and timeforce.txt (created if needed)")


def run(args) -> int:
    c = chosen(args)
    res = c.options.call(ml.simulate, c.experiment, c.parameters, duration=args.duration,
                         samples=args.samples)
    try:
        written = mlio.write_anybody(res, args.out)
    except ValueError as err:  # ml.io.FileAccessError too: the path and what to do
        raise CliError(f"--out: {err}") from None
    except OSError as err:
        raise CliError(f"--out: cannot write to {args.out!r}: {err.strerror or err}") from None
    print(f"Wrote {res.t.size} samples to {', '.join(str(p) for p in written.values())}. "
          f"{res.message}")
    return 0 if res.ok else 1
