"""The outcome map of a lab (musclelab/ui/outcome_grid.py, musclelab/ui/map_panel.py): its cells
are the runs of their settings, its colours the outcomes (refused cells grey), a click moves the
sliders, a newer request supersedes an older one, and nothing is built until it is asked for."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import musclelab as ml
import musclelab.ui as mui
from musclelab.ui.figures.style import MISSING, OUTCOME_COLOURS
from musclelab.ui.labs import lab_class
from musclelab.ui.map_panel import request_of
from musclelab.ui.outcome_grid import (
    ACTIVATION,
    CATEGORIES,
    CELLS_ENV,
    MapJobs,
    axis_names,
    category,
    cells_from_env,
    compute,
    default_pair,
)

CELLS = 5
PAIRS = {"isometric": ("total_length", ACTIVATION), "isotonic": ("load", ACTIVATION),
         "quick_release": ("total_length", "load"), "generic": ("initial_total_length", "rate")}


@pytest.fixture(scope="module")
def grids():
    """A 5 × 5 map of each experiment's lab at its starting setting (its default pair)."""
    out = {}
    for kind, (x, y) in PAIRS.items():
        lab = lab_class(kind)()
        out[kind] = compute(request_of(lab, x, y, CELLS, "outcome"))
    return out


def map_lab(kind="isometric", cells=(4, 6), **options):
    lab = lab_class(kind)()
    lab.map_options = {"cells": cells, **options}
    return lab


# --- the grid -------------------------------------------------------------------------------


def test_every_lab_has_its_default_pair_among_its_settings():
    for kind, pair in PAIRS.items():
        description = ml.EXPERIMENTS[kind]
        assert default_pair(description) == pair
        assert set(pair) <= set(axis_names(description))
        assert axis_names(description)[-1] == ACTIVATION


