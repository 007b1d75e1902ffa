"""The labs are built from the experiments' descriptions (ml.EXPERIMENTS), not spelled out.

Each experiment's form is its description (labels, tooltips, CSS classes, ranges and starting
values in display units), its lab runs the experiment the description builds (compared with
ml.simulate), and an experiment registered later gets its tab, its lab and its place in the
comparison lab with no change to musclelab/ui: no code there tells one experiment from another.
"""

from __future__ import annotations

import ast
import dataclasses
from pathlib import Path

import ipywidgets as widgets
import numpy as np
import pytest

import musclelab as ml
import musclelab.ui as mui
from musclelab.experiments import EXPERIMENT_CLASSES
from musclelab.ui.form import ExperimentForm
from musclelab.ui.labs import lab_class

UI = Path(mui.__file__).parent
#: Display units of the SI units the experiments use (the factor from SI).
SHOWN = {"m": ("mm", 1e3), "N": ("N", 1.0), "s": ("s", 1.0), "1/s": ("1/s", 1.0)}
#: A lab's run against ml.simulate of the same experiment: float round-off only.
EXACT = 1e-9
#: A value snapped to a slider's grid lies within half a step of the value asked for (a half
#: exactly, where the value lies midway and rounds to the even neighbour).
SNAPPED = 0.5 + 1e-9


def cases():
    return [(name, preset) for name in ml.EXPERIMENTS for preset in ml.PRESETS]


@pytest.mark.parametrize(("name", "preset"), cases())
def test_a_form_is_its_description(name, preset):
    description, p = ml.EXPERIMENTS[name], ml.preset(preset)
    form = ExperimentForm(description)
    form.apply(p)
    for item in description.inputs:
        unit, factor = SHOWN[item.unit]
        s = form.control(item.control)
        assert isinstance(s, widgets.FloatSlider) and s is form.sliders[item.name]
        assert s.description == f"{item.label} {item.symbol} [{unit}]"
        assert s.tooltip == item.meaning
        assert item.css in s._dom_classes
        step = item.step * factor
        lo, hi = item.range(p)
        assert s.step == pytest.approx(step)
        assert s.min == pytest.approx(lo * factor, abs=SNAPPED * step)
        assert s.max == pytest.approx(hi * factor, abs=SNAPPED * step)
        assert s.value == pytest.approx(item.default(p) * factor, abs=SNAPPED * step)
        assert round(s.value / step, 6) == round(s.value / step)  # on the slider's grid
        if item.optional:
            box = form.control(f"{item.control}_default")
            assert isinstance(box, widgets.Checkbox) and box.value
            assert box.description == f"start at {item.optional}"
            assert s.disabled
            assert form.values()[item.name] is None
        else:
            assert not s.disabled
            assert form.values()[item.name] == pytest.approx(s.value / factor, rel=1e-12)


@pytest.mark.parametrize("name", list(ml.EXPERIMENTS))
def test_each_lab_runs_its_description_s_experiment(name):
    description, p = ml.EXPERIMENTS[name], ml.soleus()
    lab = lab_class(name)()
    assert f"ml-lab-{name}" in lab._dom_classes
    assert lab.intro.startswith(f"<b>{description.title} experiment.</b>")
    # the soleus's starting values lie on the sliders' grids: the description's own case
    res = ml.simulate(description.experiment(p), p, duration=1.0, samples=lab.samples)
    shown = lab.snapshot.result
    assert np.allclose(shown.muscle_length, res.muscle_length, rtol=EXACT)
    assert np.allclose(shown.tendon_force, res.tendon_force, rtol=EXACT)
    assert lab.status_line.level == "ok"
    # the setting in words: every required input, by symbol, as its slider shows it
    for item in description.inputs:
        s = lab.form.sliders[item.name]
        words = f"{item.symbol} = {s.value:{s.readout_format}}"
        assert (words in lab.settings_text) != bool(item.optional)


@pytest.mark.parametrize("name", [n for n, d in ml.EXPERIMENTS.items()
                                  if any(i.optional for i in d.inputs)])
