"""The class pool's rules (musclelab/classroom/pool.py) with fake kernels: pacing, handing
out, never shutting down a ready kernel, shutting down those whose student left."""

from __future__ import annotations

import asyncio
import itertools
import time

import pytest

from musclelab.classroom.cpu import CpuMeter, default_busy_limit, read_cpu_times
from musclelab.classroom.pool import ClassPool, PoolBusy, PoolSettings, TooManyPages

# A fake kernel start takes this long; real ones take 1-2 s.
START_S = 0.02
# Long enough for the pool to react to anything (a few fake starts), short for the suite.
SETTLE_S = 0.3
# Deadline of every scenario: a pool that hangs fails instead of blocking the suite.
SCENARIO_TIMEOUT_S = 10.0


class FakeKernels:
    """start/shutdown/alive for a pool, with a record of what happened."""

    def __init__(self, start_s: float = START_S):
        self.start_s = start_s
        self.ids = (f"k{i}" for i in itertools.count(1))
        self.running: set[str] = set()
        self.shut_down: list[str] = []
        self.started_at: list[float] = []
        self.now_starting = 0
        self.most_at_once = 0
        self.fail_next = 0
        self.block = None  # an asyncio.Event: starts wait for it

    async def start(self):
        self.now_starting += 1
        self.most_at_once = max(self.most_at_once, self.now_starting)
        self.started_at.append(asyncio.get_running_loop().time())
        try:
            if self.block is not None:
                await self.block.wait()
            await asyncio.sleep(self.start_s)
            if self.fail_next:
                self.fail_next -= 1
                raise RuntimeError("kernel died during start")
            kid = next(self.ids)
            self.running.add(kid)
            return kid, {"page": f"<html>{kid}</html>"}
        finally:
            self.now_starting -= 1

    async def shutdown(self, kid):
        self.running.discard(kid)
        self.shut_down.append(kid)

    async def alive(self, kid):
        return kid in self.running


def make_pool(kernels: FakeKernels, *, busy=lambda: None, clock=None, **settings) -> ClassPool:
    defaults = dict(size=3, look_s=0.02, sweep_s=0.05, retry_s=0.01, max_defer_s=5.0,
                    busy_limit=0.5)
    defaults.update(settings)
    extra = {} if clock is None else {"clock": clock}
    return ClassPool(PoolSettings(**defaults), start=kernels.start, shutdown=kernels.shutdown,
                     alive=kernels.alive, busy=busy, **extra)


def run(scenario):
    asyncio.run(asyncio.wait_for(scenario(), SCENARIO_TIMEOUT_S))


async def until(condition, timeout_s: float = 5.0, what: str = "condition"):
    loop = asyncio.get_running_loop()
    end = loop.time() + timeout_s
    while not condition():
        if loop.time() > end:
            raise AssertionError(f"{what} not reached within {timeout_s} s")
        await asyncio.sleep(0.005)


# --- filling and pacing -------------------------------------------------------------------


def test_fills_to_class_size_one_kernel_at_a_time():
    kernels = FakeKernels()

    async def scenario():
        pool = make_pool(kernels, size=4)
        pool.open()
        await until(lambda: len(pool.ready) == 4, what="4 ready kernels")
        await asyncio.sleep(SETTLE_S)
        assert pool.counts() == {"ready": 4, "starting": 0, "in_use": 0, "waiting": 0,
                                 "size": 4, "kernel_cap": 8, "refused": 0}
        assert len(kernels.started_at) == 4  # no more than the class needs
        assert kernels.most_at_once == 1
        await pool.close()

    run(scenario)


def test_a_page_takes_a_ready_kernel_and_the_pool_refills():
    kernels = FakeKernels()

    async def scenario():
        pool = make_pool(kernels, size=2)
        pool.open()
        await until(lambda: len(pool.ready) == 2)
        first = list(pool.ready)[0]
        got = await pool.take()
        assert got == first  # the oldest ready kernel, with what its page needs
        assert pool.counts()["in_use"] == 1
        await until(lambda: len(pool.ready) == 2, what="refilled pool")
        assert len(kernels.running) == 3
        await pool.close()

    run(scenario)


