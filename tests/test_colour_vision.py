"""The figures' colours with the common colour-vision deficiencies, and what else tells marks
apart (no browser).

What a figure shows together is read off its legend (the HTML legend's swatches: colour, line
or dot, dash, width, fill), for the labs of every kind of figure (an experiment's, and the
comparison's) at a setting with an equilibrium outside [LM_min, LM_max]. Every two colours of
one legend must stay :data:`MIN_DISTANCE` apart (CIEDE2000) with normal vision and simulated
protanopia, deuteranopia and tritanopia (tests/colour_vision.py: Machado, Oliveira & Fernandes
2009), as must the formulations' and the events' colours; each colour must stand at 3:1 against
white (WCAG 1.4.11, non-text contrast); and no two marks of a figure may differ by colour
alone: each line has its own dash or width, each dot its own fill or size (the exceptions,
each with its reason, are :data:`BY_COLOUR`).
"""

from __future__ import annotations

import itertools
import re
from dataclasses import dataclass

import bqplot as bq
import numpy as np
import pytest
from colour_vision import (
    MACHADO_2009,
    VISIONS,
    contrast_ratio,
    delta_e_2000,
    distance,
    linear_rgb,
    simulate,
)

import musclelab.ui as mui
from musclelab.ui.figures.style import (
    EVENT_COLOURS,
    FORMULATION_COLOURS,
    MISSING,
    OUTCOME_COLOURS,
    SEQUENTIAL,
)
from musclelab.ui.legend import DASHES, entries

#: Two colours of one figure at least this far apart (CIEDE2000) with every kind of vision:
#: well above the 1 to 2 of a just-noticeable difference, about the distance of Okabe & Ito's
#: blue and reddish purple under protanopia (12), their least apart pair there.
MIN_DISTANCE = 9.0
#: WCAG 1.4.11: a graphical object at 3:1 against its background (white).
MIN_CONTRAST = 3.0
#: Two lines of the same dash told apart by their widths alone differ by at least this [px].
MIN_WIDTH_STEP = 1.0


@dataclass(frozen=True)
class Entry:
    """One legend entry, as its swatch draws it."""

    label: str
    kind: str  # "line", "dot" or "area"
    colour: str
    dash: str = ""
    width: float = 0.0
    filled: bool = True
    opacity: float = 1.0

    @property
    def style(self) -> tuple:
        """What tells it apart without its colour."""
        return (self.kind, self.dash, self.width, self.filled)


def _attr(svg: str, name: str, default: str = "") -> str:
    found = re.search(rf"\b{name}='([^']*)'", svg)
    return found.group(1) if found else default


def parse(swatch: str, label: str) -> Entry:
    if swatch.startswith("<circle"):
        fill = _attr(swatch, "fill")
        return Entry(label, "dot", _attr(swatch, "stroke").lower(), filled=fill != "white",
                     width=float(_attr(swatch, "r")))
    if swatch.startswith("<rect"):
        return Entry(label, "area", _attr(swatch, "fill").lower(),
                     opacity=float(_attr(swatch, "fill-opacity", "1")))
    return Entry(label, "line", _attr(swatch, "stroke").lower(),
                 _attr(swatch, "stroke-dasharray"), float(_attr(swatch, "stroke-width")),
                 opacity=float(_attr(swatch, "stroke-opacity", "1")))


def mark_entries(marks) -> list[Entry]:
    """The legend entries of ``marks``, read off the marks (in the order of
    :func:`musclelab.ui.legend.entries`); a dot's ``width`` is its diameter (√size)."""
    out = []
    for mark in marks:
        if not mark.visible or not mark.labels:
            continue
        colours = [c.lower() for c in (mark.colors or ["#333333"])]
        if isinstance(mark, bq.Scatter):
            out.append(Entry(mark.labels[0], "dot", colours[0],
                             width=float(mark.default_size) ** 0.5, filled=bool(mark.fill)))
            continue
        opacities = list(mark.opacities or [1.0])
        dash = DASHES.get(mark.line_style, "")
        out += [Entry(label, "line", colours[i % len(colours)], dash, float(mark.stroke_width),
                      opacity=float(opacities[i % len(opacities)]))
                for i, label in enumerate(mark.labels)]
    return out


def legend_entries(fig) -> list[Entry]:
    """What the figure's HTML legend shows (the marks' entries and the extra ones)."""
    legend = fig.legend
    shown = [label for _, label in entries(legend.marks)] if legend.from_marks else []
    marks = [e for e in mark_entries(legend.marks) if e.label in shown]
    assert [e.label for e in marks] == shown
    return marks + [parse(swatch, label) for swatch, label in legend.extra]


