"""Running a test's code in a thread of its own (shared by the UI tests)."""

from __future__ import annotations

import asyncio
import threading


def in_fresh_thread(fn):
    """Run ``fn()`` in a new thread, which has no event loop of its own (a browser driver that
    ran earlier in this process may have left one registered in the main thread); re-raise
    what it raised."""
    outcome = []

    def target():
        try:
            fn()
        except BaseException as exc:  # noqa: BLE001 - re-raised in the test's thread
            outcome.append(exc)

    worker = threading.Thread(target=target)
    worker.start()
    worker.join(timeout=60)
    assert not worker.is_alive()
    if outcome:
        raise outcome[0]


def run_in_event_loop(scenario):
    """Run the coroutine function ``scenario()`` in an event loop of a fresh thread, as a
    kernel runs the callbacks; fail on any exception the loop reports (one raised by a
    deferred redraw would end up there)."""
    reported = []

    async def main():
        asyncio.get_running_loop().set_exception_handler(lambda loop, ctx: reported.append(ctx))
        await scenario()

    in_fresh_thread(lambda: asyncio.run(main()))
    assert reported == []
