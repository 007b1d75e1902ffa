"""How fast the dashboard reacts in a real browser, against the floor of the stack.

One run starts a real Voila server per case and drives headless Debian Chromium
(/usr/bin/chromium) through Playwright. The cases:

  floor             benchmarks/trivial_bqplot.ipynb: one FloatSlider whose observer sets one
                    bqplot Lines mark's y (Voila + ipywidgets + bqplot and nothing else);
  app               notebooks/app.ipynb, its isometric lab;
  app, no run ...   benchmarks/app_without_cache.ipynb: the same app keeping no run and
                    computing none ahead (musclelab/ui/cache.py), so that every press computes
                    its run, as a mouse drag to a new value does;
  rigid vs elastic  the app's fourth tab, chosen after the page has loaded (which builds the
                    lab): the three formulations per press, its five figures.

``--cases app,cold,comparison`` chooses among them (the floor always runs).

``--app NOTEBOOK`` measures one notebook beside the floor instead, e.g. the control
benchmarks/app_without_model.ipynb (the app's page with two force-length marks moved in one
batch message, without running the model). For each case it measures

  first render      page.goto to every figure drawn (for the app: the isometric lab's three
                    figures), read from performance.now() in the page, i.e. from the start of
                    the navigation; median of N fresh loads (each one a new browser context,
                    so a cold HTTP cache, and a new kernel);
  browser CPU      the CPU time all of Chromium's processes (browser, renderer, GPU, network)
                    used from page.goto to that moment (CDP SystemInfo.getProcessInfo, 10 ms
                    resolution), median over the same loads;
  tab opens         (for the app) a click on each of the other tabs, the first time, to its
                    lab's figures drawn (the lab is built in the kernel then), from the click
                    in the page (performance.now()); median over the loads, per tab;
  key -> redraw     ArrowRight (or ArrowLeft, towards the farther end of the range: every
                    press brings a new value) on the slider's noUi-handle (for the app: the
                    isometric total length) to the redrawn force-length figure, measured in the
                    page with performance.now(): from the keydown (a capturing listener on
                    window, the first page-side sight of the key) to the figure's last DOM
                    mutation (a MutationObserver on the figure; "last" = no further mutation
                    for QUIET_MS); median over the presses. The first mutation is shown too.
  key -> all figs   the same, to the last DOM mutation of ANY of the case's figures (for the
                    app: force-length, time and speed; the floor has only its one figure): when
                    the whole app has answered the key, not only the force-length plane.
  driver -> F-L     end to end, as a test driver sees it: from the Playwright press() call in
                    Python (time.time()) to the same last mutation of the force-length figure
                    (performance.timeOrigin + performance.now() in the page; one machine, one
                    clock). It adds the driver's and the browser's input path to key -> F-L.

Each press waits a random part of a display frame first (--no-jitter: it does not). Then it
prints a table with the ratios to the floor (targets: the app's first render within 1.15x the
floor, the redraws within 1.5x, every redraw column compared with the same floor; a tab opens
within 1 s).

    .venv/bin/python benchmarks/bench_ui.py           # full run, ~5 minutes
    .venv/bin/python benchmarks/bench_ui.py --quick   # fewer repetitions, ~2 minutes
    .venv/bin/python benchmarks/bench_ui.py --preheat # every server pre-heats a kernel, as
                                                      # `make app` does for the app

The pages are offline (see CHROMIUM_ARGS in tests/browser/browser_harness.py): Voila's Font
Awesome CSS from a CDN fails fast instead of loading, identically for every case.
"""

from __future__ import annotations

import argparse
import contextlib
import dataclasses
import os
import random
import statistics
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO / "tests" / "browser"))

import browser_harness as harness  # noqa: E402
import results  # noqa: E402  (benchmarks/results.py: RESULTS.md)

