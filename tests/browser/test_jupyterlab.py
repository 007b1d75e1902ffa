"""The tutorial route: a notebook of notebooks/ opened in a real JupyterLab, all cells run from
the Run menu, and the dashboard figure renders in the notebook without any error output.

axe-core (WCAG 2 A/AA, axe_check.py) then checks what the project puts on the page: the
tutorial's rendered text (its markdown cells) and every cell's outputs (the lab's widgets and
figures). JupyterLab's own chrome is left out of the check: JupyterLab 4 has violations of its
own there (toolbar buttons with ``aria-pressed`` on a role that does not allow it, the code
editors and the heading-collapse buttons without a name, the notebook's windowed list with
children of the wrong role), which this project cannot change."""

import re

import pytest
from axe_check import expect_no_violations
from browser_harness import NOTEBOOKS
from playwright.sync_api import expect

NOTEBOOK = "01-isometric.ipynb"
# JupyterLab's first load plus a kernel start: ~5 s here; allow for a cold, loaded CI runner.
KERNEL_READY_TIMEOUT_MS = 90_000
# Running every cell of a tutorial (imports, solves, figures).
RUN_ALL_TIMEOUT_MS = 90_000
# Error outputs of a cell (tracebacks, and anything on stderr) use this MIME type.
STDERR_MIME = "application/vnd.jupyter.stderr"
# What of the page axe-core checks: the notebook's rendered markdown and its cells' outputs.
PROJECT_CONTENT = (".jp-NotebookPanel .jp-RenderedMarkdown", ".jp-NotebookPanel .jp-OutputArea")


def test_tutorial_runs_in_jupyterlab(page, page_log, jupyterlab_url):
    path = NOTEBOOKS / NOTEBOOK
    if not path.is_file():
        pytest.fail(f"notebooks/{NOTEBOOK} does not exist", pytrace=False)
    on_disk = path.read_bytes()

    page.goto(f"{jupyterlab_url}lab/tree/{NOTEBOOK}")
    panel = page.locator(".jp-NotebookPanel")
    # The status bar reads "No Kernel | Initializing", "Python 3 (ipykernel) | Connecting", ...
    # and "<kernel> | Idle" once the kernel is connected. (The toolbar's execution indicator
    # is no use here: it says "idle" before any kernel exists, and Run All then runs nothing.)
    kernel_idle = page.locator(
        ".jp-StatusBar-TextItem", has_text=re.compile(r"^(?!No Kernel).+ \| Idle$")
    )
    expect(kernel_idle).to_be_visible(timeout=KERNEL_READY_TIMEOUT_MS)

    page.locator(".lm-MenuBar-item", has_text=re.compile(r"^Run$")).click()
    page.locator('.lm-Menu-item[data-command="runmenu:run-all"]').click()  # "Run All Cells"

    figure = panel.locator(".ml-fig-force-length svg.svg-figure").first
    expect(figure).to_be_attached(timeout=RUN_ALL_TIMEOUT_MS)
    figure.scroll_into_view_if_needed()
    expect(figure).to_be_visible()
    # Every cell ran: none is queued or running ("[*]:") any more, and the kernel is idle.
    expect(panel.locator(".jp-InputPrompt", has_text="[*]")).to_have_count(
        0, timeout=RUN_ALL_TIMEOUT_MS
    )
    expect(kernel_idle).to_be_visible()

    outputs = panel.locator(".jp-OutputArea-output").all_inner_texts()
    assert not [t for t in outputs if "Traceback" in t or "Error displaying widget" in t]
    errors = panel.locator(f'.jp-OutputArea-output[data-mime-type="{STDERR_MIME}"]')
    assert not [t for t in errors.all_inner_texts() if "Error" in t]
    assert page_log.page_errors == []
    assert path.read_bytes() == on_disk, "JupyterLab wrote to the notebook"

    for selector in PROJECT_CONTENT:
        assert page.locator(selector).count() > 0, f"nothing to check: no {selector}"
    expect_no_violations(page, f"{NOTEBOOK} in JupyterLab (its text and outputs)",
                         {"include": list(PROJECT_CONTENT)})