def test_kernels_started_ahead_stop_at_max_kernels():
    kernels = FakeKernels()

    async def scenario():
        pool = make_pool(kernels, size=2, max_kernels=3)
        pool.open()
        await until(lambda: len(pool.ready) == 2)
        await pool.take()
        await pool.take()
        await asyncio.sleep(SETTLE_S)
        # two in use, one ready: three in all, no further start ahead of demand
        assert pool.counts()["ready"] == 1
        assert len(kernels.started_at) == 3
        kid, _ = await pool.take()
        assert kid in kernels.running
        await pool.close()

    run(scenario)


def test_waiting_pages_never_take_the_pool_past_max_kernels():
    """A crowd of pages (a script, a reload loop, many students at once) waits for kernels to
    be freed once max_kernels run; it does not start more."""
    kernels = FakeKernels()
    clock = Clock()

    async def scenario():
        pool = make_pool(kernels, size=2, max_kernels=4, clock=clock, connect_timeout_s=60.0,
                         handout_timeout_s=5.0)
        pool.open()
        await until(lambda: len(pool.ready) == 2)
        pages = [asyncio.create_task(pool.take()) for _ in range(10)]
        await until(lambda: sum(p.done() for p in pages) == 4, what="4 pages served")
        await asyncio.sleep(SETTLE_S)
        assert len(kernels.running) == 4 and len(kernels.started_at) == 4
        assert pool.counts()["waiting"] == 6 and pool.demand() <= 0
        # the pages that never connected are shut down: as many more are served, no more
        clock.now += 60.0
        assert len(await pool.sweep()) == 4
        await until(lambda: sum(p.done() for p in pages) == 8, what="8 pages served")
        await asyncio.sleep(SETTLE_S)
        assert len(kernels.running) == 4 and pool.counts()["waiting"] == 2
        for page in pages:
            page.cancel()
        await asyncio.gather(*pages, return_exceptions=True)
        await pool.close()

    run(scenario)


# --- one client's share ---------------------------------------------------------------------


def test_a_client_holds_at_most_per_client_kernels_and_others_are_served():
    kernels = FakeKernels()
    clock = Clock()

    async def scenario():
        pool = make_pool(kernels, size=3, per_client=2, clock=clock, connect_timeout_s=60.0)
        pool.open()
        await until(lambda: len(pool.ready) == 3)
        a1, _ = await pool.take(client="10.0.0.1")
        await pool.take(client="10.0.0.1")
        with pytest.raises(TooManyPages) as refused:
            await pool.take(client="10.0.0.1")
        assert (refused.value.held, refused.value.limit) == (2, 2)
        assert pool.held_by("10.0.0.1") == 2 and pool.counts()["refused"] == 1
        # other clients, and callers that name none, are served as before
        await pool.take(client="10.0.0.2")
        await pool.take(client="10.0.0.2")
        await pool.take()
        # one of the first client's kernels shut down: it may have another
        pool.connected(a1)
        pool.disconnected(a1)
        clock.now += pool.settings.grace_s
        await pool.sweep()
        assert pool.held_by("10.0.0.1") == 1
        await pool.take(client="10.0.0.1")
        await pool.close()

    run(scenario)


def test_a_clients_waiting_pages_count_and_a_page_that_gave_up_does_not():
    kernels = FakeKernels()

    async def scenario():
        pool = make_pool(kernels, size=1, per_client=2)
        pool.open()
        await until(lambda: len(pool.ready) == 1)
        kernels.block = asyncio.Event()  # no further kernel for now
        await pool.take(client="flood")
        waiting = asyncio.create_task(pool.take(client="flood"))
        await until(lambda: pool.counts()["waiting"] == 1)
        with pytest.raises(TooManyPages):  # one in use, one waiting: that is two
            await pool.take(client="flood")
        student = asyncio.create_task(pool.take(client="student"))
        await until(lambda: pool.counts()["waiting"] == 2)
        waiting.cancel()  # the flooder's page went away
        await asyncio.gather(waiting, return_exceptions=True)
        assert pool.held_by("flood") == 1 and pool.counts()["waiting"] == 1
        kernels.block.set()
        kid, _ = await student  # the next kernel goes to the student, not to the page gone
        assert pool.held_by("student") == 1 and kid in pool.in_use()
        await pool.close()

    run(scenario)


