"""The stack without the app: Voila + ipywidgets + bqplot in Chromium, on the benchmark's
one-slider notebook (benchmarks/trivial_bqplot.ipynb). When this fails, the harness or the
environment is broken, not musclelab."""

from browser_harness import line_paths, move_slider, slider_handle, wait_for_change
from playwright.sync_api import expect

# A redraw takes ~50 ms here; allow for a loaded CI runner.
REDRAW_TIMEOUT_S = 20.0


def test_slider_redraws_line(page, page_log, voila_trivial_url):
    page.goto(voila_trivial_url)
    figure = page.locator(".ml-fig-force-length")
    expect(figure.locator("svg.svg-figure path.line")).to_have_count(1)
    expect(figure).to_be_visible()
    before = line_paths(figure)
    assert before and before[0], "the line has no path data"

    move_slider(slider_handle(page, "ml-total-length"), up="ArrowRight", down="ArrowLeft")
    wait_for_change(lambda: line_paths(figure), before, timeout_s=REDRAW_TIMEOUT_S,
                    what="the line's path")

    assert page_log.errors == []
    assert page_log.page_errors == []
