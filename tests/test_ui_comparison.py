"""The rigid-versus-elastic lab (musclelab.ui.ComparisonLab), headless: what its figures, status
line and readout show is what ml.compare, ml.rigid_tendon_analysis and ml.energy_audit say."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from test_ui import assert_figures_finite
from test_ui_batch import batches, ordinary_updates

import musclelab as ml
import musclelab.comparison as comparison_module
import musclelab.ui as mui
from musclelab.ui import batch as batch_module
from musclelab.ui.batch import widget_tree
from musclelab.ui.comparison import FORMULATIONS, shown_activation
from musclelab.ui.figures.activation import INVERSE_LABEL
from musclelab.ui.figures.style import FORMULATION_COLOURS as COLOURS
from musclelab.ui.figures.style import FORMULATION_MARKERS as MARKERS
from musclelab.ui.figures.style import RED, TAGS_PER_LINE
from musclelab.ui.readout import describe_comparison

MM = 1e3
#: The figures carry the core's arrays (float round-off only); labels and words round.
EXACT = 1e-9


@pytest.fixture
def lab():
    return mui.ComparisonLab()


def core(lab):
    """The core's answers for the lab's current setting."""
    exp, p = lab.experiment(), lab.parameter_panel.parameters()
    c = ml.compare(exp, p, lab.duration.value, lab.samples)
    return c, ml.rigid_tendon_analysis(c.results["evolution"], p)


def lines_by_colour(mark):
    """Colour -> (x, y) of each line of a multi-line mark (a 1-D x is shared by all)."""
    ys = np.atleast_2d(np.asarray(mark.y, dtype=float))
    xs = np.asarray(mark.x, dtype=float)
    xs = np.broadcast_to(xs, ys.shape) if xs.ndim == 1 else np.atleast_2d(xs)
    return {colour: (x, y) for colour, x, y in zip(mark.colors, xs, ys)}


#: A curve against time is drawn from some of its samples (figures.geometry.bent_samples): it
#: passes within this fraction of its axis's span of every sample (about a pixel of a 300-px
#: plot; the module's THIN_TOLERANCE THIN_EVERY^2 / 4).
DRAWN = 3.2e-3


def assert_drawn(x, y, t, values, span):
    """The line (x, y) is drawn from samples of (t, values), the first and the last among
    them, and passes within DRAWN of every sample."""
    index = np.searchsorted(t, x)
    assert np.allclose(t[index], x, rtol=0, atol=1e-12)
    assert np.allclose(y, values[index], rtol=1e-9, atol=1e-9 * span)
    assert index[0] == 0 and index[-1] == t.size - 1
    assert np.max(np.abs(np.interp(t, x, y) - values)) <= DRAWN * span * (1 + 1e-9) + 1e-12


def test_the_figures_show_the_three_runs_of_the_core(lab):
    c, analysis = core(lab)
    fl, tf, sf, af, ef = lab.figures()
    paths = fl.paths()
    assert set(paths) == {COLOURS[n] for n in FORMULATIONS}
    for name, res in c.results.items():
        colour = COLOURS[name]
        # the path is drawn from samples of the run (LM(t), FT(t)), first and last included
        x, y = paths[colour]
        lm, ft = res.muscle_length * MM, res.tendon_force
        gap = [np.min(np.hypot(lm - a, ft - b)) for a, b in zip(x, y)]
        assert max(gap) < EXACT
        assert np.allclose([x[0], y[0]], [lm[0], ft[0]]) and \
            np.allclose([x[-1], y[-1]], [lm[-1], ft[-1]])
        # time figure: tendon force and muscle length, in N and mm on their own axes
        t = res.t
        f_span = tf.scale_force.max - tf.scale_force.min
        l_span = tf.scale_length.max - tf.scale_length.min
        x, _ = lines_by_colour(tf.forces)[colour]
        assert_drawn(x, tf.series(tf.forces, colour), t, ft, f_span)
        x, _ = lines_by_colour(tf.lengths)[colour]
        assert_drawn(x, tf.series(tf.lengths, colour), t, lm, l_span)
        # speeds; dissipation and stored power
        v_span = sf.scale_speed.max - sf.scale_speed.min
        assert_drawn(*lines_by_colour(sf.speeds)[colour], t, res.contraction_speed, v_span)
        assert_drawn(*lines_by_colour(sf.tendon_speeds)[colour], t, res.tendon_speed, v_span)
        audit = ml.energy_audit(res)
        p_span = ef.scale_power.max - ef.scale_power.min
        assert_drawn(*lines_by_colour(ef.dissipation)[colour], t, audit.dissipation, p_span)
        assert_drawn(*lines_by_colour(ef.stored)[colour], t, audit.stored_power, p_span)
    # the state dots: every formulation's final state, in its colour
    dots = {colour: (x, y) for x, y, colour in fl.state_points()}
    for name, res in c.results.items():
        assert np.allclose(dots[COLOURS[name]], [res.muscle_length[-1] * MM,
                                                 res.tendon_force[-1]])
    # the activations: the run's (solid), phi3E (rigid model's colour, dash-dotted), FT/FM
    # (evolution's, dashed)
    acts = lines_by_colour(af.activations)
    a_span = af.scale_activation.max - af.scale_activation.min
    t = c.results["evolution"].t
    phi3 = shown_activation(analysis.required_activation)
    assert np.all(np.isfinite(phi3))  # no gap here: drawn from its samples like the others
    assert_drawn(*lines_by_colour(af.required)[COLOURS["rigid_hill"]], t, phi3, a_span)
    assert af.required.line_style == "dash_dotted" and af.activations.line_style == "solid"
    assert_drawn(*acts["#111111"], t, c.results["evolution"].activation, a_span)
    assert_drawn(*lines_by_colour(af.virtual)[COLOURS["evolution"]], t,
                 shown_activation(analysis.virtual_activation), a_span)
    assert af.virtual.line_style == "dashed" and af.virtual.colors == [COLOURS["evolution"]]
    # the dotted line: the evolution law re-run with phi3E
    rerun = analysis.rerun
    x, _ = lines_by_colour(tf.rerun)[COLOURS["evolution"]]
    assert tf.rerun.visible
    assert_drawn(x, tf.series(tf.rerun, COLOURS["evolution"]), t, rerun.tendon_force,
                 tf.scale_force.max - tf.scale_force.min)
    assert_figures_finite(lab)


def distance_to_path(point, path) -> float:
    """The distance of ``point`` from the polyline through the rows of ``path``."""
    a, b = path[:-1], path[1:]
    d = b - a
    length = np.maximum(np.einsum("ij,ij->i", d, d), 1e-300)
    u = np.clip(np.einsum("ij,ij->i", point - a, d) / length, 0.0, 1.0)
    return float(np.min(np.hypot(*(a + u[:, None] * d - point).T)))


def test_no_figure_tells_the_formulations_apart_by_colour_alone(lab):
    """Each formulation has its marker shape (●, ■, ▲) along each of its lines, on the line
    and in its colour, and beside its name in every key (WCAG 1.4.1: not colour alone); a
    formulation that did not run has none."""
    fl, tf, sf, af, ef = lab.figures()
    c, _ = core(lab)
    shapes = set(MARKERS.values())
    assert len(shapes) == len(FORMULATIONS)
    lines = {tf: [tf.forces, tf.lengths], sf: [sf.speeds, sf.tendon_speeds],
             ef: [ef.dissipation, ef.stored]}
    for fig in (fl, tf, sf, ef):
        tags = fig.tags
        assert tags.visible
        text, colours = list(tags.text), list(tags.colors)
        x, y = np.asarray(tags.x, dtype=float), np.asarray(tags.y, dtype=float)
        for name in FORMULATIONS:
            mine = np.array([t == MARKERS[name] for t in text])
            run = c.results[name]
            still = np.ptp(run.muscle_length) == 0.0 and np.ptp(run.tendon_force) == 0.0
            # a path that does not move (the rigid model at rest at A) has one, at its place
            expected = 1 if fig is fl and still else TAGS_PER_LINE
            assert mine.sum() >= expected, (fig.title, name)
            assert {colours[i] for i in np.flatnonzero(mine)} == {COLOURS[name]}
            if fig is fl:  # on its path through the run's samples (LM [mm], FT [N])
                path = np.column_stack([run.muscle_length * MM, run.tendon_force])
                for point in zip(x[mine], y[mine]):
                    assert distance_to_path(np.array(point), path) < 1e-6, (name, point)
                continue
            # on one of its lines, as drawn (within DRAWN of the samples it is drawn from)
            scale = lines[fig][0].scales["y"]
            allowed = DRAWN * (scale.max - scale.min) * (1 + 1e-9)
            for a, b in zip(x[mine], y[mine]):
                near = []
                for mark in lines[fig]:
                    lx, ly = lines_by_colour(mark)[COLOURS[name]]
                    near.append(abs(np.interp(a, lx, ly) - b))
                assert min(near) <= allowed, (fig.title, name, a, b)
        html = fig.legend.widget.value
        for name in FORMULATIONS:
            assert f">{MARKERS[name]}</text>" in html, (fig.title, name)
    # Predict first hides them with the run (they would show its path), the run shown
    # brings them back
    lab.predict_first = True
    assert not any(fig.tags.visible for fig in (fl, tf, sf, ef))
    lab.predict_first = False
    assert all(fig.tags.visible for fig in (fl, tf, sf, ef))
    # the elastic-tendon Hill model refused at a step from 0: no markers of its own
    lab.configure(activation_mode="step", step_time=0.1)
    assert lab.snapshot.runs["elastic_hill"].refused
    for fig in (fl, tf, sf, ef):
        assert MARKERS["elastic_hill"] not in list(fig.tags.text)


def test_one_colour_per_formulation_in_every_figure(lab):
    """Each figure's per-formulation marks use the formulation colours in drawing order, and
    every legend names the three formulations."""
    order = [COLOURS[n] for n in FORMULATIONS]
    fl, tf, sf, af, ef = lab.figures()
    for mark in (fl.trajectory, tf.forces, tf.lengths, sf.speeds, sf.tendon_speeds,
                 ef.dissipation, ef.stored):
        assert list(mark.colors) == order, mark
    for fig in (fl, tf, sf, ef):
        labels = " ".join(fig.legend.labels())
        assert all(t in labels for t in ("evolution law", "Hill, elastic tendon",
                                         "Hill, rigid tendon"))
    # the readout's heads: dark text over a bar of the formulation's colour
    assert all(f"border-bottom:3px solid {c}" in lab.readout.widget.value for c in order)
    assert not any(f"color:{c}" in lab.readout.widget.value for c in order)


def test_the_lags_in_words_and_numbers_are_the_core_s(lab):
    c, analysis = core(lab)
    text = lab.status_line.text
    lag = c.summary.lag
    assert f"{lag['rigid_hill'] * MM:.0f} ms after the rigid-tendon Hill model" in text
    assert f"{lag['elastic_hill'] * MM:.0f} ms after the elastic-tendon Hill model" in text
    assert f"lags its own run by {analysis.lag * MM:.0f} ms" in text
    # the thesis's isometric case, L = 407 mm, LM0 = 52 mm: the rigid model answers first
    assert lag["rigid_hill"] > lag["elastic_hill"] > 0
    readout = lab.readout
    assert readout.value("lag of the evolution law", "rigid_hill") == \
        f"{lag['rigid_hill'] * MM:.0f}"
    assert readout.value("rise time", "evolution") == f"{c.summary.rise_time['evolution'] * MM:.0f}"
    audit = ml.energy_audit(c.results["rigid_hill"])
    assert readout.value("dissipated", "rigid_hill") == f"{audit.dissipated:.4g}"
    assert readout.value("work on the unit", "evolution") == \
        f"{c.summary.external_work['evolution']:.3g}"


def test_a_refused_formulation_is_a_sentence_and_leaves_no_line(lab):
    """A step of activation from 0: the elastic-tendon Hill model has no speed at phi = 0."""
    lab.configure(activation_mode="step", step_time=0.1)
    c, _ = core(lab)
    assert c.refused.keys() == {"elastic_hill"}
    status = lab.status_line
    assert status.level == "ok"
    assert "The elastic-tendon Hill model did not run. " + c.refused["elastic_hill"] in \
        status.status.details
    assert "Traceback" not in lab.status.value and "nan" not in lab.status.value.lower()
    elastic = COLOURS["elastic_hill"]
    fl, tf, sf, af, ef = lab.figures()
    for mark in (fl.trajectory, tf.forces, tf.lengths, sf.speeds, sf.tendon_speeds,
                 ef.dissipation, ef.stored):
        assert list(mark.colors) == [COLOURS["evolution"], COLOURS["rigid_hill"]], mark
    for fig in lab.figures():
        assert elastic not in list(fig.points.colors), fig.title  # no state dot either
    assert "Hill, elastic tendon: refused (see the status line)" in \
        lab.fig_time.legend.labels()
    assert lab.readout.value("final tendon force", "elastic_hill") == "—"
    assert_figures_finite(lab)


def test_a_rigid_tendon_stretched_faster_than_b_is_refused_in_words(lab):
    """Lengthening faster than Hill's b: the rigid-tendon model has no force at that speed."""
    lab.configure(experiment_kind="generic", total_length=405.0, final_length=425.0,
                  rate=40.0)
    run = lab.snapshot.runs["rigid_hill"]
    assert run.refused  # dL/dt = C (L∞ - L0) = 0.8 m/s at the start, beyond b = 0.1 m/s
    assert "no finite force beyond b = 100.0 mm/s of lengthening" in run.message
    assert f"The rigid-tendon Hill model did not run. {run.message}" in \
        lab.status_line.status.details
    assert lab.status_line.level in ("ok", "info")  # the lab still shows the other two
    assert "Hill, rigid tendon: refused (see the status line)" in \
        lab.fig_speed.legend.labels()
    assert_figures_finite(lab)