def test_an_optional_input_is_a_box_and_a_slider_that_shows_what_the_run_used(name):
    description, p = ml.EXPERIMENTS[name], ml.soleus()
    lab = lab_class(name)()
    for item in (i for i in description.inputs if i.optional):
        box, s = lab.form.defaulted[item.name], lab.form.sliders[item.name]
        factor = SHOWN[item.unit][1]
        run = lab.snapshot.result
        assert box.value and s.disabled
        if item.start:  # the start the run used, e.g. the passive equilibrium at L(0)
            assert s.value == pytest.approx(run.muscle_length[0] * factor,
                                            abs=SNAPPED * s.step)
        box.value = False  # untick: the slider's value is the input
        assert not s.disabled
        s.value = s.min + 0.4 * (s.max - s.min)
        values = lab.form.values()
        assert values[item.name] == pytest.approx(s.value / factor, rel=1e-12)
        expected = ml.simulate(description.build(values, 1.0), p, samples=lab.samples)
        assert lab.snapshot.result.experiment == expected.experiment
        assert np.allclose(lab.snapshot.result.tendon_force, expected.tendon_force, rtol=EXACT)
        box.value = True
        assert s.disabled and lab.form.values()[item.name] is None


def hanging_weight():
    """A description registered later, for the test: the isotonic loading under other words
    and names."""
    isotonic = ml.EXPERIMENTS["isotonic"]
    weight = dataclasses.replace(isotonic.input("load"), name="weight", symbol="W",
                                 label="weight", meaning="the weight hanging on the tendon",
                                 option="--weight", control="weight")
    return dataclasses.replace(
        isotonic, name="hanging_weight", title="Hanging weight", summary="a weight on the tendon",
        text="A weight hangs on the tendon.",
        inputs=(weight, isotonic.input("initial_muscle_length")),
        build=lambda values, activation: ml.Isotonic(values["weight"],
                                                     values["initial_muscle_length"],
                                                     activation))


def test_an_experiment_registered_later_gets_a_tab_a_lab_and_a_comparison(monkeypatch):
    description = hanging_weight()
    monkeypatch.setitem(ml.EXPERIMENTS, description.name, description)
    app = mui.App()
    titles = tuple(app.tabs.titles)
    assert titles == (*(d.title for d in ml.EXPERIMENTS.values()), "Rigid vs elastic", "Ankle")
    assert "Hanging weight" in titles
    index = titles.index("Hanging weight")
    app.tabs.selected_index = index  # a click on its tab builds its lab
    lab = app.tabs.children[index]
    assert lab is app.lab("hanging_weight") is app.hanging_weight
    assert isinstance(lab, mui.HangingWeightLab) and "ml-lab-hanging_weight" in lab._dom_classes
    assert lab.weight.description == "weight W [N]" and "ml-weight" in lab.weight._dom_classes
    assert lab.status_line.level == "ok"
    p = ml.soleus()
    res = ml.simulate(ml.Isotonic(1300.0, 0.025), p, samples=lab.samples)
    assert np.allclose(lab.snapshot.result.muscle_length, res.muscle_length, rtol=EXACT)
    lab.weight.value = 1000.0
    assert lab.snapshot.experiment == ml.Isotonic(1000.0, 0.025)
    assert lab.settings_text.startswith("Hanging weight: W = 1000 N, LM0 = 25.0 mm")
    # and the comparison lab offers it, with its form
    comparison = app.comparison
    assert ("Hanging weight", "hanging_weight") in comparison.experiment_kind.options
    comparison.experiment_kind.value = "hanging_weight"
    assert comparison.form.description is description
    assert comparison.weight.value == 1300.0
    assert comparison.status_line.level == "ok"
    assert comparison.snapshot.experiment == ml.Isotonic(1300.0, 0.025)


def _strings_and_names(path: Path):
    """The string constants (docstrings left out) and the identifiers of a module."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    docstrings = {id(node.body[0].value) for node in ast.walk(tree)
                  if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef)
                  and node.body and isinstance(node.body[0], ast.Expr)
                  and isinstance(node.body[0].value, ast.Constant)}
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and \
                id(node) not in docstrings:
            yield node.value
        elif isinstance(node, ast.Attribute):
            yield node.attr
        elif isinstance(node, ast.Name):
            yield node.id


#: ui/defaults.py keeps three views of the isometric, isotonic and generic inputs for
#: tests/strategies.py and tests/test_properties.py, which read them; no lab uses them.
KEPT_FOR_OTHER_TESTS = {"defaults.py"}


def test_no_code_of_the_ui_tells_one_experiment_from_another():
    names = set(ml.EXPERIMENTS)
    classes = {cls.__name__ for cls in EXPERIMENT_CLASSES}
    for path in sorted(UI.rglob("*.py")):
        if path.name in KEPT_FOR_OTHER_TESTS:
            continue
        found = {s for s in _strings_and_names(path) if s in names | classes}
        assert not found, f"{path.relative_to(UI)} names {sorted(found)}"
