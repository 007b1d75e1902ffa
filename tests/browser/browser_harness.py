"""Shared machinery of the browser tests (conftest.py) and of benchmarks/bench_ui.py.

Real servers, real browser: a Voila or JupyterLab server runs in its own process group on a
free port with throw-away Jupyter config/data/runtime dirs (nothing leaks in from the user's
home, nothing is written there), and Playwright drives the Debian Chromium at /usr/bin/chromium
(Playwright's own browser downloads are never used).

The DOM facts used below were checked against bqplot 0.13.1 and ipywidgets 8.1.9:
  * a FloatSlider root div carries the widget's CSS classes; its keyboard target is the
    ``.noUi-handle`` (role="slider", with aria-valuenow / aria-valuemin / aria-valuemax);
  * a bqplot Figure root div (classes on it) holds ``svg.svg-background`` (axes) and
    ``svg.svg-figure`` (marks): a Lines mark draws ``path.line`` elements, a Label mark draws
    ``text.label`` elements and a Scatter writes its points' names in ``text.dot_text``.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time
import urllib.error
import urllib.request
from collections.abc import Iterator
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
NOTEBOOKS = REPO / "notebooks"
APP_NOTEBOOK = NOTEBOOKS / "app.ipynb"
TRIVIAL_NOTEBOOK = REPO / "benchmarks" / "trivial_bqplot.ipynb"
ARTIFACTS = REPO / "test-artifacts"  # gitignored; screenshots, page logs and server logs

CHROMIUM = Path(os.environ.get("MUSCLELAB_CHROMIUM", "/usr/bin/chromium"))
CHROMIUM_ARGS = [
    "--no-sandbox",  # CI runs as root in a container
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    # Offline and deterministic: every host name fails to resolve, so the pages behave the same
    # with or without internet. Only Voila's template pulls something from outside (Font Awesome
    # CSS from cdn.jsdelivr.net); see is_benign_console_error. The rule would also swallow the IP
    # literal 127.0.0.1, hence the exclusion.
    "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
]
VIEWPORT = {"width": 1400, "height": 1000}  # large enough for a lab's three figures

LOCALHOST = "127.0.0.1"
# Cold start of voila / jupyter lab (imports, extension discovery) takes 2-10 s here; a loaded
# 2-core CI runner can be several times slower.
SERVER_START_TIMEOUT_S = 90.0
# Voila answers SIGTERM by shutting its kernels down, which takes a few seconds; after that the
# whole process group is killed.
SERVER_STOP_TIMEOUT_S = 15.0
SERVER_POLL_INTERVAL_S = 0.2


# --------------------------------------------------------------------------------------------
# Servers
# --------------------------------------------------------------------------------------------


def free_port() -> int:
    """A TCP port that was free a moment ago (the servers run with port_retries=0, so a race
    shows up as a clear start failure instead of a server silently listening elsewhere)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as sock:
        sock.bind((LOCALHOST, 0))
        return sock.getsockname()[1]