def test_the_experiment_choice_shows_each_experiment_s_form_at_its_thesis_case(lab):
    """One choice per experiment of ml.EXPERIMENTS; the chosen one's form only is on the
    page, at its description's starting values, and the run is of that experiment."""
    assert [value for _, value in lab.experiment_kind.options] == list(ml.EXPERIMENTS)
    p = ml.soleus()
    for name, description in ml.EXPERIMENTS.items():
        lab.experiment_kind.value = name  # a click
        form = lab.form
        assert form.description is description
        on_page = {id(w) for w in widget_tree(lab)}
        assert id(form.box) in on_page
        assert not any(id(f.box) in on_page for f in lab.forms() if f is not form)
        values, defaults = form.values(), description.defaults(p)
        for item in description.inputs:  # the description's case, on the sliders' grid
            if item.optional:
                assert values[item.name] is None
            else:
                assert values[item.name] == pytest.approx(defaults[item.name],
                                                          abs=item.step / 2)
        assert lab.snapshot.experiment == form.experiment(lab.activation_panel.profile())
        assert lab.settings_text.startswith(f"Rigid vs elastic tendon: {name}, ")
    lab.experiment_kind.value = "generic"
    assert (lab.total_length.value, lab.final_length.value, lab.rate.value) == \
        (415.0, 405.0, 8.0)
    assert lab.total_length.description.startswith("initial total length L0")
    assert lab.initial_length.disabled  # the passive equilibrium at L(0), as the run used
    assert lab.initial_length.value == pytest.approx(
        ml.passive_equilibrium(0.415, ml.soleus()) * MM, abs=0.05)
    lab.experiment_kind.value = "isotonic"
    assert (lab.load.value, lab.initial_length.value) == (1300.0, 25.0)
    # under a constant load the rigid and the elastic tendon are the same model
    runs = lab.snapshot.runs
    assert np.array_equal(runs["rigid_hill"].muscle_length, runs["elastic_hill"].muscle_length)
    lab.load.value = 1200.0
    lab.experiment_kind.value = "isometric"
    lab.experiment_kind.value = "isotonic"  # a form keeps its values while another is shown
    assert lab.load.value == 1200.0
    lab.reset()
    assert lab.experiment_kind.value == "isometric" and lab.total_length.value == 407.0
    lab.experiment_kind.value = "isotonic"
    assert lab.load.value == 1300.0


