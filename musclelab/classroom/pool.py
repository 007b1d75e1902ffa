"""A class's kernels: started ahead and kept ready, handed out one per page, shut down once the
student has left. Plain asyncio and no Voila (``kernels`` plugs it into Voila's kernel manager),
so that the policy can be tested on its own.

The rules:

* ``size`` kernels are kept ready (started, the app already run in them). They are started one
  at a time (``concurrency``): a start keeps one processor busy for 1-2 s.
* There are never more than ``max_kernels`` kernels in all (ready, starting and handed out;
  default 2 x ``size``), whoever asks: the machine is sized for that many.
* While students work, a kernel is started ahead of demand only when the machine was at most
  ``busy_limit`` busy over the last ``look_s`` seconds (or once ``max_defer_s`` has passed).
  With nobody working, the pool fills at once.
* A page that finds no ready kernel waits for the next one started (at once, not paced, and in
  order of arrival; at ``max_kernels``, for the next one freed), at most ``handout_timeout_s``.
* One client (a page's address, ``take(client=...)``) holds at most ``per_client`` kernels
  (handed out and not yet shut down, plus its pages still waiting for one): a further page
  from it is refused at once (``TooManyPages``), so that a script or a reload loop cannot take
  the class's kernels or queue ahead of arriving students.
* A kernel that has been handed out is shut down ``grace_s`` after its last websocket closed
  (page closed, tab gone, network lost for longer than that), or ``connect_timeout_s`` after
  it was handed out if its page never connected.
* A ready kernel is never shut down, except when it has died.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import time
from collections import deque
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from typing import Any

from .cpu import default_busy_limit

# After a failed start (kernel or notebook), wait this long before the next, doubling up to
# RETRY_MAX_S while starts keep failing.
RETRY_MAX_S = 60.0


class PoolBusy(Exception):
    """No kernel could be handed out in time (or the pool is closed)."""


class TooManyPages(PoolBusy):
    """The client already holds ``per_client`` kernels (``held``: how many)."""

    def __init__(self, client: str, held: int, limit: int):
        super().__init__(f"{client} already holds {held} kernels (at most {limit})")
        self.client = client
        self.held = held
        self.limit = limit


def _positive(name: str, value: float, *, whole: bool = False, zero: bool = False) -> None:
    ok = value >= 0 if zero else value > 0
    if whole and value != int(value):
        ok = False
    if not ok:
        need = "a whole number" if whole else "a number"
        bound = ">= 0" if zero else "> 0"
        raise ValueError(f"{name} must be {need} {bound}, got {value!r}")


@dataclass(frozen=True)
class PoolSettings:
    """How many kernels, how fast, how long (see the module docstring); times in s."""

    size: int = 30
    max_kernels: int | None = None  # None: 2 * size
    per_client: int | None = None  # None: no limit per client
    concurrency: int = 1
    grace_s: float = 30.0
    connect_timeout_s: float = 60.0
    handout_timeout_s: float = 120.0
    busy_limit: float = field(default_factory=default_busy_limit)
    look_s: float = 1.0
    max_defer_s: float = 15.0
    sweep_s: float = 2.0
    retry_s: float = 5.0

    def __post_init__(self):
        _positive("size", self.size, whole=True)
        _positive("concurrency", self.concurrency, whole=True)
        if self.max_kernels is not None:
            _positive("max_kernels", self.max_kernels, whole=True)
            if self.max_kernels < self.size:
                raise ValueError(f"max_kernels must be >= size ({self.size}), "
                                 f"got {self.max_kernels}")
        if self.per_client is not None:
            _positive("per_client", self.per_client, whole=True)
        for name in ("grace_s", "connect_timeout_s", "look_s", "max_defer_s", "retry_s"):
            _positive(name, getattr(self, name), zero=True)
        for name in ("handout_timeout_s", "sweep_s"):
            _positive(name, getattr(self, name))
        if not 0.0 <= self.busy_limit <= 1.0:
            raise ValueError(f"busy_limit must be in [0, 1], got {self.busy_limit!r}")

    @property
    def kernel_cap(self) -> int:
        return self.max_kernels if self.max_kernels is not None else 2 * self.size


@dataclass
class _Handout:
    """A kernel handed out to a page: when, to whom, its open websockets, when the last one
    closed."""

    since: float
    client: str | None = None
    connections: int = 0
    ever_connected: bool = False
    left_at: float | None = None


@dataclass(eq=False)
class _Ticket:
    """A page asking for a kernel, from the moment it asks until it has one or gives up."""

    client: str | None


StartFn = Callable[[], Awaitable[tuple[str, Any]]]
KernelFn = Callable[[str], Awaitable[Any]]


class ClassPool:
    """The kernels of one app for a class.

    ``start()`` starts a kernel and runs the app in it, returning ``(kernel_id, content)``
    (``content`` is whatever the page needs, opaque here); ``shutdown(kernel_id)`` shuts one
    down; ``alive(kernel_id)`` says whether it still runs; ``busy()`` how busy the machine has
    been since its previous call (``cpu.CpuMeter.busy``; None: unknown, do not wait).
    """

    def __init__(self, settings: PoolSettings, *, start: StartFn, shutdown: KernelFn,
                 alive: KernelFn, busy: Callable[[], float | None] = lambda: None,
                 clock: Callable[[], float] = time.monotonic,
                 log: logging.Logger | None = None):
        self.settings = settings
        self._start = start
        self._shutdown = shutdown
        self._alive = alive
        self._busy = busy
        self._clock = clock
        self.log = log or logging.getLogger(__name__)
        self.ready: deque[tuple[str, Any]] = deque()
        self.starting = 0
        self.started = 0  # kernels started successfully since open()
        self._handed: dict[str, _Handout] = {}
        self._waiters: deque[asyncio.Future] = deque()
        self._asking: set[_Ticket] = set()
        self._waiter_ticket: dict[asyncio.Future, _Ticket] = {}
        self.refused = 0  # pages refused for their client's limit since open()
        self._wake = asyncio.Event()
        self._tasks: list[asyncio.Task] = []
        self._opened_at: float | None = None
        self._full_logged = False
        self.closed = False

    # --- what the pool holds ------------------------------------------------------------------

    def counts(self) -> dict[str, int]:
        """ready, starting, in_use (handed out, not yet shut down), waiting (pages), size,
        kernel_cap (the most kernels in all), refused (pages refused for their client's
        limit)."""
        return {"ready": len(self.ready), "starting": self.starting,
                "in_use": len(self._handed), "waiting": self._waiting(),
                "size": self.settings.size, "kernel_cap": self.settings.kernel_cap,
                "refused": self.refused}

    def held_by(self, client: str) -> int:
        """Kernels handed out to ``client`` and not yet shut down, plus its pages still asking
        for one."""
        handed = sum(1 for h in self._handed.values() if h.client == client)
        return handed + sum(1 for t in self._asking if t.client == client)

    def is_ready(self, kernel_id: str) -> bool:
        return any(kid == kernel_id for kid, _ in self.ready)

    def in_use(self) -> list[str]:
        return list(self._handed)

    def _waiting(self) -> int:
        return sum(1 for fut in self._waiters if not fut.done())

    def demand(self) -> int:
        """How many more kernels should be starting now: enough for every waiting page and
        ``size`` ready ones, but never more than ``kernel_cap`` kernels in all."""
        need = self.settings.size + self._waiting() - len(self.ready) - self.starting
        total = len(self.ready) + self.starting + len(self._handed)
        return min(need, self.settings.kernel_cap - total)

    # --- life cycle ---------------------------------------------------------------------------

    def open(self, loop: asyncio.AbstractEventLoop | None = None) -> None:
        """Start filling (``concurrency`` starters) and sweeping on ``loop`` (default: the
        running one); the tasks run once the loop does."""
        if self._tasks:
            return
        loop = loop or asyncio.get_running_loop()
        self._opened_at = self._clock()
        for _ in range(self.settings.concurrency):
            self._tasks.append(loop.create_task(self._fill()))
        self._tasks.append(loop.create_task(self._sweep_forever()))

    async def close(self) -> None:
        """Stop starting and sweeping; pages still waiting get PoolBusy. The kernels themselves
        are left to the caller (the kernel manager shuts every kernel down)."""
        self.closed = True
        tasks, self._tasks = self._tasks, []
        for task in tasks:
            task.cancel()
        # Voila shuts down on a new event loop once the server's has stopped: the tasks of the
        # old one cannot be awaited there (cancelled, they never run again).
        loop = asyncio.get_running_loop()
        await asyncio.gather(*(t for t in tasks if t.get_loop() is loop),
                             return_exceptions=True)
        while self._waiters:
            fut = self._waiters.popleft()
            if not fut.done():
                fut.set_exception(PoolBusy("the server is shutting down"))

    def _poke(self) -> None:
        self._wake.set()

    async def _until(self, condition: Callable[[], bool]) -> None:
        while not condition():
            self._wake.clear()
            await self._wake.wait()

    # --- starting -----------------------------------------------------------------------------

    async def _fill(self) -> None:
        failures = 0
        while True:
            await self._until(lambda: self.demand() > 0)
            await self._headroom()
            if self.demand() <= 0:
                continue
            self.starting += 1
            t0 = self._clock()
            try:
                kernel_id, content = await self._start()
            except asyncio.CancelledError:
                raise
            except Exception:
                failures += 1
                pause = min(self.settings.retry_s * 2 ** (failures - 1), RETRY_MAX_S)
                self.log.exception("class pool: a kernel failed to start; next try in %.0f s",
                                   pause)
                self.starting -= 1
                self._poke()
                await asyncio.sleep(pause)
                continue
            self.starting -= 1
            failures = 0
            self.started += 1
            self.log.debug("class pool: kernel %s ready in %.1f s", kernel_id,
                           self._clock() - t0)
            self._deliver(kernel_id, content)

    async def _headroom(self) -> None:
        """Before a start ahead of demand while students work: wait until the machine was at
        most busy_limit busy over a look_s window, at most max_defer_s. A waiting page, or
        nobody working, ends the wait at once."""
        s = self.settings
        if self._waiting() or not self._handed:
            return
        deadline = self._clock() + s.max_defer_s
        self._busy()  # the window starts now
        while True:
            await self._sleep_unless_waiting(s.look_s)
            if self._waiting() or not self._handed:
                return
            busy = self._busy()
            if busy is None or busy <= s.busy_limit or self._clock() >= deadline:
                return

    async def _sleep_unless_waiting(self, seconds: float) -> None:
        end = self._clock() + seconds
        while not self._waiting():
            left = end - self._clock()
            if left <= 0:
                return
            self._wake.clear()
            with contextlib.suppress(asyncio.TimeoutError):
                await asyncio.wait_for(self._wake.wait(), left)

    def _deliver(self, kernel_id: str, content: Any) -> None:
        while self._waiters:
            fut = self._waiters.popleft()
            if not fut.done():
                self._hand_out(kernel_id, self._waiter_ticket.pop(fut, None))
                fut.set_result((kernel_id, content))
                self._poke()
                return
        self.ready.append((kernel_id, content))
        self._poke()
        if len(self.ready) >= self.settings.size and not self._full_logged:
            self._full_logged = True
            self.log.info("class pool: %d kernels ready for the class (%.0f s after start)",
                          len(self.ready), self._clock() - (self._opened_at or 0.0))

    # --- handing out --------------------------------------------------------------------------

    def _hand_out(self, kernel_id: str, ticket: _Ticket | None) -> None:
        self._asking.discard(ticket)
        client = ticket.client if ticket is not None else None
        self._handed[kernel_id] = _Handout(since=self._clock(), client=client)

    async def take(self, client: str | None = None) -> tuple[str, Any]:
        """A ready kernel for a page from ``client`` (the first one still alive), or the next
        one started; TooManyPages at once if ``client`` holds ``per_client`` kernels already,
        PoolBusy after handout_timeout_s."""
        limit = self.settings.per_client
        if client is not None and limit is not None:
            held = self.held_by(client)
            if held >= limit:
                self.refused += 1
                raise TooManyPages(client, held, limit)
        ticket = _Ticket(client)
        self._asking.add(ticket)  # counted for its client from now on
        try:
            return await self._take(ticket)
        finally:
            self._asking.discard(ticket)

    async def _take(self, ticket: _Ticket) -> tuple[str, Any]:
        while self.ready:
            kernel_id, content = self.ready.popleft()
            if await self._is_alive(kernel_id):
                self._hand_out(kernel_id, ticket)
                self._poke()
                return kernel_id, content
            self.log.warning("class pool: ready kernel %s had died; replacing it", kernel_id)
            await self._shutdown_quietly(kernel_id)
        if self.closed:
            raise PoolBusy("the server is shutting down")
        fut = asyncio.get_running_loop().create_future()
        self._waiters.append(fut)
        self._waiter_ticket[fut] = ticket
        self._poke()
        try:
            return await asyncio.wait_for(fut, self.settings.handout_timeout_s)
        except asyncio.TimeoutError:
            raise PoolBusy(f"no kernel free within {self.settings.handout_timeout_s:.0f} s") \
                from None
        finally:
            self._waiter_ticket.pop(fut, None)
            with contextlib.suppress(ValueError):
                self._waiters.remove(fut)

    # --- students arriving and leaving --------------------------------------------------------

    def connected(self, kernel_id: str) -> None:
        """A websocket to the kernel opened (its page, or the same student's reload)."""
        h = self._handed.get(kernel_id)
        if h is None:
            return
        h.connections += 1
        h.ever_connected = True
        h.left_at = None

    def disconnected(self, kernel_id: str) -> None:
        """A websocket to the kernel closed."""
        h = self._handed.get(kernel_id)
        if h is None:
            return
        h.connections = max(0, h.connections - 1)
        if h.connections == 0:
            h.left_at = self._clock()

    def forget(self, kernel_id: str) -> None:
        """The kernel was shut down by someone else (the page's own shutdown request)."""
        self._handed.pop(kernel_id, None)
        for item in list(self.ready):
            if item[0] == kernel_id:
                self.ready.remove(item)
        self._poke()

    def due(self, now: float | None = None) -> list[str]:
        """Kernels handed out whose student has left: no websocket for grace_s, or never one
        within connect_timeout_s of the handout. Ready kernels are never due."""
        now = self._clock() if now is None else now
        s = self.settings
        out = []
        for kernel_id, h in self._handed.items():
            if h.connections > 0:
                continue
            if h.ever_connected:
                if h.left_at is not None and now - h.left_at >= s.grace_s:
                    out.append(kernel_id)
            elif now - h.since >= s.connect_timeout_s:
                out.append(kernel_id)
        return out

    async def sweep(self, now: float | None = None) -> list[str]:
        """Shut down the kernels that are due; drop ready kernels that died. Returns the ids
        shut down because their student left."""
        gone = self.due(now)
        for kernel_id in gone:
            h = self._handed.pop(kernel_id, None)
            if h is not None:
                self.log.info("class pool: shutting down kernel %s (%s)", kernel_id,
                              "its page left" if h.ever_connected else "its page never came")
            await self._shutdown_quietly(kernel_id)
        for item in list(self.ready):
            if not await self._is_alive(item[0]):
                self.log.warning("class pool: ready kernel %s had died; replacing it", item[0])
                with contextlib.suppress(ValueError):
                    self.ready.remove(item)
                await self._shutdown_quietly(item[0])
        if gone:
            self._poke()
        return gone

    async def _sweep_forever(self) -> None:
        while True:
            await asyncio.sleep(self.settings.sweep_s)
            try:
                await self.sweep()
            except asyncio.CancelledError:
                raise
            except Exception:
                self.log.exception("class pool: sweep failed")

    async def _is_alive(self, kernel_id: str) -> bool:
        try:
            return bool(await self._alive(kernel_id))
        except Exception:
            return False

    async def _shutdown_quietly(self, kernel_id: str) -> None:
        try:
            await self._shutdown(kernel_id)
        except Exception:  # already gone, or dying: nothing left to free
            self.log.debug("class pool: shutting down %s failed", kernel_id, exc_info=True)
        self._poke()
