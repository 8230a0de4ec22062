"""Event loops for real and virtual time.

``VirtualClockLoop`` is an ordinary selector loop whose clock only moves when
every task is waiting: it then jumps straight to the next timer. A simulated
run is therefore as fast as the CPU allows. Real IO still works (the selector
is polled without blocking), so a pty or a socket can be used in virtual time.

It also replays exactly, and adding a stage (a recorder, say) changes nothing
for the others, which the stock loop does not guarantee. Three rules make it so:
- timers due at the same instant run in the order they were scheduled (the
  stock heap breaks ties by heap position, which depends on every timer present);
- the clock jumps exactly onto the next deadline (adding the wait to the time
  lands there only up to rounding, which depends on the stops on the way);
- only timers due at or before now run (the stock loop runs everything within
  its clock resolution of now together, at the earliest one's time).
"""

from __future__ import annotations

import asyncio
import heapq
import itertools
import math
import selectors
from collections.abc import Callable
from contextvars import Context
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


class _SequencedTimer(asyncio.TimerHandle):
    """A timer ordered by (deadline, scheduling order): first come, first served at a tie."""

    __slots__ = ("_key",)

    def __init__(
        self,
        when: float,
        callback: Callable[..., object],
        args: tuple[Any, ...],
        loop: asyncio.AbstractEventLoop,
        context: Context | None,
        *,
        sequence: int,
    ) -> None:
        super().__init__(when, callback, args, loop, context)
        # A timer's deadline never changes: the heap compares this tuple
        # (built once) hundreds of times per simulated second.
        self._key = (when, sequence)

    def __lt__(self, other: _SequencedTimer) -> bool:  # type: ignore[override]
        # The heap's comparison, thousands of times per simulated second: every timer in it is
        # a _SequencedTimer (call_at is the only way in), so no isinstance test.
        return self._key < other._key

    def __le__(self, other: object) -> bool:
        return self._key <= other._key if isinstance(other, _SequencedTimer) else NotImplemented

    def __gt__(self, other: object) -> bool:
        return self._key > other._key if isinstance(other, _SequencedTimer) else NotImplemented

    def __ge__(self, other: object) -> bool:
        return self._key >= other._key if isinstance(other, _SequencedTimer) else NotImplemented

    def __eq__(self, other: object) -> bool:
        return self is other

    def __hash__(self) -> int:
        return id(self)


class VirtualClockLoop(asyncio.SelectorEventLoop):
    """A loop whose ``time()`` is virtual seconds since its creation."""

    def __init__(self) -> None:
        self._virtual_now = 0.0
        self._sequence = itertools.count()
        super().__init__(_FastForwardSelector(self))

    def time(self) -> float:
        return self._virtual_now

    # asyncio runs the timers with ``when < now + _clock_resolution``: one ulp
    # of now makes that ``when <= now``. BaseEventLoop.__init__ assigns the
    # real clock's resolution, which the setter ignores.
    @property
    def _clock_resolution(self) -> float:
        return math.ulp(self._virtual_now)

    @_clock_resolution.setter
    def _clock_resolution(self, value: float) -> None:
        pass

    def call_at(  # type: ignore[override]  # typeshed's variadic generics; same behaviour
        self, when: float, callback: Callable[..., object], *args: Any, context: Context | None = None
    ) -> asyncio.TimerHandle:
        self._check_closed()  # type: ignore[attr-defined]
        timer = _SequencedTimer(when, callback, args, self, context, sequence=next(self._sequence))
        heapq.heappush(self._scheduled, timer)  # type: ignore[attr-defined]
        timer._scheduled = True  # type: ignore[attr-defined]
        return timer

    def advance(self, seconds: float) -> None:
        """Move the clock to the next deadline (exactly), or by ``seconds`` if there is none nearer."""
        target = self._virtual_now + seconds
        scheduled: list[asyncio.TimerHandle] = self._scheduled  # type: ignore[attr-defined]
        # The loop waits exactly until its earliest deadline: land on it, not on now + wait.
        if scheduled and scheduled[0].when() <= target + 1e-9 * max(1.0, abs(target)):
            target = scheduled[0].when()
        self._virtual_now = max(self._virtual_now, target)


def new_event_loop(virtual: bool) -> asyncio.AbstractEventLoop:
    """A loop in virtual time (simulation as fast as possible) or the default real-time loop."""
    return VirtualClockLoop() if virtual else asyncio.new_event_loop()
