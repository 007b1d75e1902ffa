"""Random in-range settings of a lab's controls, and the seeded sweep over them (shared by
tests/test_ui_sweep.py, which asserts what every setting shows, and
benchmarks/bench_ui_sweep.py, which times the same settings)."""

from __future__ import annotations

import ipywidgets as widgets
import numpy as np

#: Seed of the sweeps; a lab's sweep with one preset has a seed of its own (sweep_seed).
SEED = 20190614
#: Random settings per lab and preset.
SETTINGS_PER_PRESET = 20
#: Every this many settings the scrubber moves to a random sample too.
SCRUB_EVERY = 10


def random_value(control, rng):
    """An in-range value of any control: an option, a bool, a slider value or a range."""
    if isinstance(control, widgets.Checkbox):
        return bool(rng.random() < 0.5)
    if hasattr(control, "options"):  # ToggleButtons, Dropdown
        options = [opt[1] if isinstance(opt, tuple) else opt for opt in control.options]
        return options[int(rng.integers(len(options)))]
    if isinstance(control.value, tuple):  # FloatRangeSlider
        a, b = sorted(rng.uniform(control.min, control.max, 2))
        return (float(a), float(b))
    return float(rng.uniform(control.min, control.max))


def random_setting(lab, rng) -> dict:
    """Random in-range values for every control of ``lab`` that changes its run (its
    experiment's controls, the activation panel, the duration) and for a few of the muscle
    parameters (none, one, two or all of them). An optional input is mostly left to its
    default (the generic experiment's passive start), as students leave it."""
    defaulted = {id(box) for form in lab.forms() for box in form.defaulted.values()}
    setting = {}
    for control in lab.experiment_controls:
        if id(control) in defaulted:
            setting[control] = bool(rng.random() < 0.7)
        else:
            setting[control] = random_value(control, rng)
    for control in (*lab.activation_panel.controls, lab.duration):
        setting[control] = random_value(control, rng)
    names = list(lab.parameter_sliders)
    k = int(rng.choice([0, 0, 1, 2, len(names)]))
    for name in rng.choice(names, size=k, replace=False):
        s = lab.parameter_sliders[name]
        setting[s] = float(rng.uniform(s.min, s.max))
    return setting


def sweep_seed(lab_index: int, preset_index: int) -> int:
    """The seed of the sweep of the ``lab_index``-th lab with the ``preset_index``-th preset."""
    return SEED + 1000 * lab_index + preset_index


#: What :func:`sweep` yields: about to apply a setting, the setting applied (one update), the
#: scrubber moved.
BEFORE, UPDATED, SCRUBBED = "before", "updated", "scrubbed"


def sweep(lab, preset: str, seed: int, settings: int = SETTINGS_PER_PRESET):
    """Load ``preset``, then apply ``settings`` random settings one after another, each with
    one update (the controls set without an update each, as one slider move would have them
    reach the lab); yields ``(BEFORE, setting)`` before each (the caller may prepare),
    ``(UPDATED, setting)`` after it, and ``(SCRUBBED, None)`` after a scrubber move to a
    random sample (every SCRUB_EVERY settings). Between settings the parameters go back to
    the preset's, so a setting does not leak into the next."""
    rng = np.random.default_rng(seed)
    lab.choose_preset(preset)
    for i in range(settings):
        setting = random_setting(lab, rng)
        yield BEFORE, setting
        with lab._quiet():
            for control, value in setting.items():
                control.value = value
        lab.update()
        yield UPDATED, setting
        if i % SCRUB_EVERY == 0:
            lab.time_index.value = int(rng.integers(0, lab.time_index.max + 1))
            yield SCRUBBED, None
        with lab._quiet():
            lab.parameter_panel.load(lab.parameter_panel.base)
