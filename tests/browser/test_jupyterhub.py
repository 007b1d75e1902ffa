"""The two JupyterHub recipes of docs/classroom.md, as a course runs them: a real JupyterHub
(from PyPI) with its real proxy (configurable-http-proxy from npm, deploy/package.json, which
`make test` installs into build/hub), started with the repository's deploy/jupyterhub_config.py
and nothing else but environment variables it documents. One hub serves both recipes
(MUSCLELAB_HUB_RECIPE=both): the app as the hub service musclelab (`musclelab serve`), and
per-user servers (SimpleLocalProcessSpawner: every user's server runs as the test's account,
root in CI) that open the app at their default URL. Students log in with the login form
(the dummy authenticator: any name, any password); the service lets in logged-in users only
(OAuth with the hub). The module takes 40-80 s here: the hub, the service's pool of one kernel,
and one user's server.

The hub, its proxy, the service and the users' servers are stopped at the end of the module,
also after a failure; their output is in test-artifacts/jupyterhub.log."""

from __future__ import annotations

import contextlib
import json
import os
import shlex
import sys
import time
import urllib.error
import urllib.request
from pathlib import Path

import psutil
import pytest
from browser_harness import (
    ARTIFACTS,
    LOCALHOST,
    REPO,
    expect_figures_drawn,
    free_port,
    line_paths,
    move_slider,
    running_server,
    slider_handle,
    wait_for_change,
)
from playwright.sync_api import expect

CONFIG = REPO / "deploy" / "jupyterhub_config.py"
PROXY = REPO / "build" / "hub" / "node_modules" / ".bin" / "configurable-http-proxy"
CLASS_SIZE = 1
# The hub starts its proxy and the service, and waits for the service to answer; the service
# then fills its pool (a kernel that has run the app: 2-5 s here, a loaded runner is slower).
HUB_TIMEOUT_S = 180.0
# A user's server starts (2-5 s) and renders the app in a fresh kernel (5-10 s) before the
# spawn's page moves on to it.
SPAWN_TIMEOUT_S = 180
REDRAW_TIMEOUT_S = 20.0
STOP_TIMEOUT_S = 15.0


def _require_hub_stack() -> None:
    missing = []
    try:
        import jupyterhub  # noqa: F401
    except ImportError:
        missing.append("the jupyterhub package (pip install -e '.[test]')")
    if not PROXY.is_file():
        missing.append(f"{PROXY.relative_to(REPO)} (make test installs deploy/package.json "
                       "there with npm ci)")
    if not missing:
        return
    reason = "JupyterHub's tests need " + " and ".join(missing)
    if "CI" in os.environ:
        pytest.fail(f"{reason}; CI is set, so they must run", pytrace=False)
    pytest.skip(reason)


def _get(url: str, timeout: float = 5.0) -> tuple[int, bytes]:
    try:
        with urllib.request.urlopen(url, timeout=timeout) as answer:
            return answer.status, answer.read()
    except urllib.error.HTTPError as error:
        return error.code, error.read()


def _wait_for(what: str, check, timeout_s: float, log: Path):
    deadline = time.monotonic() + timeout_s
    while True:
        with contextlib.suppress(OSError, ValueError):
            result = check()
            if result:
                return result
        if time.monotonic() > deadline:
            tail = "\n".join(log.read_text(errors="replace").splitlines()[-40:])
            raise AssertionError(f"{what} not within {timeout_s:.0f} s:\n{tail}")
        time.sleep(0.25)


def _status(hub: str) -> dict:
    """The class server's pool counts, read through the hub's proxy."""
    code, body = _get(hub + "services/musclelab/musclelab/status")
    assert code == 200, (code, body[:200])
    return json.loads(body)


@pytest.fixture(scope="module")
def hub(browser, jupyter_env, tmp_path_factory):
    """A running JupyterHub with both recipes; yields the hub's public URL (".../")."""
    _require_hub_stack()
    state = tmp_path_factory.mktemp("jupyterhub")  # the hub's database, cookie secret, pid file
    port, api_port, proxy_api_port, service_port = (free_port() for _ in range(4))
    url = f"http://{LOCALHOST}:{port}/"
    venv_bin = Path(sys.executable).parent
    env = {
        **jupyter_env,
        "MUSCLELAB_HUB_RECIPE": "both",
        "MUSCLELAB_HUB_URL": url,
        "MUSCLELAB_HUB_API_URL": f"http://{LOCALHOST}:{api_port}",
        "MUSCLELAB_PROXY_API_URL": f"http://{LOCALHOST}:{proxy_api_port}",
        "MUSCLELAB_PROXY_COMMAND": shlex.join([str(PROXY)]),
        "MUSCLELAB_HUB_AUTHENTICATOR": "dummy",
        "MUSCLELAB_COMMAND": shlex.join([sys.executable, "-m", "musclelab"]),
        "MUSCLELAB_SERVICE_PORT": str(service_port),
        "MUSCLELAB_CLASS_SIZE": str(CLASS_SIZE),
        "MUSCLELAB_HUB_SPAWNER": "simple",
        "MUSCLELAB_SINGLEUSER": shlex.join([str(venv_bin / "jupyterhub-singleuser")]),
        "MUSCLELAB_NOTEBOOK_DIR": str(REPO),
        # an editable install: the app's template is the checkout's
        "MUSCLELAB_JUPYTER_PATH": str(REPO / "musclelab" / "classroom" / "jupyter-data"),
        # the users' servers find the venv's commands and kernel as a course's would
        "PATH": f"{venv_bin}{os.pathsep}{os.environ.get('PATH', '')}",
    }
    for name in list(env):
        if name.startswith(("JUPYTERHUB_", "CONFIGPROXY_")):
            del env[name]  # nothing of an outer hub
    cmd = [sys.executable, "-m", "jupyterhub", "-f", str(CONFIG),
           # what SimpleLocalProcessSpawner calls the users' homes: in the test's temp dir
           f"--SimpleLocalProcessSpawner.home_dir_template={state / 'home' / '{username}'}",
           f"--Spawner.start_timeout={SPAWN_TIMEOUT_S}",
           f"--Spawner.http_timeout={SPAWN_TIMEOUT_S}"]
    log = ARTIFACTS / "jupyterhub.log"
    with running_server(cmd, url + "hub/api", env=env, cwd=state, log_path=log) as proc:
        try:
            # the proxy answers before the hub has given it its routes
            _wait_for("the hub's API", lambda: _get(url + "hub/api")[0] == 200,
                      HUB_TIMEOUT_S, log)
            _wait_for("the service's full pool",
                      lambda: _status(url)["ready"] == CLASS_SIZE, HUB_TIMEOUT_S, log)
            yield url
        finally:
            _stop_everything_it_started(proc)