def test_phi3e_outside_0_1_is_shaded_and_said(lab):
    """Isotonic 1300 N from 25 mm: the rigid model would need more than full activation."""
    lab.experiment_kind.value = "isotonic"
    _, analysis = core(lab)
    assert analysis.outside
    stretches = lab.fig_activation.shaded_stretches()
    assert stretches and np.allclose(stretches[0], analysis.outside[0], atol=EXACT)
    assert analysis.message in lab.status_line.status.details
    assert "more than full activation" in analysis.message


def test_the_activation_the_evolution_law_needs_for_the_rigid_run_is_drawn_and_said(lab):
    """Beside phi3E, the other way round (model.md §11): the activation the evolution law
    needs to follow the rigid-tendon model's run, ml.required_activation of that run, dotted
    in the evolution law's colour. Isometric at full activation the rigid run is a steady
    state: 1 throughout, nothing said. Isotonic 1300 N from 25 mm the rigid model's
    muscle shortens at once: the evolution law would need a muscle that pushes, and the
    status line says so."""
    af = lab.fig_activation
    assert INVERSE_LABEL in af.legend.labels()
    for kind in ("isometric", "isotonic"):
        lab.experiment_kind.value = kind
        c, _ = core(lab)
        rigid = c.results["rigid_hill"]
        inverse = ml.required_activation(rigid)
        shown = shown_activation(inverse.activation)
        drawn = np.isfinite(shown)
        assert drawn.sum() > 10
        x, y = lines_by_colour(af.inverse)[COLOURS["evolution"]]
        span = af.scale_activation.max - af.scale_activation.min
        assert_drawn(x, y, rigid.t[drawn], shown[drawn], span)
        assert af.inverse.visible and af.inverse.line_style == "dotted"
        said = inverse.message in lab.status_line.status.details
        if kind == "isometric":
            assert inverse.ok and not said
            np.testing.assert_allclose(inverse.activation, 1.0, atol=1e-6)
        else:
            assert not inverse.ok and inverse.below_zero and said
            assert "push" in inverse.message


