"""The pure geometry of the figures (musclelab/ui/figures/geometry.py), without widgets: which
samples are drawn, shaded bands, vertical lines, padded ranges, sticky domains, fractions."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest
from test_ui_import import loaded_after

from musclelab.ui.figures import geometry as g


def test_the_geometry_needs_no_widget_library():
    assert not loaded_after("import musclelab.ui.figures.geometry, musclelab.ui.figures.style") \
        & {"bqplot", "ipywidgets", "traitlets"}


def test_a_straight_curve_keeps_every_nth_sample_and_a_bend_both_its_sides():
    t = np.linspace(0.0, 1.0, 401)
    straight = 3.0 * t
    jump = np.where(t < 0.5, 0.0, 1.0)
    keep = g.bent_samples(np.vstack([straight, jump]), 3.0)
    assert keep[0] and keep[-1] and keep[::g.THIN_EVERY].all()
    i = int(np.argmax(jump))
    assert keep[i - 1] and keep[i]
    assert keep.sum() <= 401 // g.THIN_EVERY + 4
    # the line drawn from the kept samples passes within the promised distance of every one
    bound = g.THIN_TOLERANCE * g.THIN_EVERY ** 2 / 4
    curve = np.sin(6.0 * t)
    keep = g.bent_samples(curve, 2.0)
    assert np.max(np.abs(np.interp(t, t[keep], curve[keep]) - curve)) <= bound * 2.0 + 1e-12


def test_a_path_keeps_a_sample_within_the_spacing_of_every_sample_left_out():
    s = np.linspace(0.0, 1.0, 2001)
    x, y = np.cos(3 * s) * (1 - s) ** 4, np.sin(3 * s) * (1 - s) ** 4  # crowds at its end
    px, py = g.thinned_path(x, y, 2.0, 2.0)
    assert px.size < 400 and (px[0], py[0]) == (x[0], y[0]) and (px[-1], py[-1]) == (x[-1], y[-1])
    gap = [np.min(np.hypot((px - a) / 2.0, (py - b) / 2.0)) for a, b in zip(x, y)]
    assert max(gap) <= g.PATH_SPACING
    nx, ny = g.thinned_path([0.0, np.nan, 1.0, 2.0], [0.0, 1.0, np.inf, 2.0], 1.0, 1.0)
    assert list(nx) == [0.0, 2.0] and list(ny) == [0.0, 2.0]


def test_a_band_is_four_points_per_stretch():
    t = np.arange(10.0)
    mask = np.array([0, 1, 1, 0, 0, 0, 1, 1, 1, 1], dtype=bool)
    x, y = g.band_outline(t, mask)
    assert list(x) == [1, 1, 3, 3, 6, 6, 9, 9]  # a stretch to the end closes at the last t
    assert list(y) == [0, 1, 1, 0] * 2
    assert g.band_outline(t, np.zeros(10, bool))[0].size == 0


def test_vertical_lines_span_the_unit_scale():
    x, y = g.vertical_lines([2.0, 5.0])
    assert x.tolist() == [[2.0, 2.0], [5.0, 5.0]] and y.tolist() == [[0.0, 1.0], [0.0, 1.0]]


def test_padded_covers_the_finite_values():
    assert g.padded([1.0, np.nan, 3.0], include=[0.0]) == pytest.approx((-0.15, 3.15))
    assert g.padded([np.inf]) == (0.0, 1.0)
    lo, hi = g.padded([2.0])  # one value: a span of its size
    assert lo < 2.0 < hi


def test_a_domain_sticks_while_the_wish_fits_and_fills_it():
    assert g.sticky_domain(None, None, 0.0, 10.0) == (0.0, 10.0)  # the first: as asked
    assert g.sticky_domain(0.0, 10.0, 1.0, 9.0) is None  # fits and fills 80 %: kept
    lo, hi = g.sticky_domain(0.0, 10.0, 2.0, 12.0)  # leaves it: widened and rounded outwards
    assert lo <= 1.0 and hi >= 13.0 and lo >= 0.0
    assert g.sticky_domain(0.0, 10.0, 4.0, 5.0) is not None  # fits but fills 10 %: renewed
    assert g.sticky_domain(0.0, 10.0, np.nan, 5.0) is None
    lo, hi = g.sticky_domain(None, None, 3.0, 3.0)  # empty: a little span around it
    assert lo < 3.0 < hi
    assert g.sticky_domain(0.0, 10.0, 1.0, 9.0, sticky=False) == (1.0, 9.0)


def test_fractions_of_a_domain_and_back():
    domain = SimpleNamespace(min=10.0, max=30.0)
    f = g.fraction_of(domain, [10.0, 20.0, 40.0])
    assert f.tolist() == [0.0, 0.5, 1.5]
    assert g.value_of(domain, f).tolist() == [10.0, 20.0, 40.0]
    assert g.fraction_of(SimpleNamespace(min=None, max=1.0), [3.0]).tolist() == [0.5]
