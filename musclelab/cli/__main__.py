"""``python -m musclelab.cli``: the command line (see ``musclelab --help``)."""

from .entry import main

raise SystemExit(main())
