"""Predict, then see (musclelab/ui/predict.py and predict_panel.py): the words and numbers of a
prediction against a run, and the labs' Predict first mode headless (no browser: values set from
Python as a front end would; the browser test is tests/browser/test_voila_predict.py)."""

from __future__ import annotations

import re

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import musclelab as ml
import musclelab.ui as mui
from musclelab.ui import app as app_module
from musclelab.ui.predict import (
    Answer,
    Prediction,
    answer_of,
    difference,
    judge,
    length_words,
    shown,
    vmax_words,
)
from musclelab.ui.view import ASK


def answer(length=55.3, force=1434.0, *, label="A", eq_mm=55.3, at=True, ended="settled",
           vmax_time=None) -> Answer:
    return Answer(length, force, label, eq_mm, at, ended, vmax_time)


# --- the words and numbers ----------------------------------------------------------------------


def test_the_issue_s_example():
    words = length_words(Prediction(52.1, 1434.0), answer())
    assert words == ("You predicted 52.1 mm and 1434 N; the muscle settles at 55.3 mm and "
                     "1434 N, at A: 3.2 mm short, spot on.")
    assert "3.2 mm long, 200 N high" in length_words(Prediction(58.5, 1634.0), answer())
    assert length_words(Prediction(55.3, 1434.2), answer()).endswith(": spot on.")


def test_a_run_that_does_not_settle_names_the_nearest_equilibrium():
    moving = answer(47.6, 3.0, label="A", eq_mm=48.0, at=False, ended="moving")
    words = length_words(Prediction(48.0, 0.0), moving)
    assert "still moving, at 47.6 mm and 3 N (nearest equilibrium: A at 48.0 mm)" in words
    assert words.endswith("0.4 mm long, 3 N low.")
    stopped = answer(20.0, 5.0, label=None, eq_mm=None, at=False, ended="stopped")
    assert "the run stops early at 20.0 mm" in length_words(Prediction(20.0, 5.0), stopped)


@pytest.mark.parametrize("said, when, actual, expected", [
    (True, 0.2, 0.12, "It reaches −vmax at 0.120 s; you said 0.200 s (0.080 s late)."),
    (True, 0.1, 0.12, "It reaches −vmax at 0.120 s; you said 0.100 s (0.020 s early)."),
    (True, 0.1204, 0.12, "It reaches −vmax at 0.120 s; you said 0.120 s (right on time)."),
    (False, None, 0.054, "It reaches −vmax at 0.054 s; you said it would not."),
    (None, None, 0.054, "It reaches −vmax at 0.054 s."),
    (True, 0.3, None, "It never reaches −vmax; you said it would."),
    (False, None, None, "It never reaches −vmax; you said so too."),
    (None, None, None, "It never reaches −vmax."),
])
def test_vmax_words(said, when, actual, expected):
    assert vmax_words(Prediction(30.0, 0.0, said, when), answer(vmax_time=actual)) == expected


@pytest.mark.parametrize("kw, name", [
    ({"muscle_length_mm": -1.0}, "muscle_length_mm"), ({"force": float("nan")}, "force"),
    ({"reaches_vmax": True}, "vmax_time"), ({"reaches_vmax": True, "vmax_time": -0.1},
                                            "vmax_time"),
    ({"reaches_vmax": "yes"}, "reaches_vmax"), ({"muscle_length_mm": "long"},
                                                "muscle_length_mm"),
])
def test_a_bad_prediction_is_refused_naming_the_parameter(kw, name):
    args = {"muscle_length_mm": 30.0, "force": 10.0, **kw}
    with pytest.raises(ValueError, match=name) as info:
        Prediction(**args)
    assert ">= 0" in str(info.value) or "True, False or None" in str(info.value) \
        or "must be a number" in str(info.value)


lengths = st.floats(0.0, 200.0, allow_nan=False)
forces = st.floats(0.0, 5000.0, allow_nan=False)