def test_pages_of_one_client_asking_at_once_get_at_most_per_client():
    """The check and the handout are one step: pages asking at the same moment, while the
    pool checks its ready kernels, cannot together take more."""
    kernels = FakeKernels()

    async def scenario():
        pool = make_pool(kernels, size=4, per_client=2)
        pool.open()
        await until(lambda: len(pool.ready) == 4)
        outcomes = await asyncio.gather(*(pool.take(client="flood") for _ in range(6)),
                                        return_exceptions=True)
        served = [o for o in outcomes if not isinstance(o, BaseException)]
        assert len(served) == 2
        assert all(isinstance(o, TooManyPages) for o in outcomes if o not in served)
        await pool.close()

    run(scenario)


def test_starts_ahead_wait_for_the_machine_while_students_work():
    """With someone working and the machine busier than busy_limit, a start ahead of demand
    waits up to max_defer_s; it goes as soon as the machine has room."""
    kernels = FakeKernels()
    readings = {"busy": 1.0}

    async def scenario():
        pool = make_pool(kernels, size=1, busy=lambda: readings["busy"], max_defer_s=60.0)
        pool.open()
        await until(lambda: len(pool.ready) == 1)  # nobody works yet: no wait
        await pool.take()
        await asyncio.sleep(SETTLE_S)
        assert len(kernels.started_at) == 1, "a refill started while the machine was busy"
        assert pool.counts()["ready"] == 0
        readings["busy"] = 0.2
        await until(lambda: len(pool.ready) == 1, what="refill once the machine had room")
        await pool.close()

    run(scenario)


def test_a_start_ahead_is_deferred_at_most_max_defer():
    kernels = FakeKernels()

    async def scenario():
        loop = asyncio.get_running_loop()
        pool = make_pool(kernels, size=1, busy=lambda: 1.0, max_defer_s=0.4)
        pool.open()
        await until(lambda: len(pool.ready) == 1)
        await pool.take()
        handed = loop.time()
        await until(lambda: len(pool.ready) == 1, what="refill after max_defer_s")
        waited = kernels.started_at[1] - handed
        assert 0.4 <= waited < 0.4 + SETTLE_S
        await pool.close()

    run(scenario)


def test_a_waiting_page_is_served_at_once_even_on_a_busy_machine():
    kernels = FakeKernels()

    async def scenario():
        loop = asyncio.get_running_loop()
        pool = make_pool(kernels, size=1, busy=lambda: 1.0, max_defer_s=60.0)
        pool.open()
        await until(lambda: len(pool.ready) == 1)
        await pool.take()
        t0 = loop.time()
        kid, _ = await pool.take()  # none ready: waits for the next start, which is not paced
        assert loop.time() - t0 < SETTLE_S
        assert kid in kernels.running
        await pool.close()

    run(scenario)


def test_waiting_pages_are_served_in_order_of_arrival():
    kernels = FakeKernels()

    async def scenario():
        pool = make_pool(kernels, size=1, max_kernels=4)
        pool.open()
        await until(lambda: len(pool.ready) == 1)
        kernels.block = asyncio.Event()  # hold the next starts
        await pool.take()
        order = []

        async def page(name):
            kid, _ = await pool.take()
            order.append((name, kid))

        pages = [asyncio.create_task(page(n)) for n in ("first", "second", "third")]
        await until(lambda: pool.counts()["waiting"] == 3)
        kernels.block.set()
        await asyncio.gather(*pages)
        assert [name for name, _ in order] == ["first", "second", "third"]
        assert [kid for _, kid in order] == ["k2", "k3", "k4"]
        await pool.close()

    run(scenario)