@pytest.fixture(scope="module")
def figures() -> dict:
    """Every kind of figure, by name; the isotonic lab at 1300 N has C beyond LM_max (grey);
    the quick-release lab's force–velocity figure."""
    isotonic = mui.IsotonicLab()
    isotonic.configure(load=1300.0)
    comparison = mui.ComparisonLab()
    out = {f"isotonic {name}": fig for name, fig in isotonic.named_figures().items()}
    out.update({f"comparison {name}": fig for name, fig in comparison.named_figures().items()})
    quick = mui.QuickReleaseLab()
    quick.panels["force_velocity"].open()  # built when opened
    out["quick release force-velocity"] = quick.panels["force_velocity"].figure
    assert any(mk.outside for mk in isotonic.snapshot.marks), "no grey point to check"
    return out


def worst(colour1: str, colour2: str) -> tuple[float, str]:
    """The least CIEDE2000 distance of two colours over :data:`VISIONS`, and with which."""
    return min((distance(colour1, colour2, v), v) for v in VISIONS)


# --- the tools ------------------------------------------------------------------------------

# Sharma, Wu & Dalal (2005), Table 1: pairs 1, 2, 7, 13, 17, 19, 25, 34 (L*, a*, b*), ΔE00.
SHARMA = [
    ((50.0, 2.6772, -79.7751), (50.0, 0.0, -82.7485), 2.0425),
    ((50.0, 3.1571, -77.2803), (50.0, 0.0, -82.7485), 2.8615),
    ((50.0, 0.0, 0.0), (50.0, -1.0, 2.0), 2.3669),
    ((50.0, 2.4900, -0.0010), (50.0, -2.4900, 0.0011), 7.2195),
    ((50.0, 2.5, 0.0), (73.0, 25.0, -18.0), 27.1492),
    ((50.0, 2.5, 0.0), (50.0, 3.1736, 0.5854), 1.0),
    ((60.2574, -34.0099, 36.2677), (60.4626, -34.1751, 39.4387), 1.2644),
    ((2.0776, 0.0795, -1.1350), (0.9033, -0.0636, -0.5514), 0.9082),
]


@pytest.mark.parametrize(("lab1", "lab2", "expected"), SHARMA)
def test_ciede2000_gives_sharma_s_values(lab1, lab2, expected):
    assert delta_e_2000(lab1, lab2) == pytest.approx(expected, abs=1e-4)
    assert delta_e_2000(lab2, lab1) == pytest.approx(expected, abs=1e-4)


def test_the_simulations_keep_the_greys_and_confuse_what_each_deficiency_confuses():
    for matrix in MACHADO_2009.values():
        assert np.allclose(matrix.sum(axis=1), 1.0, atol=1e-3)  # a grey stays that grey
    grey = linear_rgb("#777777")
    for vision in VISIONS:
        assert np.allclose(simulate(grey, vision), grey, atol=2e-3)
    # the classic confusions: a red and a green for protan and deutan vision, a blue and a
    # green for tritan vision (matplotlib's tab10 red/green: the palette's load line and
    # equilibria before Okabe & Ito's colours)
    assert distance("#d62728", "#2ca02c") > 50
    assert distance("#d62728", "#2ca02c", "deuteranopia") < MIN_DISTANCE
    assert distance("#ff7f0e", "#2ca02c", "protanopia") < MIN_DISTANCE
    assert distance("#1f77b4", "#9467bd", "protanopia") < MIN_DISTANCE
    assert distance("#0072b2", "#009e73") > 25
    assert distance("#0072b2", "#009e73", "tritanopia") < distance("#0072b2", "#009e73") / 2


def test_contrast_ratio_is_wcag_s():
    assert contrast_ratio("#000000") == pytest.approx(21.0)
    assert contrast_ratio("#767676") == pytest.approx(4.54, abs=0.01)  # the AA grey
    assert contrast_ratio("#ffffff", "#ffffff") == 1.0


# --- the figures' colours -------------------------------------------------------------------

GROUPS = {"formulations": FORMULATION_COLOURS, "events": EVENT_COLOURS,
          "outcome map": OUTCOME_COLOURS}


