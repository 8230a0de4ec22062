"""Fixed-rate execution on the event loop's clock.

Tick k of a stage is due at ``start + k * period``, computed afresh each time,
so rounding never accumulates into drift. A tick that ends after the next one
was due is an overrun: the missed ticks are skipped (never run in a burst to
catch up, which would feed a controller stale data at a wrong rate), counted,
and logged at most once per ``log_interval``.
"""

from __future__ import annotations

import asyncio
import logging
import math
from collections.abc import Awaitable, Callable
from dataclasses import dataclass

log = logging.getLogger("pico.runtime.rate")

StepFn = Callable[[float], Awaitable[None] | None]


@dataclass(slots=True)
class StageStats:
    """Counters of one stage, read by tests, the log and the run summary."""

    name: str
    hz: float
    ticks: int = 0
    overruns: int = 0  # ticks that ended late
    skipped: int = 0  # due ticks that were not run because of overruns
    worst_lateness: float = 0.0  # s past the next deadline, worst case
    last_overrun_log: float = -math.inf


async def sleep_until(loop: asyncio.AbstractEventLoop, deadline: float) -> None:
    """Sleep until the loop's clock reads ``deadline`` (call_at: no delay arithmetic)."""
    fut: asyncio.Future[None] = loop.create_future()
    handle = loop.call_at(deadline, _resolve, fut)
    try:
        await fut
    except BaseException:  # cancelled while waiting: the timer must not fire; once it has, nothing to undo
        handle.cancel()
        raise


def _resolve(fut: asyncio.Future[None]) -> None:
    if not fut.done():
        fut.set_result(None)


async def run_at_rate(step: StepFn, stats: StageStats, log_interval: float = 5.0) -> None:
    """Call ``step(now)`` every ``1 / stats.hz`` seconds of loop time, forever."""
    loop = asyncio.get_running_loop()
    period = 1.0 / stats.hz
    start = loop.time()
    k = 0
    while True:
        result = step(loop.time())
        if result is not None:  # an async step: wait for it (cheaper than inspect.isawaitable)
            await result
        stats.ticks += 1
        k += 1
        now = loop.time()
        # Tolerate float noise: a tick finishing within 1 us of its deadline is on time.
        late = now - (start + k * period)
        if late > 1e-6:
            missed = math.floor(late / period) + 1
            stats.overruns += 1
            stats.skipped += missed
            stats.worst_lateness = max(stats.worst_lateness, late)
            k += missed
            if now - stats.last_overrun_log >= log_interval:
                stats.last_overrun_log = now
                log.warning(
                    "stage %s overran its %.0f ms period by %.1f ms (%d overruns so far)",
                    stats.name,
                    period * 1e3,
                    late * 1e3,
                    stats.overruns,
                )
        # sleep_until, inlined: a coroutine and a frame fewer on each of ~260 ticks per second
        fut = loop.create_future()
        handle = loop.call_at(start + k * period, _resolve, fut)
        try:
            await fut
        except BaseException:
            handle.cancel()
            raise
