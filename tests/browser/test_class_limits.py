"""What one client can take from the class server (``musclelab serve``): its share of the
kernels per address, with and without a proxy in front; the server's cap on kernels in all;
and the memory of one kernel (with the server's preparation of each kernel).

The server serves a small widget notebook (class_limits.ipynb: a kernel in about a second, and
a box that makes it allocate memory) for a class of CLASS_SIZE, with PER_ADDRESS pages per
address, 127.0.0.9 as its trusted proxy and KERNEL_MEMORY_MB per kernel. Linux routes all of
127.0.0.0/8 to loopback: a client that binds 127.0.0.2 reaches the server on 127.0.0.1 as an
address of its own, so one process plays a flooder, a proxy and several students."""

from __future__ import annotations

import asyncio
import re
import sys
import time
from pathlib import Path

import class_client as cc
import psutil
import pytest
from browser_harness import ARTIFACTS, LOCALHOST, REPO, free_port, running_server
from playwright.sync_api import expect
from tornado.websocket import WebSocketClosedError

from musclelab.classroom.kernels import ENDED
from musclelab.classroom.server import STATUS_PATH

NOTEBOOK = Path(__file__).resolve().parent / "class_limits.ipynb"
CLASS_SIZE = 2
KERNEL_CAP = 2 * CLASS_SIZE
PER_ADDRESS = 1
PROXY = "127.0.0.9"
KERNEL_MEMORY_MB = 256
GRACE_S = 1.0
POOL_TIMEOUT_S = 120.0
# A kernel shut down GRACE_S after its page left, found by a sweep every 2 s, then replaced.
BACK_TIMEOUT_S = 60.0
STATUS = STATUS_PATH.lstrip("/")
run = cc.run_apart


@pytest.fixture(scope="module")
def limits_server(browser, jupyter_env):
    port = free_port()
    base = f"http://{LOCALHOST}:{port}/"
    cmd = [sys.executable, "-m", "musclelab", "serve", f"--port={port}", f"--ip={LOCALHOST}",
           f"--notebook={NOTEBOOK}", f"--class-size={CLASS_SIZE}", f"--grace={GRACE_S}",
           f"--max-pages-per-address={PER_ADDRESS}", f"--trusted-proxy={PROXY}",
           f"--kernel-memory={KERNEL_MEMORY_MB}"]
    with running_server(cmd, base + STATUS, env=jupyter_env, cwd=REPO,
                        log_path=ARTIFACTS / "class-limits-server.log"):
        run(wait_quiet(base, POOL_TIMEOUT_S))
        yield base


def is_quiet(s: dict) -> bool:
    return (s["ready"] == CLASS_SIZE and s["in_use"] == 0 and s["starting"] == 0
            and s["waiting"] == 0 and s["kernels"] == CLASS_SIZE)


async def wait_status(base: str, condition, what: str, timeout_s: float = BACK_TIMEOUT_S):
    deadline = time.monotonic() + timeout_s
    while True:
        now = await cc.get_json(base + STATUS)
        if condition(now):
            return now
        if time.monotonic() > deadline:
            raise AssertionError(f"{what} not reached within {timeout_s:.0f} s: {now}")
        await asyncio.sleep(0.1)


async def wait_quiet(base: str, timeout_s: float = BACK_TIMEOUT_S) -> dict:
    return await wait_status(base, is_quiet, f"{CLASS_SIZE} ready kernels, nothing else",
                             timeout_s)


async def wait_left(base: str) -> dict:
    """Until the earlier pages have gone (their kernels shut down; the pool refills
    meanwhile)."""
    return await wait_status(base, lambda s: s["in_use"] == 0 and s["waiting"] == 0,
                             "the earlier pages gone")


async def sample_kernels(base: str, stop: asyncio.Event, seen: list[dict]) -> None:
    while not stop.is_set():
        seen.append(await cc.get_json(base + STATUS))
        await asyncio.sleep(0.1)


async def student(base: str, source: str, load: cc.PageLoad | None = None) -> str:
    """A student's page from ``source``: loaded, its kernel answering a change of the box."""
    load = load or await cc.load_page(base, source=source)
    assert load.status == 200, (source, load.status, load.error)
    sock = await cc.KernelSocket.open(base, load.kernel_id, source=source)
    try:
        states = await cc.widget_states(sock)
        box = cc.find_widget(states, "IntTextModel", "ml-hold")
        await sock.idle_after(cc.set_state(sock, box, {"value": 1}))
        told = [m for m in sock.messages if m["header"]["msg_type"] == "comm_msg"
                and "holding 1 MB" in str(m["content"])]
        assert told, f"the kernel of {source} did not answer"
    finally:
        await sock.close()
    return load.kernel_id


async def leave(base: str, loads: list[cc.PageLoad], source: str) -> None:
    """Connect and close each page's websocket: its kernel goes GRACE_S later."""
    for load in loads:
        sock = await cc.KernelSocket.open(base, load.kernel_id, source=source)
        await sock.close()