def _stop_everything_it_started(proc) -> None:
    """The hub stops its proxy, the service and the users' servers when it is stopped, but each
    runs in a session of its own: what is still there after the hub (stopped by running_server
    when the fixture ends) is killed here, by process id."""
    try:
        started = psutil.Process(proc.pid).children(recursive=True)
    except psutil.NoSuchProcess:
        return
    with contextlib.suppress(psutil.NoSuchProcess):
        psutil.Process(proc.pid).terminate()
    with contextlib.suppress(psutil.Error):
        psutil.Process(proc.pid).wait(STOP_TIMEOUT_S)
    _, alive = psutil.wait_procs(started, timeout=STOP_TIMEOUT_S)
    for left in alive:
        with contextlib.suppress(psutil.NoSuchProcess):
            left.kill()
    psutil.wait_procs(alive, timeout=STOP_TIMEOUT_S)


def log_in(page, hub: str, user: str, next_url: str | None = None) -> None:
    """The hub's login form, as a student fills it in."""
    page.goto(hub + "hub/login" + (f"?next={next_url}" if next_url else ""))
    page.locator("#username_input").fill(user)
    page.locator("#password_input").fill("any password will do")
    page.locator("#login_submit").click()


def redraws_on_a_key(lab) -> None:
    figure = lab.locator(".ml-fig-force-length")
    before = line_paths(figure)
    move_slider(slider_handle(lab, "ml-total-length"))
    wait_for_change(lambda: line_paths(figure), before, timeout_s=REDRAW_TIMEOUT_S,
                    what="the force-length curves")


def outside(requests: list[str], hub: str) -> list[str]:
    return [u for u in requests if not u.startswith((hub, "blob:", "data:"))]


def test_the_hub_s_checks_of_the_service_take_no_kernel(hub):
    """The hub asks the service's page whether it is up (at its start, then every minute),
    without a login: the class server sends it to the login, without giving away a kernel of
    the class."""
    status = _status(hub)
    assert status["in_use"] == 0 and status["ready"] == CLASS_SIZE, status


def test_the_service_is_for_logged_in_users_only(page, hub):
    """Without a login, the service's page sends the browser to the hub's login form, and
    takes no kernel from the class."""
    page.goto(hub + "services/musclelab/")
    expect(page.locator("#username_input")).to_be_visible()
    assert page.url.startswith(hub + "hub/login")
    assert page.locator(".ml-lab-isometric").count() == 0
    assert _status(hub)["in_use"] == 0


def test_the_service_through_the_hub(page, hub):
    """(a) A student logs in and opens /services/musclelab/: the app, from the hub's origin
    only; a slider move redraws the force-length plane."""
    requests: list[str] = []
    page.on("request", lambda r: requests.append(r.url))
    service = hub + "services/musclelab/"
    log_in(page, hub, "alice", next_url="/services/musclelab/")
    expect(page).to_have_url(service)
    lab = page.locator(".ml-lab-isometric")
    expect_figures_drawn(lab)
    page.wait_for_load_state("networkidle")
    expect(page.locator("body")).not_to_contain_text("Traceback")
    assert _status(hub)["in_use"] == 1  # the page's kernel is the class pool's
    redraws_on_a_key(lab)
    assert any(u.startswith(service + "voila/") for u in requests), requests
    assert outside(requests, hub) == []


def test_a_per_user_server_opens_the_app(page, hub):
    """(b) A student logs in; the hub starts their server, which opens its default URL: the
    app in Voila with the app's template, from the hub's origin only; a slider move redraws."""
    requests: list[str] = []
    page.on("request", lambda r: requests.append(r.url))
    log_in(page, hub, "bob")
    app = hub + "user/bob/voila/render/notebooks/app.ipynb"
    expect(page).to_have_url(app, timeout=SPAWN_TIMEOUT_S * 1000)
    lab = page.locator(".ml-lab-isometric")
    expect_figures_drawn(lab)
    page.wait_for_load_state("networkidle")
    expect(page.locator("body")).not_to_contain_text("Traceback")
    redraws_on_a_key(lab)
    assert outside(requests, hub) == []
