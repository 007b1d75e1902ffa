"""The Ankle lab (musclelab.ui.ankle, model.md §12) in Python: what it draws is what the API
computes, the controls change the run, the time cursor moves the foot, bad settings are said in
words."""

from __future__ import annotations

import asyncio
import math

import bqplot as bq
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import musclelab as ml
import musclelab.ui as mui
from musclelab.ui.ankle.figures import HEEL, TOE, AnkleFigures, rotate
from musclelab.ui.ankle.snapshot import AnkleSetting, take_ankle


@pytest.fixture(scope="module")
def lab():
    return mui.AnkleLab()


def test_the_lab_draws_the_api_s_run_postures_and_line(lab):
    snap = lab.snapshot
    run = ml.simulate_joint(ml.Ankle(), 0.3, 0.1, duration=1.0, samples=snap.run.t.size)
    figs = lab.figs
    np.testing.assert_allclose(figs.angle_line.y, np.degrees(run.angle))
    np.testing.assert_allclose(figs.force_sol.y, run.soleus.tendon_force)
    np.testing.assert_allclose(figs.force_ta.y, run.tibialis.tendon_force)
    postures = ml.static_postures(ml.Ankle(), 0.3, 0.1)
    assert [p.stable for p in postures] == [True]
    np.testing.assert_allclose(figs.stable.x, [math.degrees(postures[0].angle)])
    assert figs.unstable.x.size == 0
    line = ml.holding_activations(ml.Ankle(), snap.holding.angle, points=120)
    np.testing.assert_allclose(figs.hold_line.x, line.soleus_activation)
    np.testing.assert_allclose(figs.hold_now.x, [0.3])
    # each muscle's -vmax line at its own speed
    assert figs.vmax_sol.y[0] == pytest.approx(-ml.soleus().max_contraction_speed)
    assert figs.vmax_ta.y[0] == pytest.approx(-ml.tibialis_anterior().max_contraction_speed)
    assert all(isinstance(f, bq.Figure) for f in lab.figures())
    for fig, css in zip(lab.figures(), ("ml-fig-ankle-drawing", "ml-fig-angle",
                                        "ml-fig-tendon-forces", "ml-fig-ankle-speeds",
                                        "ml-fig-torque-angle", "ml-fig-holding"), strict=True):
        assert css in fig._dom_classes


def test_the_status_says_where_the_foot_rests_and_what_holds_it():
    snap = take_ankle(AnkleSetting(duration=3.0))
    level, words = snap.status_text()
    assert level == "ok"
    assert snap.settled is not None and snap.settled.stable
    assert f"comes to rest at {math.degrees(snap.settled.angle):.1f}°" in words
    assert "activation pairs hold the ankle" in words


def test_a_slider_changes_the_run_and_the_time_cursor_moves_the_foot():
    lab = mui.AnkleLab()
    before = float(lab.figs.angle_line.y[-1])
    lab.tibialis.level.value = 0.8  # a strong dorsiflexor: the foot turns up
    after = float(lab.figs.angle_line.y[-1])
    assert after < before - 10
    assert "tibialis φ = 0.80" in lab.status_line.caption
    lab.scrubber.index.value = 0
    theta0 = float(lab.snapshot.run.angle[0])
    assert lab.figs.foot.x[0] == pytest.approx(rotate(HEEL, theta0)[0])
    assert lab.figs.foot.x[2] == pytest.approx(rotate(TOE, theta0)[0])
    assert "t = 0.000 s" in lab.figs.drawing.title
    lab.soleus.level.value = 0.0  # the dorsiflexor alone: the foot ends turned up
    lab.scrubber.index.value = 0
    lab.scrubber.index.value = lab.snapshot.run.t.size - 1
    theta1 = float(lab.snapshot.run.angle[-1])
    assert theta1 < 0
    assert lab.figs.foot.y[2] == pytest.approx(rotate(TOE, theta1)[1])
    assert lab.figs.foot.y[2] > 0.0  # the toes above the ankle