def test_a_flood_from_one_address_leaves_the_class_its_kernels(limits_server):
    """Twenty page loads at once from one address (a script, a reload loop): one is served,
    the others refused at once with a 429 in words; students arriving meanwhile from their own
    addresses are served and work; the kernels never exceed the cap."""

    async def scenario():
        seen, stop = [], asyncio.Event()
        sampler = asyncio.create_task(sample_kernels(limits_server, stop, seen))
        flood = [asyncio.create_task(cc.load_page(limits_server, source="127.0.0.2"))
                 for _ in range(20)]
        await asyncio.sleep(0.2)
        students = await asyncio.gather(*(student(limits_server, f"127.0.0.{i}")
                                          for i in (3, 4)))
        loads = await asyncio.gather(*flood)
        stop.set()
        await sampler
        await leave(limits_server, [x for x in loads if x.status == 200], "127.0.0.2")
        return loads, students, seen

    loads, students, seen = run(scenario())
    codes = sorted(load.status for load in loads)
    assert codes == [200] + [429] * 19, codes
    refusal = next(load for load in loads if load.status == 429)
    assert "already has 1 page of the app open" in refusal.html
    assert "wait 1 s, then reload this page" in refusal.html
    assert len(set(students)) == 2
    assert max(s["kernels"] for s in seen) <= KERNEL_CAP
    assert seen[-1]["refused"] >= 19
    run(wait_left(limits_server))


def test_behind_a_trusted_proxy_each_forwarded_address_has_its_share(limits_server):
    """From the trusted proxy, a page counts for the address it names in X-Forwarded-For;
    from anyone else, the header changes nothing."""

    def forwarded(address: str) -> dict[str, str]:
        return {"X-Forwarded-For": f"{address}, {PROXY}"}  # as a proxy behind a proxy writes it

    async def scenario():
        via_proxy = [await cc.load_page(limits_server, source=PROXY, headers=forwarded(a))
                     for a in ("10.0.0.1", "10.0.0.1", "10.0.0.2")]
        forged = [await cc.load_page(limits_server, source="127.0.0.5", headers=forwarded(a))
                  for a in ("10.9.9.1", "10.9.9.2")]
        await leave(limits_server, [x for x in via_proxy if x.status == 200], PROXY)
        await leave(limits_server, [x for x in forged if x.status == 200], "127.0.0.5")
        return [x.status for x in via_proxy], [x.status for x in forged]

    via_proxy, forged = run(scenario())
    assert via_proxy == [200, 429, 200]
    assert forged == [200, 429]
    run(wait_left(limits_server))


# --- one kernel's memory ----------------------------------------------------------------------


def _kernel_process(kernel_id: str) -> psutil.Process:
    for proc in psutil.process_iter(["cmdline"]):
        if any(f"kernel-{kernel_id}.json" in part for part in proc.info["cmdline"] or ()):
            return proc
    raise LookupError(f"no process for kernel {kernel_id}")


def prepared(kernel_id: str) -> tuple[int, int, int]:
    """(objects frozen out of the collector, address space, its cap) of a kernel, asked of
    the kernel itself through its connection file and of /proc."""
    from jupyter_client import BlockingKernelClient

    proc = _kernel_process(kernel_id)
    connection_file = next(part for part in proc.cmdline() if part.endswith(".json"))
    limits = Path(f"/proc/{proc.pid}/limits").read_text()
    cap = int(re.search(r"Max address space\s+(\d+)", limits).group(1))
    client = BlockingKernelClient(connection_file=connection_file)
    client.load_connection_file()
    client.start_channels()
    try:
        reply = client.execute_interactive(
            "", store_history=False,
            user_expressions={"frozen": "__import__('gc').get_freeze_count()"}, timeout=30)
    finally:
        client.stop_channels()
    frozen = int(reply["content"]["user_expressions"]["frozen"]["data"]["text/plain"])
    return frozen, proc.memory_info().vms, cap