def isolated_jupyter_env(base: Path) -> dict[str, str]:
    """Environment for a server with throw-away Jupyter dirs under ``base``.

    The venv's own share/jupyter (kernelspec python3, the widget and bqplot lab extensions, the
    Voila templates) is still found through sys.prefix; the user's ~/.jupyter, ~/.local/share/
    jupyter and ~/.ipython are not. JupyterLab additionally gets user settings that keep it from
    writing to the notebooks (no autosave), from fetching news, and from virtualising cells.
    """
    dirs = {name: base / name for name in ("config", "data", "runtime", "ipython")}
    for path in dirs.values():
        path.mkdir(parents=True, exist_ok=True)
    settings = dirs["config"] / "lab" / "user-settings" / "@jupyterlab"
    _write_json(
        settings / "docmanager-extension" / "plugin.jupyterlab-settings", {"autosave": False}
    )
    _write_json(
        settings / "apputils-extension" / "notification.jupyterlab-settings",
        {"fetchNews": "false", "checkForUpdates": False},
    )
    # Render every cell, also those scrolled out of view (the default "contentVisibility" skips
    # their layout, which makes their outputs look invisible to Playwright).
    _write_json(
        settings / "notebook-extension" / "tracker.jupyterlab-settings", {"windowingMode": "none"}
    )
    env = {
        key: value
        for key, value in os.environ.items()
        # extra search paths and settings dirs of the calling shell would defeat the isolation
        if key not in {"JUPYTER_PATH", "JUPYTER_CONFIG_PATH", "JUPYTERLAB_SETTINGS_DIR",
                       "JUPYTERLAB_WORKSPACES_DIR", "IPYTHONDIR"}
    }
    env.update(
        JUPYTER_CONFIG_DIR=str(dirs["config"]),
        JUPYTER_DATA_DIR=str(dirs["data"]),
        JUPYTER_RUNTIME_DIR=str(dirs["runtime"]),
        IPYTHONDIR=str(dirs["ipython"]),
        JUPYTER_PREFER_ENV_PATH="1",  # the venv's share/jupyter before any system-wide one
        JUPYTER_PLATFORM_DIRS="1",  # silences jupyter_core's migration warning
        PYDEVD_DISABLE_FILE_VALIDATION="1",  # silences the kernel's debugger warning
        PYTHONUNBUFFERED="1",  # server logs in order, even if the server is killed
    )
    return env


def _write_json(path: Path, data: object) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(data, indent=1))


# The kernel pre-heating of `make app` (Makefile VOILA_FLAGS): Voila keeps one kernel that has
# already executed the notebook, so a page load only has to fetch the result. The pool refills
# in the background after each load.
VOILA_PREHEAT_ARGS = ("--VoilaConfiguration.preheat_kernel=True",
                      "--VoilaConfiguration.default_pool_size=1")


def voila_command(
    notebook: Path, port: int, *, show_tracebacks: bool, extra_args: tuple[str, ...] = ()
) -> list[str]:
    return [
        sys.executable, "-m", "voila", str(notebook),
        "--no-browser",
        f"--port={port}",
        f"--Voila.ip={LOCALHOST}",
        "--Voila.port_retries=0",
        f"--VoilaConfiguration.show_tracebacks={show_tracebacks}",
        # Voila 0.5.13 shuts a page's kernel down with a sendBeacon POST on beforeunload, but the
        # POST lacks the _xsrf field and gets a 403 (voila-dashboards/voila#1458), so every page
        # load would leave an idle kernel behind. This localhost server, which lives for one test
        # session, skips the XSRF check so that closing a page frees its kernel.
        "--Voila.tornado_settings=disable_check_xsrf=True",
        *extra_args,
    ]


def jupyterlab_command(
    root_dir: Path, port: int, checkpoint_dir: Path, python: str = sys.executable
) -> list[str]:
    """``jupyter lab`` of the environment whose interpreter is ``python`` (default: this one)."""
    cmd = [
        python, "-m", "jupyterlab",
        "--no-browser",
        f"--port={port}",
        f"--ServerApp.ip={LOCALHOST}",
        "--ServerApp.port_retries=0",
        # no token, no password (jupyter_server 2 names of ServerApp.token / .password)
        "--IdentityProvider.token=",
        "--PasswordIdentityProvider.hashed_password=",
        f"--ServerApp.root_dir={root_dir}",
        "--ServerApp.terminals_enabled=False",
        # JupyterLab checkpoints a notebook when it opens it; an absolute checkpoint dir keeps
        # the .ipynb_checkpoints/ out of the served directory.
        f"--FileCheckpoints.checkpoint_dir={checkpoint_dir}",
        "--LabApp.news_url=None",
        "--LabApp.check_for_updates_class=jupyterlab.handlers.announcements.NeverCheckForUpdate",
    ]
    if os.geteuid() == 0:
        cmd.append("--allow-root")  # CI containers run as root; jupyter server refuses otherwise
    return cmd


