"""The paragraphs several help pages end with: units, exit status, the two-column files."""

UNITS = ("Units: lengths in m, forces in N, times in s, activation in 1 (a fraction of full "
         "activation, 0 to 1); the printed summaries show lengths in mm.")
EXIT_RUN = ("Exit status: 0 success; 1 the simulation stopped early (its message is printed and "
            "--out gets the samples up to that point); 2 invalid input (one line "
            "'musclelab: error: ...' on stderr).")
EXIT_CHECK = "Exit status: 0 success; 2 invalid input."
FILE = ("FILE: two columns, time [s] and value, separated by spaces, tabs, commas or "
        "semicolons; '#' starts a comment; a text header line before the numbers is "
        "skipped; times strictly increasing. AnyBody's exported vectors and "
        "'--format anybody' output are in this format.")