@given(lengths, lengths, forces, forces)
def test_the_words_say_the_shown_difference_and_its_side(p, a, fp, fa):
    words = length_words(Prediction(p, fp), answer(a, fa, eq_mm=a))
    dl = round(float(f"{p:.1f}") - float(f"{a:.1f}"), 1)
    df = round(float(f"{fp:.0f}") - float(f"{fa:.0f}"))
    assert difference(p, a, 1) == pytest.approx(dl, abs=1e-9)
    assert f"You predicted {p:.1f} mm and {fp:.0f} N" in words
    assert f"settles at {a:.1f} mm and {fa:.0f} N, at A" in words
    if dl == 0 and df == 0:
        assert words.endswith(": spot on.")
        return
    side = "spot on" if dl == 0 else f"{abs(dl):.1f} mm {'short' if dl < 0 else 'long'}"
    force_side = "spot on" if df == 0 else f"{abs(df):.0f} N {'low' if df < 0 else 'high'}"
    assert words.endswith(f": {side}, {force_side}.")
    # the distance said is that of the two numbers said, to the last decimal shown
    said = re.search(r"([\d.]+) mm (short|long)", words)
    if said:
        assert float(said.group(1)) == pytest.approx(abs(shown(p, 1) - shown(a, 1)), abs=1e-6)


@given(st.floats(0.0, 3.0), st.floats(0.0, 3.0))
def test_late_or_early_by_the_shown_difference(said, actual):
    words = vmax_words(Prediction(30.0, 0.0, True, said), answer(vmax_time=actual))
    dt = round(float(f"{said:.3f}") - float(f"{actual:.3f}"), 3)
    if dt == 0:
        assert words.endswith("(right on time).")
    else:
        assert words.endswith(f"({abs(dt):.3f} s {'early' if dt < 0 else 'late'}).")


def test_the_answer_of_a_run_is_its_end_its_nearest_equilibrium_and_its_speed_limit():
    p = ml.soleus()
    experiment = ml.Isometric(0.407, 0.052, 1.0)
    res = ml.simulate(experiment, p, duration=1.0, samples=401)
    eqs = ml.equilibria(experiment, p)
    a = answer_of(res, eqs)
    assert a.muscle_length_mm == pytest.approx(res.muscle_length[-1] * 1e3)
    assert a.force == pytest.approx(res.tendon_force[-1])
    assert (a.equilibrium, a.at_equilibrium, a.ended) == ("A", True, "settled")
    assert a.equilibrium_mm == pytest.approx(25.5, abs=0.05)
    assert a.vmax_time == pytest.approx(min(res.event_times("speed_limit_reached")))
    assert 0.04 < a.vmax_time < 0.07  # tutorial 1, question 5: about 0.054 s
    v = judge(Prediction(30.0, 200.0, True, 0.1), res, eqs)
    assert v.length_error_mm == pytest.approx(30.0 - shown(a.muscle_length_mm, 1))
    assert v.vmax_error == pytest.approx(0.1 - shown(a.vmax_time, 3))
    assert v.text == " ".join(v.words) and v.words[0].startswith("You predicted 30.0 mm")
    # released to nothing the muscle is at -vmax from the start (tutorial 2, question 4)
    free = ml.Isotonic(0.0, 0.040, 1.0)
    assert answer_of(ml.simulate(free, p, duration=0.2, samples=41),
                     ml.equilibria(free, p)).vmax_time == 0.0


# --- the labs, headless -------------------------------------------------------------------------


@pytest.fixture
def lab():
    return mui.IsometricLab()


def visible(marks) -> list:
    return [bool(m.visible) for m in marks]


def test_off_by_default_and_nothing_of_it_built(lab):
    assert lab.predict_first is False and lab.predict_panel is None
    plane, speed = lab.fig_force_length, lab.fig_speed
    assert plane._prediction is None and speed._prediction is None
    assert len(plane.marks) == len(mui.IsometricLab().fig_force_length.marks)
    assert "ml-predict-toggle" in lab.predict_toggle._dom_classes
    assert lab.predict_toggle.tooltip and lab.predict_toggle.description == "Predict first"


