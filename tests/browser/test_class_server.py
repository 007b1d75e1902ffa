"""The class server (``musclelab serve``, musclelab/classroom/) as a class meets it: a real
server for a class of CLASS_SIZE, real Chromium pages, and students without a browser who speak
to their kernel's websocket by hand (class_client.py), as anyone on the class network could.

The server is started once for the module, by the command line, with a short grace period so
that a closed page's kernel goes within seconds."""

from __future__ import annotations

import asyncio
import json
import re
import shlex
import signal
import subprocess
import sys
import time
import uuid

import class_client as cc
import psutil
import pytest
from browser_harness import (
    APP_NOTEBOOK,
    ARTIFACTS,
    LOCALHOST,
    REPO,
    free_port,
    line_paths,
    move_slider,
    open_lab,
    running_server,
    slider_handle,
    voila_server,
    wait_for_change,
)
from playwright.sync_api import expect

from musclelab.classroom.kernels import ENDED
from musclelab.classroom.server import (
    MAX_COMM_OPENS,
    MAX_INCOMING_BYTES,
    MAX_SOCKETS_PER_KERNEL,
    PAGE_COMM_TARGETS,
    STATUS_PATH,
    WIDGET_MESSAGES,
)

CLASS_SIZE = 2
GRACE_S = 2.0
# Served under a path, as behind JupyterHub (/services/NAME/): every URL must follow it.
BASE_URL = "/class/"
# Kernels start one at a time, 1-2 s each here; a loaded CI runner is several times slower.
POOL_TIMEOUT_S = 120.0
# A closed page's kernel is shut down GRACE_S after its websocket closed, found by a sweep
# every 2 s; then the pool starts its replacement.
LEFT_TIMEOUT_S = 60.0
# One slider step in the browser: a solve plus a redraw, ~0.1 s here.
REDRAW_TIMEOUT_S = 20.0

# Before any page script: note the msg_type of every message the page sends on a kernel
# websocket, in window.__mlSent. Pages speak the v1 protocol (binary frames: an 8-byte
# little-endian count, the offsets, the channel, then the header JSON) or plain JSON.
RECORD_SENT_JS = r"""(() => {
  window.__mlSent = [];
  const decoder = new TextDecoder();
  function msgType(data) {
    try {
      if (typeof data === 'string') return JSON.parse(data).header.msg_type;
      const bytes = data instanceof ArrayBuffer ? new Uint8Array(data)
        : new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
      const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
      const start = Number(view.getBigUint64(16, true)), end = Number(view.getBigUint64(24, true));
      return JSON.parse(decoder.decode(bytes.subarray(start, end))).msg_type;
    } catch (e) { return 'unreadable: ' + e; }
  }
  function channelAndTarget(data) {
    try {
      if (typeof data === 'string') {
        const m = JSON.parse(data);
        return [m.channel || 'shell', (m.content || {}).target_name];
      }
      const bytes = data instanceof ArrayBuffer ? new Uint8Array(data)
        : new Uint8Array(data.buffer, data.byteOffset, data.byteLength);
      const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
      const at = (i) => Number(view.getBigUint64(8 * (i + 1), true));
      const channel = decoder.decode(bytes.subarray(at(0), at(1)));
      const content = JSON.parse(decoder.decode(bytes.subarray(at(4), at(5))));
      return [channel, content.target_name];
    } catch (e) { return ['unreadable: ' + e, null]; }
  }
  window.__mlChannels = []; window.__mlOpened = [];
  const send = WebSocket.prototype.send;
  WebSocket.prototype.send = function (data) {
    if (this.url.includes('/channels')) {
      const type = msgType(data), [channel, target] = channelAndTarget(data);
      window.__mlSent.push(type);
      window.__mlChannels.push(channel);
      if (type === 'comm_open') window.__mlOpened.push(target);
    }
    return send.call(this, data);
  };
})();"""


run = cc.run_apart