@contextlib.contextmanager
def running_server(
    cmd: list[str], probe_url: str, *, env: dict[str, str], cwd: Path, log_path: Path
) -> Iterator[subprocess.Popen]:
    """Run ``cmd`` in a new process group until the context exits; wait until ``probe_url``
    answers (any HTTP status counts: the point is that the server handles requests)."""
    log_path.parent.mkdir(parents=True, exist_ok=True)
    with open(log_path, "wb") as log:
        proc = subprocess.Popen(
            cmd, cwd=cwd, env=env, stdin=subprocess.DEVNULL, stdout=log,
            stderr=subprocess.STDOUT, start_new_session=True,
        )
        try:
            _wait_until_answers(proc, probe_url, log_path)
            yield proc
        finally:
            _stop_process_group(proc)


def _wait_until_answers(proc: subprocess.Popen, url: str, log_path: Path) -> None:
    deadline = time.monotonic() + SERVER_START_TIMEOUT_S
    while True:
        if proc.poll() is not None:
            raise RuntimeError(
                f"server exited with code {proc.returncode} before answering {url}:\n"
                + _tail(log_path)
            )
        try:
            with urllib.request.urlopen(url, timeout=5):
                return
        except urllib.error.HTTPError:
            return  # an HTTP error status is an answer
        except OSError:
            pass  # not listening yet
        if time.monotonic() > deadline:
            raise RuntimeError(
                f"server did not answer {url} within {SERVER_START_TIMEOUT_S:.0f} s:\n"
                + _tail(log_path)
            )
        time.sleep(SERVER_POLL_INTERVAL_S)


def _stop_process_group(proc: subprocess.Popen) -> None:
    """SIGTERM the whole group (voila/jupyter then shut their kernels down), SIGKILL what is
    left after SERVER_STOP_TIMEOUT_S."""
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGTERM)
    try:
        proc.wait(timeout=SERVER_STOP_TIMEOUT_S)
    except subprocess.TimeoutExpired:
        pass
    # Also reaps stragglers of the group (the server itself is gone by now in the normal case).
    with contextlib.suppress(ProcessLookupError):
        os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()


def _tail(path: Path, lines: int = 40) -> str:
    try:
        return "\n".join(path.read_text(errors="replace").splitlines()[-lines:])
    except OSError:
        return "(no log)"


@contextlib.contextmanager
def voila_server(
    notebook: Path,
    *,
    env: dict[str, str],
    log_path: Path,
    show_tracebacks: bool = False,
    extra_args: tuple[str, ...] = (),
    cwd: Path | None = None,
) -> Iterator[str]:
    """A Voila server for ``notebook``; yields its base URL (the page that runs the notebook).
    ``cwd``: where Voila starts (default: the notebook's folder); it reads a voila.json there."""
    if not notebook.is_file():
        raise FileNotFoundError(f"notebook not found: {notebook}")
    port = free_port()
    base = f"http://{LOCALHOST}:{port}/"
    # Probe a static URL: requesting "/" would execute the notebook in a fresh kernel.
    probe = base + "voila/static/"
    cmd = voila_command(notebook, port, show_tracebacks=show_tracebacks, extra_args=extra_args)
    with running_server(cmd, probe, env=env, cwd=cwd or notebook.parent, log_path=log_path):
        yield base


@contextlib.contextmanager
def jupyterlab_server(
    root_dir: Path, *, env: dict[str, str], log_path: Path, checkpoint_dir: Path,
    python: str = sys.executable,
) -> Iterator[str]:
    """A JupyterLab server rooted at ``root_dir``; yields its base URL. With autosave off (see
    isolated_jupyter_env) and checkpoints in ``checkpoint_dir`` it writes nothing there.
    ``python``: the interpreter of the environment to serve from (default: this one)."""
    port = free_port()
    base = f"http://{LOCALHOST}:{port}/"
    cmd = jupyterlab_command(root_dir, port, checkpoint_dir, python)
    with running_server(cmd, base + "api", env=env, cwd=root_dir, log_path=log_path):
        yield base


