"""The muscle parameter options of every experiment command, and the set they give.

``--preset NAME`` chooses a parameter set (``musclelab presets`` lists them); ``--param
NAME=VALUE`` overrides one of its fields, checked with the others when the set is rebuilt.
"""

from __future__ import annotations

import dataclasses
import shlex

import musclelab as ml

from .argtypes import param, preset
from .errors import CliError


def add_options(parser) -> None:
    """The group "muscle parameters" of an experiment command."""
    m = parser.add_argument_group("muscle parameters")
    m.add_argument("--preset", metavar="NAME", type=preset, default="soleus",
                   help="parameter set, one of: "
                        + ", ".join(shlex.quote(n) for n in ml.PRESETS)
                        + " (default: soleus; see 'musclelab presets')")
    m.add_argument("--param", metavar="NAME=VALUE", type=param, action="append", default=[],
                   help="override one parameter of the preset, in SI units (m, N, 1, N m, "
                        "1/s as listed by 'musclelab presets'), e.g. "
                        "max_isometric_force=3000; repeatable. NAME is a field name or its "
                        "symbol (F0M, LM_opt, ...)")


def from_args(args) -> ml.MuscleParameters:
    """The preset with the ``--param`` overrides."""
    p = ml.preset(args.preset)
    if args.param:
        try:
            p = dataclasses.replace(p, **dict(args.param), name=f"{p.name} (modified)")
        except ValueError as err:
            raise CliError(f"--param: {err}") from None
    return p