def status(base: str) -> dict:
    return run(cc.get_json(base + STATUS_PATH.lstrip("/")))


def wait_status(base: str, condition, timeout_s: float, what: str) -> dict:
    deadline = time.monotonic() + timeout_s
    while True:
        now = status(base)
        if condition(now):
            return now
        if time.monotonic() > deadline:
            raise AssertionError(f"{what} not reached within {timeout_s:.0f} s: {now}")
        time.sleep(0.25)


def quiet(s: dict) -> bool:
    """Back to its ready kernels: CLASS_SIZE ready, none in use, none starting."""
    return (s["ready"] == CLASS_SIZE and s["in_use"] == 0 and s["starting"] == 0
            and s["kernels"] == CLASS_SIZE)


@pytest.fixture(scope="module")
def class_server(browser, jupyter_env):
    """`musclelab serve` for a class of CLASS_SIZE under BASE_URL, its pool full; yields the
    app's URL."""
    port = free_port()
    base = f"http://{LOCALHOST}:{port}{BASE_URL}"
    cmd = [sys.executable, "-m", "musclelab", "serve", f"--port={port}", f"--ip={LOCALHOST}",
           f"--base-url={BASE_URL}", f"--class-size={CLASS_SIZE}", f"--grace={GRACE_S}"]
    with running_server(cmd, base + STATUS_PATH.lstrip("/"), env=jupyter_env, cwd=REPO,
                        log_path=ARTIFACTS / "class-server.log"):
        wait_status(base, lambda s: s["ready"] == CLASS_SIZE, POOL_TIMEOUT_S, "a full pool")
        yield base


def redraws_on_a_key(lab) -> None:
    figure = lab.locator(".ml-fig-force-length")
    before = line_paths(figure)
    move_slider(slider_handle(lab, "ml-total-length"))
    wait_for_change(lambda: line_paths(figure), before, timeout_s=REDRAW_TIMEOUT_S,
                    what="the force-length curves")


# --- what a student's browser gets ----------------------------------------------------------


def test_the_page_shows_the_app_and_nothing_else(page, page_log, class_server):
    """No code, no traceback, no request to any other host (Font Awesome comes from the
    server: its icons are drawn with the locally served font)."""
    requests = []
    page.on("request", lambda r: requests.append(r.url))
    lab = open_lab(page, class_server)
    page.wait_for_load_state("networkidle")

    outside = [u for u in requests if not u.startswith((class_server, "blob:", "data:"))]
    assert outside == []
    html = page.content()
    assert "mui.App()" not in html and "import musclelab" not in html  # sources stripped
    expect(page.locator("body")).not_to_contain_text("Traceback")
    icon_font = page.evaluate("""async () => {
      await document.fonts.ready;
      const icon = document.querySelector('i.fa');
      return {family: icon && getComputedStyle(icon).fontFamily,
              loaded: [...document.fonts].some(f => f.family.includes('Font Awesome')
                                                   && f.status === 'loaded')};
    }""")
    assert icon_font == {"family": '"Font Awesome 5 Free"', "loaded": True}
    assert page_log.errors == [] and page_log.page_errors == []
    redraws_on_a_key(lab)


def test_a_page_sends_only_widget_messages_and_its_sliders_work(page, class_server):
    page.add_init_script(RECORD_SENT_JS)
    lab = open_lab(page, class_server)
    redraws_on_a_key(lab)
    page.locator(".widget-tab .lm-TabBar-tab", has_text=re.compile("isotonic", re.I)).click()
    expect(page.locator(".ml-lab-isotonic .ml-fig-force-length svg.svg-figure")).to_be_visible()
    sent = page.evaluate("() => window.__mlSent")
    assert "comm_msg" in sent and "kernel_info_request" in sent, sent
    assert set(sent) <= set(WIDGET_MESSAGES), sent
    # comms the page opens itself: only the widget manager's control comm, once, on shell
    assert page.evaluate("() => window.__mlOpened") == list(PAGE_COMM_TARGETS)
    assert set(page.evaluate("() => window.__mlChannels")) == {"shell"}