# --------------------------------------------------------------------------------------------
# Browser
# --------------------------------------------------------------------------------------------


def chromium_missing_reason() -> str | None:
    """Why the browser tests cannot run here, or None when they can."""
    if not CHROMIUM.exists():
        return f"Chromium not found at {CHROMIUM} (apt-get install chromium)"
    if not _playwright_importable():
        return "the playwright Python package is not installed"
    return None


def _playwright_importable() -> bool:
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return False
    return True


def launch_chromium(playwright):
    """Headless Debian Chromium through Playwright's Python API."""
    return playwright.chromium.launch(
        executable_path=str(CHROMIUM), headless=True, args=CHROMIUM_ARGS
    )


# Console errors that say nothing about the app (everything else fails test a):
#   * "Failed to load resource: net::ERR_NAME_NOT_RESOLVED" for a non-local URL: Voila's lab
#     template links Font Awesome CSS from cdn.jsdelivr.net, and CHROMIUM_ARGS make every host
#     name unresolvable (offline-deterministic). Font Awesome only provides icon glyphs.
#   * 'Error: <rect> attribute width: A negative value is not valid. ("-88")' (or height) from
#     bqplot's own script: bqplot lays out every figure when it is created, also the figures of
#     the Tab pages that are not shown (the app's isotonic and generic labs); their container
#     measures 0 px, and 0 minus the figure's margins is negative (-120 with bqplot's default
#     margins, -88 / -110 / -124 with the app's). Chromium reports the invalid SVG attribute;
#     bqplot lays the figure out again when its page is shown. The tests check that every shown
#     figure has a positive plot area (expect_plot_area), so a real layout fault still fails.
_EXTERNAL_RESOURCE = re.compile(r"^Failed to load resource: net::ERR_NAME_NOT_RESOLVED$")
_HIDDEN_FIGURE_LAYOUT = re.compile(
    r'^Error: <rect> attribute (width|height): A negative value is not valid\. \("-[0-9.]+"\)$'
)
_BQPLOT_SCRIPT = re.compile(r"/labextensions/bqplot/static/[^/]+\.js")


def is_benign_console_error(text: str, url: str) -> bool:
    """Whether a console error is one of the two known, harmless kinds listed above."""
    local = url.startswith((f"http://{LOCALHOST}:", "http://localhost:"))
    if _EXTERNAL_RESOURCE.match(text):
        return not local
    return bool(_HIDDEN_FIGURE_LAYOUT.match(text) and _BQPLOT_SCRIPT.search(url))


# --------------------------------------------------------------------------------------------
# Page queries (JavaScript run in the page; arguments are CSS selectors)
# --------------------------------------------------------------------------------------------

# The `d` attribute of every Lines path of a bqplot figure.
LINE_PATHS_JS = "fig => [...fig.querySelectorAll('svg.svg-figure path.line')]" \
    ".map(p => p.getAttribute('d') || '')"

# The texts of every Label mark and every Scatter point's name in a bqplot figure (a hidden
# name is not a text on screen).
LABEL_TEXTS_JS = "fig => [...fig.querySelectorAll('svg.svg-figure text.label, " \
    "svg.svg-figure text.dot_text')].filter(t => t.getAttribute('display') !== 'none')" \
    ".map(t => t.textContent.trim())"

# Equilibrium markers are texts that start with one capital letter followed by a colon or
# a space: "A 25.5 mm", "B: 31.8 mm" (not axis labels, not bqplot's hidden curve names "C1").
EQUILIBRIUM_LABEL = re.compile(r"^[A-Z](:|\s)")


