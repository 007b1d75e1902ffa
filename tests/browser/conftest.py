"""Fixtures of the browser tests: real Voila / JupyterLab servers and a headless Chromium.

* Every test in tests/browser gets the ``browser`` marker (``pytest -m "not browser"`` skips
  them all).
* No Chromium (or no playwright package): the tests are skipped when the environment variable
  CI is unset, and fail when CI is set, so CI never skips them silently.
* Each test gets a fresh browser context and page; console errors and uncaught page errors are
  collected in ``page_log``; at the end of every test (passed or failed) a full-page screenshot
  and the page's console log are written to test-artifacts/ (server logs go there too).
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

import pytest
from browser_harness import (
    APP_NOTEBOOK,
    ARTIFACTS,
    NOTEBOOKS,
    REPO,
    TRIVIAL_NOTEBOOK,
    VIEWPORT,
    VOILA_PREHEAT_ARGS,
    chromium_missing_reason,
    is_benign_console_error,
    isolated_jupyter_env,
    jupyterlab_server,
    launch_chromium,
    voila_server,
)

HERE = Path(__file__).resolve().parent
#: The outcome maps' cells per side in the servers' kernels (coarse, fine): a map of the app's
#: 50 × 50 and 100 × 100 takes seconds until the vectorised sweep lands (test_outcome_map.py).
MAP_CELLS_ENV, MAP_CELLS = "MUSCLELAB_MAP_CELLS", "8,12"

# Default timeout of every Playwright action and expect() in these tests. A Voila page load
# takes 1-3 s here (kernel start and notebook run, or a pre-heated kernel's result); a loaded
# 2-core runner, or a load that has to wait for the kernel pool to refill, is much slower.
UI_TIMEOUT_MS = 45_000
# Closing a page runs its beforeunload handler (Voila's kernel-shutdown beacon).
PAGE_CLOSE_TIMEOUT_MS = 10_000


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        if HERE in item.path.resolve().parents:
            item.add_marker(pytest.mark.browser)


@pytest.hookimpl(wrapper=True, tryfirst=True)
def pytest_runtest_makereport(item: pytest.Item, call: pytest.CallInfo):
    """Remember each phase's report on the item, so the artifact log can state the outcome."""
    report = yield
    setattr(item, f"_ml_report_{report.when}", report)
    return report


def _require_browser_stack() -> None:
    reason = chromium_missing_reason()
    if reason is None:
        return
    if "CI" in os.environ:
        pytest.fail(f"{reason}; CI is set, so the browser tests must run", pytrace=False)
    pytest.skip(f"{reason} (with CI set this is a failure)")


