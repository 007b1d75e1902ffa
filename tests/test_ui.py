"""Headless tests of musclelab.ui: set controls, compare the figures with the API's answers.

No browser: widgets are created without a front end (ipywidgets' dummy comm), their values set
from Python as a front end would, and the marks' data read back.
"""

from __future__ import annotations

import asyncio
import base64
import dataclasses
import html as html_module
import re
import types

import bqplot as bq
import independent as ind
import ipywidgets as widgets
import numpy as np
import pytest
from threads import in_fresh_thread, run_in_event_loop

import musclelab as ml
import musclelab.ui as mui
from musclelab.result import COLUMNS
from musclelab.ui import app as app_module
from musclelab.ui import figures as figures_module
from musclelab.ui import schedule as schedule_module
from musclelab.ui.figures import GREEN, GREY
from musclelab.ui.labs import experiment as experiment_module
from musclelab.ui.snapshot import CURVE_POINTS, without_flat_interiors
from musclelab.ui.status import Status, describe, measures_summary

#: Muscle lengths on the figures are in mm; the API's in m. Labels print one decimal, so a
#: label and the API agree to 0.05 mm; marks carry the exact value (float round-off only).
MM = 1e3
EXACT = 1e-9


@pytest.fixture(scope="module")
def app():
    return mui.App()


@pytest.fixture
def isometric():
    return mui.IsometricLab()


@pytest.fixture
def isotonic():
    return mui.IsotonicLab()


@pytest.fixture
def generic():
    return mui.GenericLab()


#: An equilibrium label reads "A 31.8 mm · stable": the "A 31.8 mm" prefix, then the kind.
KIND_SEPARATOR = " · "


def label_parts(lab):
    return [str(t).split(KIND_SEPARATOR, 1)
            for t in lab.fig_force_length.equilibrium_texts()]


def label_texts(lab):
    """The "A 31.8 mm" part of every equilibrium label (letter, space, length in mm)."""
    return [parts[0] for parts in label_parts(lab)]


def label_kinds(lab):
    """The kind written after the length: "stable", "unstable, beyond LM_max", ..."""
    return [parts[1] if len(parts) > 1 else "" for parts in label_parts(lab)]


def marker_styles(lab):
    """("filled" or "hollow", colour) of every equilibrium marker, in label order.

    One Scatter holds them all: each point's colour fills and outlines it (stroke None), and
    the unstable points are its selection, which the selected style paints white inside."""
    points = lab.fig_force_length.points
    assert points.stroke is None and points.selected_style == {"fill": "white"}
    return [("hollow" if hollow else "filled", colour)
            for _, _, colour, hollow in lab.fig_force_length.equilibrium_points()]


def equilibrium_xy(lab):
    """(LM in mm, force in N) of every equilibrium marker, in label order."""
    points = lab.fig_force_length.equilibrium_points()
    return np.array([p[0] for p in points]), np.array([p[1] for p in points])


def expected_labels(experiment, p=None):
    eqs = ml.equilibria(experiment, p or ml.soleus())
    return [f"{e.label} {e.muscle_length * MM:.1f} mm" for e in eqs]


def assert_figures_finite(lab):
    """No NaN or inf in any mark's x/y, any scale's domain, or any label text."""
    for fig in lab.figures():
        for mark in fig.marks:
            x = np.asarray(mark.x, dtype=float)
            y = np.asarray(mark.y, dtype=float)
            assert np.all(np.isfinite(x)), (fig.title, type(mark).__name__, "x")
            assert np.all(np.isfinite(y)), (fig.title, type(mark).__name__, "y")
            # one x per line, or one x shared by all the lines (a 1-D x, a 2-D y)
            assert x.shape == y.shape or (x.ndim == 1 and y.ndim == 2 and
                                          y.shape[1] == x.size), \
                (fig.title, type(mark).__name__, x.shape, y.shape)
            if isinstance(mark, bq.Label) and mark.text is not None:
                for t in np.atleast_1d(mark.text):
                    assert "nan" not in str(t).lower() and "inf" not in str(t).lower()
            for scale in mark.scales.values():
                for bound in (scale.min, scale.max):
                    assert bound is None or np.isfinite(bound)


# --- the DOM/class contract -------------------------------------------------------------


def test_app_is_a_widget_with_a_tab_per_experiment_and_the_comparison(app):
    assert isinstance(app, widgets.Widget)
    assert isinstance(app.tabs, widgets.Tab)
    assert app.tabs in app.children
    assert tuple(app.tabs.titles) == ("Isometric", "Isotonic", "Generic", "Quick release",
                                      "Rigid vs elastic", "Ankle")
    app.labs  # noqa: B018 - builds every lab (the module's App may have built them already)
    assert list(app.tabs.children) == [app.isometric, app.isotonic, app.generic,
                                       app.quick_release, app.comparison, app.ankle]
    for lab, kind in zip(app.labs, ("isometric", "isotonic", "generic", "quick_release",
                                    "comparison", "ankle"),
                         strict=True):
        assert f"ml-lab-{kind}" in lab._dom_classes
    assert isinstance(app.comparison, mui.ComparisonLab)
    assert isinstance(app.ankle, mui.AnkleLab)
    assert app.experiment_labs == app.labs[:-1]


