"""One simulated attempt with the real controller, optionally recorded: for tests and the benchmark.

Wired like ``sim.session.simulate`` (one seed split into the simulator's and
the controller's streams, the true pose traced at 10 Hz), with the
telemetry's stage added when one is given.

``ReplayLoop`` is ``VirtualClockLoop`` made blind to stages it does not run
for: with the shipped loop, adding any stage (even one that does nothing)
changes the order in which other stages due at the same instant run, and so
the trajectory, because (1) asyncio breaks ties between equal deadlines by
heap position, which depends on every timer present, (2) the clock moves by
adding the wait to its time, so it lands on a deadline only up to rounding,
which depends on the stops made on the way, and (3) asyncio runs every timer
within its clock resolution (1 ns) of now together, at the earliest one's
time. ReplayLoop breaks ties by scheduling order, jumps exactly onto the next
deadline and treats only deadlines <= now as due. It is the change proposed
for ``pico.runtime.clock.VirtualClockLoop``; until then the tests that check
that recording changes nothing run on it.
"""

from __future__ import annotations

import asyncio
import heapq
import itertools
import math
import time
from collections.abc import Callable
from contextvars import Context
from dataclasses import dataclass
from typing import Any

import numpy as np

from pico.brain import make_controller
from pico.config import Config
from pico.controller import Controller
from pico.runtime.clock import VirtualClockLoop, new_event_loop
from pico.runtime.rate import StepFn
from pico.runtime.runner import RunResult, Runtime
from pico.telemetry.session import Telemetry
from sim.io import SimRobotIO
from sim.referee import AttemptReport
from sim.simulation import Simulation
from sim.world import World

Row = tuple[float, float, float, float]


class _OrderedTimer(asyncio.TimerHandle):
    """A timer ordered by (deadline, scheduling order): equal deadlines run first come, first served."""

    __slots__ = ("_order",)

    def __init__(
        self,
        when: float,
        callback: Callable[..., object],
        args: tuple[Any, ...],
        *,
        loop: asyncio.AbstractEventLoop,
        context: Context | None,
        order: int,
    ) -> None:
        super().__init__(when, callback, args, loop, context)
        self._order = order

    def _key(self) -> tuple[float, int]:
        return (self.when(), self._order)

    def __lt__(self, other: object) -> bool:
        return isinstance(other, _OrderedTimer) and self._key() < other._key()

    def __le__(self, other: object) -> bool:
        return isinstance(other, _OrderedTimer) and self._key() <= other._key()

    def __gt__(self, other: object) -> bool:
        return isinstance(other, _OrderedTimer) and self._key() > other._key()

    def __ge__(self, other: object) -> bool:
        return isinstance(other, _OrderedTimer) and self._key() >= other._key()

    def __hash__(self) -> int:
        return hash(self._key())


class ReplayLoop(VirtualClockLoop):
    """VirtualClockLoop whose stages run in an order that no other stage can change (see above)."""

    def __init__(self) -> None:
        super().__init__()
        self._orders = itertools.count()

    @property
    def _clock_resolution(self) -> float:
        # asyncio runs every timer with ``when < now + resolution``: one ulp makes that ``when <= now``.
        return math.ulp(self._virtual_now)

    @_clock_resolution.setter
    def _clock_resolution(self, value: float) -> None:
        pass  # BaseEventLoop.__init__ sets the real clock's resolution: not ours

    def call_at(  # type: ignore[override]
        self, when: float, callback: Callable[..., object], *args: Any, context: Context | None = None
    ) -> asyncio.TimerHandle:
        self._check_closed()  # type: ignore[attr-defined]
        timer = _OrderedTimer(when, callback, args, loop=self, context=context, order=next(self._orders))
        heapq.heappush(self._scheduled, timer)  # type: ignore[attr-defined]
        timer._scheduled = True  # type: ignore[attr-defined]
        return timer

    def advance(self, seconds: float) -> None:
        """Land exactly on the deadline the loop waits for (``now + seconds`` only up to rounding)."""
        target = self._virtual_now + seconds
        scheduled = self._scheduled  # type: ignore[attr-defined]
        if scheduled and abs(scheduled[0].when() - target) <= 1e-9 * max(1.0, abs(target)):
            target = max(self._virtual_now, scheduled[0].when())
        self._virtual_now = target


@dataclass(slots=True)
class Attempt:
    report: AttemptReport
    run: RunResult
    trajectory: list[Row]  # t, x, y, a of the true pose at 10 Hz
    wall_s: float
    loop_cpu_s: float  # CPU time of the thread that ran the loop
    runtime: Runtime[Any]


def run_attempt(
    world: World,
    cfg: Config,
    *,
    seed: int = 0,
    time_budget: float = 10.0,
    telemetry: Telemetry | None = None,
    strategy: str = "pledge",
    replay: bool = True,
    controller: Controller[Any] | None = None,
) -> Attempt:
    """``replay`` runs on ReplayLoop (stage order immune to extra stages), else on the shipped loop.

    ``controller`` replaces the real one (the strategy is then ignored).
    """
    sim_seed, controller_seed = np.random.SeedSequence(seed).spawn(2)
    sim = Simulation(world, cfg.sim, np.random.default_rng(sim_seed), time_budget=time_budget)
    if controller is None:
        controller = make_controller(cfg, strategy, np.random.default_rng(controller_seed))
    runtime: Runtime[Any] = Runtime(SimRobotIO(sim), controller, cfg)
    trajectory: list[Row] = []

    def trace(now: float) -> None:
        p = sim.true_pose
        trajectory.append((sim.time, p.x, p.y, p.a))

    stages: list[tuple[str, float, StepFn]] = [("sim.trace", 10.0, trace)]
    if telemetry is not None:
        stages += telemetry.stages(runtime, sim=sim)
    loop = ReplayLoop() if replay else new_event_loop(virtual=True)
    wall, cpu = time.perf_counter(), time.thread_time()
    try:
        run = loop.run_until_complete(runtime.run(extra_stages=stages))
    finally:
        loop.close()
    wall, cpu = time.perf_counter() - wall, time.thread_time() - cpu
    if not sim.finished:
        sim.abort()
    report = sim.report(strategy=strategy, seed=seed, attempt=1, oracle_time_s=None, wall_time_s=wall)
    if telemetry is not None:
        telemetry.end_attempt(report.to_dict())
    return Attempt(report, run, trajectory, wall, cpu, runtime)
