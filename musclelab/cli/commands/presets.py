"""``musclelab presets``: the parameter sets, every value with its symbol and unit."""

from __future__ import annotations

import shlex

import musclelab as ml

HELP = "list the muscle parameter presets and their values"
DESCRIPTION = ("List the parameter presets (--preset NAME) with every value, its symbol and its "
               "unit, and the derived constants.")


def add_arguments(parser) -> None:
    """No options."""


def run(args) -> int:
    blocks = []
    for name, make in ml.PRESETS.items():
        p = make()
        blocks.append(
            f"{p.describe()}\n"
            f"  derived: vmax = {p.max_contraction_speed:.6g} m/s, a = {p.hill_a:.6g} N, "
            f"b = {p.hill_b:.6g} m/s, L0T = {p.tendon_length_at_max_force:.6g} m\n"
            f"  use: --preset {shlex.quote(name)}"
        )
    print("\n\n".join(blocks))
    return 0