def test_without_the_clamp_the_energy_figure_shows_the_broken_second_law(lab, monkeypatch):
    """A muscle on a slack tendon with L0M = 30 mm recoils faster than vmax
    (tests/test_energy.py): without the clamp of eq. 2.9 its dissipation is negative."""
    lab.configure(resting_muscle_length=30.0, total_length=405.0, initial_length=36.0,
                  duration=0.3)
    ef = lab.fig_energy
    assert not ef.unclamped.visible
    res = lab.snapshot.result
    free = ml.energy_audit(res, clamp=False)
    assert free.violated.any()
    runs = []
    monkeypatch.setattr(lab, "_take", lambda *a: runs.append(a))  # a toggle is no new run
    lab.no_clamp.value = True
    assert runs == []
    assert ef.unclamped.visible
    assert_drawn(np.asarray(ef.unclamped.x), np.asarray(ef.unclamped.y), res.t,
                 free.dissipation, ef.scale_power.max - ef.scale_power.min)
    assert (np.asarray(ef.unclamped.y) < 0).any()
    assert "D of the evolution law without the clamp of eq. 2.9" in ef.legend.labels()
    band = ef.verticals.fill_opacities[0] > 0 and ef.verticals.colors[0] == RED
    assert band, "the stretch where D < 0 is shaded red"
    assert "the second law is broken there" in lab.readout.widget.value
    lab.no_clamp.value = False
    assert not ef.unclamped.visible
    assert "second law is broken" not in lab.readout.widget.value


