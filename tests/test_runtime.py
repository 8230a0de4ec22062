"""The runtime in virtual time: rates, overruns, staleness, standstill, faults."""

from __future__ import annotations

import asyncio
import itertools
import math

import pytest

from pico.config import Config, default_config
from pico.intent import Drive, Intent
from pico.runtime.runner import EndReason, RunResult, Runtime
from pico.types import Twist
from tests.fakes import FakeRobot, ScriptedController

pytestmark = pytest.mark.looptime


@pytest.fixture
def cfg() -> Config:
    return default_config()


async def run_for(runtime: Runtime[int], seconds: float, **kwargs: object) -> RunResult:
    loop = asyncio.get_running_loop()
    loop.call_at(loop.time() + seconds, runtime.request_stop, EndReason.SIGNAL, "test over")
    return await runtime.run(**kwargs)  # type: ignore[arg-type]


def forward(now: float) -> Intent:
    return Drive(Twist(0.3, 0.0, 0.0))


async def test_each_stage_holds_its_rate_over_a_minute(cfg: Config) -> None:
    runtime = Runtime(FakeRobot(), ScriptedController(forward), cfg)
    result = await run_for(runtime, 60.0)
    for stats in result.stats.values():
        assert abs(stats.ticks - 60.0 * stats.hz) <= 1, stats
        assert stats.overruns == 0


async def test_a_stage_that_overruns_does_not_delay_the_others(cfg: Config) -> None:
    async def slow(now: float) -> None:
        await asyncio.sleep(0.25)  # a 10 Hz stage whose work takes 250 ms

    runtime = Runtime(FakeRobot(), ScriptedController(forward), cfg)
    result = await run_for(runtime, 60.0, extra_stages=[("slow", 10.0, slow)])
    slow_stats = result.stats["slow"]
    assert slow_stats.overruns > 0
    assert slow_stats.ticks <= 60 / 0.25 + 1  # it ran as often as it could, no catch-up bursts
    for name in ("sensing", "perception", "control", "actuation", "watchdog"):
        stats = result.stats[name]
        assert abs(stats.ticks - 60.0 * stats.hz) <= 1, stats
        assert stats.overruns == 0


async def test_perception_runs_once_per_new_scan(cfg: Config) -> None:
    controller = ScriptedController(forward)
    runtime = Runtime(FakeRobot(scan_hz=30.0), controller, cfg)
    await run_for(runtime, 10.0)
    assert abs(controller.perceptions - 300) <= 2


async def test_stale_laser_stops_the_base_until_data_returns(cfg: Config) -> None:
    robot = FakeRobot()
    runtime = Runtime(robot, ScriptedController(forward), cfg)
    loop = asyncio.get_running_loop()
    t0 = loop.time()
    loop.call_at(t0 + 5.0, setattr, robot, "laser_on", False)
    loop.call_at(t0 + 8.0, setattr, robot, "laser_on", True)
    await run_for(runtime, 12.0)
    limit = cfg.watchdog.stale_after + 1.0 / cfg.runtime.watchdog_hz + 1e-9
    cmds = [(e.t - t0, e.twist) for e in robot.commands()]
    assert all(tw.is_zero() for t, tw in cmds if 5.0 + limit <= t < 8.0)
    assert any(not tw.is_zero() for t, tw in cmds if 8.0 + limit <= t < 12.0)
    assert any(not tw.is_zero() for t, tw in cmds if 2.0 <= t < 5.0)


async def test_silent_odometry_stops_the_base(cfg: Config) -> None:
    robot = FakeRobot()
    runtime = Runtime(robot, ScriptedController(forward), cfg)
    loop = asyncio.get_running_loop()
    t0 = loop.time()
    loop.call_at(t0 + 3.0, setattr, robot, "odom_on", False)
    await run_for(runtime, 6.0)
    limit = cfg.watchdog.stale_after + 1.0 / cfg.runtime.watchdog_hz + 1e-9
    assert all(e.twist.is_zero() for e in robot.commands() if e.t - t0 >= 3.0 + limit)


async def test_standstill_is_broken_well_before_thirty_seconds(cfg: Config) -> None:
    robot = FakeRobot()
    controller = ScriptedController()  # halts for ever and ignores the watchdog's request
    runtime = Runtime(robot, controller, cfg)
    loop = asyncio.get_running_loop()
    t0 = loop.time()
    result = await run_for(runtime, 65.0)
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
    controller = ScriptedController(forward)
    controller.raise_at = 3.0
    runtime = Runtime(robot, controller, cfg)
    result = await runtime.run()
    assert result.reason is EndReason.FAULT
    assert "planned failure" in result.detail
    assert result.reason.exit_code != 0
    fault_t = min(e.t for e in robot.events if e.kind == "cmd" and e.t >= 3.0 and e.twist.is_zero())
    after = [e for e in robot.events if e.t >= fault_t]
    # zero is the first thing after the fault, nothing moves again, and close comes last
    assert all(e.twist.is_zero() for e in after if e.kind == "cmd")
    assert robot.events[-1].kind == "close"
    assert robot.events[-2].kind == "cmd" and robot.events[-2].twist.is_zero()


async def test_the_controller_finishing_ends_the_run_with_success(cfg: Config) -> None:
    robot = FakeRobot()
    controller = ScriptedController(forward)
    controller.finish_at = 2.0
    result = await Runtime(robot, controller, cfg).run()
    assert result.reason is EndReason.DONE and result.reason.exit_code == 0
    assert robot.commands()[-1].twist.is_zero()


async def test_a_lost_link_ends_the_run(cfg: Config) -> None:
    robot = FakeRobot()
    loop = asyncio.get_running_loop()
    loop.call_at(loop.time() + 1.0, setattr, robot, "healthy", False)
    result = await Runtime(robot, ScriptedController(forward), cfg).run()
    assert result.reason is EndReason.LINK_LOST
    assert robot.commands()[-1].twist.is_zero()


async def test_commands_above_the_limits_are_scaled(cfg: Config) -> None:
    robot = FakeRobot()
    runtime = Runtime(robot, ScriptedController(lambda now: Drive(Twist(3.0, 4.0, -9.0))), cfg)
    await run_for(runtime, 2.0)
    moving = [e.twist for e in robot.commands() if not e.twist.is_zero()]
    assert moving
    for tw in moving:
        assert math.hypot(tw.vx, tw.vy) == pytest.approx(0.5)
        assert tw.vy / tw.vx == pytest.approx(4.0 / 3.0)
        assert tw.va == -1.2