# --------------------------------------------------------------------------------------------
# Servers (session-scoped, started on first use)
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def jupyter_env(tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    env = isolated_jupyter_env(tmp_path_factory.mktemp("jupyter"))
    # small outcome maps (musclelab/ui/outcome_grid.py: CELLS_ENV), unless the caller says
    env.setdefault(MAP_CELLS_ENV, MAP_CELLS)
    return env


def _require_notebook(path: Path) -> None:
    if not path.is_file():
        pytest.fail(f"{path.relative_to(path.parents[1])} does not exist", pytrace=False)


@pytest.fixture(scope="session")
def voila_app_url(jupyter_env: dict[str, str]) -> Iterator[str]:
    """The real app (notebooks/app.ipynb) in Voila, with the kernel pre-heating of `make app`
    and, like it, started in the repository's root (so with its voila.json). Tracebacks are
    shown on this test server only, so that an exception in a cell shows up as "Traceback"
    text the tests look for."""
    _require_browser_stack()
    _require_notebook(APP_NOTEBOOK)
    with voila_server(
        APP_NOTEBOOK, env=jupyter_env, log_path=ARTIFACTS / "voila-app.log",
        show_tracebacks=True, extra_args=VOILA_PREHEAT_ARGS, cwd=REPO,
    ) as url:
        yield url


@pytest.fixture(scope="session")
def voila_trivial_url(jupyter_env: dict[str, str]) -> Iterator[str]:
    """The one-slider bqplot notebook of the benchmark: proves the stack without the app."""
    _require_browser_stack()
    with voila_server(
        TRIVIAL_NOTEBOOK, env=jupyter_env, log_path=ARTIFACTS / "voila-trivial.log",
        show_tracebacks=True,
    ) as url:
        yield url


@pytest.fixture(scope="session")
def jupyterlab_url(
    jupyter_env: dict[str, str], tmp_path_factory: pytest.TempPathFactory
) -> Iterator[str]:
    """A real JupyterLab rooted at notebooks/ that writes nothing there (no autosave,
    checkpoints in a temp dir)."""
    _require_browser_stack()
    with jupyterlab_server(
        NOTEBOOKS, env=jupyter_env, log_path=ARTIFACTS / "jupyterlab.log",
        checkpoint_dir=tmp_path_factory.mktemp("checkpoints"),
    ) as url:
        yield url


# --------------------------------------------------------------------------------------------
# Browser and pages
# --------------------------------------------------------------------------------------------


@pytest.fixture(scope="session")
def browser():
    _require_browser_stack()
    from playwright.sync_api import expect, sync_playwright

    expect.set_options(timeout=UI_TIMEOUT_MS)
    with sync_playwright() as playwright:
        chromium = launch_chromium(playwright)
        try:
            yield chromium
        finally:
            chromium.close()


@dataclass
class PageLog:
    """What a page reported: console errors (minus the benign ones), uncaught page errors, and
    every console line for the artifact log."""

    errors: list[str] = field(default_factory=list)
    page_errors: list[str] = field(default_factory=list)
    ignored: list[str] = field(default_factory=list)
    lines: list[str] = field(default_factory=list)

    def on_console(self, msg) -> None:
        url = (msg.location or {}).get("url", "")
        line = f"[{msg.type}] {msg.text}" + (f"  ({url})" if url else "")
        self.lines.append(line)
        if msg.type != "error":
            return
        if is_benign_console_error(msg.text, url):
            self.ignored.append(line)
        else:
            self.errors.append(line)

    def on_page_error(self, error) -> None:
        self.page_errors.append(str(error))
        self.lines.append(f"[pageerror] {error}")


@pytest.fixture
def page_log() -> PageLog:
    return PageLog()


def _artifact_stem(item: pytest.Item) -> str:
    return re.sub(r"[^A-Za-z0-9_.-]+", "_", f"{item.path.stem}__{item.name}")


@pytest.fixture
def page(browser, page_log: PageLog, request: pytest.FixtureRequest):
    """A fresh context and page; screenshot + console log into test-artifacts/ at the end."""
    context = browser.new_context(viewport=VIEWPORT)
    context.set_default_timeout(UI_TIMEOUT_MS)
    page = context.new_page()
    page.on("console", page_log.on_console)
    page.on("pageerror", page_log.on_page_error)
    # Accept "leave this page?" prompts so that closing with run_before_unload really closes
    # (JupyterLab asks when a notebook is modified); other dialogs are dismissed, as by default.
    page.on("dialog", lambda d: d.accept() if d.type == "beforeunload" else d.dismiss())
    try:
        yield page
    finally:
        _save_artifacts(request.node, page, page_log)
        try:
            # run_before_unload fires Voila's kernel-shutdown beacon, freeing the page's kernel
            with page.expect_event("close", timeout=PAGE_CLOSE_TIMEOUT_MS):
                page.close(run_before_unload=True)
        finally:
            context.close()


def _save_artifacts(item: pytest.Item, page, page_log: PageLog) -> None:
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    report = getattr(item, "_ml_report_call", None)
    outcome = report.outcome if report is not None else "error"
    stem = _artifact_stem(item)
    log = [f"outcome: {outcome}", f"url: {page.url}", *page_log.lines]
    (ARTIFACTS / f"{stem}.console.txt").write_text("\n".join(log) + "\n")
    try:
        page.screenshot(path=str(ARTIFACTS / f"{stem}.png"), full_page=True)
    except Exception as exc:  # a crashed page must not hide the test's own failure
        (ARTIFACTS / f"{stem}.screenshot-failed.txt").write_text(f"{exc!r}\n")
