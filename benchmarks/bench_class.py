"""A class of 30 arrives at the class server (``make serve``), works, and leaves.

    .venv/bin/python benchmarks/bench_class.py                # starts `musclelab serve`, ~5 min
    .venv/bin/python benchmarks/bench_class.py --flood        # the class twice: alone, then
                                                              # with a flooder beside it
    .venv/bin/python benchmarks/bench_class.py --url http://127.0.0.1:8866/   # a running one

Either way it first waits until the server's pool is full (``/musclelab/status``). Then:

  24 plain clients   GET the app's page all at once (asyncio, one process: they take almost no
                     CPU from the server). Each then does what a page does with its kernel,
                     without drawing anything: opens the kernel websocket, asks for every
                     widget's state (as ipywidgets' front end does on load), and moves the
                     total-length slider PRESSES times about 1 s apart (a widget state update,
                     which makes the kernel solve and send the figures' new data). So the
                     server carries 24 working students, not 24 idle kernels.
  6 browser students real Chromium pages (Playwright, Debian's /usr/bin/chromium), arriving
                     0.5 s apart right after; each waits for the app's three figures, then
                     presses ArrowRight on the total-length slider PRESSES times about 1 s apart.
  everyone leaves    pages closed, websockets closed, all at the same moment.

Each student comes from an address of its own, as in a classroom (the server holds each address
to ``--max-pages-per-address`` pages): a plain client binds its own loopback address (Linux
routes all of 127.0.0.0/8 to loopback), and the browsers, which all connect from 127.0.0.1,
each name their own address in X-Forwarded-For, as JupyterHub's proxy would: the server started
here trusts 127.0.0.1 as its proxy (a server given with --url needs
``--trusted-proxy 127.0.0.1`` for that).

With --flood, the class comes twice to the same server: alone, then with a flooder beside it,
one address (127.0.0.2) that sends FLOOD_BURST page loads at once as the class arrives and then
reloads every FLOOD_GAP_S until the class leaves, never connecting to a kernel (a script, a
reload loop); it prints the class's figures both times, what the flooder got, and the two side
by side.

It prints: page load time (the plain clients' GET, median and p95); the browsers' first render
(navigation start to every figure drawn, as benchmarks/bench_ui.py measures it); slider key to
redrawn force-length plane in the browsers (in-page keydown to the plane's last DOM change,
bench_ui's ARM_JS) and the plain clients' update to the kernel's idle status; errors; kernels
and memory (RSS of the server and all its kernels) before, at the peak and after; and how long
after the class left the server was back to its ready kernels, and how long until every
student's kernel was gone and the memory within 10 % of where it was before; and where the
processors' time went while the class worked: the server process, its kernels, this benchmark
(its Chromium pages, Playwright, the plain clients), and everything else on the machine. The
six browsers run on this machine, beside the server: their drawing takes processor time that a
real class's browsers, on the students' own machines, do not.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import os
import random
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "browser"))
sys.path.insert(0, str(REPO / "benchmarks"))

import bench_ui  # noqa: E402  (DRAWN_JS, ARM_JS: the same measurements as the UI benchmark)
import browser_harness as harness  # noqa: E402
import class_client as cc  # noqa: E402
import results  # noqa: E402  (benchmarks/results.py: RESULTS.md)

STATUS = "musclelab/status"
CHEAP, BROWSERS, PRESSES = 24, 6, 10
CLASS_SIZE = 30
BROWSER_GAP_S = 0.5  # between two browser students' arrivals
PRESS_GAP_S = 1.0  # a person's pace: about one press a second (+-20 %)
RENDER_TIMEOUT_MS = 180_000
REDRAW_TIMEOUT_MS = 20_000
POOL_TIMEOUT_S = 600.0  # a full pool of 30 on a loaded 2-core machine
BACK_TIMEOUT_S = 300.0  # after the class left
SAMPLE_S = 0.5
MEMORY_BACK = 1.10  # "memory came back": within 10 % of the RSS before the class
SEED = 20261215
FLOODER = "127.0.0.2"
FLOOD_BURST = 120  # page loads at once, as the class arrives
FLOOD_GAP_S = 0.25  # then one more every so often, until the class leaves
PROXY = "127.0.0.1"  # the browsers' address; trusted as a proxy by the server started here
# Targets of the issue.
PAGE_P95_S, RENDER_P95_S, SLIDER_P95_MS, BACK_S = 5.0, 15.0, 300.0, 180.0


@dataclass
class Record:
    page_load_s: list[float] = field(default_factory=list)
    render_s: list[float] = field(default_factory=list)
    redraw_ms: list[float] = field(default_factory=list)
    update_ms: list[float] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    samples: list[tuple[float, dict, int | None]] = field(default_factory=list)
    flood: list[tuple[int, float]] = field(default_factory=list)  # (status, seconds) per load


def rss_bytes(pid: int | None) -> int | None:
    """RSS of the server process and every process under it (its kernels)."""
    if pid is None:
        return None
    import psutil

    try:
        root = psutil.Process(pid)
        procs = [root, *root.children(recursive=True)]
    except psutil.Error:
        return None
    total = 0
    for proc in procs:
        with contextlib.suppress(psutil.Error):
            total += proc.memory_info().rss
    return total


def cpu_seconds(pid: int | None) -> dict[str, float]:
    """Processor seconds (user + system) so far: the server process, its kernels (the processes
    under it), this benchmark with its Chromium and Playwright, and the whole machine."""
    import psutil

    from musclelab.classroom.cpu import read_cpu_times

    def tree(root):
        total = 0.0
        for proc in (root, *root.children(recursive=True)):
            with contextlib.suppress(psutil.Error):
                t = proc.cpu_times()
                total += t.user + t.system
        return total

    out = {}
    if pid is not None:
        with contextlib.suppress(psutil.Error):
            server = psutil.Process(pid)
            t = server.cpu_times()
            out["server"] = t.user + t.system
            out["kernels"] = tree(server) - out["server"]
    out["benchmark"] = tree(psutil.Process())
    ticks = read_cpu_times()
    if ticks is not None:
        out["machine"] = ticks[0] / os.sysconf("SC_CLK_TCK")
    return out


def listening_pid(port: int) -> int | None:
    """The process listening on ``port`` here (for --url), if it can be seen."""
    import psutil

    try:
        for conn in psutil.net_connections(kind="tcp"):
            if conn.status == psutil.CONN_LISTEN and conn.laddr and conn.laddr.port == port:
                return conn.pid
    except (psutil.Error, PermissionError):
        return None
    return None


async def status(base: str) -> dict:
    return await cc.get_json(base + STATUS, timeout_s=30.0)


async def wait_for(base: str, condition, timeout_s: float, what: str) -> dict:
    deadline = time.monotonic() + timeout_s
    while True:
        with contextlib.suppress(Exception):
            now = await status(base)
            if condition(now):
                return now
        if time.monotonic() > deadline:
            raise RuntimeError(f"{what}: not within {timeout_s:.0f} s")
        await asyncio.sleep(1.0)


async def sampler(base: str, pid: int | None, rec: Record, stop: asyncio.Event) -> None:
    while not stop.is_set():
        with contextlib.suppress(Exception):
            rec.samples.append((time.monotonic(), await status(base), rss_bytes(pid)))
        with contextlib.suppress(asyncio.TimeoutError):
            await asyncio.wait_for(stop.wait(), SAMPLE_S)


def student_address(i: int) -> str:
    """The loopback address plain student ``i`` connects from (127.0.1.1, 127.0.1.2, ...)."""
    return f"127.0.{1 + i // 250}.{1 + i % 250}"


async def plain_student(i: int, base: str, presses: int, rng: random.Random, rec: Record,
                        leave: asyncio.Event) -> None:
    source = student_address(i)
    load = await cc.load_page(base, source=source)
    if load.status != 200 or not load.kernel_id:
        rec.errors.append(f"plain client {i}: page load {load.status} {load.error}")
        return
    rec.page_load_s.append(load.seconds)
    try:
        sock = await cc.KernelSocket.open(base, load.kernel_id, source=source)
    except Exception as exc:
        rec.errors.append(f"plain client {i}: websocket: {exc!r}")
        return
    try:
        await sock.reply(sock.send("kernel_info_request", {}), 60.0)
        states = await cc.widget_states(sock, 60.0)
        slider = cc.find_widget(states, "FloatSliderModel", "ml-total-length")
        state = states[slider]["state"]
        value, step = state["value"], state["step"]
        direction = 1 if state["max"] - value >= value - state["min"] else -1
        for _ in range(presses):
            await asyncio.sleep(PRESS_GAP_S * rng.uniform(0.8, 1.2))
            value += direction * step
            t0 = time.perf_counter()
            await sock.idle_after(cc.set_state(sock, slider, {"value": value}), 30.0)
            rec.update_ms.append((time.perf_counter() - t0) * 1e3)
    except Exception as exc:
        rec.errors.append(f"plain client {i}: {exc!r}")
    await leave.wait()
    await sock.close()


async def flooder(base: str, rec: Record, leave: asyncio.Event) -> None:
    """FLOOD_BURST page loads at once from FLOODER, then one every FLOOD_GAP_S until the class
    leaves; none of them connects to its kernel."""

    async def one():
        load = await cc.load_page(base, source=FLOODER)
        rec.flood.append((load.status, load.seconds))

    pending = [asyncio.create_task(one()) for _ in range(FLOOD_BURST)]
    while not leave.is_set():
        with contextlib.suppress(asyncio.TimeoutError):
            await asyncio.wait_for(leave.wait(), FLOOD_GAP_S)
        if not leave.is_set():
            pending.append(asyncio.create_task(one()))
    await asyncio.gather(*pending)


async def browser_student(i: int, browser, base: str, presses: int, rng: random.Random,
                          rec: Record, leave: asyncio.Event) -> None:
    # its own address, named as a proxy names it (the browsers all connect from PROXY)
    context = await browser.new_context(
        viewport=harness.VIEWPORT,
        extra_http_headers={"X-Forwarded-For": f"10.0.{i // 250}.{1 + i % 250}"})
    page = await context.new_page()
    page.on("pageerror", lambda err: rec.errors.append(f"browser {i}: page error {err}"))
    case = bench_ui.APP
    try:
        await page.goto(base, timeout=RENDER_TIMEOUT_MS)
        drawn = await page.wait_for_function(
            bench_ui.DRAWN_JS, arg=[case.scope, list(case.figures)], polling="raf",
            timeout=RENDER_TIMEOUT_MS)
        value = await drawn.json_value()
        if isinstance(value, str):
            raise RuntimeError(f"the app failed: {value[:300]}")
        rec.render_s.append(float(value) / 1e3)
        handle = page.locator(f"{case.scope} .widget-slider.{case.slider} .noUi-handle")
        lo, hi, now = [float(await handle.get_attribute(a))
                       for a in ("aria-valuemin", "aria-valuemax", "aria-valuenow")]
        key = "ArrowRight" if hi - now >= now - lo else "ArrowLeft"
        await handle.focus()
        figure = f"{case.scope} .{case.figure}"
        every = [f"{case.scope} .{c}" for c in case.figures]
        for _ in range(presses):
            await asyncio.sleep(PRESS_GAP_S * rng.uniform(0.8, 1.2))
            await page.evaluate(bench_ui.ARM_JS,
                                [figure, every, bench_ui.QUIET_MS, REDRAW_TIMEOUT_MS])
            await handle.press(key)
            times = await page.evaluate("() => window.__mlPending")
            rec.redraw_ms.append(times["last"])
    except Exception as exc:
        rec.errors.append(f"browser {i}: {type(exc).__name__}: {str(exc).splitlines()[0]}")
    await leave.wait()
    with contextlib.suppress(Exception):
        await page.close(run_before_unload=True)
    await context.close()


async def the_class(base: str, pid: int | None, args, flood: bool = False
                    ) -> tuple[Record, dict]:
    from playwright.async_api import async_playwright

    rec = Record()
    stop, leave = asyncio.Event(), asyncio.Event()
    rng = random.Random(SEED)
    before = await status(base)
    rss_before = rss_bytes(pid)
    sampling = asyncio.create_task(sampler(base, pid, rec, stop))
    async with async_playwright() as pw:
        browser = await pw.chromium.launch(executable_path=str(harness.CHROMIUM), headless=True,
                                           args=harness.CHROMIUM_ARGS)
        t_arrive = time.monotonic()
        cpu_arrive = cpu_seconds(pid)
        flooding = asyncio.create_task(flooder(base, rec, leave)) if flood else None
        plain = [asyncio.create_task(plain_student(i, base, args.presses,
                                                   random.Random(rng.random()), rec, leave))
                 for i in range(args.plain)]
        browsers = []
        for i in range(args.browsers):
            await asyncio.sleep(BROWSER_GAP_S)
            browsers.append(asyncio.create_task(browser_student(
                i, browser, base, args.presses, random.Random(rng.random()), rec, leave)))

        async def done_working():
            # everyone leaves once every student has made their presses (or failed)
            while (len(rec.redraw_ms) + len(rec.update_ms) + len(rec.errors)
                   < (args.browsers + args.plain) * args.presses
                   and not all(t.done() for t in plain + browsers)):
                await asyncio.sleep(0.2)

        try:
            await asyncio.wait_for(done_working(), 900)
        except asyncio.TimeoutError:
            rec.errors.append("the class did not finish its presses within 900 s")
        t_leave = time.monotonic()
        cpu_leave = cpu_seconds(pid)
        leave.set()
        await asyncio.gather(*plain, *browsers)
        if flooding is not None:
            await flooding
        await browser.close()
    # back to the ready kernels: pool full, nothing in use, nothing starting
    size = before["size"]
    back_at = memory_at = None
    deadline = time.monotonic() + BACK_TIMEOUT_S
    while time.monotonic() < deadline and (back_at is None or memory_at is None):
        now = await status(base)
        rss = rss_bytes(pid)
        t = time.monotonic()
        if back_at is None and now["ready"] == size and now["in_use"] == 0 \
                and now["starting"] == 0 and now["kernels"] == size:
            back_at = t
        if memory_at is None and rss is not None and rss_before and now["in_use"] == 0 \
                and rss <= MEMORY_BACK * rss_before:
            memory_at = t
        if rss is None and back_at is not None:
            break
        await asyncio.sleep(1.0)
    stop.set()
    await sampling
    after = await status(base)
    summary = {
        "before": before, "after": after, "rss_before": rss_before, "rss_after": rss_bytes(pid),
        "class_s": t_leave - t_arrive,
        "cpu": {k: cpu_leave[k] - cpu_arrive[k] for k in cpu_leave if k in cpu_arrive},
        "back_s": None if back_at is None else back_at - t_leave,
        "memory_back_s": None if memory_at is None else memory_at - t_leave,
        "peak_kernels": max((s[1]["kernels"] for s in rec.samples), default=None),
        "peak_waiting": max((s[1]["waiting"] for s in rec.samples), default=None),
        "peak_rss": max((s[2] for s in rec.samples if s[2] is not None), default=None),
        "chromium": browser.version if hasattr(browser, "version") else "",
    }
    return rec, summary


def pct(values: list[float], q: float) -> float:
    """The q-quantile (0..1) by linear interpolation, nan for no values."""
    if not values:
        return float("nan")
    ordered = sorted(values)
    pos = (len(ordered) - 1) * q
    lo = int(pos)
    hi = min(lo + 1, len(ordered) - 1)
    return ordered[lo] + (ordered[hi] - ordered[lo]) * (pos - lo)


def gb(value: int | None) -> str:
    return "n/a" if value is None else f"{value / 1e9:.1f} GB"


def report(rec: Record, s: dict, args, server: str, pool_s: float | None,
           flood: bool = False) -> list[tuple[str, bool, str]]:
    """Print the class's figures (and the flooder's); returns the targets' checks."""
    load = " ".join(f"{x:.2f}" for x in os.getloadavg())
    with_ = f", with a flooder at {FLOODER}" if flood else ""
    print(f"bench_class: a class of {args.plain + args.browsers}{with_} on {os.cpu_count()} "
          f"CPUs; load average now {load} (before the class: {args.load_before})")
    print(f"server: {server}" + (f"; pool of {s['before']['size']} full in {pool_s:.0f} s"
                                 if pool_s is not None else ""))
    print(f"class: {args.plain} plain clients at once (page GET, kernel websocket, widget "
          f"states, {args.presses} slider updates ~{PRESS_GAP_S:.0f} s apart), then "
          f"{args.browsers} Chromium students {BROWSER_GAP_S} s apart ({args.presses} "
          f"ArrowRight presses ~{PRESS_GAP_S:.0f} s apart); all left after "
          f"{s['class_s']:.0f} s")
    cpu = s["cpu"]
    if "machine" in cpu:
        ours = sum(cpu.get(k, 0.0) for k in ("server", "kernels", "benchmark"))
        parts = ", ".join(f"{k} {cpu[k]:.1f} s" for k in ("server", "kernels", "benchmark")
                          if k in cpu)
        print(f"processor time while the class worked ({s['class_s']:.0f} s x "
              f"{os.cpu_count()} CPUs = {s['class_s'] * os.cpu_count():.0f} s): {parts}, "
              f"everything else {max(0.0, cpu['machine'] - ours):.0f} s")
    rows = [
        ("page load, plain HTTP GET [s]", rec.page_load_s, 1.0, "{:.2f}"),
        ("browser first render [s]", rec.render_s, 1.0, "{:.1f}"),
        ("slider key -> F-L redraw, browsers [ms]", rec.redraw_ms, 1.0, "{:.0f}"),
        ("slider update -> kernel idle, plain* [ms]", rec.update_ms, 1.0, "{:.0f}"),
    ]
    print(f"{'':<42} {'median':>8} {'p95':>8} {'max':>8} {'n':>5}")
    for name, values, _, fmt in rows:
        cells = [fmt.format(f(values)) if values else "-"
                 for f in (statistics.median, lambda v: pct(v, 0.95), max)]
        print(f"{name:<42} {cells[0]:>8} {cells[1]:>8} {cells[2]:>8} {len(values):>5}")
    print("* from the update sent to the kernel's idle status, all its messages received and "
          "decoded in Python")
    print(f"errors: {len(rec.errors)}" + "".join(f"\n  {e}" for e in rec.errors[:20]))
    print(f"kernels: {s['before']['kernels']} before, peak {s['peak_kernels']}, "
          f"{s['after']['kernels']} after (ready {s['after']['ready']}, in use "
          f"{s['after']['in_use']}); pages waiting for a kernel at most: {s['peak_waiting']}")
    print(f"memory (RSS of server + kernels): {gb(s['rss_before'])} before, peak "
          f"{gb(s['peak_rss'])}, {gb(s['rss_after'])} after")
    back = f"not within {BACK_TIMEOUT_S:.0f} s" if s["back_s"] is None \
        else f"{s['back_s']:.0f} s"
    mem = "n/a" if s["memory_back_s"] is None else f"{s['memory_back_s']:.0f} s"
    print(f"after the class left: students' kernels gone and memory within "
          f"{MEMORY_BACK - 1:.0%} of before in {mem}; back to its {s['before']['size']} ready "
          f"kernels in {back}")
    served = len(rec.page_load_s) + len(rec.render_s)
    checks = [
        ("every page served", served == args.plain + args.browsers,
         f"{served}/{args.plain + args.browsers}"),
        ("0 errors", not rec.errors, str(len(rec.errors))),
        (f"page load p95 <= {PAGE_P95_S:g} s", pct(rec.page_load_s, .95) <= PAGE_P95_S,
         f"{pct(rec.page_load_s, .95):.2f} s"),
        (f"browser first render p95 <= {RENDER_P95_S:g} s",
         pct(rec.render_s, .95) <= RENDER_P95_S, f"{pct(rec.render_s, .95):.1f} s"),
        (f"slider p95 <= {SLIDER_P95_MS:g} ms", pct(rec.redraw_ms, .95) <= SLIDER_P95_MS,
         f"{pct(rec.redraw_ms, .95):.0f} ms"),
        (f"back to ready kernels within {BACK_S:g} s",
         s["back_s"] is not None and s["back_s"] <= BACK_S, back),
    ]
    for name, ok, figure in checks:
        print(f"target {name}: {'met' if ok else 'MISSED'} ({figure})")
    if flood:
        codes = [code for code, _ in rec.flood]
        refused_s = [sec for code, sec in rec.flood if code == 429]
        other = len(codes) - codes.count(200) - codes.count(429)
        print(f"flooder {FLOODER}: {len(codes)} page loads ({FLOOD_BURST} at once, then one "
              f"every {FLOOD_GAP_S:g} s): {codes.count(200)} served, {codes.count(429)} "
              f"refused (429), {other} other; a refusal took "
              f"{statistics.median(refused_s) if refused_s else float('nan'):.2f} s median, "
              f"{pct(refused_s, 0.95):.2f} s p95; the server's count of refused pages: "
              f"{s['after'].get('refused', 'n/a')}")
    return checks