def test_a_page_waits_at_most_handout_timeout():
    kernels = FakeKernels()

    async def scenario():
        kernels.block = asyncio.Event()  # no kernel ever comes
        pool = make_pool(kernels, size=1, handout_timeout_s=0.2)
        pool.open()
        with pytest.raises(PoolBusy, match="no kernel free within"):
            await pool.take()
        assert pool.counts()["waiting"] == 0
        await pool.close()

    run(scenario)


def test_a_failed_start_is_retried():
    kernels = FakeKernels()
    kernels.fail_next = 2

    async def scenario():
        pool = make_pool(kernels, size=2)
        pool.open()
        await until(lambda: len(pool.ready) == 2, what="pool full after two failed starts")
        assert len(kernels.started_at) == 4
        await pool.close()

    run(scenario)


def test_close_answers_waiting_pages_and_stops_starting():
    kernels = FakeKernels()

    async def scenario():
        kernels.block = asyncio.Event()
        pool = make_pool(kernels, size=1)
        pool.open()
        page = asyncio.create_task(pool.take())
        await until(lambda: pool.counts()["waiting"] == 1)
        await pool.close()
        with pytest.raises(PoolBusy):
            await page
        kernels.block.set()
        await asyncio.sleep(SETTLE_S)
        assert kernels.running == set()

    run(scenario)


# --- who is shut down ---------------------------------------------------------------------


class Clock:
    def __init__(self):
        self.now = 1000.0

    def __call__(self):
        return self.now


def test_ready_kernels_are_never_shut_down():
    kernels = FakeKernels()
    clock = Clock()

    async def scenario():
        pool = make_pool(kernels, size=3, clock=clock, grace_s=1.0, connect_timeout_s=1.0)
        pool.open()
        await until(lambda: len(pool.ready) == 3)
        clock.now += 1e6  # any time later
        assert pool.due() == []
        assert await pool.sweep() == []
        assert kernels.shut_down == []
        assert len(pool.ready) == 3
        await pool.close()

    run(scenario)


def test_a_left_page_kernel_is_shut_down_after_the_grace_period():
    kernels = FakeKernels()
    clock = Clock()

    async def scenario():
        pool = make_pool(kernels, size=1, clock=clock, grace_s=30.0, connect_timeout_s=60.0)
        pool.open()
        await until(lambda: len(pool.ready) == 1)
        kid, _ = await pool.take()
        pool.connected(kid)
        clock.now += 600.0  # a long lesson, connected all along
        assert pool.due() == []
        pool.disconnected(kid)
        clock.now += 29.0
        assert pool.due() == []
        clock.now += 1.0
        assert pool.due() == [kid]
        assert await pool.sweep() == [kid]
        assert kernels.shut_down == [kid]
        assert pool.counts()["in_use"] == 0
        await until(lambda: len(pool.ready) == 1, what="refill")
        await pool.close()

    run(scenario)


def test_a_reload_within_the_grace_period_keeps_the_kernel():
    kernels = FakeKernels()
    clock = Clock()

    async def scenario():
        pool = make_pool(kernels, size=1, clock=clock, grace_s=30.0)
        pool.open()
        await until(lambda: len(pool.ready) == 1)
        kid, _ = await pool.take()
        pool.connected(kid)
        pool.disconnected(kid)
        clock.now += 20.0
        pool.connected(kid)  # the page came back
        clock.now += 100.0
        assert pool.due() == []
        # a second tab on the same kernel: the kernel stays while one of them is open
        pool.connected(kid)
        pool.disconnected(kid)
        clock.now += 100.0
        assert pool.due() == []
        await pool.close()

    run(scenario)


