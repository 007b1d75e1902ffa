"""Runs kept and computed ahead (musclelab.ui.cache): a kept run is the run that would be
computed, and an arrow-key step finds its run ready."""

from __future__ import annotations

import asyncio
import dataclasses

import ipywidgets as widgets
import numpy as np
import pytest
from threads import in_fresh_thread

import musclelab as ml
import musclelab.ui as mui
from musclelab.ui import schedule as schedule_module
from musclelab.ui.cache import SnapshotCache, neighbours, snapshot_key
from musclelab.ui.labs import experiment as experiment_module

MM = 1e3


@pytest.fixture
def counted(monkeypatch):
    """The number of runs the labs compute from now on (calls of take_snapshot)."""
    calls = []
    real = experiment_module.take_snapshot

    def take(*args):
        calls.append(args)
        return real(*args)

    monkeypatch.setattr(experiment_module, "take_snapshot", take)
    return calls


def shown(lab):
    """What the force-length plane and the time figure show, as plain arrays and texts."""
    fl = lab.fig_force_length
    return (np.array(fl.load.x), np.array(fl.load.y), np.array(fl.points.x),
            np.array(fl.points.y), fl.equilibrium_texts(),
            lab.fig_time.series("tendon force FT"), lab.status_line.text)


def assert_same(a, b):
    for x, y in zip(a, b, strict=True):
        if isinstance(x, np.ndarray):
            assert x.shape == y.shape and np.allclose(x, y, rtol=1e-12, atol=1e-9)
        else:
            assert x == y


def test_a_setting_seen_before_is_not_computed_again(counted):
    lab = mui.IsometricLab()
    lab.total_length.value = 410.0
    lab.total_length.value = 407.0
    assert len(counted) == 2  # 407 mm when the lab was built, then 410 mm; 407 mm was kept
    fresh = mui.IsometricLab()
    assert_same(shown(lab), shown(fresh))


def test_the_neighbours_of_a_slider_are_computed_ahead(counted):
    lab = mui.IsometricLab()
    step = lab.total_length.step
    assert lab.prefetch(lab.total_length) == 2
    assert lab.prefetch(lab.total_length) == 0  # kept already
    computed = len(counted)
    hits = lab.cache.hits
    lab.total_length.value = round(407.0 + step, 1)  # what the right arrow key sends
    assert len(counted) == computed and lab.cache.hits == hits + 1
    # the kept run is the run of that setting: the labels are the API's
    eqs = ml.equilibria(ml.Isometric(0.4071, 0.052), ml.soleus())
    assert lab.fig_force_length.equilibrium_texts()[0].startswith(
        f"A {eqs[0].muscle_length * MM:.1f} mm")
    fresh = mui.IsometricLab()
    fresh.total_length.value = round(407.0 + step, 1)
    assert_same(shown(lab), shown(fresh))
    # and the force-length plane's messages for it were prepared with the run
    snap = lab.snapshot
    assert ("force-length", len(snap.t) - 1) in snap.prepared and "trajectory" in snap.prepared


def test_every_input_of_a_run_is_part_of_its_key(counted):
    lab = mui.IsometricLab()
    lab.prefetch(lab.total_length)
    lab.activation.value = 0.5  # another activation: the runs kept are not this setting's
    before = len(counted)
    lab.total_length.value = 407.1
    assert len(counted) == before + 1
    lab.activation.value = 1.0
    lab.parameter_sliders["max_isometric_force"].value = 2500.0
    before = len(counted)
    lab.total_length.value = 407.0  # computed at 2830 N before: not this run
    assert len(counted) == before + 1
    res = ml.simulate(ml.Isometric(0.407, 0.052),
                      dataclasses.replace(ml.soleus(), max_isometric_force=2500.0),
                      samples=lab.samples)
    assert np.allclose(lab.fig_time.series("tendon force FT"), res.tendon_force, rtol=1e-9)


