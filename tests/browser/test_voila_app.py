"""The real teaching app (notebooks/app.ipynb: ``musclelab.ui.App()``) served by a real Voila,
driven with the keyboard in Chromium. Selectors are the CSS-class contract of docs/api.md:
lab roots ``ml-lab-<experiment>``; sliders ``ml-total-length``, ``ml-initial-length``,
``ml-load``; figures ``ml-fig-force-length``, ``ml-fig-time``, ``ml-fig-speed``; status line
``ml-status``. Each tab a test opens is also checked by axe-core (WCAG 2 A/AA, axe_check.py):
no violation on the whole page."""

import re

from axe_check import expect_no_violations
from browser_harness import (
    ARTIFACTS,
    MAX_PRESSES,
    PRESS_SETTLE_S,
    equilibrium_labels,
    expect_figures_drawn,
    keep_pressing_until_changed,
    line_paths,
    messages_of_a_slider_move,
    move_slider,
    open_lab,
    record_widget_messages,
    slider_handle,
    slider_value,
    wait_for_change,
)
from playwright.sync_api import expect

# One slider step costs the kernel a solve plus the browser a redraw, ~0.1 s here; a loaded
# 2-core runner gets 200 times that.
REDRAW_TIMEOUT_S = 20.0
REDRAW_TIMEOUT_MS = int(REDRAW_TIMEOUT_S * 1000)
# Labels may need several presses to change (see keep_pressing_until_changed): room for
# MAX_PRESSES presses of PRESS_SETTLE_S each, plus a slow last redraw.
LABEL_TIMEOUT_S = MAX_PRESSES * PRESS_SETTLE_S + REDRAW_TIMEOUT_S
# The core's ModelDomainError text for a start with tau + a <= 0 says "singular".
SINGULAR = re.compile("singular", re.IGNORECASE)


def test_renders_without_errors(page, page_log, voila_app_url):
    lab = open_lab(page, voila_app_url)
    expect(lab.locator(".ml-status")).to_have_text(re.compile(r"\S"))
    # Late errors (a failing comm message, a widget that cannot render) would come now.
    page.wait_for_load_state("networkidle")

    assert page_log.page_errors == []
    assert page_log.errors == [], "console errors (the ignored ones are listed in the artifact)"
    expect(page.locator("body")).not_to_contain_text("Traceback")
    expect_no_violations(page, "the app's isometric tab")


def test_total_length_moves_tendon_curve_and_labels(page, page_log, voila_app_url):
    lab = open_lab(page, voila_app_url)
    figure = lab.locator(".ml-fig-force-length")
    curves = line_paths(figure)
    labels = equilibrium_labels(figure)
    assert labels, "no equilibrium labels (texts like 'A 25.5 mm') on the force-length figure"

    total = slider_handle(lab, "ml-total-length")
    key = move_slider(total)

    wait_for_change(lambda: line_paths(figure), curves, timeout_s=REDRAW_TIMEOUT_S,
                    what="the force-length curves")
    keep_pressing_until_changed(total, key, lambda: equilibrium_labels(figure), labels,
                                timeout_s=LABEL_TIMEOUT_S, what="the equilibrium labels")
    assert page_log.page_errors == []


def test_a_key_press_reaches_the_figures_as_batches(page, page_log, voila_app_url):
    """musclelab/ui/batch.py: once the page's channel has said it is there, what a slider
    move changes in the figures and the status line comes as batch messages, not as one
    widget update per mark."""
    record_widget_messages(page)
    lab = open_lab(page, voila_app_url)
    after = messages_of_a_slider_move(page, lab, timeout_s=LABEL_TIMEOUT_S)
    assert any(m["batch"] for m in after), after
    assert [m for m in after if m["method"] == "update"] == [], after
    assert page_log.page_errors == []


def test_singular_start_shows_message(page, page_log, voila_app_url):
    """Longest initial muscle length and shortest total length: the tendon is slack at the start
    and the parallel element carries more than Hill's a (soleus: muscle length >= ~60.01 mm with
    total - muscle < 375 mm), so the evolution law is singular at t = 0."""
    lab = open_lab(page, voila_app_url)
    initial = slider_handle(lab, "ml-initial-length")
    total = slider_handle(lab, "ml-total-length")
    initial.focus()
    initial.press("End")
    total.focus()
    total.press("Home")

    status = lab.locator(".ml-status")
    try:
        expect(status).to_contain_text(SINGULAR, timeout=REDRAW_TIMEOUT_MS)
    except AssertionError as exc:
        raise AssertionError(
            f"no 'singular' message at initial length {slider_value(initial)} and total length "
            f"{slider_value(total)}: {exc}"
        ) from exc
    expect(page.locator("body")).not_to_contain_text("Traceback")
    assert page_log.page_errors == []


def test_isotonic_tab_load_moves_labels(page, page_log, voila_app_url):
    open_lab(page, voila_app_url)
    isotonic = page.locator(".ml-lab-isotonic")
    expect(isotonic.locator(".ml-fig-force-length svg.svg-figure")).to_be_hidden()
    # the isotonic lab is built when its tab is first chosen: a placeholder until then
    expect(page.locator(".ml-lab-placeholder")).to_have_count(5)  # every tab but the first

    page.locator(".widget-tab .lm-TabBar-tab", has_text=re.compile("isotonic", re.I)).click()
    expect_figures_drawn(isotonic)
    figure = isotonic.locator(".ml-fig-force-length")
    labels = equilibrium_labels(figure)

    load = slider_handle(isotonic, "ml-load")
    key = move_slider(load)

    after = keep_pressing_until_changed(load, key, lambda: equilibrium_labels(figure), labels,
                                        timeout_s=LABEL_TIMEOUT_S,
                                        what="the isotonic equilibrium labels")
    assert labels or after, "no equilibrium labels on the isotonic force-length figure"
    assert page_log.page_errors == []
    expect_no_violations(page, "the app's isotonic tab")


def test_quick_release_tab_shows_the_step_and_follows_its_slider(page, page_log, voila_app_url):
    """The fourth experiment's lab, built from its description alone: its figures drawn, the
    step and the speed in the status line, a release-time key press redrawing the run."""
    open_lab(page, voila_app_url)
    page.locator(".widget-tab .lm-TabBar-tab", has_text=re.compile("quick release", re.I)).click()
    lab = page.locator(".ml-lab-quick_release")
    expect_figures_drawn(lab)
    status = lab.locator(".ml-status")
    expect(status).to_contain_text("Measured: the step in total length at the release")
    expect(status).to_contain_text(re.compile(r"= 7\.2\d* mm"))
    time_figure = lab.locator(".ml-fig-time")
    before = line_paths(time_figure)
    release = slider_handle(lab, "ml-release-time")
    key = move_slider(release)
    keep_pressing_until_changed(release, key, lambda: line_paths(time_figure), before,
                                timeout_s=LABEL_TIMEOUT_S, what="the quick release's run")
    page.screenshot(path=str(ARTIFACTS / "quick-release-lab.png"), full_page=True)
    assert page_log.page_errors == []
    expect_no_violations(page, "the app's quick release tab")
