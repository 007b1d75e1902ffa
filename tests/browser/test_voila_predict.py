"""Predict, then see (musclelab/ui/predict_panel.py) in the real app, in Voila and Chromium, in
one page load: Predict first turned on with the keyboard hides the run; a prediction typed with
the keyboard alone (Tab, typing, Space, Enter), Show me, and the answer beside it with the
distance in words; then a new setting hides the run again, a click on the force–length plane
marks the prediction, and the words give the distance to that run. The distances are checked
against the same settings run in this process, to the rounding the words show.

Selectors (docs/api.md): ``ml-predict-toggle``, ``ml-predict-length``, ``ml-predict-force``,
``ml-predict-vmax``, ``ml-predict-time``, ``ml-predict-show``, ``ml-predict-feedback``."""

import re

import pytest
from browser_harness import slider_handle, slider_value
from playwright.sync_api import expect
from test_voila_app import REDRAW_TIMEOUT_MS, open_lab

import musclelab.ui as mui
from musclelab.ui.predict import answer_of

#: The texts on screen of a figure's labels and named points (a text inside a hidden mark is
#: not on screen, whatever its own attribute says; Chromium's checkVisibility() says it is).
SHOWN_TEXTS_JS = """fig => {
  const shown = (t) => {
    for (let n = t; n && n !== fig; n = n.parentElement) {
      if (getComputedStyle(n).display === "none" || n.getAttribute("display") === "none") {
        return false;
      }
    }
    return true;
  };
  return [...fig.querySelectorAll("svg.svg-figure text.label, svg.svg-figure text.dot_text")]
    .filter(shown).map((t) => t.textContent.trim());
}"""
EQUILIBRIUM = re.compile(r"^[A-Z] \d")
ASKING = "Predict first: the run is hidden"
#: The words round lengths to 0.1 mm and times to 1 ms: a distance said is within half a unit
#: of each of the two numbers it is made of.
LENGTH_TOLERANCE_MM, TIME_TOLERANCE_S = 0.1 + 1e-9, 0.001 + 1e-12


def shown_texts(figure) -> list[str]:
    return figure.evaluate(SHOWN_TEXTS_JS)


def type_into(page, text: str) -> None:
    """Replace what the focused entry holds with ``text``, from the keyboard."""
    page.keyboard.press("Control+A")
    page.keyboard.type(text)


def focused(locator) -> bool:
    return locator.evaluate("e => e === document.activeElement")


def tab_to(page, locator, presses: int = 3) -> None:
    """Press Tab until ``locator`` has the focus (at most ``presses`` times)."""
    for _ in range(presses):
        page.keyboard.press("Tab")
        if focused(locator):
            return
    raise AssertionError(f"{presses} presses of Tab did not reach {locator}")


def distance(words: str, unit: str, sides: str) -> tuple[float, str]:
    found = re.search(rf"([\d.]+) {unit} ({sides})", words)
    assert found, f"no distance in {unit} in {words!r}"
    return float(found.group(1)), found.group(2)


@pytest.fixture(scope="module")
def here():
    """The isometric lab in this process, at the app's starting setting."""
    return mui.IsometricLab()