def test_the_evolution_law_refusing_keeps_the_last_plot(lab):
    fl = lab.fig_force_length
    lab.total_length.value = 400.0
    kept = {m: (np.array(m.x), np.array(m.y)) for m in fl.marks}
    lab.initial_length.value = 62.0  # singular with a slack tendon
    assert lab.status_line.level == "error" and "singular" in lab.status_line.text
    for m, (x, y) in kept.items():
        assert np.array_equal(m.x, x) and np.array_equal(m.y, y)


def test_a_change_touches_few_marks(lab, sent):
    lab.total_length.value = 410.0
    fl = lab.fig_force_length
    touched = {id(w) for w, *_ in sent}
    assert {id(m) for m in fl.marks} & touched == {id(fl.load), id(fl.trajectory),
                                                  id(fl.points), id(fl.tags)}
    for fig in lab.secondary_figures():
        # a mark per line style, the cursor, the state dots and the formulations' markers
        assert len({id(m) for m in fig.marks} & touched) <= 6, fig.title
        assert id(fig) not in touched


def test_a_slider_move_is_two_messages_the_plane_first(sent):
    channel = batch_module.channel()
    channel.ready = True
    try:
        lab = mui.ComparisonLab(defer=0.0)
        members = [w for fig in lab.figures() for w in widget_tree(fig)]
        sent.clear()
        lab.total_length.value = 410.0
        assert ordinary_updates(sent, members + [lab.status, lab.readout.widget]) == []
        first, second = batches(sent)
    finally:
        channel.ready = False
    ids = [{u["id"] for u in b["updates"]} for b in (first, second)]
    fl = lab.fig_force_length
    assert {fl.load.model_id, fl.trajectory.model_id, fl.points.model_id, fl.tags.model_id,
            lab.status.model_id} <= ids[0]
    assert {lab.fig_time.forces.model_id, lab.fig_energy.dissipation.model_id,
            lab.fig_activation.required.model_id, lab.readout.widget.model_id} <= ids[1]
    # the status line again in the second (the re-run's lag, computed with those figures)
    assert ids[0] & ids[1] == {lab.status.model_id}
    assert "Re-run with the rigid model's activation" in lab.status_line.text