def test_only_the_first_lab_is_built_until_its_tab_is_chosen():
    app = mui.App()
    assert app.built() == ("isometric",)
    placeholder = app.tabs.children[1]
    assert "ml-lab-placeholder" in placeholder._dom_classes
    app.tabs.selected_index = 1  # as a click on the tab does
    assert app.built() == ("isometric", "isotonic")
    assert app.tabs.children[1] is app.isotonic and app.tabs.selected_index == 1
    assert tuple(app.tabs.titles) == ("Isometric", "Isotonic", "Generic", "Quick release",
                                      "Rigid vs elastic", "Ankle")
    assert app.isotonic.status_line.level == "ok"
    app.tabs.selected_index = 0
    assert app.tabs.children[0] is app.isometric
    assert app.generic is app.lab("generic") and app.built() == ("isometric", "isotonic",
                                                                   "generic")
    app.tabs.selected_index = 4
    assert app.built()[-1] == "comparison" and app.tabs.children[4] is app.comparison
    with pytest.raises(ValueError, match="kind must be one of"):
        app.lab("eccentric")


def test_build_all_builds_every_lab_at_once(monkeypatch):
    """What the HTML export asks for: every tab holds its lab, no placeholder is left."""
    monkeypatch.delenv(app_module.BUILD_ALL_ENV, raising=False)
    app = mui.App(build_all=True)
    assert app.built() == ("isometric", "isotonic", "generic", "quick_release", "comparison",
                           "ankle")
    assert list(app.tabs.children) == [app.isometric, app.isotonic, app.generic,
                                       app.quick_release, app.lab("comparison"), app.ankle]
    assert app.tabs.selected_index == 0
    assert app.ankle.status_line.level == "ok"
    for lab in app.experiment_labs:
        assert lab.status_line.level == "ok"
        # a page without a kernel cannot build the folded parts later: they are there
        assert lab.parameter_panel.built and lab.parameter_panel.body.children
        assert lab._help_text.value == lab.view.help_html


@pytest.mark.parametrize(("value", "built"), [("1", ("isometric", "isotonic", "generic",
                                                      "quick_release", "comparison", "ankle")),
                                              ("0", ("isometric",)), ("", ("isometric",))])
def test_the_environment_asks_for_every_lab(monkeypatch, value, built):
    monkeypatch.setenv(app_module.BUILD_ALL_ENV, value)
    assert mui.App().built() == built
    assert mui.App(build_all=False).built() == ("isometric",)


def test_the_app_leaves_the_collector_alone_even_in_a_kernel(monkeypatch):
    """Freezing the heap acts on the whole process: the app notebook and the class server do
    it where they prepare the process (freeze_heap), never App while it builds a lab."""
    import gc

    from musclelab.ui.labs import base as labs_base

    gc.unfreeze()
    for module in (labs_base, app_module):  # wherever App might ask
        monkeypatch.setattr(module, "_in_running_kernel", lambda: True, raising=False)
    app = mui.App()
    app.lab("comparison")
    assert gc.get_freeze_count() == 0
    try:
        app_module.freeze_heap()
        assert gc.get_freeze_count() > 0
    finally:
        gc.unfreeze()


def test_a_lab_that_cannot_be_built_says_so_in_its_tab(monkeypatch):
    app = mui.App()

    def broken(name, preset):
        raise RuntimeError("no such preset")

    monkeypatch.setattr(app_module, "build_lab", broken)
    app.tabs.selected_index = 2
    text = app.tabs.children[2].value
    assert "could not be built" in text and "RuntimeError: no such preset" in text
    assert app.built() == ("isometric",)


def test_controls_and_figures_carry_their_css_classes(app):
    for lab in app.experiment_labs:
        assert "ml-initial-length" in lab.initial_length._dom_classes
        assert "ml-activation" in lab.activation._dom_classes
        assert "ml-status" in lab.status._dom_classes
        assert isinstance(lab.status, widgets.HTML)
        css_classes = ("ml-fig-force-length", "ml-fig-time", "ml-fig-speed")
        if lab is app.comparison:
            css_classes += ("ml-fig-activation", "ml-fig-energy")
        for fig, css in zip(lab.figures(), css_classes, strict=True):
            assert isinstance(fig, bq.Figure)
            assert css in fig._dom_classes
    for lab in (app.isometric, app.generic, app.comparison):
        s = lab.total_length
        assert isinstance(s, widgets.FloatSlider)
        assert "ml-total-length" in s._dom_classes
        assert s.continuous_update is True
        assert "[mm]" in s.description
    assert "ml-load" in app.isotonic.load._dom_classes
    assert "[N]" in app.isotonic.load.description
    assert "[mm]" in app.isotonic.initial_length.description