def test_predict_then_see_by_keyboard_and_by_a_click(page, page_log, voila_app_url, here):
    lab = open_lab(page, voila_app_url)
    plane, speed = lab.locator(".ml-fig-force-length"), lab.locator(".ml-fig-speed")
    status, feedback = lab.locator(".ml-status"), lab.locator(".ml-predict-feedback")
    expect(lab.locator(".ml-predict")).to_have_count(0)  # built only when first turned on
    assert [t for t in shown_texts(plane) if EQUILIBRIUM.match(t)]

    # --- on, from the keyboard: the run is hidden ----------------------------------------
    toggle = lab.locator(".ml-predict-toggle")
    toggle.focus()
    page.keyboard.press("Enter")
    expect(status).to_contain_text(ASKING, timeout=REDRAW_TIMEOUT_MS)
    expect(lab.locator(".ml-predict")).to_be_visible()
    assert not [t for t in shown_texts(plane) if EQUILIBRIUM.match(t)]
    expect(status).not_to_contain_text("Steady state")
    show = lab.locator("button.ml-predict-show")
    expect(show).to_be_disabled()
    # every new control has an accessible name
    expect(toggle).to_have_accessible_name(re.compile("Predict first"))
    expect(show).to_have_accessible_name(re.compile("Show me"))
    for css, name in (("ml-predict-length", "settles at LM [mm]"),
                      ("ml-predict-force", "with a force of [N]"),
                      ("ml-predict-time", "reaches −vmax at t [s]")):
        expect(lab.locator(f".{css} input")).to_have_accessible_name(name)
    for radio, name in zip(lab.locator(".ml-predict-vmax input").all(),
                           ("it reaches −vmax", "it never reaches −vmax"), strict=True):
        expect(radio).to_have_accessible_name(name)

    # --- a prediction with the keyboard alone --------------------------------------------
    length = lab.locator(".ml-predict-length input")
    page.keyboard.press("Tab")
    expect(length).to_be_focused()
    type_into(page, "30.5")
    page.keyboard.press("Tab")
    expect(lab.locator(".ml-predict-force input")).to_be_focused()
    type_into(page, "300")
    page.keyboard.press("Tab")  # into the radio group: its first answer, "it reaches -vmax"
    page.keyboard.press("Space")
    time_entry = lab.locator(".ml-predict-time input")
    expect(time_entry).to_be_enabled(timeout=REDRAW_TIMEOUT_MS)
    tab_to(page, time_entry)  # past the second answer: ipywidgets' radios are tab stops each
    type_into(page, "0.1")
    # the time typed enables "Show me" (the entry updates as it is typed): wait for it before
    # moving on, or a Tab pressed first skips the still disabled button
    expect(show).to_be_enabled(timeout=REDRAW_TIMEOUT_MS)
    tab_to(page, show)
    page.keyboard.press("Enter")

    expect(feedback).to_contain_text("You predicted 30.5 mm and 300 N",
                                     timeout=REDRAW_TIMEOUT_MS)
    words = feedback.inner_text()
    answer = answer_of(here.snapshot.result, here.snapshot.equilibria)
    mm, side = distance(words, "mm", "short|long")
    assert mm == pytest.approx(abs(30.5 - answer.muscle_length_mm), abs=LENGTH_TOLERANCE_MM)
    assert side == ("long" if 30.5 > answer.muscle_length_mm else "short")
    assert f"at {answer.equilibrium}:" in words
    seconds, when = distance(words, "s", "late|early")
    assert seconds == pytest.approx(abs(0.1 - answer.vmax_time), abs=TIME_TOLERANCE_S)
    assert when == ("late" if 0.1 > answer.vmax_time else "early")
    # the answer is on screen, the prediction still beside it
    expect(status).to_contain_text("Steady state at A")
    assert "your prediction" in shown_texts(plane)
    assert "you said 0.100 s" in shown_texts(speed)
    assert [t for t in shown_texts(plane) if EQUILIBRIUM.match(t)]

    # --- a new setting hides the run again; a click on the plane ---------------------------
    total = slider_handle(lab, "ml-total-length")
    total.focus()
    total.press("ArrowRight")
    expect(status).to_contain_text(ASKING, timeout=REDRAW_TIMEOUT_MS)
    expect(feedback).to_have_text("")
    expect(show).to_be_disabled()
    here.configure(total_length=slider_value(total))
    before = length.input_value()
    area = plane.locator("svg.svg-background rect.plotarea_background").bounding_box()
    page.mouse.click(area["x"] + 0.2 * area["width"], area["y"] + 0.25 * area["height"])
    expect(length).not_to_have_value(before, timeout=REDRAW_TIMEOUT_MS)
    expect(show).to_be_enabled()
    show.click()
    expect(feedback).to_contain_text("You predicted", timeout=REDRAW_TIMEOUT_MS)
    words = feedback.inner_text()
    predicted = re.search(r"You predicted ([\d.]+) mm and (\d+) N", words)
    assert predicted, words
    predicted_mm = float(predicted.group(1))
    assert predicted_mm == pytest.approx(float(length.input_value()), abs=0.05)
    answer = answer_of(here.snapshot.result, here.snapshot.equilibria)
    assert f"settles at {answer.muscle_length_mm:.1f} mm" in words
    mm, side = distance(words, "mm", "short|long")
    assert mm == pytest.approx(abs(predicted_mm - answer.muscle_length_mm),
                               abs=LENGTH_TOLERANCE_MM)
    assert side == ("long" if predicted_mm > answer.muscle_length_mm else "short")
    assert "your prediction" in shown_texts(plane)
    assert page_log.page_errors == []
    expect(page.locator("body")).not_to_contain_text("Traceback")
