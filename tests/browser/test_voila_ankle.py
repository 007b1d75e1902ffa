"""The Ankle tab (musclelab.ui.AnkleLab, model.md §12) in a real Voila and Chromium: built when
chosen, its six figures drawn without console errors, axe-core (WCAG 2 A/AA) finds no
violation with it open; a key press on the tibialis's activation turns the foot and redraws the
plane, and the time cursor moves the foot. Selectors: ``ml-lab-ankle``; figures
``ml-fig-ankle-drawing``, ``ml-fig-angle``, ``ml-fig-tendon-forces``, ``ml-fig-ankle-speeds``,
``ml-fig-torque-angle``, ``ml-fig-holding``; sliders ``ml-soleus-activation``,
``ml-tibialis-activation``; ``ml-status``; the time slider ``ml-scrubber``."""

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
from test_voila_app import LABEL_TIMEOUT_S

FIGURES = ("ml-fig-ankle-drawing", "ml-fig-angle", "ml-fig-tendon-forces",
           "ml-fig-ankle-speeds", "ml-fig-torque-angle", "ml-fig-holding")
TAB = re.compile("^ankle$", re.IGNORECASE)


def open_ankle(page, url):
    """Load the app, choose the Ankle tab, and return the lab once its figures are drawn."""
    return open_tab(page, url, "ankle", TAB, FIGURES)


def test_the_ankle_tab_renders_its_figures_without_errors(page, page_log, voila_app_url):
    lab = open_ankle(page, voila_app_url)
    status = lab.locator(".ml-status")
    expect(status).to_contain_text("activation pairs hold the ankle")
    expect(status).to_contain_text("Ankle: soleus φ = 0.30, tibialis φ = 0.10")
    page.wait_for_load_state("networkidle")
    assert page_log.page_errors == []
    assert page_log.errors == [], "console errors (the ignored ones are listed in the artifact)"
    expect(page.locator("body")).not_to_contain_text("Traceback")
    expect_no_violations(page, "the app's ankle tab")


def test_a_key_press_turns_the_foot_and_the_cursor_moves_it(page, page_log, voila_app_url):
    lab = open_ankle(page, voila_app_url)
    plane, drawing = lab.locator(".ml-fig-torque-angle"), lab.locator(".ml-fig-ankle-drawing")
    before = line_paths(plane)
    handle = slider_handle(lab, "ml-tibialis-activation")
    key = move_slider(handle)
    keep_pressing_until_changed(handle, key, lambda: line_paths(plane), before,
                                timeout_s=LABEL_TIMEOUT_S, what="the torque-angle plane")
    expect(lab.locator(".ml-status")).not_to_contain_text("tibialis φ = 0.10")
    # the time cursor back to the start: the foot is drawn where it began
    foot_before = line_paths(drawing)
    scrubber = slider_handle(lab, "ml-scrubber")
    scrubber.focus()
    scrubber.press("Home")
    keep_pressing_until_changed(scrubber, "Home", lambda: line_paths(drawing), foot_before,
                                timeout_s=LABEL_TIMEOUT_S, what="the foot's drawing")
    expect(drawing).to_contain_text("t = 0.000 s")
    assert page_log.page_errors == []