def test_runs_are_kept_and_the_neighbours_computed_ahead(lab):
    taken = []
    real = lab._take

    def take(*inputs):
        taken.append(inputs)
        return real(*inputs)

    lab._take = take
    assert lab.prefetch(lab.total_length) == 2
    lab.total_length.value = round(lab.total_length.value + lab.total_length.step, 1)
    assert len(taken) == 2 and lab.cache.hits >= 1  # the step found its run ready
    # and what the plane sends for it was worked out ahead too
    assert ("force-length", len(lab.snapshot.t) - 1) in lab.snapshot.prepared


def test_scrubber_moves_every_state_dot(lab):
    lab.time_index.value = 40
    snap = lab.snapshot
    dots = {colour: (x, y) for x, y, colour in lab.fig_force_length.state_points()}
    for name, run in snap.runs.items():
        assert np.allclose(dots[COLOURS[name]], [run.muscle_length[40], run.tendon_force[40]])
    for fig in lab.secondary_figures():
        assert np.isclose(fig.cursor_time(), snap.t[40])


def test_export_offers_the_extra_figures(lab, monkeypatch):
    sent = []
    monkeypatch.setattr(lab.fig_energy, "send", lambda msg, buffers=None: sent.append(msg))
    values = [v for _, v in lab.export.figure_choice.options]
    assert values == ["force-length", "time", "speed", "activation", "energy"]
    lab.export.figure_choice.value = "energy"
    lab.export.png_button.click()
    assert sent and sent[0]["filename"] == "musclelab-comparison-energy.png"