def test_url_options_do_not_start_kernels_outside_the_pool(class_server):
    """Voila's own handler starts a fresh kernel, unpaced, for any ?template= or ?theme=."""
    wait_status(class_server, lambda s: s["ready"] == CLASS_SIZE, POOL_TIMEOUT_S, "full pool")
    before = status(class_server)

    async def visit():
        load = await cc.load_page(class_server + "?template=classic&theme=dark")
        after = await cc.get_json(class_server + STATUS_PATH.lstrip("/"))
        sock = await cc.KernelSocket.open(class_server, load.kernel_id)  # and leave
        await sock.close()
        return load, after

    load, after = run(visit())
    assert load.status == 200 and load.kernel_id
    assert "cdn.jsdelivr.net" not in load.html
    assert after["in_use"] == before["in_use"] + 1  # the page's kernel is a pool kernel
    assert after["ready"] == before["ready"] - 1 or after["starting"] > before["starting"]


# --- what a page cannot do ------------------------------------------------------------------


def test_a_page_cannot_run_code_but_widget_messages_work(class_server, tmp_path):
    marker = tmp_path / "executed"
    code = f"open({str(marker)!r}, 'w').write('x'); executed = True"

    async def scenario():
        load = await cc.load_page(class_server)
        sock = await cc.KernelSocket.open(class_server, load.kernel_id)
        try:
            info = await sock.reply(sock.send("kernel_info_request", {}))
            assert info["content"]["status"] == "ok"
            execute = sock.send("execute_request", {
                "code": code, "silent": False, "store_history": True,
                "user_expressions": {"x": "executed"}, "allow_stdin": False,
                "stop_on_error": True})
            shutdown = sock.send("shutdown_request", {"restart": False}, channel="control")
            # The kernel handles shell messages in order: once the comm_info_request is
            # answered, an execute_request that had reached it would have been answered too.
            comms = await sock.reply(sock.send("comm_info_request", {}))
            assert comms["content"]["status"] == "ok"
            states = await cc.widget_states(sock)
            slider = cc.find_widget(states, "FloatSliderModel", "ml-total-length")
            value = states[slider]["state"]["value"]
            update = cc.set_state(sock, slider, {"value": value + 1.0})
            await sock.idle_after(update)
            answers = [m["header"]["msg_type"] for m in sock.answers_to(update)]
            await asyncio.sleep(1.0)
            return (sock.answers_to(execute), sock.answers_to(shutdown), answers,
                    await cc.get_json(class_server + STATUS_PATH.lstrip("/")))
        finally:
            await sock.close()

    to_execute, to_shutdown, to_update, now = run(scenario())
    assert to_execute == [] and not marker.exists()
    assert to_shutdown == []
    assert "comm_msg" in to_update  # the app answered the slider (echo and figure updates)
    assert now["in_use"] >= 1  # the kernel is still there


def test_an_old_protocol_client_does_not_stall_the_server(class_server):
    """Voila 0.5.13's websocket handler reads a binary message to a client of the legacy
    protocol with the v1 layout and never comes back (a list of some 10^17 offsets) on the
    first one, e.g. the widget states with their arrays: the whole server hangs."""

    async def scenario():
        load = await cc.load_page(class_server)
        sock = await cc.KernelSocket.open(class_server, load.kernel_id, protocol=cc.LEGACY)
        try:
            states = await asyncio.wait_for(cc.widget_states(sock), 30.0)
            t0 = time.perf_counter()
            await cc.get_json(class_server + STATUS_PATH.lstrip("/"), timeout_s=10.0)
            answer_s = time.perf_counter() - t0
            binary = [m for m in sock.messages if m.get("buffers")]
            return len(states), answer_s, len(binary)
        finally:
            await sock.close()

    n_widgets, answer_s, n_binary = run(scenario())
    assert n_binary >= 1  # the case in question: a binary frame to a legacy client
    assert n_widgets > 50
    assert answer_s < 5.0


