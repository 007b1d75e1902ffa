"""The quick-release tab's force–velocity section in the real app (Voila, Chromium): folded
and empty until its header is clicked, then Hill's curve recreated, its figure
(``ml-fig-force-velocity``) drawn with its lines and its caption in words; axe-core finds no
violation on the page with it open. One page load."""

import re

from axe_check import expect_no_violations
from browser_harness import ARTIFACTS, expect_figures_drawn, expect_plot_area, open_lab
from playwright.sync_api import expect

# Opening the section runs 100 quick releases in the kernel (~0.2 s here); a loaded 2-core
# runner takes many times that.
OPEN_TIMEOUT_MS = 60_000


def test_the_force_velocity_section_draws_hills_curve_when_opened(page, page_log,
                                                                  voila_app_url):
    open_lab(page, voila_app_url)
    page.locator(".widget-tab .lm-TabBar-tab", has_text=re.compile("quick release", re.I)).click()
    lab = page.locator(".ml-lab-quick_release")
    expect_figures_drawn(lab)
    section = lab.locator(".ml-force-velocity")
    expect(section).to_be_visible()
    # folded, and nothing built inside it yet
    expect(lab.locator(".ml-fig-force-velocity")).to_have_count(0)
    section.locator(".jupyter-widget-Collapse-header").first.click()
    figure = lab.locator(".ml-fig-force-velocity")
    expect(figure.locator("svg.svg-figure")).to_be_visible(timeout=OPEN_TIMEOUT_MS)
    expect_plot_area(figure)
    expect(figure.locator("svg.svg-figure path.line").first).to_be_attached()
    expect(figure).to_contain_text("Force–velocity")
    expect(figure).to_contain_text("load F [N]")
    caption = lab.locator(".ml-fv-caption")
    expect(caption).to_contain_text("φ·fL = 1.000", timeout=OPEN_TIMEOUT_MS)
    expect(caption).to_contain_text("Hill's hyperbola")
    figure.scroll_into_view_if_needed()
    page.screenshot(path=str(ARTIFACTS / "quick-release-force-velocity.png"), full_page=True)
    assert page_log.page_errors == []
    expect(page.locator("body")).not_to_contain_text("Traceback")
    expect_no_violations(page, "the quick release tab with its force–velocity section open")