def test_a_kernel_over_its_memory_is_stopped_and_its_page_says_so(page, limits_server):
    """The server prepares each kernel, for a notebook that does neither itself: the heap
    frozen out of the collector, the address space capped. One allocation past the ceiling
    fails in the kernel (MemoryError) and it goes on; memory that grows past the ceiling stops
    the kernel: its page says so in words, and the other students' kernels are left alone."""
    page.goto(limits_server)
    expect(page.locator(".ml-told")).to_contain_text("holding 0 MB")
    kernel_id = page.evaluate(
        "() => JSON.parse(document.getElementById('jupyter-config-data').textContent).kernelId")
    frozen, mapped, cap = prepared(kernel_id)
    assert frozen > 10_000  # the notebook's widgets, numpy, ipywidgets, ...
    # the cap: the address space once the kernel was ready, plus the ceiling
    assert mapped < cap <= mapped + 2 * KERNEL_MEMORY_MB * 2**20
    other = run(cc.load_page(limits_server, source="127.0.0.7"))
    assert other.status == 200

    async def grow():
        sock = await cc.KernelSocket.open(limits_server, kernel_id, source="127.0.0.8")
        try:
            states = await cc.widget_states(sock)
            box = cc.find_widget(states, "IntTextModel", "ml-hold")
            await sock.idle_after(cc.set_state(sock, box, {"value": 4 * KERNEL_MEMORY_MB}))
            refused = [m for m in sock.messages if "MemoryError" in str(m["content"])]
            # up to 48 MB below the ceiling at once, then about 16 MB at a time (less than
            # the kernel held when ready: its resident memory passes the ceiling before its
            # address space reaches the cap), until the kernel is stopped
            held_mb = _kernel_process(kernel_id).memory_info().rss >> 20
            first = max(1, KERNEL_MEMORY_MB - held_mb - 48)
            steps = [first] + [16 + i for i in range(12) if 16 + i != first]  # each a change
            for mb in steps:
                try:
                    sock.send("comm_msg", {"comm_id": box, "data": {
                        "method": "update", "state": {"value": mb}, "buffer_paths": []}})
                except WebSocketClosedError:  # stopped since the last look: what we wait for
                    break
                await asyncio.sleep(0.3)
                if sock.closed:
                    break
            with pytest.raises(ConnectionError):
                await sock.wait_for(lambda m: False, timeout_s=10.0)
            return refused, sock.close_code, sock.close_reason
        finally:
            await sock.close()

    refused, code, reason = run(grow())
    assert refused, "a 1 GB allocation was not refused in the kernel"
    assert (code, reason) == ENDED["memory"]
    banner = page.locator("#ml-kernel-ended")
    expect(banner).to_be_visible()
    expect(banner).to_contain_text("used more memory than the class server allows")
    expect(banner).to_contain_text("Reload this page")
    assert run(cc.get_json(limits_server + STATUS))["stopped_for_memory"] == 1
    with pytest.raises(LookupError):
        _kernel_process(kernel_id)
    assert _kernel_process(other.kernel_id).is_running()  # the other student's kernel
    run(leave(limits_server, [other], "127.0.0.7"))


# --- many addresses at once (last: leaves every kernel in use) ---------------------------


async def raw_page_request(base: str, source: str):
    """A page request on a connection of its own from ``source``: (the connection's reader,
    writer). Closing the writer is a client giving up."""
    from urllib.parse import urlparse

    url = urlparse(base)
    reader, writer = await asyncio.open_connection(url.hostname, url.port,
                                                   local_addr=(source, 0))
    writer.write(f"GET {url.path} HTTP/1.1\r\nHost: {url.netloc}\r\n\r\n".encode())
    await writer.drain()
    return reader, writer


def test_pages_beyond_the_kernel_cap_wait_and_stop_waiting_when_they_leave(limits_server):
    """Pages from many addresses at once: no more than 2 x the class size of kernels run; the
    pages beyond wait, and a page whose client gave up no longer waits (nor takes a kernel
    later). Last in this module: the pages served hold the class's kernels for a minute."""
    run(wait_left(limits_server))

    async def scenario():
        seen, stop = [], asyncio.Event()
        sampler = asyncio.create_task(sample_kernels(limits_server, stop, seen))
        sources = [f"127.0.1.{i}" for i in range(1, 9)]
        requests = [await raw_page_request(limits_server, src) for src in sources]
        answers = {i: asyncio.create_task(reader.readline())
                   for i, (reader, _) in enumerate(requests)}
        deadline = time.monotonic() + POOL_TIMEOUT_S
        while sum(t.done() for t in answers.values()) < KERNEL_CAP \
                and time.monotonic() < deadline:
            await asyncio.sleep(0.1)
        await asyncio.sleep(1.0)  # no more are served
        served = [i for i, t in answers.items() if t.done()]
        waiting = (await cc.get_json(limits_server + STATUS))["waiting"]
        for i, (_, writer) in enumerate(requests):  # everyone gives up
            answers[i].cancel()
            writer.close()
        deadline = time.monotonic() + 10.0
        while (await cc.get_json(limits_server + STATUS))["waiting"] and \
                time.monotonic() < deadline:
            await asyncio.sleep(0.1)
        await asyncio.sleep(1.0)
        stop.set()
        await sampler
        after = await cc.get_json(limits_server + STATUS)
        status_lines = [answers[i].result() for i in served]
        return status_lines, waiting, seen, after

    status_lines, waiting, seen, after = run(scenario())
    assert len(status_lines) == KERNEL_CAP
    assert all(line.startswith(b"HTTP/1.1 200") for line in status_lines), status_lines
    assert waiting == 8 - KERNEL_CAP
    assert max(s["kernels"] for s in seen) <= KERNEL_CAP
    assert max(s["ready"] + s["starting"] + s["in_use"] for s in seen) <= KERNEL_CAP
    # the pages given up waited no longer and took no kernel; those served never connected
    # and are shut down after the connect timeout (a minute)
    assert after["waiting"] == 0 and after["in_use"] == KERNEL_CAP
    assert after["kernels"] == KERNEL_CAP and after["starting"] == 0