# Fresh page loads per case for the first-render median.
LOADS, QUICK_LOADS = 5, 2
# Measured key presses per case, after WARMUP presses that are not counted (the first updates
# pay for lazy imports and JIT warm-up in the kernel and the page).
PRESSES, QUICK_PRESSES = 30, 8
WARMUP, QUICK_WARMUP = 3, 2
# A redraw is over when the figure has not changed for this long. The app may update its marks
# in several comm messages; they arrive within a few ms of each other, far less than this.
QUIET_MS = 200
# Before each press, a random delay of up to one display frame (60 Hz), so that presses fall at
# random moments of the browser's frame clock, as a person's do. Without it (--no-jitter) each
# press follows the driver's round trip at a nearly fixed moment of the frame, and a redraw
# lands in the first or the second frame after the key for every press at once.
FRAME_S = 1.0 / 60.0
JITTER_SEED = 20261213
# A press that changes nothing within this time is an error (slider at its end, app broken).
REDRAW_TIMEOUT_MS = 20_000
# Page loads and kernel starts on a loaded 2-core machine.
RENDER_TIMEOUT_MS = 120_000
# After a page is closed its kernel is shut down; let that finish before the next measurement,
# so it does not compete for the CPU. After a render, let the kernel and the page go idle.
SETTLE_S = 1.0
# With --preheat, each load takes the pooled kernel and Voila refills the pool in the background
# (start a kernel, execute the notebook: ~3 s for the app here); the next load must find it full.
PREHEAT_REFILL_S = 8.0
# Targets: the app's redraws within 1.5x the floor, its first render within 1.15x, and a tab
# opened for the first time drawn within 1 s.
TARGET_RATIO = 1.5
RENDER_TARGET_RATIO = 1.15
TAB_TARGET_MS = 1000.0
# The app's other tabs: (tab text, the lab's CSS scope, its figures), opened in this order.
APP_TABS = (
    ("Isotonic", ".ml-lab-isotonic", ("ml-fig-force-length", "ml-fig-time", "ml-fig-speed")),
    ("Generic", ".ml-lab-generic", ("ml-fig-force-length", "ml-fig-time", "ml-fig-speed")),
    ("Quick release", ".ml-lab-quick_release",
     ("ml-fig-force-length", "ml-fig-time", "ml-fig-speed")),
    ("Rigid vs elastic", ".ml-lab-comparison",
     ("ml-fig-force-length", "ml-fig-time", "ml-fig-speed", "ml-fig-activation",
      "ml-fig-energy")),
)


class BenchError(RuntimeError):
    pass


@dataclass(frozen=True)
class Case:
    name: str
    notebook: Path
    scope: str  # CSS selector of the page part that holds the slider and the figures
    figures: tuple[str, ...]  # figure classes that must be drawn for "first render"
    slider: str = "ml-total-length"
    figure: str = "ml-fig-force-length"
    tab: str | None = None  # text of the app's tab to choose first (its lab is built then)
    target: bool = False  # the targets are checked for this case


FLOOR = Case("trivial bqplot (floor)", harness.TRIVIAL_NOTEBOOK, "body", ("ml-fig-force-length",))
APP = Case(
    "musclelab app (isometric)",
    harness.APP_NOTEBOOK,
    ".ml-lab-isometric",
    ("ml-fig-force-length", "ml-fig-time", "ml-fig-speed"),
    target=True,
)
# The same app with no run kept or computed ahead: each key press computes its run, as a mouse
# drag to a value not seen before does (benchmarks/app_without_cache.ipynb).
APP_COLD = dataclasses.replace(APP, name="app, no run computed ahead", target=False,
                               notebook=REPO / "benchmarks" / "app_without_cache.ipynb")
# The fourth tab, the rigid-vs-elastic lab: each press solves three formulations (its runs one
# step either side computed ahead, as in the isometric lab); "first render" includes choosing
# the tab, which builds the lab.
APP_COMPARISON = Case(
    "app, rigid vs elastic tab",
    harness.APP_NOTEBOOK,
    ".ml-lab-comparison",
    ("ml-fig-force-length", "ml-fig-time", "ml-fig-speed", "ml-fig-activation",
     "ml-fig-energy"),
    tab="Rigid vs elastic",
    target=True,
)
CASES = {"app": APP, "cold": APP_COLD, "comparison": APP_COMPARISON}