def test_neighbours_outside_the_model_or_the_range_are_left_out():
    lab = mui.IsometricLab()
    lab.total_length.value = lab.total_length.max
    assert neighbours(lab.total_length) == [round(lab.total_length.max - 0.1, 1)]
    # a slack tendon and LM0 at the edge of the singular region: a step up leaves the model
    lab.configure(total_length=400.0, initial_length=60.0)
    assert lab.status_line.level == "ok"
    kept = len(lab.cache)
    assert lab.prefetch(lab.initial_length) == 1  # 59.9 mm; 60.1 mm is in the singular region
    assert len(lab.cache) == kept + 1
    assert lab.status_line.level == "ok"  # nothing shown changed


def test_neighbours_round_like_the_slider():
    s = widgets.FloatSlider(value=407.0, min=380.0, max=407.3, step=0.1)
    assert neighbours(s) == [406.9, 407.1]
    s.value = 407.3
    assert neighbours(s) == [407.2]
    assert neighbours(widgets.IntSlider(value=5, min=0, max=5)) == [4]
    assert neighbours(widgets.FloatSlider(value=1.0, step=0.0)) == []


def test_snapshot_cache_keeps_the_most_recent_runs():
    cache = SnapshotCache(size=2)
    cache.put("a", 1)
    cache.put("b", 2)
    assert cache.get("a") == 1  # a is now the most recent
    cache.put("c", 3)
    assert "b" not in cache and "a" in cache and "c" in cache
    assert cache.get("b") is None
    assert (cache.hits, cache.misses) == (1, 1)
    cache.put(None, 4)  # no key, nothing kept
    assert len(cache) == 2


def test_a_run_key_is_its_inputs():
    p = ml.soleus()
    key = snapshot_key("isometric", ml.Isometric(0.407, 0.052), p, 1.0, 401, 1.0)
    assert key == snapshot_key("isometric", ml.Isometric(0.407, 0.052), ml.soleus(), 1, 401, 1)
    assert key != snapshot_key("isometric", ml.Isometric(0.407, 0.052), p, 1.0, 401, 0.5)
    assert key != snapshot_key("isometric", ml.Isometric(0.4071, 0.052), p, 1.0, 401, 1.0)

    class Unhashable:
        __hash__ = None

    assert snapshot_key("isometric", Unhashable(), p, 1.0, 401, 1.0) is None


def test_inside_a_kernel_a_slider_move_computes_its_neighbours_soon(monkeypatch):
    monkeypatch.setattr(schedule_module, "in_running_kernel", lambda: True)

    async def scenario():
        lab = mui.IsometricLab(defer=0)
        lab.total_length.value = 410.0
        assert lab.scheduler.prefetch_pending
        assert len(lab.cache) == 2  # 407 and 410 mm
        await asyncio.sleep(3 * schedule_module.PREFETCH_DELAY_S)
        assert not lab.scheduler.prefetch_pending
        hits = lab.cache.hits
        lab.total_length.value = 410.1
        assert lab.cache.hits == hits + 1
        lab.activation.value = 0.5  # not an experiment slider: nothing computed ahead
        assert not lab.scheduler.prefetch_pending

    in_fresh_thread(lambda: asyncio.run(scenario()))


def test_outside_a_kernel_nothing_is_computed_ahead(counted):
    lab = mui.IsometricLab()
    lab.total_length.value = 410.0
    assert not lab.scheduler.prefetch_pending and len(counted) == 2  # 407 and 410 mm, no neighbour


@pytest.mark.parametrize("make", [mui.GenericLab, mui.IsotonicLab])
def test_runs_are_kept_in_every_lab_and_activation_mode(counted, make):
    lab = make()
    lab.activation_panel.mode.value = "ramp"
    slider = lab.experiment_controls[0]
    first = slider.value
    slider.value = neighbours(slider)[0]
    before = len(counted)
    slider.value = first  # ramp activation, generic L(t): the kept run is found again
    assert len(counted) == before
