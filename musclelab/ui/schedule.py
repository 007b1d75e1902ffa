"""When a lab's work runs: the update at once, the other figures a moment later, runs ahead.

A change gives a lab two blocks of work (:class:`Scheduler`): the *update* (the run and the
force-length plane, the figure a student watches while dragging) at once, and the *redraw* of
the other figures. Inside a kernel the redraw follows SECONDARY_DELAY_S later as a callback of
its own, so that the plane's message reaches the browser first and is drawn in its next frame;
changes that come meanwhile only replace the run the redraw will show (a fast drag redraws the
other figures about every SECONDARY_DELAY_S). Outside a running event loop (scripts, headless
tests) the redraw runs at once. After a slider move, the runs one step either side are computed
PREFETCH_DELAY_S later (:mod:`.cache`), so that an arrow key finds its run ready.

The three blocks are attributes (``update_block``, ``redraw_block``, ``prefetch_block``) that
the scheduler calls; :mod:`.timing` wraps the first two from outside to time them.
"""

from __future__ import annotations

import asyncio

#: Inside a kernel the figures other than the force-length plane are redrawn this long after
#: a change [s], a message of their own after the plane's (see benchmarks/bench_ui.py).
SECONDARY_DELAY_S = 0.004
#: Inside a kernel, the runs one step either side of the slider just moved are computed this
#: long after the move [s], when the browser has drawn it.
PREFETCH_DELAY_S = 0.03


def in_running_kernel() -> bool:
    """True inside an IPython kernel whose event loop is running (Voila, JupyterLab); not in
    scripts and tests, whose runs are never computed ahead."""
    try:
        from ipykernel.kernelbase import Kernel
    except ImportError:
        return False
    if not Kernel.initialized():
        return False
    try:
        asyncio.get_running_loop()
    except RuntimeError:
        return False
    return True


class Scheduler:
    """Runs a lab's blocks of work (see the module docstring).

    ``update_block()`` returns True for a valid setting and leaves in ``pending`` what the
    redraw is to show (``redraw_block(*pending)``); ``prefetch_block(control)`` computes the
    runs next to a slider's value. ``on_error(exc)`` hears of an exception in a deferred
    redraw, which must never reach the event loop. ``defer``: seconds the redraw waits after
    a change; None: SECONDARY_DELAY_S in a running kernel, else 0; 0: never deferred.
    """

    def __init__(self, update_block, redraw_block, prefetch_block, on_error, *,
                 defer: float | None = None):
        self.update_block = update_block
        self.redraw_block = redraw_block
        self.prefetch_block = prefetch_block
        self.on_error = on_error
        self.defer = defer
        #: the arguments of the redraw still to come, or None
        self.pending = None
        self._timer = None
        self._prefetch_timer = None

    def update(self) -> bool:
        """The update now, then the redraw now or a moment later; True for a valid setting."""
        ok = self.update_block()
        if self.pending is not None:
            self._schedule_redraw()
        return ok

    def defer_seconds(self) -> float:
        """How long the redraw waits after a change: ``defer`` if set, else SECONDARY_DELAY_S
        inside a running kernel and 0 outside one."""
        if self.defer is not None:
            return max(float(self.defer), 0.0)
        return SECONDARY_DELAY_S if in_running_kernel() else 0.0

    def _schedule_redraw(self) -> None:
        delay = self.defer_seconds()
        try:
            loop = asyncio.get_running_loop() if delay > 0.0 else None
        except RuntimeError:  # no event loop to wait in: draw now
            loop = None
        if loop is None:
            self.flush()
        elif self._timer is None:  # one redraw, with the latest run, however many changes
            self._timer = loop.call_later(delay, self._on_timer)

    def _on_timer(self) -> None:
        self._timer = None
        try:
            self.flush()
        except Exception as exc:  # noqa: BLE001 - it would reach the event loop: say it
            self.on_error(exc)

    @property
    def redraw_pending(self) -> bool:
        """True while a redraw waits."""
        return self.pending is not None

    def flush(self) -> None:
        """Run a redraw that waits now (tests, exports); nothing if none waits."""
        if self._timer is not None:
            self._timer.cancel()
            self._timer = None
        if self.pending is None:
            return
        pending, self.pending = self.pending, None
        self.redraw_block(*pending)

    # --- runs computed ahead --------------------------------------------------------------
    def prefetch_soon(self, control) -> None:
        """Inside a running kernel, compute the runs next to ``control``'s value
        PREFETCH_DELAY_S from now (None: nothing); a newer call replaces an older one."""
        self.cancel_prefetch()
        if control is None or not in_running_kernel():
            return
        loop = asyncio.get_running_loop()
        self._prefetch_timer = loop.call_later(PREFETCH_DELAY_S, self._on_prefetch, control)

    def cancel_prefetch(self) -> None:
        if self._prefetch_timer is not None:
            self._prefetch_timer.cancel()
            self._prefetch_timer = None

    @property
    def prefetch_pending(self) -> bool:
        """True while runs wait to be computed ahead."""
        return self._prefetch_timer is not None

    def _on_prefetch(self, control) -> None:
        self._prefetch_timer = None
        try:
            self.prefetch_block(control)
        except Exception:  # noqa: BLE001 - never reaches the event loop; nothing was shown
            pass