def test_turned_on_the_run_is_hidden_and_the_setting_stays(lab):
    before = visible(lab.view.answer_marks())
    lab.predict_first = True
    panel = lab.predict_panel
    assert panel.asking and lab.view.concealed
    assert visible(lab.view.answer_marks()) == [False] * len(before)
    plane = lab.fig_force_length
    assert plane.points.visible is False and plane.trajectory.visible is False
    assert plane.load.visible and plane.muscle.visible  # the setting: curves and load line
    assert lab.fig_speed.limit_band.visible  # -vmax stays
    assert lab.status_line.status is ASK
    assert "Steady state" not in lab.status.value and "Measured" not in lab.status.value
    assert lab.time_index.disabled and lab.play.disabled and lab.export.csv_button.disabled
    assert panel.show_button.disabled  # nothing marked yet
    # every new control has a name a screen reader can say
    for control in (panel.length, panel.force, panel.reaches, panel.time, panel.show_button):
        assert control.description and control.tooltip


def test_it_reaches_vmax_waits_for_a_time_typed(lab):
    """"It reaches −vmax" with no time typed is no answer (it was taken as 0 s): Show me
    waits, and the panel asks when; a time typed, 0 s included, is one."""
    lab.predict_first = True
    panel = lab.predict_panel
    panel.mark(30.0, 300.0)
    assert not panel.show_button.disabled
    panel.reaches.value = True
    assert panel.show_button.disabled and "When will it first reach −vmax" in \
        panel.feedback.value
    panel.show_button.click()
    assert panel.verdict is None and panel.asking  # nothing shown
    panel.time.value = 0.0  # at once
    assert not panel.show_button.disabled and panel.feedback.value == ""
    panel.show_button.click()
    assert panel.verdict is not None and panel.prediction().vmax_time == 0.0
    assert any("you said 0.000 s" in w for w in panel.verdict.words)
    # a new setting asks again, for a new time too
    lab.configure(activation=0.5)
    assert panel.asking and not panel.time_given
    panel.mark(30.0, 300.0)
    panel.reaches.value = True
    assert panel.show_button.disabled
    panel.reaches.value = False  # it never reaches it: no time needed
    assert not panel.show_button.disabled


def test_a_prediction_by_the_entries_then_show_me(lab):
    lab.predict_first = True
    panel = lab.predict_panel
    panel.length.value = 30.0
    panel.force.value = 300.0
    assert not panel.show_button.disabled
    marker, gap = lab.fig_force_length.prediction_marks()
    assert list(marker.x) == [30.0] and list(marker.y) == [300.0]
    assert list(marker.names) == ["your prediction"] and marker.marker == "cross"
    panel.reaches.value = True
    assert not panel.time.disabled
    panel.time.value = 0.1
    panel.show_button.click()
    snap = lab.snapshot
    expected = judge(Prediction(30.0, 300.0, True, 0.1), snap.result, snap.equilibria)
    assert panel.verdict == expected
    assert all(w in panel.feedback.value for w in expected.words)
    assert "4.5 mm long" in panel.feedback.value  # A is at 25.5 mm
    assert "role='status'" in panel.feedback.value  # said by a screen reader when it comes
    # the answer is back, the prediction stays beside it, dashed to the settling point
    assert not lab.view.concealed and lab.fig_force_length.points.visible
    assert all(m.visible for m in lab.fig_time.traces) and lab.fig_speed.speeds.visible
    assert "Steady state at A" in lab.status_line.text
    assert list(marker.x) == [30.0] and marker.visible and marker.interactions == {}
    assert gap.visible and gap.line_style == "dashed"
    np.testing.assert_allclose(gap.x, [30.0, snap.muscle_length[-1]])
    np.testing.assert_allclose(gap.y, [300.0, snap.tendon_force[-1]])
    time_marker, line = lab.fig_speed.prediction_marks()
    assert line.visible and list(line.x) == [0.1, 0.1] and line.line_style == "dash_dotted"
    assert time_marker.marker == "diamond" and list(time_marker.names) == ["you said 0.100 s"]
    assert lab.play.playing and lab.time_index.value == 0 and not lab.time_index.disabled