def test_the_maps_missing_grey_stays_apart_from_every_step_of_its_scale():
    for colour in SEQUENTIAL:
        d, vision = worst(colour, MISSING)
        assert d >= MIN_DISTANCE, f"{colour} and the grey {MISSING}: ΔE00 {d:.1f} ({vision})"


@pytest.mark.parametrize("group", GROUPS)
def test_the_formulations_and_the_events_stay_apart_with_every_kind_of_vision(group):
    colours = GROUPS[group]
    for (a, ca), (b, cb) in itertools.combinations(colours.items(), 2):
        d, vision = worst(ca, cb)
        assert d >= MIN_DISTANCE, f"{group}: {a} {ca} and {b} {cb}: ΔE00 {d:.1f} ({vision})"


def test_the_colours_of_each_figure_stay_apart_with_every_kind_of_vision(figures):
    checked = 0
    for name, fig in figures.items():
        colours = sorted({e.colour for e in legend_entries(fig)})
        for ca, cb in itertools.combinations(colours, 2):
            d, vision = worst(ca, cb)
            assert d >= MIN_DISTANCE, f"{name}: {ca} and {cb}: ΔE00 {d:.1f} ({vision})"
            checked += 1
    assert checked >= 30


@pytest.mark.parametrize("group", GROUPS)
def test_the_groups_colours_stand_out_against_white(group):
    for what, colour in GROUPS[group].items():
        assert contrast_ratio(colour) >= MIN_CONTRAST, (group, what, colour)


def test_every_legend_colour_stands_out_against_white(figures):
    """Shading (an area, a line drawn see-through as a band) is left out: it is a ground."""
    for name, fig in figures.items():
        for e in legend_entries(fig):
            if e.kind == "area" or e.opacity < 1.0:
                continue
            assert contrast_ratio(e.colour) >= MIN_CONTRAST, (name, e)


# --- what else than colour ------------------------------------------------------------------

def test_entries_that_colour_does_not_tell_apart_differ_in_their_style(figures):
    for name, fig in figures.items():
        items = legend_entries(fig)
        for a, b in itertools.combinations(items, 2):
            if a.colour != b.colour and worst(a.colour, b.colour)[0] >= MIN_DISTANCE:
                continue
            assert a.style != b.style, f"{name}: {a.label!r} and {b.label!r} look alike"


def _differ_by_more_than_colour(a: Entry, b: Entry) -> bool:
    if a.kind != b.kind or a.filled != b.filled or a.dash != b.dash:
        return True
    if a.kind == "dot":  # a dot a fifth smaller in diameter, or more
        return min(a.width, b.width) <= 0.8 * max(a.width, b.width)
    return abs(a.width - b.width) >= MIN_WIDTH_STEP


#: Legend entries left out of the style check: the formulations' key (colour is what a
#: formulation is, checked above; what a line shows, its style); the grey equilibria, drawn
#: as the others are, whose labels on the plane say that they lie outside
#: (test_an_equilibrium_says_what_it_is_by_its_fill_and_its_label).
BY_COLOUR = ("evolution law", "Hill, elastic tendon", "Hill, rigid tendon", "path of the",
             "outside [LM_min, LM_max]")


def test_no_two_marks_of_a_figure_differ_by_colour_alone(figures):
    """Curves, lines and dots of one figure: each with its own dash, width, marker or fill."""
    checked = 0
    for name, fig in figures.items():
        items = [e for e in legend_entries(fig) if not e.label.startswith(BY_COLOUR)]
        for a, b in itertools.combinations(items, 2):
            assert _differ_by_more_than_colour(a, b), f"{name}: {a} and {b}"
            checked += 1
    assert checked >= 60


def test_an_equilibrium_says_what_it_is_by_its_fill_and_its_label(figures):
    """Stable filled, unstable hollow, and the label of a grey one (outside [LM_min,
    LM_max]) says so: the colour is never the only sign."""
    fig = figures["isotonic force-length"]
    texts = fig.equilibrium_texts()
    points = fig.equilibrium_points()
    assert len(texts) == len(points) >= 2
    for text, (_, _, _, hollow) in zip(texts, points):
        assert hollow == text.split(" · ")[1].startswith("unstable"), text
    outside = [t for t in texts if "beyond LM_max" in t or "below LM_min" in t]
    assert outside, texts
    legend = {e.label: e for e in legend_entries(fig)}
    stable, unstable = (legend[f"equilibrium, {k}"] for k in ("stable (filled)",
                                                             "unstable (hollow)"))
    assert stable.filled and not unstable.filled