def test_a_page_that_never_connects_is_shut_down_after_connect_timeout():
    kernels = FakeKernels()
    clock = Clock()

    async def scenario():
        pool = make_pool(kernels, size=1, clock=clock, grace_s=5.0, connect_timeout_s=60.0)
        pool.open()
        await until(lambda: len(pool.ready) == 1)
        kid, _ = await pool.take()  # e.g. a plain HTTP client, or a tab closed at once
        clock.now += 59.0
        assert pool.due() == []
        clock.now += 1.0
        assert pool.due() == [kid]
        await pool.close()

    run(scenario)


def test_a_ready_kernel_that_died_is_replaced_and_never_handed_out():
    kernels = FakeKernels()

    async def scenario():
        pool = make_pool(kernels, size=2)
        pool.open()
        await until(lambda: len(pool.ready) == 2)
        dead = pool.ready[0][0]
        kernels.running.discard(dead)  # killed from outside
        kid, _ = await pool.take()
        assert kid != dead
        await until(lambda: len(pool.ready) == 2 and not pool.is_ready(dead))
        # dying in the pool is noticed by the sweep as well
        other = pool.ready[0][0]
        kernels.running.discard(other)
        await until(lambda: other in kernels.shut_down, what="sweep of the dead kernel")
        await until(lambda: len(pool.ready) == 2, what="replacement")
        await pool.close()

    run(scenario)


def test_a_kernel_shut_down_elsewhere_is_forgotten():
    kernels = FakeKernels()

    async def scenario():
        pool = make_pool(kernels, size=1)
        pool.open()
        await until(lambda: len(pool.ready) == 1)
        kid, _ = await pool.take()
        pool.forget(kid)  # the page's own shutdown request
        assert pool.counts()["in_use"] == 0
        pool.disconnected(kid)  # late news of it changes nothing
        assert pool.due(now=1e12) == []
        await pool.close()

    run(scenario)


# --- settings and the processor meter -------------------------------------------------------


@pytest.mark.parametrize(("field", "value", "words"), [
    ("size", 0, "size must be a whole number > 0, got 0"),
    ("concurrency", 1.5, "concurrency must be a whole number > 0"),
    ("grace_s", -1.0, "grace_s must be a number >= 0, got -1.0"),
    ("handout_timeout_s", 0.0, "handout_timeout_s must be a number > 0"),
    ("busy_limit", 1.5, r"busy_limit must be in \[0, 1\], got 1.5"),
    ("max_kernels", 2, r"max_kernels must be >= size \(30\), got 2"),
    ("per_client", 0, "per_client must be a whole number > 0, got 0"),
])
def test_settings_are_checked(field, value, words):
    with pytest.raises(ValueError, match=words):
        PoolSettings(**{field: value})


def test_cpu_meter_reports_the_busy_fraction_between_looks(tmp_path):
    stat = tmp_path / "stat"

    def write(user, idle, iowait):
        # cpu user nice system idle iowait irq softirq steal guest guest_nice
        stat.write_text(f"cpu  {user} 0 0 {idle} {iowait} 0 0 0 50 0\ncpu0 1 2 3 4\n")

    meter = CpuMeter(read=lambda: read_cpu_times(stat))
    write(100, 100, 0)
    assert meter.busy() is None  # the first look only starts the window
    write(175, 110, 15)  # 75 busy ticks out of 100; iowait counts as idle; guest not twice
    assert meter.busy() == pytest.approx(0.75)
    assert read_cpu_times(tmp_path / "missing") is None
    assert CpuMeter(read=lambda: None).busy() is None


def test_this_machine_has_a_cpu_meter_and_a_limit_with_one_processor_free():
    if read_cpu_times() is None:
        pytest.skip("no /proc/stat (not Linux)")
    meter = CpuMeter()
    meter.busy()
    end = time.monotonic() + 0.2  # the kernel counts in ticks of 10 ms
    while time.monotonic() < end:
        pass
    assert 0.0 < meter.busy() <= 1.0
    assert default_busy_limit(2) == 0.5
    assert default_busy_limit(4) == 0.75
    assert default_busy_limit(1) == 0.5
