"""musclelab.ui.access: what every lab brings to the page so that it is accessible.

No browser here: what the script does in a page (names, live region, focus ring, axe-core's
verdict) is checked by the browser tests (tests/browser/test_accessibility.py and every test
that opens a tab, a tutorial in JupyterLab or a page of the site)."""

from __future__ import annotations

import re

import anywidget
import pytest
from colour_vision import contrast_ratio

import musclelab.ui as mui
from musclelab.ui import access
from musclelab.ui.status import StatusLine

#: The backgrounds a focus ring is drawn on: white, and JupyterLab's light-theme greys of
#: tabs and accordion titles (#eeeeee) and of a pressed button (#e0e0e0).
BACKGROUNDS = ("#ffffff", "#eeeeee", "#e0e0e0")


def test_every_lab_brings_the_kernel_s_one_script():
    labs = (mui.IsometricLab(), mui.ComparisonLab())
    fronts = {id(lab.view.access) for lab in labs}
    assert len(fronts) == 1
    front = labs[0].view.access
    assert isinstance(front, anywidget.AnyWidget) and front.comm is not None
    assert access.SCRIPT in front._esm and "initialize() { musclelabAccess(document); }" in \
        front._esm
    front.close()
    assert access.front_end() is not front  # a closed one is replaced


def test_the_status_line_is_marked_as_a_live_region():
    line = StatusLine()
    assert {"ml-status", access.LIVE} <= set(line.widget._dom_classes)
    # the script makes the content of every such widget a polite live region
    assert f"'.{access.LIVE} > .widget-html-content'" in access.SCRIPT
    assert "'role', 'status'" in access.SCRIPT and "'aria-live', 'polite'" in access.SCRIPT


@pytest.mark.parametrize("background", BACKGROUNDS)
def test_the_focus_ring_stands_out_at_3_to_1(background):
    """WCAG 1.4.11: a focus indicator at 3:1 against what is next to it."""
    assert contrast_ratio(access.FOCUS_COLOUR, background) >= 3.0


def test_the_style_sheet_reaches_the_page_in_one_piece():
    """The CSS is put in the script as a JavaScript string (JSON), and the page's script runs
    it once."""
    assert '"' + access.CSS.replace("\n", "\\n").replace('"', '\\"') + '"' in access.SCRIPT
    assert re.search(r"outline: 2px solid #[0-9a-fA-F]{6} !important", access.CSS)
    script = access.page_script()
    assert script.startswith(access.SCRIPT) and script.rstrip().endswith(
        "musclelabAccess(document);")
