"""``python -m musclelab``: the command line (see ``musclelab --help``)."""

from .cli import main

raise SystemExit(main())
