"""Dashboards (ipywidgets + bqplot). The only part of musclelab that imports widget libraries.

``musclelab.ui.App()`` is the whole teaching app: one tab per experiment of
``ml.EXPERIMENTS`` and one that compares the formulations. The labs can also be shown one at a
time: ``<Name>Lab()`` for every experiment (``IsometricLab()``, ``IsotonicLab()``,
``GenericLab()``, ...: :class:`~.labs.ExperimentLab` built from its description) and
``ComparisonLab()`` (rigid vs elastic tendon) and ``AnkleLab()`` (two muscles on a joint,
:mod:`.ankle`). Importing this package is cheap: the widget
libraries are imported on first use of one of these names.

Modules: ``defaults`` (units shown, samples, shared ranges), ``form`` (an experiment's
controls, from its description), ``controls`` (sliders, activation, parameters, scrubber),
``snapshot`` (everything a figure shows, computed by the core, before anything is drawn) and
``comparison`` (the same for the three formulations side by side), ``status`` (the words of
the status line) and ``readout`` (the comparison's words and table), ``figures`` (the bqplot
figures: a package), ``legend`` (their HTML legends), ``view`` and ``comparison_view`` (what a
lab shows), ``schedule`` (when a lab's work runs), ``timing`` (its durations, for benchmarks),
``export`` (CSV, PNG, SVG), ``cache`` (runs kept and computed ahead), ``batch`` (one message
for all of an update's widget changes), ``labs`` (the lab classes: a package) and ``app``
(the tabs).
"""

from __future__ import annotations

import importlib

import musclelab as ml

_LAZY = {
    "App": "app",
    "Lab": "labs",
    "ExperimentLab": "labs",
    "ComparisonLab": "labs",
    "AnkleLab": "ankle",
}


def lab_class_name(name: str) -> str:
    """The lab class's name of experiment ``name``: "isometric" -> "IsometricLab"."""
    return "".join(part.capitalize() for part in name.split("_")) + "Lab"


def _experiment_labs() -> dict:
    return {lab_class_name(name): name for name in ml.EXPERIMENTS}


__all__ = [*_LAZY, *_experiment_labs()]


def __getattr__(name):
    if name in _LAZY:
        module = importlib.import_module(f"{__name__}.{_LAZY[name]}")
        value = getattr(module, name)
        globals()[name] = value
        return value
    experiments = _experiment_labs()
    if name in experiments:  # looked up each time: the registry may have grown
        return importlib.import_module(f"{__name__}.labs").lab_class(experiments[name])
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def __dir__():
    return sorted(set(globals()) | set(__all__) | set(_experiment_labs()))