def test_a_step_of_activation_and_gravity_off():
    lab = mui.AnkleLab()
    lab.soleus.mode.value = "step"
    lab.soleus.step.value = 0.2
    run = lab.snapshot.run
    assert run.soleus.activation[run.t < 0.2].max() == 0.0
    assert run.soleus.activation[-1] == pytest.approx(0.3)
    lab.gravity.value = False
    assert lab.snapshot.ankle.gravity == 0.0
    assert "gravity off" in lab.status_line.caption
    lab.reset()
    assert lab.soleus.mode.value == "constant" and lab.gravity.value is True
    assert lab.snapshot.setting == AnkleSetting()


def test_an_error_is_said_in_words_and_the_last_picture_stays(monkeypatch):
    lab = mui.AnkleLab()
    shown = np.array(lab.figs.angle_line.y)

    def refuse(setting, samples=0):
        raise ValueError("initial_angle must be within the range, got 3 rad")

    monkeypatch.setattr("musclelab.ui.ankle.lab.run_setting", refuse)
    lab.initial_angle.value = 10.0
    assert lab.status_line.level == "error"
    assert "outside the model" in lab.status_line.text and "Traceback" not in lab.status.value
    np.testing.assert_array_equal(lab.figs.angle_line.y, shown)


def test_configure_sets_several_controls_and_runs_once():
    lab = mui.AnkleLab()
    lab.configure(soleus=0.5, tibialis=0.5, tibialis_step=0.2, gravity=False, duration=2.0)
    setting = lab.snapshot.setting
    assert setting == AnkleSetting(0.5, 0.5, None, 0.2, False, 0.0, 2.0)
    assert lab.run.t[-1] == pytest.approx(2.0)
    with pytest.raises(ValueError, match="soleus activation"):
        lab.configure(soleus=1.5)


def test_the_statics_follow_the_run_as_a_block_of_their_own():
    """In an event loop (as in a kernel) the run is drawn at once and the plane waits for its
    own block; flush draws it."""
    lab = mui.AnkleLab(defer=10.0)
    plane_before = np.array(lab.figs.curve_sol.y)

    async def move():
        lab.soleus.level.value = 0.9
        assert lab.run.soleus.activation[-1] == pytest.approx(0.9)
        assert lab.snapshot.setting.soleus_level == 0.3  # the statics not yet redrawn
        assert lab.scheduler.redraw_pending
        lab.flush()

    asyncio.run(move())
    assert lab.snapshot.setting.soleus_level == 0.9
    assert not np.array_equal(lab.figs.curve_sol.y, plane_before)


def test_no_stable_rest_is_said_when_the_foot_still_moves():
    snap = take_ankle(AnkleSetting(duration=0.2, initial_angle_deg=40.0))
    level, words = snap.status_text()
    assert snap.settled is None and "still moving" in words


@settings(max_examples=12, deadline=None)
@given(st.floats(0.0, 1.0), st.floats(0.0, 1.0), st.booleans())
def test_the_torque_angle_plane_shows_its_postures_and_curves_in_the_range(phi_s, phi_t,
                                                                          gravity):
    """The plane spans the range of motion (and the postures, and the run), and its torque
    scale is what the curves reach inside that range, not the thousands of N m of the passive
    torque at the plane's ends (which drew every curve inside the range flat at 0): every
    posture is inside the view, and the curves inside the range fill at least a tenth of it."""
    snap = take_ankle(AnkleSetting(soleus_level=phi_s, tibialis_level=phi_t, gravity=gravity))
    figs = AnkleFigures()  # the figures alone, drawn from the snapshot
    figs.draw(snap)
    x, y = figs.plane_scales["x"], figs.plane_scales["y"]
    low, high = (math.degrees(v) for v in snap.ankle.range_of_motion)
    assert x.min <= low and x.max >= high
    for p in snap.postures:
        torque = float(snap.ankle.soleus_moment_arm_at(p.angle)) * p.soleus_force
        assert x.min <= math.degrees(p.angle) <= x.max
        assert y.min <= torque <= y.max
    c = snap.curves
    inside = [np.abs(torque[(np.degrees(angle) >= low) & (np.degrees(angle) <= high)])
              for angle, torque in ((c.soleus_angle, c.soleus_torque),
                                    (c.other_angle, c.other_torque))]
    reach = max(float(np.nanmax(part)) if part.size else 0.0 for part in inside)
    reach = max(reach, float(np.max(np.abs(snap.run.soleus.torque))))
    assert reach >= 0.1 * (y.max - y.min), (reach, y.min, y.max)