def test_defaults_are_the_thesis_cases(app):
    iso, ton, gen, quick, comparison = app.experiment_labs
    assert (iso.total_length.value, iso.initial_length.value, iso.activation.value) == \
        (407.0, 52.0, 1.0)
    assert (ton.load.value, ton.initial_length.value, ton.activation.value) == (1300.0, 25.0, 1.0)
    assert (gen.total_length.value, gen.final_length.value, gen.rate.value,
            gen.activation.value) == (415.0, 405.0, 8.0, 1.0)
    assert (quick.total_length.value, quick.initial_length.value, quick.release_time.value,
            quick.load.value) == (434.9, 40.0, 0.3, 849.0)
    assert (comparison.experiment_kind.value, comparison.total_length.value,
            comparison.initial_length.value) == ("isometric", 407.0, 52.0)
    for lab in app.experiment_labs:
        assert lab.status_line.level == "ok"
        assert lab.status_line.text.startswith("Steady state at A:")


# --- figures agree with the API --------------------------------------------------------


def test_isotonic_points_abc_match_the_api(isotonic):
    exp = ml.Isotonic(1300.0, 0.025, activation=1.0)
    assert label_texts(isotonic) == expected_labels(exp) == ["A 31.8 mm", "B 48.2 mm",
                                                            "C 63.0 mm"]
    fl = isotonic.fig_force_length
    eqs = ml.equilibria(exp, ml.soleus())
    x, y = equilibrium_xy(isotonic)
    assert np.allclose(x, [e.muscle_length * MM for e in eqs], atol=EXACT)
    assert np.allclose(y, [1300.0] * 3)
    # A stable: filled green; B unstable: hollow green; C beyond LM_max: grey
    assert marker_styles(isotonic) == [("filled", GREEN), ("hollow", GREEN), ("filled", GREY)]
    assert label_kinds(isotonic) == ["stable", "unstable", "stable, beyond LM_max"]
    assert np.allclose(fl.load.y, 1300.0)


def test_moving_total_length_moves_labels_and_load_line(isometric):
    before = np.array(isometric.fig_force_length.load.y)
    isometric.total_length.value = 423.0
    exp = ml.Isometric(0.423, 0.052, activation=1.0)
    assert label_texts(isometric) == expected_labels(exp)
    assert not np.array_equal(before, isometric.fig_force_length.load.y)
    assert "Steady state at A: muscle length 32.3 mm, tendon force 1434 N" in \
        isometric.status_line.text
    # the load line is the tendon curve FT(L - LM)
    fl = isometric.fig_force_length
    tendon = ml.EvolutionLaw(ml.soleus()).curves.tendon
    assert np.allclose(fl.load.y, tendon((423.0 - np.asarray(fl.load.x)) / MM), rtol=1e-12)


def test_flat_stretches_are_drawn_from_their_ends():
    """The load line leaves out the inner points of its flat stretches (slack tendon, clip at
    the top): the same polyline, so it passes through every point left out."""
    x = np.linspace(0.0, 10.0, 101)
    y = np.clip(np.where(x < 3.0, 0.0, (x - 3.0) ** 2), 0.0, 20.0)
    tx, ty = without_flat_interiors(x, y)
    assert tx.size < 60 and tx[0] == x[0] and tx[-1] == x[-1]
    assert np.array_equal(np.interp(x, tx, ty), y)
    assert without_flat_interiors(x[:2], y[:2])[0].size == 2


def test_the_load_line_is_thinned_where_flat(isometric):
    fl = isometric.fig_force_length
    assert np.asarray(fl.load.x).size < CURVE_POINTS  # the slack stretch is one segment
    assert np.count_nonzero(np.asarray(fl.load.y) == 0.0) <= 2


def test_trajectory_and_time_series_are_the_simulation(isometric):
    isometric.configure(total_length=434.9, initial_length=35.0)
    exp = ml.Isometric(0.4349, 0.035, activation=1.0)
    res = ml.simulate(exp, ml.soleus(), duration=1.0, samples=isometric.samples)
    fl, tf, sf = isometric.figures()
    # the trajectory (a dotted line) is drawn from samples of the simulated path (LM(t), FT(t)),
    # the first and the last among them; every sample left out lies close to one kept
    dx, dy = fl.trajectory_path()
    lm, ft = res.muscle_length * MM, res.tendon_force
    assert fl.trajectory.line_style == "dotted"
    assert 10 <= dx.size <= lm.size
    kept = [int(np.argmin(np.hypot(lm - x, ft - y))) for x, y in zip(dx, dy)]
    assert np.allclose(dx, lm[kept], atol=1e-9) and np.allclose(dy, ft[kept], rtol=1e-9)
    assert kept[0] == 0 and kept[-1] == lm.size - 1 and kept == sorted(kept)
    span_x, span_y = np.ptp(isometric.snapshot.x_range), np.ptp(isometric.snapshot.force_range)
    gap = [np.min(np.hypot((dx - x) / span_x, (dy - y) / span_y)) for x, y in zip(lm, ft)]
    assert max(gap) <= figures_module.PATH_SPACING
    # time figure: four Lines marks (FT, FM, LM, LT - LsT), read back in N and mm; speeds: one
    # mark each (v, vT)
    assert np.allclose(tf.traces[0].x, res.t)
    assert np.allclose(tf.series("tendon force FT"), res.tendon_force, rtol=1e-9)
    assert np.allclose(tf.series("available FM = FPE + FCE"), res.available_force, rtol=1e-9)
    assert np.allclose(tf.series("muscle length LM"), res.muscle_length * MM, atol=1e-9)
    stretch = (res.tendon_length - ml.soleus().tendon_slack_length) * MM
    assert np.allclose(tf.series("tendon stretch LT − LsT"), stretch, atol=1e-9)
    assert np.allclose(sf.speeds.y, res.contraction_speed, rtol=1e-12)
    assert np.allclose(sf.tendon_speeds.y, res.tendon_speed, rtol=1e-12, atol=1e-15)
    assert label_texts(isometric) == expected_labels(exp)
    assert "2830 N" in isometric.status_line.text


