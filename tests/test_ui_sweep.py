"""Robustness of the labs: every control's range, and a randomized sweep of settings.

Nothing may escape a callback, the status line is always set, and no NaN or inf ever reaches a
figure. Settings outside the model are fine, as long as the status line says so.
"""

from __future__ import annotations

import numpy as np
import pytest
from test_ui import assert_figures_finite

import musclelab as ml
import musclelab.ui as mui
from musclelab.ui.status import Status

#: Randomized settings (per lab); seeded so that a failure can be replayed.
SWEEP_SETTINGS = 150
SEED = 20190614
SENTINEL = Status("info", "sentinel: no update yet")
#: Values tried on every slider: min, max and these fractions of the range in between.
FRACTIONS = (0.0, 1.0, 0.13, 0.5, 0.87)

LABS = (mui.IsometricLab, mui.IsotonicLab, mui.GenericLab)


@pytest.fixture(scope="module", params=LABS, ids=lambda c: c.kind)
def lab(request):
    return request.param()


def assert_updated(lab):
    """The last change produced a fresh status that is not an internal error."""
    assert lab.status_line.status is not SENTINEL, "the status line was not set"
    assert lab.status_line.text
    assert not lab.status_line.text.startswith("Something went wrong"), lab.status_line.text
    assert "Traceback" not in lab.status.value
    assert_figures_finite(lab)


def values_for(control, fractions=FRACTIONS):
    """Values to try on a control, in its own units."""
    if hasattr(control, "options"):  # Dropdown, ToggleButtons
        return [opt[1] if isinstance(opt, tuple) else opt for opt in control.options]
    if isinstance(control.value, bool):
        return [False, True]
    lo, hi = control.min, control.max
    if isinstance(control.value, tuple):  # FloatRangeSlider
        return [(lo + f * (hi - lo), lo + min(1.0, f + 0.2) * (hi - lo)) for f in fractions]
    return [lo + f * (hi - lo) for f in fractions]


def test_every_control_accepts_its_whole_range(lab):
    controls = [*lab.controls, lab.preset, lab.time_index]
    for control in controls:
        for value in values_for(control):
            lab.status_line.show(SENTINEL)
            changed = control.value != value
            control.value = value  # through the observer, as a front end does
            if not changed:
                continue
            if control is lab.time_index:
                assert_figures_finite(lab)  # moves the state point only
                continue
            assert_updated(lab)
        lab.reset()
        assert lab.status_line.level == "ok"


def random_setting(lab, rng):
    """Random in-range values for every control (a subset of the muscle parameters)."""
    setting = {}
    for control in lab.experiment_controls:
        if control is getattr(lab, "passive_start", None):
            setting[control] = bool(rng.random() < 0.7)
        else:
            setting[control] = float(rng.uniform(control.min, control.max))
    panel = lab.activation_panel
    setting[panel.mode] = str(rng.choice(panel.MODES))
    setting[panel.level] = float(rng.uniform(0.0, 1.0))
    setting[panel.step_time] = float(rng.uniform(panel.step_time.min, panel.step_time.max))
    a, b = sorted(rng.uniform(panel.ramp.min, panel.ramp.max, 2))
    setting[panel.ramp] = (float(a), float(b))
    setting[lab.duration] = float(rng.uniform(lab.duration.min, lab.duration.max))
    names = list(lab.parameter_sliders)
    k = int(rng.choice([0, 0, 1, 2, len(names)]))
    for name in rng.choice(names, size=k, replace=False):
        s = lab.parameter_sliders[name]
        setting[s] = float(rng.uniform(s.min, s.max))
    return setting


def test_randomized_sweep(lab):
    rng = np.random.default_rng(SEED + len(lab.kind))
    presets = list(ml.PRESETS)
    outcomes = {"ok": 0, "info": 0, "warning": 0, "error": 0}
    for i in range(SWEEP_SETTINGS):
        if i % 25 == 0:
            lab.choose_preset(presets[(i // 25) % len(presets)])
        setting = random_setting(lab, rng)
        lab.status_line.show(SENTINEL)
        with lab._quiet():
            for control, value in setting.items():
                control.value = value
        lab.update()
        assert_updated(lab)
        outcomes[lab.status_line.level] += 1
        if i % 10 == 0:  # and the scrubber, now and then
            lab.time_index.value = int(rng.integers(0, lab.time_index.max + 1))
            assert_figures_finite(lab)
        # the previous setting must not leak into the next: back to the preset's parameters
        with lab._quiet():
            lab.parameter_panel.load(lab.parameter_panel.base)
    # the sweep is not all errors: most random settings are valid runs
    assert outcomes["ok"] + outcomes["info"] + outcomes["warning"] > SWEEP_SETTINGS // 3
