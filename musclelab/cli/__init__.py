"""The ``musclelab`` command: simulate an experiment, list its equilibria, compare the
formulations, write AnyBody's files, show the presets, serve the app, export the site.

Run ``musclelab --help`` (or ``python -m musclelab --help``). Every quantity is in SI units
(lengths m, forces N, times s, activation 1); the printed summaries show mm.

Exit status: 0 success; 1 the simulation stopped early (its message is printed); 2 invalid
input: one line ``musclelab: error: ...`` on stderr, never a traceback.

The package, one job per module: :mod:`.errors` (the error type, a leaf), :mod:`.parser`
(argparse without sys.exit), :mod:`.argtypes` (text to checked values), :mod:`.experiment`,
:mod:`.activation` and :mod:`.muscle` (the option groups and what they give; the experiment's
options are built from its description, for every registered experiment),
:mod:`.subcommands` (a sub-command per experiment), :mod:`.commands` (a handler per command),
:mod:`.table` (the commands and the parser) and :mod:`.entry` (:func:`main`).
"""

from .entry import main
from .errors import CliError
from .table import build_parser

__all__ = ["CliError", "build_parser", "main"]
