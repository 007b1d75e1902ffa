"""Robustness of the labs: every control's range, and a randomized sweep of settings.

Nothing may escape a callback, the status line is always set, and no NaN or inf ever reaches a
figure. Settings outside the model are fine, as long as the status line says so. The sweep runs
every lab with every preset; benchmarks/bench_ui_sweep.py times the same settings.
"""

from __future__ import annotations

import pytest
from test_ui import assert_figures_finite
from ui_settings import BEFORE, SCRUBBED, SETTINGS_PER_PRESET, sweep, sweep_seed

import musclelab as ml
import musclelab.ui as mui
from musclelab.ui.labs import lab_class
from musclelab.ui.status import Status

SENTINEL = Status("info", "sentinel: no update yet")
#: Values tried on every slider: min, max and these fractions of the range in between.
FRACTIONS = (0.0, 1.0, 0.13, 0.5, 0.87)

#: Every experiment's lab (ml.EXPERIMENTS), then the rigid-versus-elastic lab.
LABS = (*(lab_class(name) for name in ml.EXPERIMENTS), mui.ComparisonLab)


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


@pytest.mark.parametrize("preset", list(ml.PRESETS))
def test_randomized_sweep(lab, preset):
    """Random in-range settings of every control, with ``preset`` loaded first (the seeded
    sweep of tests/ui_settings.py, which benchmarks/bench_ui_sweep.py times)."""
    seed = sweep_seed(LABS.index(type(lab)), list(ml.PRESETS).index(preset))
    outcomes = {"ok": 0, "info": 0, "warning": 0, "error": 0}
    for stage, _ in sweep(lab, preset, seed):
        if stage == SCRUBBED:  # the state point only
            assert_figures_finite(lab)
        elif stage == BEFORE:
            lab.status_line.show(SENTINEL)
        else:
            assert_updated(lab)
            outcomes[lab.status_line.level] += 1
    # the sweep is not all errors: a fair share of random settings are valid runs (random
    # parameter sliders break LM_min < LM_opt < LM_max or stretch a tendon beyond 10 F0M in
    # about half of them; the quick release's 20 tibialis settings give 6 valid runs)
    assert outcomes["ok"] + outcomes["info"] + outcomes["warning"] >= SETTINGS_PER_PRESET // 4
    lab.choose_preset("soleus")
