"""The last tab of the app, "Rigid vs elastic" (musclelab.ui.ComparisonLab), in a real Voila
and Chromium: it is built when chosen, draws its five figures without console errors, redraws
its force-length plane on a key press, and says in words why a formulation did not run.
Selectors: lab root ``ml-lab-comparison``; figures ``ml-fig-force-length``, ``ml-fig-time``,
``ml-fig-speed``, ``ml-fig-activation``, ``ml-fig-energy``; ``ml-status``; the activation
mode buttons ``ml-activation-mode``. axe-core (WCAG 2 A/AA) finds no violation on the page with
this tab open."""

import re

from axe_check import expect_no_violations
from browser_harness import (
    keep_pressing_until_changed,
    line_paths,
    move_slider,
    open_tab,
    slider_handle,
)
from playwright.sync_api import expect
from test_voila_app import LABEL_TIMEOUT_S, REDRAW_TIMEOUT_MS

FIGURES = ("ml-fig-force-length", "ml-fig-time", "ml-fig-speed", "ml-fig-activation",
           "ml-fig-energy")
TAB = re.compile("rigid vs elastic", re.IGNORECASE)


def open_comparison(page, url):
    """Load the app, choose its tab, and return the lab once its figures are drawn."""
    return open_tab(page, url, "comparison", TAB, FIGURES)


def test_the_fourth_tab_renders_its_figures_without_errors(page, page_log, voila_app_url):
    lab = open_comparison(page, voila_app_url)
    status = lab.locator(".ml-status")
    expect(status).to_contain_text("Lag: the evolution law reaches half of its force change")
    expect(lab.locator(".ml-readout")).to_contain_text("Hill, rigid tendon")
    page.wait_for_load_state("networkidle")
    assert page_log.page_errors == []
    assert page_log.errors == [], "console errors (the ignored ones are listed in the artifact)"
    expect(page.locator("body")).not_to_contain_text("Traceback")
    expect_no_violations(page, "the app's rigid-vs-elastic tab")


def test_a_key_press_on_its_total_length_redraws_its_force_length_plane(page, page_log,
                                                                       voila_app_url):
    lab = open_comparison(page, voila_app_url)
    figure = lab.locator(".ml-fig-force-length")
    before = line_paths(figure)
    total = slider_handle(lab, "ml-total-length")
    key = move_slider(total)
    keep_pressing_until_changed(total, key, lambda: line_paths(figure), before,
                                timeout_s=LABEL_TIMEOUT_S, what="the force-length plane")
    assert page_log.page_errors == []


def test_a_refused_formulation_shows_its_sentence(page, page_log, voila_app_url):
    """A step of activation from 0: the elastic-tendon Hill model has no speed at phi = 0."""
    lab = open_comparison(page, voila_app_url)
    lab.locator(".ml-activation-mode button", has_text="step").click()
    status = lab.locator(".ml-status")
    expect(status).to_contain_text("The elastic-tendon Hill model did not run.",
                                   timeout=REDRAW_TIMEOUT_MS)
    expect(status).to_contain_text("has no muscle speed")
    expect(lab.locator(".ml-legend").nth(1)).to_contain_text(
        "Hill, elastic tendon: refused (see the status line)")
    body = page.locator("body")
    expect(body).not_to_contain_text("Traceback")
    expect(status).not_to_contain_text(re.compile(r"\bnan\b", re.IGNORECASE))
    assert page_log.page_errors == []
