"""One module per command: its own options (``add_arguments``) and its handler (``run``).

The table in :mod:`musclelab.cli.table` says which command is which; ``serve`` and
``export-html`` define their options next to their servers (:mod:`musclelab.classroom.command`,
:mod:`musclelab.site.command`).
"""