# Before any page script: wrap WebSocket so that every message the page receives is noted in
# window.__mlMessages as {method, batch}: the widget message's method ("update", "custom",
# "echo_update", ...; "" for others) and whether it is a musclelab batch (musclelab/ui/batch.py).
# Jupyter's binary frames carry their JSON header and content as text, found here by pattern.
RECORD_MESSAGES_JS = r"""(() => {
  const Native = window.WebSocket;
  window.__mlMessages = [];
  function Recording(...args) {
    const ws = new Native(...args);
    ws.addEventListener('message', (event) => {
      const data = event.data;
      const text = typeof data === 'string' ? data
        : data instanceof ArrayBuffer ? new TextDecoder('latin1').decode(data) : '';
      const method = /"method":\s*"(\w+)"/.exec(text);
      window.__mlMessages.push({method: method ? method[1] : '',
                                batch: text.includes('"musclelab-batch"')});
    });
    return ws;
  }
  Recording.prototype = Native.prototype;
  Object.assign(Recording, {CONNECTING: 0, OPEN: 1, CLOSING: 2, CLOSED: 3});
  window.WebSocket = Recording;
})();"""


# --------------------------------------------------------------------------------------------
# Page helpers (Playwright locators in, Python values out)
# --------------------------------------------------------------------------------------------

# Polling period of wait_for_change: fine enough not to add latency, coarse enough not to load
# the page (each poll is one round trip to the page).
POLL_INTERVAL_S = 0.05
# keep_pressing_until_changed: how long one key press may take to show (one kernel round trip
# and a redraw, ~0.1 s here) before the next press, and at most how many presses. Labels are
# rounded (0.1 mm): one slider step may move an equilibrium by less than that.
PRESS_SETTLE_S = 1.0
MAX_PRESSES = 20


def slider_handle(scope, css_class: str):
    """The keyboard target of the FloatSlider with ``css_class`` inside ``scope``."""
    return scope.locator(f".widget-slider.{css_class} .noUi-handle")


def move_slider(handle, *, up: str = "PageUp", down: str = "PageDown") -> str:
    """Focus the slider handle and press ``up`` (or ``down`` when the handle sits in the top
    tenth of its range, where ``up`` might not move it); returns the key pressed."""
    lo, hi, now = (float(handle.get_attribute(a))
                   for a in ("aria-valuemin", "aria-valuemax", "aria-valuenow"))
    key = down if hi - now < 0.1 * (hi - lo) else up
    handle.focus()
    handle.press(key)
    return key


def slider_value(handle) -> float:
    return float(handle.get_attribute("aria-valuenow"))


def expect_plot_area(figure) -> None:
    """Wait until the bqplot figure is laid out with a plot area of positive size."""
    from playwright.sync_api import expect

    area = figure.locator("svg.svg-background rect.plotarea_background")
    for side in ("width", "height"):
        expect(area).to_have_attribute(side, re.compile(r"^[1-9][0-9.]*$"))


def line_paths(figure) -> list[str]:
    return figure.evaluate(LINE_PATHS_JS)


def equilibrium_labels(figure) -> list[str]:
    return [t for t in figure.evaluate(LABEL_TEXTS_JS) if EQUILIBRIUM_LABEL.match(t)]


def wait_for_change(read, before, *, timeout_s: float, what: str):
    """Poll ``read()`` until it differs from ``before``; return the new value."""
    deadline = time.monotonic() + timeout_s
    while True:
        now = read()
        if now != before:
            return now
        if time.monotonic() > deadline:
            raise AssertionError(f"{what} did not change within {timeout_s:.0f} s: {now!r}")
        time.sleep(POLL_INTERVAL_S)