def test_curves_are_the_core_curves(isometric):
    isometric.activation.value = 0.4
    fl = isometric.fig_force_length
    x = np.asarray(fl.muscle.x) / MM
    # against tests/independent.py's statement of the curves (model.md §4)
    assert np.allclose(fl.muscle.y, ind.fpe(x) + 0.4 * 2830.0 * ind.fl(x), rtol=1e-9)
    assert np.allclose(fl.passive.y, ind.fpe(x), rtol=1e-9)
    assert np.allclose(fl.active.y, 0.4 * 2830.0 * ind.fl(x), rtol=1e-9)
    marks = dict(zip(np.atleast_1d(fl.landmark_labels.text), fl.landmark_labels.x, strict=True))
    assert marks == {"LM_min": 20.0, "LM_opt": 40.0, "L0M": 48.0, "LM_max": 60.0}


def test_speed_plot_draws_minus_vmax(isometric):
    sf = isometric.fig_speed
    assert np.allclose(sf.limit_band.y, -0.4)
    assert isometric.snapshot.events  # the default run reaches -vmax at 0.054 s
    hits = ml.simulate(ml.Isometric(0.407, 0.052), ml.soleus()).event_times(
        "speed_limit_reached")
    assert np.allclose([t for t, _ in sf.limit_points()], hits, atol=1e-9)
    assert np.allclose([v for _, v in sf.limit_points()], -0.4)
    # the stretch where FCE is about zero is shaded: it holds the moment v reaches -vmax
    stretches = sf.shaded_stretches()
    assert stretches and any(a <= hits[0] <= b for a, b in stretches)


def test_events_are_marked_on_the_time_plot(isometric):
    res = ml.simulate(ml.Isometric(0.407, 0.052), ml.soleus(), samples=isometric.samples)
    taut = res.event_times("tendon_taut")
    assert taut
    times = isometric.fig_time.vertical_times()  # the events, then the cursor
    assert np.isclose(times[:-1], taut[0]).any()
    assert f"tendon taut {taut[0]:.3f} s" in isometric.fig_time.event_texts()


def test_scrubber_moves_the_state_point_on_every_figure(isometric):
    snap = isometric.snapshot
    isometric.time_index.value = 40
    fl, tf, sf = isometric.figures()
    assert np.allclose(fl.state_point(), [snap.muscle_length[40], snap.tendon_force[40]])
    assert np.isclose(tf.cursor_time(), snap.t[40]) and np.isclose(sf.cursor_time(), snap.t[40])
    # the last points of the speed figure: v and vT at time t
    assert np.allclose(np.asarray(sf.points.y)[-2:],
                       [snap.contraction_speed[40], snap.tendon_speed[40]])
    # the time figure's four dots sit on a [0, 1] scale: fractions of the force / length axes
    f0, f1 = tf.scale_force.min, tf.scale_force.max
    l0, l1 = tf.scale_length.min, tf.scale_length.max
    dots = np.asarray(tf.points.y)[-4:]
    assert np.allclose(f0 + dots[:2] * (f1 - f0), [snap.tendon_force[40],
                                                   snap.available_force[40]])
    assert np.allclose(l0 + dots[2:] * (l1 - l0), [snap.muscle_length[40],
                                                   snap.tendon_stretch[40]])
    assert np.allclose(np.asarray(tf.points.x)[-4:], [snap.t[40]] * 4)
    assert isometric.scrubber.label.value == f"t = {snap.t[40]:.3f} s"
    # the state point keeps its time when the setting changes
    isometric.total_length.value = 410.0
    assert isometric.time_index.value == 40


def test_generic_load_line_follows_the_scrubber(generic):
    fl = generic.fig_force_length
    generic.time_index.value = 0
    at_start = np.array(fl.load.y)
    generic.time_index.value = generic.time_index.max
    assert not np.array_equal(at_start, fl.load.y)
    tendon = ml.EvolutionLaw(ml.soleus()).curves.tendon
    x = np.asarray(fl.load.x)
    # the experiment's own L(t), in mm, at the end of the run
    L_end = generic.experiment().total_length.scalar(float(generic.snapshot.t[-1])) * MM
    assert np.allclose(fl.load.y, tendon((L_end - x) / MM), rtol=1e-12)
    assert fl.final_load.visible


