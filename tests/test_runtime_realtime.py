"""The same runtime on the real clock: a short smoke test, and SIGINT/SIGTERM handling."""

from __future__ import annotations

import asyncio
import os
import signal

import pytest

from pico.config import default_config
from pico.intent import Drive
from pico.runtime.runner import EndReason, Runtime
from pico.types import Twist
from tests.fakes import FakeRobot, ScriptedController


async def test_real_time_rates_roughly_hold() -> None:
    cfg = default_config()
    runtime = Runtime(FakeRobot(), ScriptedController(lambda now: Drive(Twist(0.2, 0, 0))), cfg)
    loop = asyncio.get_running_loop()
    loop.call_later(0.4, runtime.request_stop, EndReason.SIGNAL, "test over")
    result = await asyncio.wait_for(runtime.run(), timeout=10.0)
    for stats in result.stats.values():
        # A busy machine may run fewer ticks (skipped, not made up), never more than the schedule has.
        assert 1 <= stats.ticks <= 0.4 * stats.hz + 1, stats


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
async def test_a_signal_stops_the_base_then_ends_the_run(sig: signal.Signals) -> None:
    robot = FakeRobot()
    runtime = Runtime(robot, ScriptedController(lambda now: Drive(Twist(0.2, 0, 0))), default_config())
    loop = asyncio.get_running_loop()
    loop.call_later(0.2, os.kill, os.getpid(), sig)
    result = await asyncio.wait_for(runtime.run(), timeout=10.0)  # a lost signal fails, not hangs
    assert result.reason is EndReason.SIGNAL
    assert sig.name in result.detail
    assert result.reason.exit_code == 1
    assert robot.events[-1].kind == "close"
    assert robot.commands()[-1].twist.is_zero()
    assert any(not e.twist.is_zero() for e in robot.commands())
