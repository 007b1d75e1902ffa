"""The offline site (musclelab/site, `make html`) in Chromium: every page opened from file://
with every request that is not file:// refused, as on a machine without network.

Each page must load without a console error, a page error, a refused or a failed request; every
figure the page's stored widget state holds must be drawn (a bqplot SVG with a plot area of
positive size and lines with data), each tab of the app in turn; the equations must be
typeset by MathJax (and none left as TeX); printing must swap the live widgets for the static
figures, one per figure; axe-core (WCAG 2 A/AA, axe_check.py) must find no violation, on every
tab of a page with tabs.
"""

from __future__ import annotations

import re

import nbformat
import pytest
from axe_check import expect_no_violations
from browser_harness import expect_plot_area, line_paths
from site_pages import REPO, figure_ids, site_model_source, widget_state

NOTEBOOKS = {p.stem: p for p in sorted((REPO / "notebooks").glob("*.ipynb"))}
PAGES = ["index", *NOTEBOOKS, "model", "api"]
#: A line of a drawn figure: a path with at least a few points ("M x,y L x,y ...").
MIN_PATH_CHARS = 20


def _offline(page) -> tuple[list[str], list[str]]:
    """Refuse every request that is not for a file; returns the refused and failed URLs."""
    refused, failed = [], []

    def route(route):
        url = route.request.url
        if url.startswith("file://"):
            route.continue_()
        else:
            refused.append(url)
            route.abort()

    page.context.route("**/*", route)
    page.on("requestfailed", lambda r: failed.append(f"{r.url}: {r.failure}"))
    return refused, failed


#: True once a bqplot figure has drawn at least two lines with data (its marks are added
#: after its axes, one promise each).
LINES_DRAWN_JS = (f"fig => [...fig.querySelectorAll('svg.svg-figure path.line')]"
                  f".filter(p => (p.getAttribute('d') || '').length >= {MIN_PATH_CHARS})"
                  f".length >= 2")


def _check_drawn(page, figure) -> None:
    """A bqplot figure on screen: laid out with a plot area of positive size, lines with data."""
    expect_plot_area(figure)
    page.wait_for_function(LINES_DRAWN_JS, arg=figure.element_handle())
    box = figure.bounding_box()
    assert box and box["width"] > 100 and box["height"] > 100, box
    paths = line_paths(figure)
    assert sum(len(d) >= MIN_PATH_CHARS for d in paths) >= 2, paths


def _check_figures(page, count: int) -> None:
    """Every one of the ``count`` figures of the page is drawn: those shown, and those of the
    other tabs once their tab is chosen."""
    from playwright.sync_api import expect

    figures = page.locator(".bqplot.figure")
    expect(figures).to_have_count(count)
    tabs = page.locator(".lm-TabBar-tab")
    seen = 0
    for i in range(max(tabs.count(), 1)):
        if tabs.count():
            tabs.nth(i).click()
            expect(tabs.nth(i)).to_have_class(re.compile("lm-mod-current"))
        shown = [figures.nth(k) for k in range(count) if figures.nth(k).is_visible()]
        assert shown, f"tab {i}: no figure shown"
        for figure in shown:
            _check_drawn(page, figure)
        seen += len(shown)
    assert seen == count, f"{seen} figures shown of the {count} the page holds"


def _check_accessible(page, name: str) -> None:
    """No axe-core violation on the page, nor on any other tab of it."""
    from playwright.sync_api import expect

    expect_no_violations(page, f"{name}.html")
    tabs = page.locator(".lm-TabBar-tab")
    for i in range(tabs.count()):
        if "lm-mod-current" in (tabs.nth(i).get_attribute("class") or ""):
            continue
        tabs.nth(i).click()
        expect(tabs.nth(i)).to_have_class(re.compile("lm-mod-current"))
        expect_no_violations(page, f"{name}.html, tab {tabs.nth(i).inner_text()!r}")


def _has_math(name: str) -> bool:
    """Whether the page's source writes equations ($...$)."""
    if name in NOTEBOOKS:
        nb = nbformat.read(NOTEBOOKS[name], as_version=4)
        return any("$" in c.source for c in nb.cells if c.cell_type == "markdown")
    return name == "model" and "$" in site_model_source().read_text(encoding="utf-8")


def _check_math(page) -> None:
    count = page.evaluate("() => MathJax.startup.promise.then("
                          "() => document.querySelectorAll('mjx-container').length)")
    assert count > 0, "no equation typeset"
    assert page.locator("mjx-merror").count() == 0, "MathJax could not read an equation"
    # the page's text without the typeset equations and without code (which may show "$")
    text = page.evaluate("() => { const main = document.querySelector('main').cloneNode(true);"
                         " main.querySelectorAll('mjx-container, code, pre, script, style')"
                         ".forEach(e => e.remove()); return main.textContent; }")
    for tex in ("$", "\\frac", "^{", "_{"):
        assert tex not in text, f"TeX left on the page: {tex!r}"


def _check_print(page, count: int) -> None:
    page.emulate_media(media="print")
    try:
        static = page.locator("svg.ml-static-figure")
        assert static.count() == count
        for i in range(count):
            box = static.nth(i).bounding_box()
            assert box and box["width"] > 200 and box["height"] > 100, box
            assert static.nth(i).locator("path.line").count() >= 2
        live = page.locator(".ml-widget-output > .jupyter-widgets")
        assert live.count() > 0 and not any(live.nth(i).is_visible()
                                            for i in range(live.count()))
    finally:
        page.emulate_media(media="screen")
    assert not page.locator("svg.ml-static-figure").first.is_visible()


@pytest.mark.parametrize("name", PAGES)
def test_the_page_works_from_disk_without_a_network(exported_site, page, page_log, name):
    refused, failed = _offline(page)
    path = exported_site.out / f"{name}.html"
    text = path.read_text(encoding="utf-8")
    page.goto(path.as_uri())
    state = widget_state(text)
    if state is not None:
        count = len(figure_ids(state))
        assert count >= 3
        _check_figures(page, count)
        _check_print(page, count)
    if _has_math(name):
        assert "MathJax-script" in text
        _check_math(page)
    assert (name in ("model", "index", "api")) == (state is None)
    _check_accessible(page, name)
    page.wait_for_timeout(300)  # late console messages (fonts, deferred redraws)
    assert not refused, f"requests to the network: {refused}"
    assert not failed, f"failed requests: {failed}"
    assert not page_log.page_errors, page_log.page_errors
    assert not page_log.errors and not page_log.ignored, page_log.errors + page_log.ignored