@settings(max_examples=12, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(kind=st.sampled_from(sorted(PAIRS)), row=st.integers(0, CELLS - 1),
       column=st.integers(0, CELLS - 1))
def test_a_cell_is_the_run_of_its_setting(grids, kind, row, column):
    grid = grids[kind]
    request = grid.request
    experiment = request.point(grid.x[column], grid.y[row])
    try:
        res = ml.simulate(experiment, request.parameters, request.duration, request.samples)
    except (ValueError, ml.ModelDomainError):
        assert grid.refused[row, column]
        assert grid.outcome[row, column] == "refused"
        assert np.isnan(grid.force[row, column]) and np.isnan(grid.vmax_time[row, column])
        return
    assert not grid.refused[row, column]
    steady = res.ok and bool(res.event_times("steady_state"))
    assert grid.steady[row, column] == steady
    if steady:
        assert grid.force[row, column] == pytest.approx(res.tendon_force[-1], rel=1e-9)
    else:
        assert np.isnan(grid.force[row, column])
    reached = res.event_times("speed_limit_reached")
    if len(reached):
        assert grid.vmax_time[row, column] == pytest.approx(reached[0], rel=1e-9)
    else:
        assert np.isnan(grid.vmax_time[row, column])
    word = grid.outcome[row, column]
    assert word == ("moving" if res.ok and not steady else "stopped" if not res.ok else word)


def test_the_grid_varies_the_two_settings_and_keeps_the_others(grids):
    grid = grids["isometric"]
    lo, hi = ml.EXPERIMENTS["isometric"].input("total_length").range(grid.request.parameters)
    assert grid.x[0] == pytest.approx(lo) and grid.x[-1] == pytest.approx(hi)
    assert grid.y[0] == 0.0 and grid.y[-1] == 1.0
    experiment = grid.request.point(grid.x[2], grid.y[3])
    assert experiment.total_length == pytest.approx(grid.x[2])
    assert experiment.initial_muscle_length == pytest.approx(
        dict(grid.request.values)["initial_muscle_length"])


def test_outcome_categories():
    assert [category(w) for w in ("A", "B", "C", "D", "moving", "stopped", "refused")] == \
        list(range(len(CATEGORIES)))
    assert list(OUTCOME_COLOURS) == [key for key, _ in CATEGORIES]
    assert dict(CATEGORIES)["stopped"].startswith("stops early")


def test_refused_cells_are_coloured_as_refused():
    lab = map_lab(cells=(6, 6))
    lab.outcome_map = True
    panel = lab.map_panel
    panel.y_select.value = "initial_muscle_length"  # too long a tendon, or the singular region
    grid = panel.grid
    assert grid.refused.any() and (~grid.refused).any()
    colour = np.asarray(panel.heatmap.color)
    refused = CATEGORIES.index(("refused", dict(CATEGORIES)["refused"]))
    assert (colour[grid.refused] == refused).all()
    assert (colour[~grid.refused] != refused).all()
    colours = panel.colour_scale.colors
    assert colours[refused] == OUTCOME_COLOURS["refused"]
    assert "refused" in panel.legend.value
    # with a quantity: refused cells (no value) take the scale's lowest stop, the grey
    panel.quantity.value = "force"
    colour = np.asarray(panel.heatmap.color)
    assert (colour[grid.refused] == panel.colour_scale.min).all()
    assert panel.colour_scale.colors[0] == MISSING
    assert (colour[~np.isnan(grid.force)] > panel.colour_scale.min).all()
    assert "grey" in panel.legend.value
    assert panel.colour_axis.label == "steady tendon force FT [N]"


# --- the panel ------------------------------------------------------------------------------


def test_nothing_is_built_until_the_map_is_asked_for():
    lab = map_lab()
    assert lab.map_panel is None
    assert lab.map_toggle.description == "Outcome map"
    lab.outcome_map = True
    panel = lab.map_panel
    assert panel.box in lab._controls_box.children
    assert panel.grid.request.cells == 6  # the fine map, at once outside an event loop
    assert "settles at A" in panel.caption.value
    assert "current setting" in panel.caption.value.lower()
    lab.outcome_map = False
    assert panel.box not in lab._controls_box.children


def test_the_app_reads_the_cells_from_the_environment():
    assert cells_from_env({}) == (50, 100)
    assert cells_from_env({CELLS_ENV: "8"}) == (8, 16)
    assert cells_from_env({CELLS_ENV: "8,12"}) == (8, 12)
    assert cells_from_env({CELLS_ENV: "many"}) == (50, 100)


def test_a_click_moves_the_sliders_to_the_cell():
    lab = map_lab()
    lab.outcome_map = True
    panel = lab.map_panel
    grid = panel.grid
    # what the browser sends on a click: the cell hit
    panel._on_cell_click(panel.heatmap, {"event": "element_click",
                                         "data": {"rowNum": 1, "columnNum": 4, "color": 0}})
    assert lab.total_length.value == pytest.approx(grid.x[4] * 1000, abs=lab.total_length.step)
    assert lab.activation.value == pytest.approx(grid.y[1], abs=lab.activation.step)
    assert list(panel.marker.x) == [lab.total_length.value]
    assert list(panel.marker.y) == [lab.activation.value]
    assert panel.heatmap.selected is None
    assert panel.grid is grid  # moving one of the two axes does not recompute the map
    assert lab.snapshot.result.experiment.total_length == pytest.approx(
        lab.total_length.value / 1000)


def test_another_slider_recomputes_the_map():
    lab = map_lab()
    lab.outcome_map = True
    panel = lab.map_panel
    before = panel.grid
    lab.duration.value = 0.5
    assert panel.grid is not before and panel.grid.request.duration == 0.5


class Queue:
    """An executor, a poster and a timer that run nothing until told."""

    def __init__(self):
        self.jobs, self.posted, self.timers = [], [], []

    def submit(self, fn, *args):
        self.jobs.append((fn, args))

    def post(self, fn):
        self.posted.append(fn)

    def later(self, delay, fn):
        timer = Timer(fn)
        self.timers.append(timer)
        return timer

    def run_job(self, i=0):
        fn, args = self.jobs.pop(i)
        fn(*args)

    def run_posted(self):
        while self.posted:
            self.posted.pop(0)()


class Timer:
    def __init__(self, fn):
        self.fn, self.cancelled = fn, False

    def cancel(self):
        self.cancelled = True

    def fire(self):
        if not self.cancelled:
            self.fn()


def test_a_newer_request_supersedes_an_older_one():
    q = Queue()
    delivered, computed = [], []

    def work(request, cancelled):
        computed.append(request)
        return None if cancelled() else f"grid of {request}"

    jobs = MapJobs(work, delivered.append, pytest.fail, executor=q, post=q.post, later=q.later)
    jobs.request("old coarse", "old fine")
    jobs.request("new coarse", "new fine")
    assert q.timers[0].cancelled  # the old fine map is never asked for
    q.run_job(0)  # the old job, superseded before it started: dropped
    assert computed == [] and q.posted == []
    q.run_job(0)
    q.run_posted()
    assert delivered == ["grid of new coarse"]
    q.timers[1].fire()  # the sliders rested: the fine map
    q.run_job(0)
    q.run_posted()
    assert delivered == ["grid of new coarse", "grid of new fine"]


def test_a_result_that_comes_after_a_newer_request_is_not_shown():
    q = Queue()
    delivered = []
    jobs = MapJobs(lambda r, cancelled: r, delivered.append, pytest.fail, executor=q,
                   post=q.post, later=q.later)
    jobs.request("first")
    q.run_job()  # computed, its delivery waiting for the event loop...
    jobs.request("second")  # ... when a newer request comes
    q.run_posted()
    assert delivered == []
    q.run_job()
    q.run_posted()
    assert delivered == ["second"]


def test_a_running_map_stops_at_its_next_chunk(grids):
    request = grids["isometric"].request
    calls = []

    def cancelled():
        calls.append(1)
        return len(calls) > 1

    assert compute(request, cancelled, chunk=5) is None
    assert len(calls) == 2


def test_the_panel_drops_a_stale_map_and_fades_the_old_one():
    q = Queue()
    lab = map_lab(executor=q, post=q.post, later=q.later)
    lab.outcome_map = True
    panel = lab.map_panel
    q.run_job()
    q.run_posted()
    first = panel.grid
    assert first is not None and panel.heatmap.opacity == 1.0
    lab.duration.value = 0.6
    assert panel.heatmap.opacity < 1.0 and "Computing the map" in panel.caption.value
    lab.duration.value = 0.7
    while q.jobs:
        q.run_job()
    q.run_posted()
    assert panel.grid.request.duration == 0.7
    assert panel.heatmap.opacity == 1.0 and "Computing" not in panel.caption.value


def test_an_error_is_said_in_words(monkeypatch):
    lab = map_lab()
    lab.outcome_map = True
    panel = lab.map_panel

    def broken(*args, **kwargs):
        raise RuntimeError("the solver broke")

    monkeypatch.setattr("musclelab.ui.map_panel.compute", broken)
    lab.duration.value = 0.4
    assert "could not be computed" in panel.caption.value
    assert "Traceback" not in panel.caption.value


def test_the_comparison_lab_has_no_map():
    assert not hasattr(mui.ComparisonLab, "_outcome_map")
