"""VirtualClockLoop's three rules, checked on the loop itself rather than through replays."""

from __future__ import annotations

import asyncio
from collections.abc import Callable, Iterator

import numpy as np
import pytest

from pico.runtime.clock import VirtualClockLoop


class JumpRecordingLoop(VirtualClockLoop):
    """Notes every time the clock jumps to, so a test sees the stops on the way."""

    def __init__(self) -> None:
        super().__init__()
        self.stops: list[float] = []

    def advance(self, seconds: float) -> None:
        super().advance(seconds)
        self.stops.append(self.time())


@pytest.fixture
def loop() -> Iterator[JumpRecordingLoop]:
    loop = JumpRecordingLoop()
    yield loop
    loop.close()


def run_timers(loop: JumpRecordingLoop, until: float) -> None:
    """Run the loop until its clock reads ``until`` (virtual: at once)."""
    done = loop.create_future()
    loop.call_at(until, done.set_result, None)
    loop.run_until_complete(done)


def test_timers_due_at_the_same_instant_run_first_come_first_served(loop: JumpRecordingLoop) -> None:
    order: list[int] = []
    rng = np.random.default_rng(7)
    # Many timers at one instant, scheduled between timers at other instants
    # (some cancelled): the heap's shape then differs from the scheduling order.
    for i in range(200):
        loop.call_at(float(rng.uniform(0.0, 2.0)), lambda: None)
        loop.call_at(1.0, order.append, i)
        if i % 3 == 0:
            loop.call_at(float(rng.uniform(0.5, 1.5)), lambda: None).cancel()
    run_timers(loop, 3.0)
    assert order == list(range(200))


def test_the_clock_jumps_exactly_onto_each_deadline(loop: JumpRecordingLoop) -> None:
    rng = np.random.default_rng(3)
    deadlines = np.cumsum(rng.uniform(1e-3, 0.3, 500)).tolist()
    seen: list[tuple[float, float]] = []

    def chain(i: int) -> Callable[[], None]:
        def fire() -> None:
            seen.append((deadlines[i], loop.time()))
            if i + 1 < len(deadlines):
                # scheduled from inside a callback, as a stage schedules its next tick
                loop.call_at(deadlines[i + 1], chain(i + 1))

        return fire

    loop.call_at(deadlines[0], chain(0))
    run_timers(loop, deadlines[-1] + 1.0)
    assert len(seen) == len(deadlines)
    wrong = [(want, got) for want, got in seen if got != want]
    assert not wrong, f"{len(wrong)} timers ran off their deadline, e.g. {wrong[0]}"
    # and it gets there in one jump: it never stops short of a deadline on the way
    stray = sorted(set(loop.stops) - {*deadlines, deadlines[-1] + 1.0})
    assert not stray, f"the clock stopped at {len(stray)} times no timer asked for, e.g. {stray[0]!r}"


def test_the_clock_jumps_exactly_onto_a_deadline_that_a_sum_would_miss(
    loop: JumpRecordingLoop,
) -> None:
    # 0.1 + (0.42 - 0.1) is 0.41999999999999993 in binary floating point
    assert 0.1 + (0.42 - 0.1) != 0.42
    seen: list[float] = []

    async def scenario() -> None:
        await asyncio.sleep(0.1)
        fut: asyncio.Future[None] = loop.create_future()

        def fire() -> None:
            seen.append(loop.time())
            fut.set_result(None)

        loop.call_at(0.42, fire)
        await fut

    loop.run_until_complete(scenario())
    assert seen == [0.42]
    assert loop.stops == [0.1, 0.42], "the clock stopped short of the deadline on the way"


def test_only_timers_that_are_due_run(loop: JumpRecordingLoop) -> None:
    # 1e-12 s apart: far finer than a real clock's resolution, far coarser than one ulp of 1.0
    ran: list[tuple[str, float]] = []
    loop.call_at(1.0, lambda: ran.append(("a", loop.time())))
    loop.call_at(1.0 + 1e-12, lambda: ran.append(("b", loop.time())))
    run_timers(loop, 2.0)
    assert ran == [("a", 1.0), ("b", 1.0 + 1e-12)]


def test_an_idle_loop_jumps_to_the_next_timer_at_once(loop: JumpRecordingLoop) -> None:
    async def nap() -> float:
        await asyncio.sleep(3600.0)
        return loop.time()

    assert loop.run_until_complete(nap()) == 3600.0
