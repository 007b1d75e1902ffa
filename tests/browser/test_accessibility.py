"""The app from the keyboard alone, in a real Voila and Chromium (musclelab/ui/access.py): the
Tab key reaches a slider of the generic lab, whose handle then shows a visible focus ring and
says its name; the arrow keys move it, the figures are redrawn and the status line, a polite
live region, gets the new words; axe-core (WCAG 2 A/AA) finds no violation on the generic tab.
(The other tabs are checked by the tests that open them: test_voila_app.py and
test_voila_comparison.py.)"""

import re

from axe_check import expect_no_violations
from browser_harness import (
    expect_figures_drawn,
    keep_pressing_until_changed,
    line_paths,
    open_lab,
    slider_value,
)
from playwright.sync_api import expect
from test_voila_app import LABEL_TIMEOUT_S

TAB = re.compile("generic", re.IGNORECASE)
LAB = ".ml-lab-generic"
#: Tab presses allowed to get from the lab's first line to its first slider (the activation
#: buttons, checkboxes and readouts come before some sliders; the first is a few presses away).
MAX_TABS = 12

#: What is focused: its classes, aria-label, its slider's description (the visible label),
#: whether it matches :focus-visible, and the computed outline and box-shadow that show it.
FOCUSED_JS = """() => {
  const el = document.activeElement;
  const s = getComputedStyle(el);
  const slider = el.closest('.widget-slider');
  const label = slider && slider.querySelector(':scope > .widget-label');
  return {cls: el.className || '', label: el.getAttribute('aria-label'),
          description: label ? label.textContent.trim() : '',
          inLab: !!el.closest('""" + LAB + """'), visible: el.matches(':focus-visible'),
          outline: s.outlineStyle === 'none' ? 0 : parseFloat(s.outlineWidth),
          shadow: s.boxShadow};
}"""


def _focus_first_slider(page, lab) -> dict:
    """Press Tab from the lab's first line until a slider handle of the lab has the focus."""
    lab.locator(".ml-controls .widget-html").first.click()  # sets where Tab starts from
    for _ in range(MAX_TABS):
        page.keyboard.press("Tab")
        focused = page.evaluate(FOCUSED_JS)
        if focused["inLab"] and "noUi-handle" in focused["cls"]:
            return focused
    raise AssertionError(f"{MAX_TABS} presses of Tab did not reach a slider of the generic "
                         f"lab; focus on {focused}")


def test_a_slider_is_reached_and_moved_with_the_keyboard(page, page_log, voila_app_url):
    open_lab(page, voila_app_url)
    page.locator(".widget-tab .lm-TabBar-tab", has_text=TAB).click()
    lab = page.locator(LAB)
    expect_figures_drawn(lab)

    focused = _focus_first_slider(page, lab)
    handle = lab.locator(".noUi-handle:focus")
    description = focused["description"]
    assert description and focused["label"] == description, focused
    assert focused["visible"], f"the focused slider does not match :focus-visible: {focused}"
    assert focused["outline"] >= 2 or focused["shadow"] not in ("", "none"), (
        f"no visible focus indicator (outline or box-shadow) on the slider: {focused}")

    status = lab.locator(".ml-status [role='status'][aria-live='polite']")
    expect(status).to_have_count(1)
    words = status.inner_text()
    figure = lab.locator(".ml-fig-time")
    before = line_paths(figure)
    lo, hi = (float(handle.get_attribute(a)) for a in ("aria-valuemin", "aria-valuemax"))
    key = "ArrowLeft" if hi - slider_value(handle) < 0.1 * (hi - lo) else "ArrowRight"
    start = slider_value(handle)
    page.keyboard.press(key)
    keep_pressing_until_changed(handle, key, lambda: line_paths(figure), before,
                                timeout_s=LABEL_TIMEOUT_S, what="the generic lab's time plot")
    assert slider_value(handle) != start
    expect(status).not_to_have_text(words)
    assert page.evaluate(FOCUSED_JS)["label"] == description, "the focus left the slider"

    expect_no_violations(page, "the app's generic tab")
    assert page_log.page_errors == []