def test_large_requests_and_messages_are_refused(class_server):
    """The app takes no uploads: a request body or a websocket message over
    MAX_INCOMING_BYTES is cut off at once; the server goes on."""
    from tornado.httpclient import AsyncHTTPClient, HTTPRequest

    async def scenario():
        request = HTTPRequest(class_server + "voila/api/shutdown/x", method="POST",
                              body=b"x" * (MAX_INCOMING_BYTES + 1), request_timeout=30)
        try:
            response = await AsyncHTTPClient().fetch(request, raise_error=False)
            code = response.code
        except Exception as exc:  # the server closes the connection: also a refusal
            code = type(exc).__name__
        load = await cc.load_page(class_server)
        sock = await cc.KernelSocket.open(class_server, load.kernel_id)
        small = await sock.reply(sock.send("comm_info_request", {}))
        sock.send("comm_info_request", {"pad": "x" * MAX_INCOMING_BYTES})
        try:
            await sock.wait_for(lambda m: False, timeout_s=10.0, start=len(sock.messages))
            closed = False
        except ConnectionError:
            closed = True
        except TimeoutError:
            closed = False
        await sock.close()
        return code, small, closed, await cc.get_json(class_server + STATUS_PATH.lstrip("/"))

    code, small, closed, now = run(scenario())
    assert code != 204 and code != 403, code  # neither handled nor checked for its token
    assert small["content"]["status"] == "ok" and closed
    assert now["size"] == CLASS_SIZE


def _html_model_open(comm_id: str) -> dict:
    """A comm_open that would make the kernel build an HTML widget of 50 kB."""
    return {"comm_id": comm_id, "target_name": "jupyter.widget", "data": {
        "state": {"_model_name": "HTMLModel", "_model_module": "@jupyter-widgets/controls",
                  "_model_module_version": "2.0.0", "_view_name": "HTMLView",
                  "_view_module": "@jupyter-widgets/controls",
                  "_view_module_version": "2.0.0", "value": "x" * 50_000},
        "buffer_paths": []}}


def test_a_page_cannot_open_comms_of_its_choosing(class_server):
    """The kernel builds a widget for any comm_open of the widget target: a page could grow
    its kernel without bound. A page may open only the control comm, a few times."""

    async def scenario():
        load = await cc.load_page(class_server)
        sock = await cc.KernelSocket.open(class_server, load.kernel_id)
        try:
            states = await cc.widget_states(sock)  # the page's own control comm: 1 open
            mine = [uuid.uuid4().hex for _ in range(20)]
            for comm_id in mine:
                sock.send("comm_open", _html_model_open(comm_id),
                          metadata={"version": "2.1.0"})
            controls = [uuid.uuid4().hex for _ in range(MAX_COMM_OPENS + 3)]
            for comm_id in controls:
                sock.send("comm_open", {"comm_id": comm_id, "target_name": cc.CONTROL_TARGET,
                                        "data": {}}, metadata={"version": cc.CONTROL_VERSION})
            info = await sock.reply(sock.send("comm_info_request", {}))
            # another connection (a reload) opens its own control comm
            other = await cc.KernelSocket.open(class_server, load.kernel_id)
            again = await cc.widget_states(other)
            await other.close()
            return len(states), info["content"]["comms"], mine, controls, len(again)
        finally:
            await sock.close()

    n_states, comms, mine, controls, n_again = run(scenario())
    assert n_states > 50 and n_again == n_states
    assert not set(mine) & set(comms)  # no widget of the page's making
    assert sum(c in comms for c in controls) == MAX_COMM_OPENS - 1  # one went on states


