"""The outcome map (musclelab/ui/map_panel.py) in the real app, in Voila and Chromium, in one
page load: the isometric lab's "Outcome map" toggle builds the panel, the heat map is drawn
(at the small size the browser tests' servers ask for: conftest.MAP_CELLS), a click on a cell
moves the total length and activation sliders to that cell's values (checked against the same
click in this process) and the diamond that marks the current setting moves with them.

Selectors (docs/api.md): ``ml-map-toggle``, ``ml-map``, ``ml-fig-map``, ``ml-map-status``,
``ml-map-legend``."""

import re

from browser_harness import slider_handle, slider_value
from conftest import MAP_CELLS
from playwright.sync_api import expect
from test_voila_app import REDRAW_TIMEOUT_MS, open_lab
from threads import in_fresh_thread

from musclelab.ui.labs import lab_class

COARSE, FINE = (int(n) for n in MAP_CELLS.split(","))
#: The cell clicked: [row (along the activation), column (along the total length)].
ROW, COLUMN = 2, 8
#: Where the diamond is drawn (bqplot's Scatter: a group translated to the point).
MARKER_JS = """fig => [...fig.querySelectorAll("svg.svg-figure g.object_grp")]
  .map((p) => p.getAttribute("transform")).join(" ")"""


def expected_values() -> tuple[float, float]:
    """The sliders' values after the same click in this process's lab (in a thread without
    an event loop, where the map is computed at once: Playwright's loop runs in this one)."""
    out = []

    def click():
        lab = lab_class("isometric")()
        lab.map_options = {"cells": (FINE, FINE)}
        lab.outcome_map = True
        lab.map_panel.choose_cell(ROW, COLUMN)
        out.append((float(lab.total_length.value), float(lab.activation.value)))

    in_fresh_thread(click)
    return out[0]


def test_a_click_on_the_map_moves_the_sliders(page, page_log, voila_app_url):
    lab = open_lab(page, voila_app_url)
    expect(lab.locator(".ml-map")).to_have_count(0)  # built only when first asked for
    toggle = lab.locator(".ml-map-toggle")
    expect(toggle).to_have_accessible_name(re.compile("Outcome map"))
    toggle.click()
    figure = lab.locator(".ml-fig-map")
    caption = lab.locator(".ml-map-status")
    cells = figure.locator("rect.heatmapcell")
    # the fine map, once the sliders rest
    expect(cells).to_have_count(FINE * FINE, timeout=REDRAW_TIMEOUT_MS)
    expect(caption).to_contain_text("current setting", ignore_case=True)
    expect(caption).to_contain_text("settles at A", timeout=REDRAW_TIMEOUT_MS)
    expect(caption).not_to_contain_text("Computing", timeout=REDRAW_TIMEOUT_MS)
    expect(lab.locator(".ml-map-legend")).to_contain_text("settles at A")
    expect(figure).to_have_attribute("role", "img", timeout=REDRAW_TIMEOUT_MS)
    expect(figure).to_have_accessible_name(re.compile("Outcome map: the colour is the outcome"))
    marker_before = figure.evaluate(MARKER_JS)
    assert marker_before

    total, activation = slider_handle(lab, "ml-total-length"), slider_handle(lab, "ml-activation")
    length_mm, level = expected_values()
    assert (slider_value(total), slider_value(activation)) != (length_mm, level)
    figure.locator("g.heatmaprow").nth(ROW).locator("rect.heatmapcell").nth(COLUMN).click()
    expect(total).to_have_attribute("aria-valuenow", re.compile(rf"^{length_mm:g}"),
                                    timeout=REDRAW_TIMEOUT_MS)
    # noUiSlider rounds aria-valuenow to 0.1; its aria-valuetext is the slider's readout
    expect(activation).to_have_attribute("aria-valuetext", f"{level:.2f}")
    assert abs(slider_value(total) - length_mm) < 1e-6
    page.wait_for_function(f"() => {{ const f = document.querySelector('.ml-fig-map'); "
                           f"return f && ({MARKER_JS})(f) !== {marker_before!r}; }}",
                           timeout=REDRAW_TIMEOUT_MS)
    expect(caption).to_contain_text(f"φ = {level:.4g}")
    assert page_log.page_errors == []
    expect(page.locator("body")).not_to_contain_text("Traceback")