def test_a_click_on_the_plane_marks_the_point(lab):
    lab.predict_first = True
    panel = lab.predict_panel
    marker, _ = lab.fig_force_length.prediction_marks()
    assert marker.interactions == {"click": "add"}
    marker.x, marker.y = np.array([41.234]), np.array([512.6])  # what bqplot's "add" sends
    assert (panel.length.value, panel.force.value) == (41.2, 513.0)
    assert list(marker.x) == [41.2] and not panel.show_button.disabled
    marker.x, marker.y = np.array([41.2, 35.04]), np.array([513.0, 100.2])  # a second click
    assert (panel.length.value, panel.force.value) == (35.0, 100.0)
    assert len(marker.x) == 1
    panel.show()
    assert panel.verdict.words[0].startswith(f"You predicted {panel.length.value:.1f} mm")
    assert "never" not in panel.verdict.words[1]  # it does reach -vmax; nothing was said
    assert panel.verdict.words[1].startswith("It reaches −vmax at 0.05")


def test_a_new_setting_hides_again_and_forgets_the_prediction(lab):
    lab.predict_first = True
    panel = lab.predict_panel
    panel.mark(30.0, 300.0)
    panel.show()
    lab.total_length.value = 420.0
    assert panel.asking and lab.view.concealed and panel.show_button.disabled
    assert panel.feedback.value == "" and len(panel.marker.x) == 0
    assert not panel.gap.visible and lab.status_line.status is ASK
    assert lab.fig_force_length.points.visible is False
    lab.flush()
    assert not any(m.visible for m in lab.fig_time.traces)  # the later redraw hides too
    panel.mark(31.0, 1000.0)
    panel.show()
    assert "settles at 30.9 mm" in panel.feedback.value


def test_turned_off_the_lab_is_as_without_it(lab):
    plain = mui.IsometricLab()
    lab.predict_first = True
    column = list(lab._controls_box.children)
    assert column[column.index(lab.predict_toggle) + 1] is lab.predict_panel.box
    lab.predict_first = False
    assert lab.predict_panel.box not in lab._controls_box.children
    assert len(lab._controls_box.children) == len(plain._controls_box.children)
    assert not lab.view.concealed and lab.predict_panel.marker.visible is False
    assert visible(lab.view.answer_marks()) == visible(plain.view.answer_marks())
    assert lab.status_line.text == plain.status_line.text
    assert not lab.time_index.disabled
    lab.total_length.value = 420.0  # no more asking
    assert not lab.view.concealed and lab.predict_panel.snapshot is None


def test_ask_sets_the_question_and_turns_it_on(lab):
    lab.ask(total_length=423.0, initial_length=48.0)
    assert lab.predict_first and lab.predict_panel.asking
    assert lab.total_length.value == 423.0 and lab.initial_length.value == 48.0
    lab.predict_panel.mark(30.0, 1400.0)
    lab.predict_panel.show()
    assert "settles at 32.3 mm and 1434 N, at A" in lab.predict_panel.feedback.value
    lab.ask()  # the same setting again: asked again
    assert lab.predict_panel.asking


def test_ask_does_nothing_for_a_page_without_a_kernel(lab, monkeypatch):
    monkeypatch.setenv(app_module.BUILD_ALL_ENV, "1")
    lab.ask(total_length=423.0)
    assert not lab.predict_first and lab.predict_panel is None
    assert lab.total_length.value != 423.0


def test_the_comparison_lab_asks_for_the_evolution_law():
    lab = mui.ComparisonLab()
    lab.predict_first = True
    assert lab.readout.widget.layout.visibility == "hidden"
    assert not any(visible(lab.view.answer_marks()))
    assert lab.fig_speed.limit.visible and lab.fig_activation.bounds.visible
    panel = lab.predict_panel
    panel.mark(25.0, 250.0)
    panel.show()
    base = lab.snapshot.base
    assert panel.verdict == judge(Prediction(25.0, 250.0), base.result, base.equilibria)
    assert lab.readout.widget.layout.visibility is None
    assert "Lag" in lab.status_line.text