def compare(alone: list, flooded: list) -> None:
    print("the class alone / with the flooder:")
    for (name, ok1, fig1), (_, ok2, fig2) in zip(alone, flooded):
        print(f"  {name}: {fig1} ({'met' if ok1 else 'MISSED'}) / {fig2} "
              f"({'met' if ok2 else 'MISSED'})")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--url", help="a running class server (default: start one)")
    parser.add_argument("--class-size", type=int, default=CLASS_SIZE,
                        help=f"the pool of the server started here (default {CLASS_SIZE})")
    parser.add_argument("--plain", type=int, default=CHEAP, help=f"default {CHEAP}")
    parser.add_argument("--browsers", type=int, default=BROWSERS, help=f"default {BROWSERS}")
    parser.add_argument("--presses", type=int, default=PRESSES, help=f"default {PRESSES}")
    parser.add_argument("--flood", action="store_true",
                        help="the class twice: alone, then with a flooder beside it")
    args = parser.parse_args(argv)
    missing = harness.chromium_missing_reason()
    if missing:
        print(f"bench_class: {missing}", file=sys.stderr)
        return 2

    with contextlib.ExitStack() as stack:
        if args.url:
            base = args.url if args.url.endswith("/") else args.url + "/"
            pid = None  # found once the server answers
            server = f"{base} (given)"
        else:
            tmp = stack.enter_context(tempfile.TemporaryDirectory(prefix="bench_class-"))
            port = harness.free_port()
            base = f"http://{harness.LOCALHOST}:{port}/"
            cmd = [sys.executable, "-m", "musclelab", "serve", f"--port={port}",
                   f"--class-size={args.class_size}", f"--trusted-proxy={PROXY}"]
            proc = stack.enter_context(harness.running_server(
                cmd, base + STATUS, env=harness.isolated_jupyter_env(Path(tmp)), cwd=REPO,
                log_path=harness.ARTIFACTS / "bench-class-server.log"))
            pid = proc.pid
            server = (f"musclelab serve --class-size={args.class_size} "
                      f"--trusted-proxy={PROXY} (as `make serve`, the browsers' address trusted "
                      f"as a proxy)")
        t0 = time.monotonic()
        try:
            full = asyncio.run(wait_for(base, lambda s: s["ready"] >= s["size"],
                                        POOL_TIMEOUT_S, "a full pool"))
        except RuntimeError as exc:
            print(f"bench_class: {exc}", file=sys.stderr)
            return 1
        pool_s = None if args.url else time.monotonic() - t0
        if args.url:
            from urllib.parse import urlparse

            pid = listening_pid(urlparse(base).port or 80)
        time.sleep(2.0)  # let the last start settle
        args.load_before = " ".join(f"{x:.2f}" for x in os.getloadavg())
        del full
        rec, summary = asyncio.run(the_class(base, pid, args))
        alone = report(rec, summary, args, server, pool_s)
        if args.flood:
            print()
            asyncio.run(wait_for(base, lambda s: s["ready"] >= s["size"] and not s["in_use"],
                                 POOL_TIMEOUT_S, "the pool full again"))
            time.sleep(2.0)
            args.load_before = " ".join(f"{x:.2f}" for x in os.getloadavg())
            rec, summary = asyncio.run(the_class(base, pid, args, flood=True))
            flooded = report(rec, summary, args, server, None, flood=True)
            print()
            compare(alone, flooded)
    return 0


if __name__ == "__main__":
    with results.recorded():
        code = main()
    sys.exit(code)
