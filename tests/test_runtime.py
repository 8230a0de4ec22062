"""The runtime in virtual time: rates, overruns, staleness, standstill, faults.

Rates and stop latencies are measured at the robot (what FakeRobot received
and when), not read from the runtime's own counters, and every run is under a
virtual-time limit so that a broken end condition fails at once instead of
hanging.
"""

from __future__ import annotations

import asyncio
import dataclasses
import itertools
import math

import numpy as np
import pytest

from pico.config import Config, WatchdogConfig, default_config
from pico.intent import Drive, Intent
from pico.runtime.clock import VirtualClockLoop
from pico.runtime.rate import StageStats, StepFn, run_at_rate
from pico.runtime.runner import EndReason, RunResult, Runtime
from pico.runtime.watchdog import Standstill, StandstillMonitor
from pico.types import Odometry, Twist
from tests.fakes import Event, FakeRobot, ScriptedController

pytestmark = pytest.mark.looptime

LIMIT = 120.0  # [s] of virtual time: every run here ends long before, unless an end condition broke


@pytest.fixture
def cfg() -> Config:
    return default_config()


@pytest.fixture
def slow_watch(cfg: Config) -> Config:
    """A watchdog much slower than actuation: a stop that waited for it would come late."""
    return dataclasses.replace(cfg, runtime=dataclasses.replace(cfg.runtime, watchdog_hz=5.0))


async def run_within(runtime: Runtime[int], stop_after: float | None = None, **kwargs: object) -> RunResult:
    """Run, asking for a stop ``stop_after`` s in; TimeoutError (virtual) if the run does not end."""
    loop = asyncio.get_running_loop()
    if stop_after is not None:
        loop.call_at(loop.time() + stop_after, runtime.request_stop, EndReason.SIGNAL, "test over")
    return await asyncio.wait_for(runtime.run(**kwargs), timeout=LIMIT)  # type: ignore[arg-type]


def per_second(times: list[float], t0: float, first: int, last: int) -> list[int]:
    """How many of ``times`` fall in each whole second [t0 + s, t0 + s + 1) for s in first..last-1."""
    counts, _ = np.histogram(np.asarray(times) - t0, bins=np.arange(first, last + 1, dtype=float))
    return [int(c) for c in counts]


def assert_zero_after(robot: FakeRobot, mark: str, latency: float) -> None:
    """After the robot's mark ``mark``, zero arrives within ``latency`` and the base never moves again."""
    i = next(i for i, e in enumerate(robot.events) if e.kind == mark)
    _assert_zero([e for e in robot.events[i + 1 :] if e.kind == "cmd"], robot.events[i].t, latency)


def assert_zero_within(robot: FakeRobot, t_event: float, latency: float, until: float = math.inf) -> None:
    """After ``t_event``, zero arrives within ``latency`` and the base does not move again before ``until``."""
    _assert_zero([e for e in robot.commands() if t_event < e.t < until], t_event, latency)


def _assert_zero(after: list[Event], t_event: float, latency: float) -> None:
    zero = next((e for e in after if e.twist.is_zero()), None)
    assert zero is not None, "no zero command reached the robot after the event"
    assert zero.t - t_event <= latency + 1e-9, f"zero came {zero.t - t_event:.3f} s after the event"
    moving = [e for e in after if e.t >= zero.t and not e.twist.is_zero()]
    assert not moving, f"the base moved again {moving[0].t - t_event:.3f} s after the event"


class CountingStandstill(StandstillMonitor):
    """The watchdog's standstill monitor, noting when the watchdog consults it."""

    def __init__(self, cfg: WatchdogConfig) -> None:
        super().__init__(cfg)
        self.times: list[float] = []

    def update(self, now: float, odom: Odometry) -> Standstill:
        self.times.append(now)
        return super().update(now, odom)


def forward(now: float) -> Intent:
    return Drive(Twist(0.3, 0.0, 0.0))