# performance.now() once every figure in the scope shows at least one drawn line, else false;
# the text of an error output if the notebook failed (Voila renders it as stderr output).
# Polled by page.wait_for_function on every animation frame.
DRAWN_JS = """([scope, figures]) => {
  const error = document.querySelector('[data-mime-type="application/vnd.jupyter.stderr"]');
  if (error) return error.innerText || 'error output';
  const root = document.querySelector(scope);
  if (!root) return false;
  for (const cls of figures) {
    const svg = root.querySelector(`.${cls} svg.svg-figure`);
    if (!svg || svg.getBoundingClientRect().width <= 0) return false;
    const lines = [...svg.querySelectorAll('path.line')];
    if (!lines.some(p => (p.getAttribute('d') || '').length > 0)) return false;
  }
  return performance.now();
}"""

# window.__mlPending: after the next keydown, the times to the first and the last mutation of the
# measured figure (the force-length plane) and to the last mutation of any of the case's figures
# (for the app: all three); resolved once none of them has changed for quietMs.
ARM_JS = """([selector, allSelectors, quietMs, timeoutMs]) => {
  const figure = document.querySelector(selector);
  const all = allSelectors.map(s => document.querySelector(s)).filter(f => f);
  window.__mlPending = new Promise((resolve, reject) => {
    let tKey = null, tFirst = null, tLast = null, tAll = null, quiet = null;
    const onKey = () => { tKey = performance.now(); };
    window.addEventListener('keydown', onKey, {capture: true, once: true});
    const observer = new MutationObserver((records) => {
      if (tKey === null) return;  // not caused by our key press
      const now = performance.now();
      if (records.some(r => figure.contains(r.target))) {
        if (tFirst === null) tFirst = now;
        tLast = now;
      }
      tAll = now;
      clearTimeout(quiet);
      quiet = setTimeout(done, quietMs);
    });
    const giveUp = setTimeout(() => {
      observer.disconnect();
      reject(new Error(`no redraw within ${timeoutMs} ms of the key press`));
    }, timeoutMs);
    function done() {
      if (tLast === null) return;  // only the other figures changed so far: keep waiting
      observer.disconnect();
      clearTimeout(giveUp);
      // epoch ms of the last change of the measured figure, for the driver-side figure
      resolve({first: tFirst - tKey, last: tLast - tKey, all: tAll - tKey,
               lastEpoch: performance.timeOrigin + tLast});
    }
    for (const f of new Set([figure, ...all])) {
      observer.observe(f, {subtree: true, childList: true, attributes: true,
                           characterData: true});
    }
  });
}"""


def fresh_page(browser):
    context = browser.new_context(viewport=harness.VIEWPORT)
    context.set_default_timeout(RENDER_TIMEOUT_MS)
    page = context.new_page()
    # Voila has no beforeunload prompt; accept any so that close() really closes.
    page.on("dialog", lambda d: d.accept())
    return context, page


def close(context, page, settle_s: float) -> None:
    """Close with beforeunload, which sends Voila's kernel-shutdown beacon; then settle."""
    with page.expect_event("close", timeout=10_000):
        page.close(run_before_unload=True)
    context.close()
    time.sleep(settle_s)


def load_and_wait(page, url: str, case: Case) -> float:
    """Navigate, wait until the case's figures are drawn; return that moment in page time."""
    page.goto(url)
    if case.tab:
        page.locator(".widget-tab .lm-TabBar-tab", has_text=case.tab).click(
            timeout=RENDER_TIMEOUT_MS)
    handle = page.wait_for_function(
        DRAWN_JS, arg=[case.scope, list(case.figures)], polling="raf",
        timeout=RENDER_TIMEOUT_MS,
    )
    value = handle.json_value()
    if isinstance(value, str):
        raise BenchError(f"{case.notebook.name} failed in Voila: {value[:2000]}")
    return float(value)


def browser_cpu_s(cdp) -> float:
    """The CPU time (s) all of Chromium's processes have used so far."""
    info = cdp.send("SystemInfo.getProcessInfo")["processInfo"]
    return sum(float(p.get("cpuTime", 0.0)) for p in info)


