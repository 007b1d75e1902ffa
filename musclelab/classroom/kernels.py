"""The class pool inside Voila 0.5.13's pre-heated kernel manager.

Voila's own pool starts every missing kernel at once after a page load (30 after a class
arrives: both processors held for half a minute), and keeps every kernel a page ever had (the
page's shutdown beacon is refused for want of an XSRF token, voila-dashboards/voila#1458).
jupyter_server's idle culler does not help: it counts a kernel's idle time from its last
activity, which for a pooled kernel is the end of its notebook run, so a kernel that waited in
the pool longer than the timeout is culled the moment it is handed out, before its page could
connect. ``ClassroomKernelManager`` keeps Voila's way of
preparing a kernel (``_initialize``: start it, render the notebook in it) and of handing one
to the page handler (``get_rendered_notebook``), and leaves when to start, which kernel to hand
out and when to shut one down to ``pool.ClassPool``. The websocket layer reports each page's
connections (``notify_connect`` / ``notify_disconnect``), which is how the pool knows that a
student has left, and the page handler says whose page it is (``CLIENT``), which is how the
pool holds each address to its share.

A kernel that dies is not restarted (jupyter_client's default: a fresh kernel, without the app,
behind a page whose widgets it does not know, and a ready kernel that is no longer ready). Once
the notebook has run, a kernel is prepared for its page: the objects alive then (the app's
widgets, some 10^5, alive as long as the page) are frozen out of the garbage collector, so that
a full collection, which would walk them in tens of milliseconds in the middle of a slider
drag, walks only what came later; and its address space is capped (``memory``). A watch every
``watch_interval`` seconds stops a kernel whose resident memory passes ``kernel_memory`` and
notices one that has died: either way its pages are told in words (their websocket is closed
with a code from ``ENDED`` and a sentence for the student, which the page template shows) and
the pool starts another.
"""

from __future__ import annotations

import asyncio
import contextvars
import os
from collections import Counter

from jupyter_core.utils import ensure_async
from jupyter_server.services.kernels.kernelmanager import AsyncMappingKernelManager
from traitlets import Float, Integer
from voila.utils import ENV_VARIABLE
from voila.voila_kernel_manager import voila_kernel_manager_factory

from . import memory
from .cpu import CpuMeter, default_busy_limit
from .pool import ClassPool, PoolSettings

#: The client (an address, see server.client_address) whose page asks for a kernel: set by the
#: page handler around Voila's page rendering, read where Voila asks this manager for a kernel.
CLIENT: contextvars.ContextVar[str | None] = contextvars.ContextVar("musclelab_client",
                                                                   default=None)

#: Why a kernel was ended under its page: the websocket close code (4000-4999: for
#: applications) and the sentence the page shows (a close reason: at most 123 bytes).
ENDED = {
    "memory": (4001, "Your lab used more memory than the class server allows one page, so it "
                     "was stopped. Reload this page for a fresh lab."),
    "died": (4002, "Your lab stopped unexpectedly (its Python process ended). Reload this "
                   "page for a fresh lab."),
}
#: Run in a kernel once its notebook has run (see the module docstring).
PREPARE_CODE = "import gc\ngc.collect()\ngc.freeze()\n"
PREPARE_TIMEOUT_S = 60.0
MB = 1 << 20

# Voila's pre-heated kernel manager with an empty pool of its own: what is kept from it is the
# preparation of a kernel (_initialize) and the bookkeeping of notebook_data.
_VoilaPreheated = voila_kernel_manager_factory(
    AsyncMappingKernelManager, preheat_kernel=True, default_pool_size=0
)


def _event_loop() -> asyncio.AbstractEventLoop:
    """The loop the server will run (Voila's own manager finds it the same way: the manager is
    made before the loop runs)."""
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        pass
    try:
        return asyncio.get_event_loop()
    except RuntimeError:
        loop = asyncio.new_event_loop()
        asyncio.set_event_loop(loop)
        return loop