def test_a_classic_run_that_stopped_early_is_said_and_drawn_so_far(lab):
    snap = lab.snapshot  # a kept run: changed on a copy only
    run = snap.runs["elastic_hill"]
    half = run.t.size // 2
    cut = {f: getattr(run, f)[:half] for f in ("t", "muscle_length", "tendon_force",
                                                "contraction_speed", "tendon_speed")}
    stopped = dataclasses.replace(run, ok=False, message="Stopped at t = 0.500 s: a test.",
                                  audit=None, **cut)
    copy = dataclasses.replace(snap, runs={**snap.runs, "elastic_hill": stopped}, prepared={})
    assert stopped.stopped and not stopped.refused
    status = describe_comparison(copy)
    assert "The elastic-tendon Hill model stopped early. Stopped at t = 0.500 s" in \
        status.details
    lab.view.redraw(copy, lab.view.show(copy, lab.settings_words()))
    # drawn up to where it stopped (a multi-line mark pads a shorter line with its last point)
    drawn = lab.fig_time.series(lab.fig_time.forces, COLOURS["elastic_hill"])
    assert np.allclose(drawn[:half], cut["tendon_force"], rtol=1e-9, atol=1e-9)
    assert np.allclose(drawn[half:], cut["tendon_force"][-1])
    x, _ = lab.fig_force_length.paths()[COLOURS["elastic_hill"]]
    assert np.isclose(x[-1], cut["muscle_length"][-1])
    assert "Hill, elastic tendon (stopped early)" in lab.fig_time.legend.labels()
    assert_figures_finite(lab)


def test_an_internal_failure_of_a_classic_model_is_not_hidden(monkeypatch):
    """A classic formulation raising something the core does not turn into words is a bug:
    the lab says "Something went wrong" (what the sweeps of test_ui_sweep.py look for), it
    does not carry on without that formulation."""
    real = comparison_module.simulate

    def simulate(*args, model="evolution", **kw):
        if model == "rigid_hill":
            raise ZeroDivisionError("a bug")
        return real(*args, model=model, **kw)

    lab = mui.ComparisonLab()
    shown = lab.snapshot
    monkeypatch.setattr(comparison_module, "simulate", simulate)  # what ml.compare calls
    lab.total_length.value = 410.0
    assert lab.status_line.text.startswith("Something went wrong: ZeroDivisionError: a bug")
    assert lab.snapshot is shown  # the last valid plot stays
    assert "Traceback" not in lab.status.value


def test_a_run_of_one_sample_is_drawn(lab):
    """A run that stops at its first sample (the tendon force limit at once): every figure
    still gets valid marks (bqplot refuses a 0-d array, which one point of one line became)."""
    lab.configure(experiment_kind="generic", total_length=427.6, final_length=442.5,
                  rate=24.3, activation=0.73, resting_muscle_length=12.4)
    assert lab.snapshot.t.size == 1 and not lab.snapshot.result.ok
    assert lab.status_line.level == "warning" and "force" in lab.status_line.text
    assert_figures_finite(lab)


def test_the_analysis_comes_with_the_figures_and_keeps_a_later_error(lab):
    """The rigid-tendon analysis is computed with the time, activation and energy figures
    (their block of work, after the plane's); the status line then adds the re-run's lag, but
    a later setting's error, already showing, is not overwritten by an earlier run's words."""
    snap = lab.snapshot
    assert snap.analysed and snap.analysis is not None
    assert f"lags its own run by {snap.analysis.lag * MM:.0f} ms" in lab.status_line.text
    fresh = lab._take(*lab._inputs())  # as an update computes it: not analysed yet
    assert not fresh.analysed and fresh.analysis is None
    lab.parameter_sliders["min_muscle_length"].value = 45.0  # above LM_opt: refused
    assert lab.status_line.level == "error"
    lab.scheduler.pending = (snap, len(snap.t) - 1)  # the earlier run's redraw, still waiting
    lab.flush()
    assert lab.status_line.level == "error"
