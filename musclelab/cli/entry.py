"""``main()``: parse, run the command's handler, turn every failure into an exit status.

Exit status: 0 success; 1 the simulation stopped early (the handler says so); 2 invalid input,
said in one line ``musclelab: error: ...`` on stderr, never a traceback; 130 interrupted;
141 the reader of standard output went away (``musclelab ... --out - | head``).
"""

from __future__ import annotations

import os
import sys

from .errors import CliError, Exit
from .messages import one_line
from .table import build_parser


def _silence_stdout() -> None:
    """Point stdout at /dev/null so that the interpreter's final flush does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
    except (OSError, ValueError, AttributeError):
        pass


def _fail(message: str) -> int:
    print(f"musclelab: error: {one_line(message)}", file=sys.stderr)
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
    except Exit as stop:
        return stop.status if isinstance(stop.status, int) else 2
    except (CliError, ValueError, OSError) as err:  # ValueError incl. ml.ModelDomainError
        return _fail(str(err))
    except KeyboardInterrupt:
        print("musclelab: interrupted", file=sys.stderr)
        return 130