# The moment of the next pointerdown anywhere in the page (the first page-side sight of a
# click), as window.__mlClickAt.
ARM_CLICK_JS = """() => {
  window.__mlClickAt = null;
  window.addEventListener('pointerdown', () => { window.__mlClickAt = performance.now(); },
                          {capture: true, once: true});
}"""


def open_tabs_ms(page) -> dict[str, float]:
    """Each of the app's other tabs clicked for the first time: the ms from the click (its
    pointerdown in the page) to the lab's figures drawn."""
    out = {}
    for text, scope, figures in APP_TABS:
        page.evaluate(ARM_CLICK_JS)
        page.locator(".widget-tab .lm-TabBar-tab", has_text=text).click(
            timeout=RENDER_TIMEOUT_MS)
        handle = page.wait_for_function(DRAWN_JS, arg=[scope, list(figures)], polling="raf",
                                        timeout=RENDER_TIMEOUT_MS)
        value = handle.json_value()
        if isinstance(value, str):
            raise BenchError(f"the {text} tab failed: {value[:2000]}")
        out[text] = float(value) - float(page.evaluate("() => window.__mlClickAt"))
    return out


def first_render_ms(browser, cdp, url: str, case: Case, settle_s: float, tabs: bool = False):
    """(first render in ms, the browser's CPU time for it in s, and, with ``tabs``, the ms
    each other tab of the app took to open the first time)."""
    context, page = fresh_page(browser)
    try:
        cpu0 = browser_cpu_s(cdp)
        rendered = load_and_wait(page, url, case)
        cpu = browser_cpu_s(cdp) - cpu0
        opened = {}
        if tabs:
            time.sleep(SETTLE_S)
            opened = open_tabs_ms(page)
        return rendered, cpu, opened
    finally:
        close(context, page, settle_s)


def key_to_redraw_ms(browser, url: str, case: Case, presses: int, warmup: int, settle_s: float,
                     jitter: bool = True):
    """(first-mutation, last-mutation, last-mutation-of-all-figures, driver-to-last-mutation
    times) of ``presses`` key presses, in ms."""
    context, page = fresh_page(browser)
    try:
        load_and_wait(page, url, case)
        time.sleep(SETTLE_S)
        scope = page.locator(case.scope)
        handle = harness.slider_handle(scope, case.slider)
        figure = f"{case.scope} .{case.figure}"
        every = [f"{case.scope} .{cls}" for cls in case.figures]
        lo, hi, now = (float(handle.get_attribute(a))
                       for a in ("aria-valuemin", "aria-valuemax", "aria-valuenow"))
        # Always towards the farther end: every press brings a value not shown before (the
        # sliders have room for far more than warmup + presses steps).
        key = "ArrowRight" if hi - now >= now - lo else "ArrowLeft"
        handle.focus()
        first, last, whole, driver = [], [], [], []
        rng = random.Random(JITTER_SEED)  # the same delays for every case
        for i in range(warmup + presses):
            page.evaluate(ARM_JS, [figure, every, QUIET_MS, REDRAW_TIMEOUT_MS])
            if jitter:  # a key press at a random moment of the display frame, as a person's
                time.sleep(rng.uniform(0.0, FRAME_S))
            pressed_ms = time.time() * 1e3  # the same machine's clock as the page's timeOrigin
            handle.press(key)
            times = page.evaluate("() => window.__mlPending")
            if i >= warmup:
                first.append(times["first"])
                last.append(times["last"])
                whole.append(times["all"])
                driver.append(times["lastEpoch"] - pressed_ms)
        return first, last, whole, driver
    finally:
        close(context, page, settle_s)