def keep_pressing_until_changed(handle, key: str, read, before, *, timeout_s: float, what: str):
    """Give the last press PRESS_SETTLE_S to show, then press ``key`` on the slider ``handle``
    again, until ``read()`` differs from ``before`` (at most MAX_PRESSES more presses, then keep
    polling until ``timeout_s``); return the new value."""
    deadline = time.monotonic() + timeout_s
    presses = 0
    while True:
        settled = min(deadline, time.monotonic() + PRESS_SETTLE_S)
        while True:
            now = read()
            if now != before:
                return now
            if time.monotonic() >= settled:
                break
            time.sleep(POLL_INTERVAL_S)
        if time.monotonic() >= deadline:
            raise AssertionError(
                f"{what} did not change within {timeout_s:.0f} s and {presses} more presses of "
                f"{key} (slider at {slider_value(handle)}): {now!r}"
            )
        if presses < MAX_PRESSES:
            handle.press(key)
            presses += 1


#: CSS classes of a lab's three bqplot figures (docs/api.md).
FIGURES = ("ml-fig-force-length", "ml-fig-time", "ml-fig-speed")


def open_lab(page, url: str, experiment: str = "isometric"):
    """Load the app at ``url`` and return the lab's root once its three figures are drawn."""
    page.goto(url)
    lab = page.locator(f".ml-lab-{experiment}")
    expect_figures_drawn(lab)
    return lab


def open_tab(page, url: str, kind: str, tab, figures):
    """Load the app, choose the tab whose title matches ``tab`` (its lab, ``ml-lab-<kind>``,
    is built when first chosen) and return the lab once each of ``figures`` (CSS classes) is
    drawn."""
    from playwright.sync_api import expect

    open_lab(page, url)
    lab = page.locator(f".ml-lab-{kind}")
    expect(lab).to_have_count(0)  # built when its tab is first chosen
    page.locator(".widget-tab .lm-TabBar-tab", has_text=tab).click()
    for css_class in figures:
        figure = lab.locator(f".{css_class}")
        expect(figure.locator("svg.svg-figure")).to_be_visible()
        expect_plot_area(figure)
        # the marks are drawn after the figure's frame: wait for a drawn line
        expect(figure.locator("svg.svg-figure path.line").first).to_be_attached()
    return lab


def expect_figures_drawn(lab) -> None:
    from playwright.sync_api import expect

    for css_class in FIGURES:
        figure = lab.locator(f".{css_class}")
        expect(figure.locator("svg.svg-figure")).to_be_visible()
        expect_plot_area(figure)
    # marks are drawn after the figure's frame: wait for the force-length curves themselves
    expect(lab.locator(".ml-fig-force-length svg.svg-figure path.line").first).to_be_attached()


def record_widget_messages(page) -> None:
    """From the next navigation on, note every message the page receives (RECORD_MESSAGES_JS)."""
    page.add_init_script(RECORD_MESSAGES_JS)


def widget_messages(page) -> list[dict]:
    """The messages noted so far: [{"method": ..., "batch": bool}, ...] in arrival order."""
    return page.evaluate("() => window.__mlMessages")


def messages_of_a_slider_move(page, lab, *, timeout_s: float) -> list[dict]:
    """The messages (widget_messages) a move of the lab's total-length slider brings, once the
    page's batch channel has answered (musclelab/ui/batch.py): the slider is moved until the
    equilibrium labels change, then again, and what arrives for the second move, within
    PRESS_SETTLE_S of the labels changing (the time and speed figures too), is returned.
    ``record_widget_messages(page)`` must come before the page is loaded."""
    figure = lab.locator(".ml-fig-force-length")
    total = slider_handle(lab, "ml-total-length")
    key = move_slider(total)  # the first press: the channel's answer may still be on its way
    labels = keep_pressing_until_changed(total, key, lambda: equilibrium_labels(figure),
                                         equilibrium_labels(figure), timeout_s=timeout_s,
                                         what="the equilibrium labels")
    page.wait_for_timeout(PRESS_SETTLE_S * 1000)
    before = len(widget_messages(page))
    keep_pressing_until_changed(total, key, lambda: equilibrium_labels(figure), labels,
                                timeout_s=timeout_s, what="the equilibrium labels")
    page.wait_for_timeout(PRESS_SETTLE_S * 1000)
    return widget_messages(page)[before:]