async def test_each_stage_runs_at_its_rate_as_the_robot_sees_it(cfg: Config) -> None:
    # a laser faster than perception, so that perception's own rate is what limits it
    robot = FakeRobot(scan_hz=100.0)
    controller = ScriptedController(forward)
    runtime = Runtime(robot, controller, cfg)
    watch = CountingStandstill(cfg.watchdog)
    runtime.standstill = watch
    t0 = asyncio.get_running_loop().time()
    result = await run_within(runtime, stop_after=20.0)
    rt = cfg.runtime
    seen = {
        "sensing": (robot.laser_polls, rt.sense_hz),
        "perception": (controller.perceived_stamps, rt.perception_hz),
        "control": (controller.decision_times, rt.control_hz),
        "actuation": ([e.t for e in robot.commands()], rt.actuation_hz),
        "watchdog": (watch.times, rt.watchdog_hz),
    }
    for name, (times, hz) in seen.items():
        counts = per_second(times, t0, 1, 19)  # whole seconds, away from the start and the stop
        assert all(abs(c - hz) <= 1 for c in counts), (name, hz, counts)
        assert result.stats[name].overruns == 0


async def test_a_stage_that_overruns_does_not_delay_the_others(cfg: Config) -> None:
    async def slow(now: float) -> None:
        await asyncio.sleep(0.25)  # a 10 Hz stage whose work takes 250 ms

    runtime = Runtime(FakeRobot(), ScriptedController(forward), cfg)
    result = await run_within(runtime, stop_after=20.0, extra_stages=[("slow", 10.0, slow)])
    assert result.stats["slow"].overruns > 0
    for name in ("sensing", "perception", "control", "actuation", "watchdog"):
        stats = result.stats[name]
        assert abs(stats.ticks - 20.0 * stats.hz) <= 1, stats
        assert stats.overruns == 0


async def test_an_overrun_skips_the_missed_ticks_instead_of_bursting(cfg: Config) -> None:
    period = 0.1
    calls: list[float] = []

    async def hiccup(now: float) -> None:
        calls.append(now)
        if len(calls) == 10:
            await asyncio.sleep(0.55)  # one tick takes 5.5 periods, the rest none

    loop = asyncio.get_running_loop()
    t0 = loop.time()
    runtime = Runtime(FakeRobot(), ScriptedController(forward), cfg)
    result = await run_within(runtime, stop_after=3.0, extra_stages=[("hiccup", 1.0 / period, hiccup)])
    gaps = np.diff(calls)
    assert gaps.min() >= period - 1e-9, "ticks ran back to back to catch up"
    phases = (np.asarray(calls) - t0) / period
    assert np.allclose(phases, np.round(phases), atol=1e-6), "ticks left the stage's grid"
    assert result.stats["hiccup"].overruns == 1
    assert result.stats["hiccup"].skipped == 5  # due at 1.0 .. 1.4 while the 0.9 tick ran until 1.45


async def test_perception_runs_once_per_new_scan_from_a_slower_laser(cfg: Config) -> None:
    assert cfg.runtime.perception_hz > 10.0
    controller = ScriptedController(forward)
    runtime = Runtime(FakeRobot(scan_hz=10.0), controller, cfg)
    await run_within(runtime, stop_after=10.0)
    stamps = controller.perceived_stamps
    assert len(set(stamps)) == len(stamps), "a scan was perceived twice"
    scan = runtime.scans.sample
    assert scan is not None
    assert abs(controller.perceptions - scan.seq) <= 1, "a scan was not perceived"
    assert abs(controller.perceptions - 100) <= 2


async def test_a_stop_request_zeroes_the_base_at_once(cfg: Config) -> None:
    robot = FakeRobot()
    runtime = Runtime(robot, ScriptedController(forward), cfg)
    loop = asyncio.get_running_loop()

    def stop() -> None:
        robot.mark("stop")
        runtime.request_stop(EndReason.SIGNAL, "test over")

    loop.call_at(loop.time() + 2.0, stop)
    await run_within(runtime)
    assert any(not e.twist.is_zero() for e in robot.commands())
    assert_zero_after(robot, "stop", 1.0 / cfg.runtime.actuation_hz)
    assert robot.events[-1].kind == "close"