def _load_average() -> str:
    try:
        with open("/proc/loadavg") as f:
            return " ".join(f.read().split()[:3])
    except OSError:
        return "unknown"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="fewer repetitions")
    parser.add_argument("--app", type=Path, metavar="NOTEBOOK",
                        help="measure only this notebook beside the floor (it must show an "
                             "isometric lab; for experiments)")
    parser.add_argument("--no-jitter", action="store_true",
                        help="press right after the driver's round trip, at a nearly fixed "
                             "moment of the display frame (no random delay)")
    parser.add_argument("--preheat", action="store_true",
                        help="every Voila server keeps one pre-heated kernel (as `make app`)")
    parser.add_argument("--cases", default=",".join(CASES),
                        help="which cases beside the floor, comma-separated, of "
                             f"{', '.join(CASES)} (default: all)")
    args = parser.parse_args(argv)
    loads = QUICK_LOADS if args.quick else LOADS
    presses = QUICK_PRESSES if args.quick else PRESSES
    warmup = QUICK_WARMUP if args.quick else WARMUP

    missing = harness.chromium_missing_reason()
    if missing:
        print(f"bench_ui: {missing}", file=sys.stderr)
        return 2
    if args.app:
        cases = (FLOOR, dataclasses.replace(APP, name=args.app.stem[:28],
                                            notebook=args.app.resolve()))
    else:
        names = [n.strip() for n in args.cases.split(",") if n.strip()]
        unknown = [n for n in names if n not in CASES]
        if unknown or not names:
            parser.error(f"--cases: unknown {', '.join(unknown) or '(none given)'}; "
                         f"choose from {', '.join(CASES)}")
        cases = (FLOOR, *(CASES[n] for n in names))
    try:
        results, version = measure(cases, loads=loads, presses=presses, warmup=warmup,
                                   preheat=args.preheat, jitter=not args.no_jitter)
    except (BenchError, RuntimeError, FileNotFoundError) as exc:
        print(f"bench_ui: {exc}\n(server logs: {harness.ARTIFACTS}/bench-voila-*.log)",
              file=sys.stderr)
        return 1
    print_table(results, cases, loads=loads, presses=presses, version=version,
                preheat=args.preheat, jitter=not args.no_jitter)
    return 0


def measure(cases, *, loads: int, presses: int, warmup: int, preheat: bool, jitter: bool):
    from playwright.sync_api import sync_playwright

    extra = harness.VOILA_PREHEAT_ARGS if preheat else ()
    settle_s = PREHEAT_REFILL_S if preheat else SETTLE_S

    results: dict[str, dict[str, float]] = {c.name: {} for c in cases}
    with tempfile.TemporaryDirectory(prefix="bench_ui-") as tmp, contextlib.ExitStack() as stack:
        env = harness.isolated_jupyter_env(Path(tmp))
        urls = {
            case.name: stack.enter_context(harness.voila_server(
                case.notebook, env=env, extra_args=extra,
                log_path=harness.ARTIFACTS / f"bench-voila-{i}-{case.notebook.stem}.log"))
            for i, case in enumerate(cases)
        }
        playwright = stack.enter_context(sync_playwright())
        browser = harness.launch_chromium(playwright)
        cdp = browser.new_browser_cdp_session()
        try:
            # Interleaved loads, so that a slow phase of the machine hits every case alike.
            renders: dict[str, list[float]] = {c.name: [] for c in cases}
            cpus: dict[str, list[float]] = {c.name: [] for c in cases}
            tabs: dict[str, list[float]] = {text: [] for text, _, _ in APP_TABS}
            for _ in range(loads):
                for case in cases:
                    rendered, cpu, opened = first_render_ms(
                        browser, cdp, urls[case.name], case, settle_s,
                        tabs=case is APP)
                    renders[case.name].append(rendered)
                    cpus[case.name].append(cpu)
                    for text, ms in opened.items():
                        tabs[text].append(ms)
            for case in cases:
                first, last, whole, driver = key_to_redraw_ms(
                    browser, urls[case.name], case, presses, warmup, settle_s, jitter
                )
                results[case.name] = {
                    "render": statistics.median(renders[case.name]),
                    "cpu": statistics.median(cpus[case.name]),
                    "first": statistics.median(first),
                    "last": statistics.median(last),
                    "last_min": min(last),
                    "last_max": max(last),
                    "all": statistics.median(whole),
                    "driver": statistics.median(driver),
                }
            version = browser.version
        finally:
            browser.close()
    results["tabs"] = {text: statistics.median(ms) for text, ms in tabs.items() if ms}
    return results, version