def test_generic_initial_length(generic):
    assert generic.initial_length.disabled
    assert generic.initial_length.value == pytest.approx(
        ml.passive_equilibrium(0.415, ml.soleus()) * MM, abs=0.05)
    assert "ml-initial-length-default" in generic.initial_length_default._dom_classes
    assert generic.initial_length_default.description == \
        "start at the passive equilibrium at L(0), where FT = FPE"
    generic.initial_length_default.value = False
    assert not generic.initial_length.disabled
    generic.initial_length.value = 30.0
    assert generic.experiment().initial_muscle_length == pytest.approx(0.030)
    assert np.isclose(generic.snapshot.muscle_length[0], 30.0)


def test_activation_profiles(isometric):
    isometric.activation_panel.mode.value = "step"
    isometric.activation_panel.step_time.value = 0.2
    phi = isometric.snapshot.result.activation
    t = isometric.snapshot.t
    assert np.all(phi[t < 0.19] == 0.0) and np.all(phi[t > 0.21] == 1.0)
    isometric.activation_panel.mode.value = "ramp"
    isometric.activation_panel.ramp.value = (0.1, 0.5)
    phi = isometric.snapshot.result.activation
    assert np.isclose(np.interp(0.3, isometric.snapshot.t, phi), 0.5, atol=0.01)
    assert isometric.status_line.level in ("ok", "info")
    # the setting is written on the first line of the status line (the titles stay fixed)
    assert "ramp" in isometric.settings_text
    assert isometric.settings_text in isometric.status.value


# --- errors end up in words, plots stay --------------------------------------------------


def test_singular_region_gives_a_message_and_keeps_the_plot(isometric):
    fl = isometric.fig_force_length
    before = {m: (np.array(m.x), np.array(m.y)) for m in fl.marks}
    labels = label_texts(isometric)
    isometric.total_length.value = 400.0  # slack tendon: fine so far
    kept = {m: (np.array(m.x), np.array(m.y)) for m in fl.marks}
    isometric.initial_length.value = 62.0  # beyond 60.008 mm with a slack tendon
    assert "singular" in isometric.status_line.text
    assert isometric.status_line.level == "error"
    assert "Traceback" not in isometric.status.value
    assert "last valid" in isometric.status_line.text
    for m, (x, y) in kept.items():
        assert np.array_equal(m.x, x) and np.array_equal(m.y, y)
    assert before  # and the earlier plot was replaced only by valid runs
    isometric.initial_length.value = 52.0
    isometric.total_length.value = 407.0
    assert label_texts(isometric) == labels
    assert isometric.status_line.level == "ok"


def test_invalid_parameters_give_a_message(isometric):
    isometric.parameter_sliders["min_muscle_length"].value = 45.0  # above LM_opt
    assert isometric.status_line.level == "error"
    assert "outside the model" in isometric.status_line.text
    assert "min_muscle_length" in isometric.status_line.text