async def test_stale_laser_stops_the_base_until_data_returns(slow_watch: Config) -> None:
    cfg = slow_watch
    robot = FakeRobot()
    runtime = Runtime(robot, ScriptedController(forward), cfg)
    loop = asyncio.get_running_loop()
    t0 = loop.time()
    loop.call_at(t0 + 5.01, setattr, robot, "laser_on", False)
    loop.call_at(t0 + 8.0, setattr, robot, "laser_on", True)
    await run_within(runtime, stop_after=12.0)
    # the last scan came before 5.01 s; from stale_after after it, zero within one actuation period
    last_scan = max(t for t in robot.scan_times if t - t0 < 5.01)
    assert_zero_within(
        robot, last_scan + cfg.watchdog.stale_after, 1.0 / cfg.runtime.actuation_hz, until=t0 + 8.0
    )
    cmds = [(e.t - t0, e.twist) for e in robot.commands()]
    limit = cfg.watchdog.stale_after + 1.0 / cfg.runtime.watchdog_hz + 1e-9
    assert any(not tw.is_zero() for t, tw in cmds if 8.0 + limit <= t < 12.0)
    assert any(not tw.is_zero() for t, tw in cmds if 2.0 <= t < 5.0)


async def test_silent_odometry_stops_the_base(slow_watch: Config) -> None:
    cfg = slow_watch
    robot = FakeRobot()
    runtime = Runtime(robot, ScriptedController(forward), cfg)
    loop = asyncio.get_running_loop()
    t0 = loop.time()
    loop.call_at(t0 + 3.01, setattr, robot, "odom_on", False)
    await run_within(runtime, stop_after=6.0)
    # the last odometry came at 3.0 s: zero within one actuation period of stale_after after it
    stale = t0 + 3.0 + cfg.watchdog.stale_after
    assert_zero_within(robot, stale, 1.0 / cfg.runtime.actuation_hz)


async def test_standstill_is_broken_well_before_thirty_seconds(cfg: Config) -> None:
    robot = FakeRobot()
    controller = ScriptedController()  # halts for ever and ignores the watchdog's request
    runtime = Runtime(robot, controller, cfg)
    loop = asyncio.get_running_loop()
    t0 = loop.time()
    result = await run_within(runtime, stop_after=65.0)
    # first the task manager is asked ...
    assert controller.standstill_calls
    assert controller.standstill_calls[0] - t0 == pytest.approx(cfg.watchdog.standstill_after, abs=0.2)
    # ... and since it does not comply, the watchdog moves the base itself, before 30 s
    moving = [e.t - t0 for e in robot.commands() if not e.twist.is_zero()]
    assert moving
    assert moving[0] == pytest.approx(cfg.watchdog.standstill_force_after, abs=0.2)
    assert moving[0] < 30.0
    # no window of 30 s without motion, over the whole run
    times = [0.0, *moving, 65.0]
    assert max(b - a for a, b in itertools.pairwise(times)) < 30.0
    assert result.standstill_forces >= 2


async def test_a_crashing_task_stops_the_base_before_the_exit(cfg: Config) -> None:
    robot = FakeRobot()
    controller = ScriptedController(forward, robot)
    controller.raise_at = 3.0
    runtime = Runtime(robot, controller, cfg)
    result = await run_within(runtime)
    assert result.reason is EndReason.FAULT
    assert "planned failure" in result.detail
    assert result.reason.exit_code != 0
    # zero is the first thing after the fault, nothing moves again, and close comes last
    assert_zero_after(robot, "fault", 1.0 / cfg.runtime.actuation_hz)
    assert robot.events[-1].kind == "close"
    assert robot.events[-2].kind == "cmd" and robot.events[-2].twist.is_zero()


