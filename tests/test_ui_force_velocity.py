"""The quick-release lab's force–velocity section (musclelab/ui/force_velocity_panel.py).

Folded and unbuilt until opened (no figure, no computation: the lab stays as light as the
others); once open, its figure shows what ml.force_velocity gives for the lab's hold (the
shortening speed, -dLM/dt), the lab's own run as a dot on the law's curve (checked against
model.md's relation), and a caption that says where the curves coincide and where they part.
The hold's controls compute it again, the load moves the dot only.
"""

from __future__ import annotations

import bqplot as bq
import independent as ind
import ipywidgets as widgets
import numpy as np
import pytest

import musclelab as ml
import musclelab.ui as mui
from musclelab.ui.figures.force_velocity import ForceVelocityFigure
from musclelab.ui.force_velocity_panel import ForceVelocityPanel


@pytest.fixture
def lab():
    return mui.QuickReleaseLab()


def panel_of(lab) -> ForceVelocityPanel:
    return lab.panels["force_velocity"]


def figures_in(widget) -> list:
    """Every bqplot Figure in the widget tree under ``widget``."""
    found, stack = [], [widget]
    while stack:
        w = stack.pop()
        if isinstance(w, bq.Figure):
            found.append(w)
        stack.extend(c for c in getattr(w, "children", ()) if isinstance(c, widgets.Widget))
    return found


def test_it_is_folded_and_nothing_is_built_or_computed_before_it_is_opened(lab):
    panel = panel_of(lab)
    assert isinstance(panel.box, widgets.Accordion) and panel.box.selected_index is None
    assert "ml-force-velocity" in panel.box._dom_classes
    assert panel.box in lab.view.box.children  # under the lab's figures
    assert panel.figure is None and panel.computed == 0
    assert not any(isinstance(f, ForceVelocityFigure) for f in figures_in(lab))
    lab.configure(total_length=430.0)  # changes while folded compute nothing
    assert panel.computed == 0


def test_only_the_labs_whose_experiment_asks_for_it_have_it():
    for name in ml.EXPERIMENTS:
        lab = mui.labs.lab_class(name)()
        assert ("force_velocity" in lab.panels) == (name == "quick_release")


def test_the_first_page_of_the_app_has_no_force_velocity_figure():
    app = mui.App()
    assert app.built() == ("isometric",)
    assert not any(isinstance(f, ForceVelocityFigure) for f in figures_in(app))


def test_opened_it_draws_the_releases_of_the_labs_hold(lab):
    panel = panel_of(lab)
    panel.open()
    fig = panel.figure
    assert isinstance(fig, ForceVelocityFigure) and "ml-fig-force-velocity" in fig._dom_classes
    assert fig in figures_in(lab)
    assert fig.title.startswith("Force–velocity")  # its accessible name, as the others'
    labels = [axis.label for axis in fig.axes]
    assert labels == ["load F [N]", "shortening speed v = −dLM/dt [m/s]"]
    e = lab.snapshot.experiment
    fv = ml.force_velocity(lab.snapshot.parameters, e.total_length, e.initial_muscle_length,
                           e.release_time, activation=e.activation)
    assert panel.computed == 1
    assert np.array_equal(fig.law.x, fv.load)
    assert np.allclose(fig.law.y, -fv.release_speed, rtol=1e-12)
    assert np.allclose(fig.elastic.y, -fv.elastic_hill_speed, rtol=1e-12)
    # Hill's hyperbola, by its own formula: v = (F0M + a) b / (F + a) - b
    P = ind.SOLEUS
    assert np.allclose(fig.hill.y, (P.F0M + P.A) * P.B / (np.asarray(fig.hill.x) + P.A) - P.B,
                       rtol=1e-12)
    assert fig.law.marker == "circle" and fig.hill.line_style == "dashed"
    assert fig.elastic.line_style == "dash_dotted"
    # the lab's run: its load and its own release speed, on the law's relation at the hold
    F, v = fig.setting_point()
    assert F == e.load == 849.0
    assert v == pytest.approx(-lab.snapshot.result.measures["release_speed"].value)
    LM = fv.muscle_length_at_release
    tau = F - ind.fpe(LM)
    assert -v == pytest.approx(P.B * (tau - P.F0M * ind.fl(LM)) / (tau + P.A), rel=1e-6)
    assert len(fig.legend.labels()) == 4


def test_the_caption_says_where_the_curves_coincide_and_where_they_part(lab):
    panel = panel_of(lab)
    panel.open()
    words = panel.caption.value
    assert "φ·fL = 1.000" in words and "lie on Hill's hyperbola" in words
    lab.configure(activation=0.5)
    words = panel.caption.value
    fv = panel.curves
    assert f"φ·fL = {fv.phi_fl:.3f}" in words and fv.phi_fl < 0.5
    assert "part at light loads" in words
    assert f"{fv.phi_fl * 0.4:.3f} m/s" in words and "vmax = 0.400 m/s" in words
    assert f"{fv.isometric_force:.0f} N" in words


def test_the_load_moves_the_dot_the_hold_computes_again(lab):
    panel = panel_of(lab)
    panel.open()
    assert panel.computed == 1
    lab.load.value = 1500.0
    assert panel.computed == 1
    F, v = panel.figure.setting_point()
    assert F == 1500.0
    assert v == pytest.approx(-lab.snapshot.result.measures["release_speed"].value)
    lab.duration.value = 0.8  # the run's length is not the hold's
    assert panel.computed == 1
    changes = [("total_length", 430.0), ("initial_length", 35.0), ("release_time", 0.2),
               ("activation", 0.7)]
    for count, (name, value) in enumerate(changes, start=2):
        lab.configure(**{name: value})
        assert panel.computed == count, name
        e = lab.snapshot.experiment
        assert panel.curves.total_length == e.total_length
        assert panel.curves.initial_muscle_length == e.initial_muscle_length
        assert panel.curves.release_time == e.release_time
    lab.choose_preset("tibialis anterior")
    assert panel.computed == len(changes) + 2
    assert panel.curves.parameters == lab.snapshot.parameters
    assert panel.curves.parameters.max_isometric_force == ml.tibialis_anterior().max_isometric_force


def test_folded_again_it_waits_and_computes_when_reopened(lab):
    panel = panel_of(lab)
    panel.open()
    panel.box.selected_index = None
    lab.configure(total_length=430.0)
    assert panel.computed == 1
    panel.open()
    assert panel.computed == 2 and panel.curves.total_length == pytest.approx(0.43)


def test_a_page_without_a_kernel_gets_it_drawn_and_open(lab):
    """The exported page has no kernel to compute the section when a reader opens it: it is
    drawn, once, and shown open."""
    lab.unfold()
    panel = panel_of(lab)
    assert panel.figure is not None and panel.computed == 1
    assert panel.box.selected_index == 0