def print_table(
    results, cases, *, loads: int, presses: int, version: str, preheat: bool, jitter: bool
) -> None:
    floor = results[cases[0].name]
    kernels = "pre-heated kernels" if preheat else "a new kernel per load"
    moment = ("at random moments of the frame" if jitter
              else "right after the driver's round trip (no jitter)")
    print(f"bench_ui: Chromium {version}, {os.cpu_count()} CPUs, {kernels}; medians of {loads} "
          f"fresh page loads and {presses} key presses (after warm-up), {moment}; quiet "
          f"window {QUIET_MS} ms")
    header = (f"{'case':<28} {'first render':>13} {'browser CPU':>12} {'key->1st change':>16} "
              f"{'key->F-L redraw':>16} {'(min..max)':>11} {'key->all figures':>17} "
              f"{'driver->F-L redraw':>19}")
    print(header + "\n" + f"{'':<28} {'[ms]':>13} {'[s]':>12} {'[ms]':>16} {'[ms]':>16} "
          f"{'':>11} {'[ms]':>17} {'[ms]':>19}")
    print("-" * len(header))
    keys = ("render", "cpu", "first", "last", "all", "driver")
    for case in cases:
        r = results[case.name]
        spread = f"{r['last_min']:.0f}..{r['last_max']:.0f}"
        print(f"{case.name:<28} {r['render']:>13.0f} {r['cpu']:>12.2f} {r['first']:>16.1f} "
              f"{r['last']:>16.1f} {spread:>11} {r['all']:>17.1f} {r['driver']:>19.1f}")
    print("ratio to the floor:")
    for case in cases[1:]:
        ratios = {key: results[case.name][key] / floor[key] for key in keys}
        print(f"  {case.name:<26} {ratios['render']:>13.2f} {ratios['cpu']:>12.2f} "
              f"{ratios['first']:>16.2f} {ratios['last']:>16.2f} {'':>11} "
              f"{ratios['all']:>17.2f} {ratios['driver']:>19.2f}")
    print("key->: from the keydown in the page; driver->: from the Playwright press() call in "
          "Python (end to end)\nF-L redraw: last change of the force-length figure; all "
          "figures: last change of any of the case's figures (the floor has one)\nbrowser "
          "CPU: every Chromium process, from page.goto to the first render")
    tabs = results.get("tabs", {})
    if tabs:
        print("the app's other tabs, opened for the first time (click to the lab's figures "
              "drawn), median [ms]: " + ", ".join(f"{t} {ms:.0f}" for t, ms in tabs.items()))
    for case in [c for c in cases[1:] if c.target] or cases[1:2]:
        app = results[case.name]
        ratios = {key: app[key] / floor[key] for key in keys}
        checks = [("key->F-L redraw", "last", TARGET_RATIO), ("key->all figures", "all",
                                                              TARGET_RATIO),
                  ("driver->F-L redraw", "driver", TARGET_RATIO)]
        if not case.tab:  # the first page; a tab's first opening has its own target
            checks.insert(0, ("first render", "render", RENDER_TARGET_RATIO))
        for what, key, target in checks:
            verdict = "met" if ratios[key] <= target else "MISSED"
            print(f"target {what} <= {target}x floor ({case.name}): {verdict} "
                  f"({ratios[key]:.2f}x)")
    if tabs:
        slowest = max(tabs, key=tabs.get)
        verdict = "met" if tabs[slowest] <= TAB_TARGET_MS else "MISSED"
        print(f"target a tab opens within {TAB_TARGET_MS:.0f} ms: {verdict} (slowest: "
              f"{slowest}, {tabs[slowest]:.0f} ms)")
    print(f"load average (1, 5, 15 min) at the end: {_load_average()}")


if __name__ == "__main__":
    with results.recorded():
        code = main()
    sys.exit(code)