def test_a_page_gets_no_traceback_and_no_server_path(class_server):
    """Messages the kernel cannot handle make it log a traceback (with the server's paths)
    to its stderr, which jupyter_server forwards as stream messages: none reach the page."""

    async def scenario():
        load = await cc.load_page(class_server)
        sock = await cc.KernelSocket.open(class_server, load.kernel_id)
        try:
            states = await cc.widget_states(sock)
            slider = cc.find_widget(states, "FloatSliderModel", "ml-total-length")
            sent = [
                sock.send("comm_open", {"target_name": cc.CONTROL_TARGET}),  # no comm_id
                sock.send("comm_msg", {"comm_id": slider, "data": {"method": "no such"}}),
                sock.send("comm_msg", {"comm_id": slider, "data": {
                    "method": "update", "state": {"max": "not a number"},
                    "buffer_paths": [["max", 3]]}}),
                sock.send("comm_msg", {"comm_id": slider}),  # no data
                sock.send("comm_close", {}),
            ]
            for msg_id in sent:
                await sock.idle_after(msg_id)
            await sock.reply(sock.send("comm_info_request", {}))
            await asyncio.sleep(0.6)  # stderr is flushed to the page about every 0.2 s
            return sock.messages
        finally:
            await sock.close()

    messages = run(scenario())
    types = {m["header"]["msg_type"] for m in messages}
    assert not types & {"stream", "error"}, types
    text = " ".join(json.dumps(m["content"]) for m in messages)
    for leak in ("Traceback", "site-packages", str(REPO), sys.prefix):
        assert leak not in text, leak


def test_broken_frames_and_many_websockets_do_not_stall_the_server(class_server):
    """jupyter_server takes a frame's first bytes for its count of parts and lists that many
    offsets (v1: 8 bytes of 0xff, some 10^19) or builds a format string that long (legacy):
    the server's event loop would never come back. Such frames are dropped unread. And a
    kernel takes only a few websockets (a page has one; a script opening thousands would run
    the server out of file descriptors)."""
    from tornado.httpclient import HTTPClientError

    v1_bomb = b"\xff" * 8 + b"\x00" * 64
    legacy_bomb = b"\x7f\xff\xff\xff" + b"\x00" * 64

    async def scenario():
        load = await cc.load_page(class_server)
        socks = [await cc.KernelSocket.open(class_server, load.kernel_id)
                 for _ in range(MAX_SOCKETS_PER_KERNEL - 1)]
        socks.append(await cc.KernelSocket.open(class_server, load.kernel_id,
                                                protocol=cc.LEGACY))
        try:
            with pytest.raises(HTTPClientError) as refused:
                await cc.KernelSocket.open(class_server, load.kernel_id)
            socks[0].send_raw(v1_bomb)
            socks[-1].send_raw(legacy_bomb)
            t0 = time.perf_counter()
            await cc.get_json(class_server + STATUS_PATH.lstrip("/"), timeout_s=10.0)
            answered_s = time.perf_counter() - t0
            info = await socks[0].reply(socks[0].send("kernel_info_request", {}))
            return refused.value.code, answered_s, info["content"]["status"]
        finally:
            for sock in socks:
                await sock.close()

    code, answered_s, status_ = run(scenario())
    assert code == 429
    assert answered_s < 5.0 and status_ == "ok"


# --- students leaving, one student's trouble --------------------------------------------------


def test_a_left_page_kernel_is_shut_down_and_ready_kernels_are_kept(class_server):
    wait_status(class_server, quiet, LEFT_TIMEOUT_S + 60.0, "the server back to its ready kernels")
    started = status(class_server)["started"]

    async def visit():
        load = await cc.load_page(class_server)
        sock = await cc.KernelSocket.open(class_server, load.kernel_id)
        await sock.reply(sock.send("kernel_info_request", {}))
        await sock.close()
        return load.kernel_id

    run(visit())
    assert status(class_server)["in_use"] == 1
    # gone GRACE_S after the websocket closed, and replaced
    wait_status(class_server, quiet, LEFT_TIMEOUT_S, "the left page's kernel shut down")
    now = status(class_server)
    assert now["started"] == started + 1
    # ready kernels idle for several grace periods are never shut down (or replaced)
    time.sleep(3 * GRACE_S + 2.0)
    assert status(class_server) == now