@pytest.mark.parametrize("kind", ["sync", "async"])
def test_a_stage_that_raises_stops_the_base_before_any_other_stage_runs(kind: str, cfg: Config) -> None:
    # On VirtualClockLoop, whose same-instant timers run first-come, the broken stage's
    # step at 2.0 s (sync: a 25 Hz tick scheduled at 1.96 s) or its wake-up at 2.02 s
    # (async: scheduled at 1.98 s) comes before actuation's tick at that instant
    # (scheduled at 1.98 s or 2.00 s): actuation runs right after the raise, before the
    # task's done callback could stop the base. Only a hold inside the call keeps it zero.
    robot = FakeRobot()
    broke = False

    def sync_step(now: float) -> None:
        nonlocal broke
        if now >= 2.0 and not broke:
            broke = True
            robot.mark("fault")
            raise ValueError("a stage broke")

    async def async_step(now: float) -> None:
        nonlocal broke
        if now >= 1.97 and not broke:
            broke = True
            await asyncio.sleep(0.04)
            robot.mark("fault")
            raise ValueError("a stage broke")

    stage: tuple[str, float, StepFn] = (
        ("broken", 25.0, sync_step) if kind == "sync" else ("broken", 50.0, async_step)
    )

    async def scenario() -> RunResult:
        runtime = Runtime(robot, ScriptedController(forward), cfg)
        return await asyncio.wait_for(runtime.run(extra_stages=[stage]), timeout=LIMIT)

    loop = VirtualClockLoop()
    try:
        result = loop.run_until_complete(scenario())
    finally:
        loop.close()
    assert result.reason is EndReason.FAULT and "a stage broke" in result.detail
    assert_zero_after(robot, "fault", 0.0)
    assert robot.events[-1].kind == "close"


async def test_the_controller_finishing_ends_the_run_with_success(cfg: Config) -> None:
    robot = FakeRobot()
    controller = ScriptedController(forward, robot)
    controller.finish_at = 2.0
    result = await run_within(Runtime(robot, controller, cfg))
    assert result.reason is EndReason.DONE and result.reason.exit_code == 0
    assert_zero_after(robot, "done", 1.0 / cfg.runtime.actuation_hz)


async def test_the_controller_giving_up_ends_the_run_with_failure(cfg: Config) -> None:
    robot = FakeRobot()
    controller = ScriptedController(forward, robot)
    controller.fail_at = 2.0
    result = await run_within(Runtime(robot, controller, cfg))
    assert result.reason is EndReason.FAILED and result.reason.exit_code == 1
    assert_zero_after(robot, "failed", 1.0 / cfg.runtime.actuation_hz)


async def test_a_lost_link_ends_the_run(slow_watch: Config) -> None:
    cfg = slow_watch
    robot = FakeRobot()
    loop = asyncio.get_running_loop()

    def lose_link() -> None:
        robot.mark("lost")
        robot.healthy = False

    loop.call_at(loop.time() + 1.01, lose_link)
    result = await run_within(Runtime(robot, ScriptedController(forward), cfg))
    assert result.reason is EndReason.LINK_LOST and result.reason.exit_code == 1
    assert any(not e.twist.is_zero() for e in robot.commands())
    assert_zero_after(robot, "lost", 1.0 / cfg.runtime.actuation_hz)


async def test_commands_above_the_limits_are_scaled(cfg: Config) -> None:
    robot = FakeRobot()
    runtime = Runtime(robot, ScriptedController(lambda now: Drive(Twist(3.0, 4.0, -9.0))), cfg)
    await run_within(runtime, stop_after=2.0)
    moving = [e.twist for e in robot.commands() if not e.twist.is_zero()]
    assert moving
    for tw in moving:
        assert math.hypot(tw.vx, tw.vy) == pytest.approx(0.5)
        assert tw.vy / tw.vx == pytest.approx(4.0 / 3.0)
        assert tw.va == -1.2


def test_a_stage_cancelled_while_it_waits_leaves_no_live_timer() -> None:
    # run_at_rate waits on its own timer; cancelled in that wait it must cancel the timer too,
    # or the loop would keep a dead stage's wake-up (and its future) scheduled.
    loop = VirtualClockLoop()
    try:
        stage = loop.create_task(run_at_rate(lambda now: None, StageStats("s", 10.0)))
        loop.run_until_complete(asyncio.sleep(0.25))
        stage.cancel()
        loop.run_until_complete(asyncio.gather(stage, return_exceptions=True))
        live = [h for h in loop._scheduled if not h.cancelled()]  # type: ignore[attr-defined]
        assert live == []
        assert stage.cancelled()
    finally:
        loop.close()
