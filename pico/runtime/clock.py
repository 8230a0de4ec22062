"""Event loops for real and virtual time.

``VirtualClockLoop`` is an ordinary selector loop whose clock only moves when
every task is waiting: it then jumps straight to the next timer. A simulated
run is therefore as fast as the CPU allows and, since the order of timers is
fixed by their times alone, replays exactly. Real IO still works (the selector
is polled without blocking), so a pty or a socket can be used in virtual time.
"""

from __future__ import annotations

import asyncio
import selectors
from typing import Any


class _FastForwardSelector(selectors.BaseSelector):
    """Polls the real selector without blocking; an idle wait advances the clock instead."""

    def __init__(self, clock: VirtualClockLoop) -> None:
        self._real = selectors.DefaultSelector()
        self._clock = clock

    def register(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self._real.register(fileobj, events, data)

    def unregister(self, fileobj: Any) -> selectors.SelectorKey:
        return self._real.unregister(fileobj)

    def modify(self, fileobj: Any, events: int, data: Any = None) -> selectors.SelectorKey:
        return self._real.modify(fileobj, events, data)

    def select(self, timeout: float | None = None) -> list[tuple[selectors.SelectorKey, int]]:
        if timeout is None:
            # Nothing scheduled: only IO can wake the loop, so wait for it for real.
            return self._real.select(None)
        events = self._real.select(0)
        if not events and timeout > 0:
            self._clock.advance(timeout)
        return events

    def close(self) -> None:
        self._real.close()

    def get_map(self) -> Any:
        return self._real.get_map()


class VirtualClockLoop(asyncio.SelectorEventLoop):
    """A loop whose ``time()`` is virtual seconds since its creation."""

    def __init__(self) -> None:
        self._virtual_now = 0.0
        super().__init__(_FastForwardSelector(self))

    def time(self) -> float:
        return self._virtual_now

    def advance(self, seconds: float) -> None:
        self._virtual_now += seconds


def new_event_loop(virtual: bool) -> asyncio.AbstractEventLoop:
    """A loop in virtual time (simulation as fast as possible) or the default real-time loop."""
    return VirtualClockLoop() if virtual else asyncio.new_event_loop()