class ClassroomKernelManager(_VoilaPreheated):
    """Kernels for a class: ``class_size`` ready, paced refills, the kernels of students who
    left shut down (see musclelab/classroom/pool.py). Serves one notebook."""

    class_size = Integer(30, config=True, help="Ready kernels kept for arriving students.")
    max_kernels = Integer(
        0, config=True,
        help="Kernels started ahead of demand stop at this many in all (0: 2 x class_size).")
    grace = Float(30.0, config=True,
                  help="Seconds after a page's last websocket closed until its kernel is "
                       "shut down.")
    connect_timeout = Float(
        60.0, config=True,
        help="Seconds after the handout until the kernel of a page that never connected is "
             "shut down.")
    handout_timeout = Float(120.0, config=True,
                            help="Seconds a page waits for a kernel before a 503 answer.")
    busy_limit = Float(
        -1.0, config=True,
        help="Kernels are started ahead of demand while students work only when the machine "
             "was at most this busy (0..1; negative: one processor left free).")
    max_defer = Float(15.0, config=True,
                      help="... or once this many seconds have passed since the last start.")
    sweep_interval = Float(2.0, config=True, help="Seconds between checks for left pages.")
    max_per_address = Integer(
        4, config=True,
        help="Kernels one client address may hold: pages open or closed less than the grace "
             "period ago, and pages waiting for a kernel (0: no limit).")
    kernel_memory = Integer(
        512, config=True,
        help="Memory one kernel may use, in MB: a kernel whose resident memory passes it is "
             "stopped (0: no limit).")
    watch_interval = Float(1.0, config=True,
                           help="Seconds between looks at every kernel's memory and life.")

    pool: ClassPool | None = None
    _watch_task: asyncio.Task | None = None

    def pool_settings(self) -> PoolSettings:
        return PoolSettings(
            size=self.class_size,
            max_kernels=self.max_kernels or None,
            grace_s=self.grace,
            connect_timeout_s=self.connect_timeout,
            handout_timeout_s=self.handout_timeout,
            busy_limit=self.busy_limit if self.busy_limit >= 0 else default_busy_limit(),
            max_defer_s=self.max_defer,
            sweep_s=self.sweep_interval,
            per_client=self.max_per_address or None,
        )

    def __init__(self, **kwargs):
        self._sockets: dict[str, set] = {}
        self._ending: set[str] = set()
        self.ended: Counter[str] = Counter()
        super().__init__(**kwargs)

    # --- Voila's pool interface -------------------------------------------------------------

    def fill_if_needed(self, delay=None, notebook_name=None, **kwargs) -> None:
        """Voila calls this once from __init__; the pool then fills itself."""
        if self.pool is not None:
            return
        if notebook_name is None:
            raise ValueError("the class server serves one notebook (voila NOTEBOOK), "
                             "not a directory")
        self._notebook = notebook_name
        self.pool = ClassPool(self.pool_settings(), start=self._start_ready,
                              shutdown=self._shutdown_for_pool, alive=self._alive,
                              busy=CpuMeter().busy, log=self.log)
        loop = _event_loop()
        self.pool.open(loop)
        self._watch_task = loop.create_task(self._watch_forever())
        self.log.info("class pool: starting %d kernels for the class, one at a time",
                      self.class_size)

    def get_pool_size(self, notebook_name: str) -> int:
        return len(self.pool.ready) if self.pool else 0

    async def get_rendered_notebook(self, notebook_name: str, extra_kernel_env_variables=None,
                                    **kwargs):
        """A ready kernel's rendered page, as Voila's handler wants it: (render task, the
        cells rendered so far, kernel id). Raises pool.PoolBusy when none came in time."""
        if notebook_name != self._notebook:
            raise NameError(f"the class server serves {self._notebook}, not {notebook_name}")
        kernel_id, content = await self.pool.take(client=CLIENT.get())
        renderer = content["renderer"]
        renderer.stop_generator = True
        return content["task"], renderer.rendered_cache, kernel_id

    # --- what the pool calls ----------------------------------------------------------------

    def _start_kwargs(self) -> dict:
        """The kernel's working directory and environment, as Voila's fill_if_needed makes
        them for a pre-heated kernel."""
        default = self.kernel_pools_config.get("default", {})
        config = self.kernel_pools_config.get(self._notebook, default)
        env = os.environ.copy()
        for key, value in config.get("kernel_env_variables",
                                     default.get("kernel_env_variables", {})).items():
            env.setdefault(key, value)
        env[ENV_VARIABLE.VOILA_BASE_URL] = self.parent.base_url
        env[ENV_VARIABLE.VOILA_SERVER_URL] = self.parent.server_url
        env[ENV_VARIABLE.VOILA_APP_PORT] = str(self.parent.port)
        env[ENV_VARIABLE.VOILA_PREHEAT] = "True"
        return {"path": os.path.dirname(self._notebook), "env": env}

    async def _start_ready(self):
        """Start a kernel, run the notebook in it to the end, prepare it for its page."""
        content = await self._initialize(self._notebook, None, **self._start_kwargs())
        kernel_id = content["kernel_id"]
        km = self.get_kernel(kernel_id)
        km.stop_restarter()  # (stop_restarter only stops while autorestart is set)
        km.autorestart = False
        try:
            await content["task"]
            await self._prepare(kernel_id)
        except BaseException:
            content["task"].cancel()
            await self._shutdown_for_pool(kernel_id)
            raise
        return kernel_id, content

    async def _prepare(self, kernel_id: str) -> None:
        """Freeze the app's objects out of the collector, cap the address space."""
        km = self.get_kernel(kernel_id)
        client = km.client()
        client.start_channels()
        try:
            reply = await client.execute(PREPARE_CODE, silent=True, store_history=False,
                                         reply=True, timeout=PREPARE_TIMEOUT_S)
        finally:
            client.stop_channels()
        if reply["content"].get("status") != "ok":
            raise RuntimeError(f"preparing kernel {kernel_id} failed: "
                               f"{reply['content'].get('ename')}")
        pid = self._pid(kernel_id)
        if self.kernel_memory > 0 and pid is not None:
            mapped = memory.address_space_bytes(pid)
            if mapped is None or not memory.cap_address_space(
                    pid, mapped + self.kernel_memory * MB):
                self.log.warning("class pool: could not cap the address space of kernel %s",
                                 kernel_id)

    async def _shutdown_for_pool(self, kernel_id: str) -> None:
        if kernel_id in self:
            await self.shutdown_kernel(kernel_id)

    async def _alive(self, kernel_id: str) -> bool:
        if kernel_id not in self:
            return False
        return bool(await ensure_async(self.get_kernel(kernel_id).is_alive()))

    # --- each kernel's memory and life -------------------------------------------------------

    def _pid(self, kernel_id: str) -> int | None:
        try:
            km = self.get_kernel(kernel_id)
        except KeyError:
            return None
        return getattr(getattr(km, "provisioner", None), "pid", None)

    async def watch(self) -> list[tuple[str, str]]:
        """Stop each kernel over ``kernel_memory``, clear away each one that died; returns
        (kernel id, "memory" or "died") for each."""
        ended = []
        for kernel_id in self.list_kernel_ids():
            try:
                km = self.get_kernel(kernel_id)
            except KeyError:  # shut down meanwhile
                continue
            if kernel_id in self._ending or getattr(km, "shutting_down", False):
                continue
            pid = self._pid(kernel_id)
            if pid is None:
                continue  # not started yet
            reason = None
            if not await self._alive(kernel_id):
                reason = "died"
            elif self.kernel_memory > 0:
                rss = memory.rss_bytes(pid)
                if rss is not None and rss > self.kernel_memory * MB:
                    reason = "memory"
                    self.log.warning("class pool: kernel %s uses %.0f MB, more than the %d MB "
                                     "allowed; stopping it", kernel_id, rss / MB,
                                     self.kernel_memory)
            if reason is not None:
                await self.end_kernel(kernel_id, reason)
                ended.append((kernel_id, reason))
        return ended

    async def _watch_forever(self) -> None:
        while True:
            await asyncio.sleep(self.watch_interval)
            try:
                await self.watch()
            except asyncio.CancelledError:
                raise
            except Exception:
                self.log.exception("class pool: watching the kernels failed")

    async def end_kernel(self, kernel_id: str, reason: str) -> None:
        """Shut the kernel down at once, then close its pages' websockets with the code and
        sentence of ``reason`` (a key of ENDED); the pool starts another kernel."""
        if reason == "died":
            self.log.warning("class pool: kernel %s died", kernel_id)
        self._ending.add(kernel_id)
        self.ended[reason] += 1
        try:
            if kernel_id in self:
                await self.shutdown_kernel(kernel_id, now=True)
        except Exception:  # gone already: nothing left to free
            self.log.debug("class pool: shutting down %s failed", kernel_id, exc_info=True)
        finally:
            self._ending.discard(kernel_id)
            if self.pool is not None:
                self.pool.forget(kernel_id)
        code, words = ENDED[reason]
        for socket in list(self._sockets.pop(kernel_id, ())):
            socket.close(code, words)

    # --- a page's websockets ----------------------------------------------------------------

    def socket_opened(self, kernel_id: str, socket) -> None:
        """A page's websocket to the kernel is open (``socket.close(code, reason)`` ends it)."""
        self._sockets.setdefault(kernel_id, set()).add(socket)

    def socket_closed(self, kernel_id: str, socket) -> None:
        sockets = self._sockets.get(kernel_id)
        if sockets is not None:
            sockets.discard(socket)
            if not sockets:
                del self._sockets[kernel_id]

    def sockets_of(self, kernel_id: str) -> int:
        return len(self._sockets.get(kernel_id, ()))

    # --- connections, culling, shutdown -----------------------------------------------------

    def notify_connect(self, kernel_id):
        super().notify_connect(kernel_id)
        if self.pool is not None:
            self.pool.connected(kernel_id)

    def notify_disconnect(self, kernel_id):
        super().notify_disconnect(kernel_id)
        if self.pool is not None:
            self.pool.disconnected(kernel_id)

    async def cull_kernel_if_idle(self, kernel_id: str):
        """jupyter_server's idle culler (off unless configured) never takes a ready kernel."""
        if self.pool is not None and self.pool.is_ready(kernel_id):
            return None
        return await super().cull_kernel_if_idle(kernel_id)

    async def shutdown_kernel(self, kernel_id: str, *args, **kwargs):
        if self.pool is not None:
            self.pool.forget(kernel_id)
        return await super().shutdown_kernel(kernel_id, *args, **kwargs)

    async def shutdown_all(self, *args, **kwargs):
        task, self._watch_task = self._watch_task, None
        if task is not None:
            task.cancel()
        if self.pool is not None:
            try:
                await self.pool.close()
            except Exception:  # the kernels must go down whatever happened to the pool
                self.log.exception("class pool: closing failed")
        return await super().shutdown_all(*args, **kwargs)

    def status(self) -> dict:
        """The pool's counts, every kernel the server holds, and the kernels ended under their
        pages: stopped for their memory, and died."""
        counts = self.pool.counts() if self.pool else {}
        return {**counts, "kernels": len(self.list_kernel_ids()),
                "started": self.pool.started if self.pool else 0,
                "stopped_for_memory": self.ended["memory"], "died": self.ended["died"]}