def _kernel_process(kernel_id: str) -> psutil.Process:
    for proc in psutil.process_iter(["cmdline"]):
        if any(f"kernel-{kernel_id}.json" in part for part in proc.info["cmdline"] or ()):
            return proc
    raise LookupError(f"no process for kernel {kernel_id}")


def test_one_students_bad_input_or_dead_kernel_leaves_another_working(page, class_server):
    """B's bad settings, then B's kernel killed: A works on. B's kernel is not restarted (a
    fresh kernel would not know B's widgets): B's page is told in words (the websocket closed
    with a code and a sentence, which the page template shows: test_class_limits.py), and the
    dead kernel is cleared away."""
    lab = open_lab(page, class_server)  # student A, in a browser
    died_before = status(class_server)["died"]

    async def student_b():
        load = await cc.load_page(class_server)
        sock = await cc.KernelSocket.open(class_server, load.kernel_id)
        try:
            states = await cc.widget_states(sock)
            total = cc.find_widget(states, "FloatSliderModel", "ml-total-length")
            initial = cc.find_widget(states, "FloatSliderModel", "ml-initial-length")
            # settings outside the model: not a number, far outside the slider, and the
            # singular start (longest muscle, shortest total length)
            for model_id, state in ((total, {"value": "not a number"}),
                                    (total, {"value": 1e12}),
                                    (initial, {"value": 1e12}),
                                    (total, {"value": -1e12})):
                await sock.idle_after(cc.set_state(sock, model_id, state))
            # B's kernel still answers, then dies
            await sock.reply(sock.send("comm_info_request", {}))
            _kernel_process(load.kernel_id).send_signal(signal.SIGKILL)
            with pytest.raises(ConnectionError):
                await sock.wait_for(lambda m: False, timeout_s=30.0)
            return load.kernel_id, sock.close_code, sock.close_reason
        finally:
            await sock.close()

    b_kernel, code, reason = run(student_b())
    assert (code, reason) == ENDED["died"]
    redraws_on_a_key(lab)  # A works on
    expect(lab.locator(".ml-status")).not_to_contain_text("Traceback")
    now = status(class_server)
    assert now["died"] == died_before + 1
    with pytest.raises(LookupError):  # gone, not restarted
        _kernel_process(b_kernel)


# --- make app's pages ---------------------------------------------------------------------------


def _make_app_command() -> tuple[dict[str, str], list[str]]:
    """JUPYTER_PATH and the Voila options of `make app` (as `make -n app` prints them)."""
    out = subprocess.run(["make", "-s", "--no-print-directory", "-n", "app"], cwd=REPO,
                         capture_output=True, text=True, check=True).stdout
    line = next(ln for ln in out.replace("\\\n", " ").splitlines() if "bin/voila " in ln)
    words = shlex.split(line)
    path = next(w for w in words if w.startswith("JUPYTER_PATH="))
    env = {"JUPYTER_PATH": path.split("=", 1)[1].split("$")[0]}  # less the caller's own
    voila = next(i for i, w in enumerate(words) if w.endswith("bin/voila"))
    flags = [w for w in words[voila + 2:] if not w.startswith(("--port", "--no-browser"))]
    return env, flags


def test_make_app_pages_request_nothing_from_outside(page, page_log, jupyter_env):
    env, flags = _make_app_command()
    assert "--template=musclelab" in flags
    requests = []
    page.on("request", lambda r: requests.append(r.url))
    with voila_server(APP_NOTEBOOK, env={**jupyter_env, **env},
                      log_path=ARTIFACTS / "voila-make-app.log",
                      extra_args=tuple(flags)) as url:
        open_lab(page, url)
        page.wait_for_load_state("networkidle")
    assert [u for u in requests if not u.startswith((url, "blob:", "data:"))] == []
    assert page_log.errors == []