def test_unexpected_errors_are_short_and_without_traceback(isometric, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("solver exploded")

    monkeypatch.setattr(experiment_module, "take_snapshot", broken)
    isometric.total_length.value = 420.0
    assert isometric.status_line.text.startswith("Something went wrong: RuntimeError: "
                                                 "solver exploded")
    assert "Traceback" not in isometric.status.value
    monkeypatch.undo()
    isometric.total_length.value = 421.0
    assert isometric.status_line.level == "ok"


def test_a_callback_error_never_escapes(isometric, monkeypatch):
    monkeypatch.setattr(isometric.export, "save_png", lambda: 1 / 0)
    isometric.export.png_button.click()
    assert "ZeroDivisionError" in isometric.status_line.text


def test_run_stopped_midway_is_reported(isometric):
    snap = isometric.snapshot  # a kept run (musclelab.ui.cache): changed on a copy only
    stopped = snap.result.replace(ok=False, message="Stopped at t = 0.500 s: singular.")
    status = describe(dataclasses.replace(snap, result=stopped))
    assert status.level == "warning"
    assert "Stopped at t = 0.500 s" in status.text and "up to that point" in status.text


def test_passive_interval_is_explained(isometric):
    isometric.activation.value = 0.0
    assert label_texts(isometric) == ["A 32.0 mm"]
    assert "from 32.0 to 48.0 mm" in isometric.status_line.text
    assert isometric.fig_force_length.rest_interval.visible


# --- presets, parameters, reset ----------------------------------------------------------


def test_parameter_sliders_come_from_the_metadata(isometric):
    assert set(isometric.parameter_sliders) == set(ml.parameters.PARAMETER_NAMES)
    for name, s in isometric.parameter_sliders.items():
        info = ml.parameter_info(name)
        lo, hi, step = info["slider"]
        factor = 1e3 if info["unit"] == "m" else 1.0
        assert s.min == pytest.approx(lo * factor) and s.max == pytest.approx(hi * factor)
        assert s.step == pytest.approx(step * factor)
        assert (info["unit"] == "m") == ("[mm]" in s.description)
        assert info["meaning"] in s.tooltip
    assert isinstance(isometric.parameter_panel.accordion, widgets.Accordion)
    assert isometric.parameter_panel.accordion.selected_index is None  # folded away


def test_parameter_sliders_are_built_when_their_panel_first_opens():
    """Folded away, the parameter sliders are not built (the page would create and draw them
    unseen); opening the panel builds them with the preset's values, a preset chosen before
    included, and moving one then reaches the run."""
    lab = mui.IsotonicLab()
    panel = lab.parameter_panel
    assert not panel.built and panel.body.children == ()
    lab.preset.value = "tibialis anterior"
    panel.accordion.selected_index = 0  # the student opens it
    assert panel.built and len(panel.body.children) == len(ml.parameters.PARAMETER_NAMES) + 1
    p = ml.preset("tibialis anterior")
    assert panel.sliders["max_isometric_force"].value == pytest.approx(p.max_isometric_force)
    assert panel.parameters() == p
    panel.sliders["max_isometric_force"].value = 1234.0
    assert lab.snapshot.parameters.max_isometric_force == 1234.0


def _descendants(widget):
    yield widget
    for child in getattr(widget, "children", ()):
        yield from _descendants(child)


def test_the_help_is_sent_when_first_opened(isometric):
    help_box = next(w for w in _descendants(isometric) if isinstance(w, widgets.Accordion)
                    and "ml-help" in w._dom_classes)
    assert help_box.children[0].value == ""
    help_box.selected_index = 0
    assert "force" in help_box.children[0].value
    assert help_box.children[0].value == isometric.view.help_html


@pytest.mark.parametrize("name", list(ml.PRESETS))
def test_presets_load_their_parameters(isometric, name):
    isometric.preset.value = name
    assert isometric.parameter_panel.parameters() == ml.preset(name)
    assert isometric.status_line.level in ("ok", "info")
    p = ml.preset(name)
    L = isometric.total_length
    assert L.min <= L.value <= L.max
    assert L.value == pytest.approx((p.tendon_slack_length + 0.8 * p.optimal_muscle_length) * MM,
                                    abs=0.051)


def test_changed_parameter_reaches_the_model(isotonic):
    isotonic.parameter_sliders["max_isometric_force"].value = 3000.0
    p = isotonic.snapshot.parameters
    assert p.max_isometric_force == 3000.0
    exp = ml.Isotonic(1300.0, 0.025, activation=1.0)
    assert label_texts(isotonic) == expected_labels(exp, p)


def test_reset_restores_the_starting_setting(isotonic):
    start = label_texts(isotonic)
    isotonic.configure(load=2000.0, initial_length=40.0, activation=0.5)
    isotonic.preset.value = "tibialis anterior"
    isotonic.reset_button.click()
    assert isotonic.preset.value == "soleus"
    assert (isotonic.load.value, isotonic.initial_length.value) == (1300.0, 25.0)
    assert label_texts(isotonic) == start


# --- export --------------------------------------------------------------------------------


def test_csv_export_is_a_data_link_with_the_full_run(isotonic):
    assert isotonic.export.csv_link.value == ""
    isotonic.export.csv_button.click()
    html = isotonic.export.csv_link.value
    m = re.search(r'download="([^"]+)" href="data:text/csv;base64,([^"]+)"', html)
    assert m and m.group(1) == "musclelab-isotonic.csv"
    text = base64.b64decode(m.group(2)).decode()
    lines = text.strip().splitlines()
    assert lines[0] == ",".join(f"{n} [{u}]" for n, u in COLUMNS.items())
    assert len(lines) == 1 + 1001
    res = ml.simulate(ml.Isotonic(1300.0, 0.025), ml.soleus(), samples=1001)
    last = np.array(lines[-1].split(","), dtype=float)
    assert np.allclose(last[1], res.muscle_length[-1], rtol=1e-9)
    isotonic.load.value = 1200.0  # a new run: the old link no longer matches
    assert isotonic.export.csv_link.value == ""


def test_png_and_svg_buttons_ask_the_figure_to_save(isometric, monkeypatch):
    sent = []
    for fig in isometric.figures():
        monkeypatch.setattr(fig, "send", lambda msg, buffers=None, _f=fig: sent.append(msg))
    isometric.export.png_button.click()
    isometric.export.figure_choice.value = "speed"
    isometric.export.svg_button.click()
    assert sent == [{"type": "save_png", "filename": "musclelab-isometric-force-length.png",
                     "scale": None},
                    {"type": "save_svg", "filename": "musclelab-isometric-speed.svg"}]


def test_a_saved_figure_has_its_legend_and_the_screen_keeps_the_html_one(isometric, sent):
    fig = isometric.fig_speed
    isometric.export.figure_choice.value = "speed"
    isometric.export.svg_button.click()
    # in order: bqplot's legend on, the save, the legend off again
    legend_marks = {id(m) for m in fig.legend.marks}
    steps = []
    for widget, msg, _ in sent:
        state = msg.get("state", {})
        if id(widget) in legend_marks and "display_legend" in state:
            steps.append(("legend", state["display_legend"]))
        elif widget is fig and msg.get("method") == "custom":
            steps.append(("save", msg["content"]["type"]))
    on = [s for s in steps if s == ("legend", True)]
    assert on and steps.index(("save", "save_svg")) > max(
        i for i, s in enumerate(steps) if s == ("legend", True))
    assert steps[-1] == ("legend", False)
    assert not any(m.display_legend for m in fig.legend.marks)


def test_legends_are_html_above_the_figures(isometric, isotonic):
    fl, tf, sf = (fig.legend.labels() for fig in isometric.figures())
    assert fl[:4] == ["passive FPE(LM)", "active φ·F0M·fL(LM), φ = 1.00",
                      "muscle at v = 0: FPE + φ·F0M·fL", "tendon FT(L − LM)"]
    assert "equilibrium, unstable (hollow)" in fl and "state at time t" in fl
    assert tf == list(figures_module.TimeFigure.LABELS)
    assert sf == ["−vmax = −0.40 m/s", "FCE ≈ 0 (v at −vmax), shaded", "contraction speed v",
                  "tendon speed vT", "v reaches −vmax"]
    for fig in isometric.figures():
        assert "ml-legend" in fig.legend.widget._dom_classes
        assert not any(m.display_legend for m in fig.marks)  # bqplot's legend is off
        html = fig.legend.widget.value
        assert all(html_module.escape(label) in html for label in fig.legend.labels())
    isometric.activation.value = 0.5
    assert "active φ·F0M·fL(LM), φ = 0.50" in isometric.fig_force_length.legend.labels()
    # an entry only while its mark is shown: no -vmax hit at a light load
    isotonic.load.value = 2700.0
    assert "v reaches −vmax" not in isotonic.fig_speed.legend.labels()


def test_an_exported_force_length_figure_names_the_setting(isometric, monkeypatch):
    fl = isometric.fig_force_length
    monkeypatch.setattr(fl, "send", lambda msg, buffers=None: None)
    assert fl.title == "Force–length plane"  # on screen: fixed, the setting is in the status
    isometric.export.png_button.click()
    assert fl.title == isometric.settings_text
    assert fl.title.startswith("Isometric: L = 407.0 mm, LM0 = 52.0 mm")
    isometric.total_length.value = 410.0
    assert fl.title == "Force–length plane"


# --- live runs ------------------------------------------------------------------------------


def test_live_updates_are_small(isometric):
    assert isometric.samples <= 401
    assert len(isometric.snapshot.t) == isometric.samples


def test_the_benchmarks_instrument_records_each_block_from_outside(isometric):
    """musclelab/ui/timing.py (benchmarks/bench_ui_kernel.py times with it): one duration per
    update and per redraw; a refused setting has no redraw; detached, nothing more."""
    from musclelab.ui import timing

    times = timing.attach(isometric)
    assert np.isnan(times.last_update) and np.isnan(times.last_redraw)
    isometric.total_length.value = 410.0
    assert len(times.updates) == len(times.redraws) == 1
    assert times.last_update >= 0.0 and times.last_redraw >= 0.0
    isometric.initial_length.value = 62.0  # singular with this tendon: refused, no redraw
    assert isometric.status_line.level == "error"
    assert (len(times.updates), len(times.redraws)) == (2, 1)
    times.detach()
    isometric.total_length.value = 411.0
    assert (len(times.updates), len(times.redraws)) == (2, 1)


# --- what a change sends to the browser ---------------------------------------------------------


def touched(lab, messages):
    """The marks (and figures) of each figure that got a message."""
    out = []
    for fig in lab.figures():
        parts = [fig, *fig.marks]
        out.append({id(w) for w, *_ in messages if any(w is part for part in parts)})
    return out


def test_a_change_touches_few_marks(isometric, sent):
    isometric.total_length.value = 410.0
    fl, tf, sf = touched(isometric, sent)
    # the load line, the trajectory and one Scatter for the equilibria, their labels and the
    # state point; per time / speed figure the lines (a mark each: each its own dash), the
    # vertical lines and the points; never a title or a legend. (With a front end these leave
    # as two batches: test_ui_batch.py.)
    f = isometric.fig_force_length
    assert fl == {id(f.load), id(f.trajectory), id(f.points)}
    tfig, sfig = isometric.fig_time, isometric.fig_speed
    assert tf <= {id(m) for m in (*tfig.traces, tfig.verticals, tfig.points)}
    assert sf <= {id(m) for m in (sfig.speeds, sfig.tendon_speeds, sfig.verticals, sfig.points)}
    assert id(isometric.fig_time) not in tf and id(isometric.fig_speed) not in sf
    status = [msg for w, msg, _ in sent if w is isometric.status]
    assert len(status) == 1  # the status line and the setting it names: one message


def test_an_unchanged_setting_sends_nothing_to_the_figures(isometric, sent):
    isometric.update()
    assert touched(isometric, sent) == [set(), set(), set()]
    isometric.time_index.value = isometric.time_index.value  # no change: nothing either
    assert touched(isometric, sent) == [set(), set(), set()]


# --- the time and speed figures follow a moment later inside a kernel ----------------------


def test_time_and_speed_figures_follow_the_force_length_plane():
    delay = schedule_module.SECONDARY_DELAY_S

    async def scenario():
        lab = mui.IsometricLab(defer=delay)  # as in a kernel: time and speed figures deferred
        assert lab.defer_seconds() == delay
        assert not lab.redraw_pending  # the first picture is complete at once
        draws = []
        draw = lab.fig_time.draw
        lab.fig_time.draw = lambda snap: draws.append(snap) or draw(snap)
        before = np.array(lab.fig_time.traces[0].y)
        lab.total_length.value = 423.0
        # the force-length plane answered at once; the time figure waits
        assert label_texts(lab) == expected_labels(ml.Isometric(0.423, 0.052))
        assert lab.redraw_pending and np.array_equal(lab.fig_time.traces[0].y, before)
        lab.total_length.value = 424.0  # before the redraw: it will show this run only
        await asyncio.sleep(5 * delay)
        assert not lab.redraw_pending and len(draws) == 1
        res = ml.simulate(ml.Isometric(0.424, 0.052), ml.soleus(), samples=lab.samples)
        assert np.allclose(lab.fig_time.series("tendon force FT"), res.tendon_force, rtol=1e-9)
        assert np.allclose(lab.fig_speed.speeds.y, res.contraction_speed, rtol=1e-12)
        assert_figures_finite(lab)

    run_in_event_loop(scenario)


def test_flush_draws_a_deferred_redraw_at_once():
    async def scenario():
        lab = mui.IsometricLab(defer=schedule_module.SECONDARY_DELAY_S)
        lab.total_length.value = 423.0
        lab.time_index.value = 40  # while the redraw waits: it will show the state at 40
        assert lab.redraw_pending
        lab.flush()
        assert not lab.redraw_pending
        snap = lab.snapshot
        assert np.allclose(lab.fig_time.series("tendon force FT"), snap.tendon_force)
        assert np.isclose(lab.fig_time.cursor_time(), snap.t[40])
        assert np.allclose(np.asarray(lab.fig_speed.points.y)[-2:],
                           [snap.contraction_speed[40], snap.tendon_speed[40]])
        lab.flush()  # nothing pending: nothing happens

    run_in_event_loop(scenario)


def test_no_deferral_when_asked_or_outside_an_event_loop(isometric):
    assert isometric.defer_seconds() == 0.0  # no running kernel here: drawn at once

    def asked_without_loop():
        isometric.defer = 0.02  # asked to defer, but no event loop runs: drawn at once anyway
        isometric.total_length.value = 425.0
        assert not isometric.redraw_pending

    in_fresh_thread(asked_without_loop)

    async def scenario():
        plain = mui.IsometricLab()  # an event loop, but no kernel (a test runner's, say)
        assert plain.defer_seconds() == 0.0
        lab = mui.IsometricLab(defer=0)
        assert lab.defer_seconds() == 0.0
        lab.total_length.value = 423.0
        assert not lab.redraw_pending
        assert np.allclose(lab.fig_time.series("tendon force FT"), lab.snapshot.tendon_force)

    run_in_event_loop(scenario)


def test_a_failing_deferred_redraw_becomes_a_message():
    async def scenario():
        lab = mui.IsometricLab(defer=schedule_module.SECONDARY_DELAY_S)

        def broken(snap):
            raise RuntimeError("time plot exploded")

        lab.fig_time.draw = broken
        lab.total_length.value = 423.0
        assert lab.redraw_pending  # the failure happens later, in the event loop's callback
        await asyncio.sleep(5 * schedule_module.SECONDARY_DELAY_S)
        assert lab.status_line.text.startswith("Something went wrong: RuntimeError: time plot "
                                               "exploded")
        assert "Traceback" not in lab.status.value

    run_in_event_loop(scenario)  # and nothing reached the event loop


def test_status_widget_shows_the_text(isometric):
    isometric.status_line.show(Status("ok", "a < b & c"))
    assert "a &lt; b &amp; c" in isometric.status.value
    assert_figures_finite(isometric)


def test_numbers_too_large_are_explained():
    from musclelab.ui.status import explain_error

    status = explain_error(OverflowError("math range error"))
    assert status.level == "error"
    assert "outside what the model can compute" in status.text


def test_set_xy_drops_non_finite_points():
    from musclelab.ui.figures import set_xy

    line = bq.Lines(x=[0.0], y=[0.0], scales={"x": bq.LinearScale(), "y": bq.LinearScale()})
    set_xy(line, [0.0, 1.0, 2.0, 3.0], [1.0, np.nan, np.inf, 4.0])
    assert list(line.x) == [0.0, 3.0] and list(line.y) == [1.0, 4.0]
    set_xy(line, [[0.0, 0.0], [np.nan, 1.0]], [[0.0, 1.0], [0.0, 1.0]])
    assert np.asarray(line.x).size == 2  # one line left (bqplot squeezes it to 1-D)
    label = bq.Label(x=[0.0], y=[0.0], text=["a"],
                     scales={"x": bq.LinearScale(), "y": bq.LinearScale()})
    set_xy(label, [0.0, np.nan], [1.0, 1.0], text=np.array(["kept", "dropped"]))
    assert list(np.atleast_1d(label.text)) == ["kept"]


def test_the_status_details_give_an_experiments_measures_in_display_units():
    result = types.SimpleNamespace(measures={
        "step": ml.Measure(0.007248, "m", "the step in total length"),
        "speed": ml.Measure(-0.1273, "m/s", "the speed after it")})
    assert measures_summary(result) == ("Measured: the step in total length = 7.248 mm; the "
                                        "speed after it = -0.1273 m/s.")
    assert measures_summary(types.SimpleNamespace(measures={})) == ""
