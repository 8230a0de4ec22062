"""A scan the controller cannot read is skipped and logged sparingly; if it persists, the base stops."""

from __future__ import annotations

import asyncio
import logging
import math
from dataclasses import replace

import numpy as np
import pytest

from pico.brain import make_controller
from pico.config import Config, default_config
from pico.controller import Outcome
from pico.intent import Drive, Intent
from pico.runtime.runner import EndReason, Runtime
from pico.types import LaserScan, Pose2D, Twist
from tests.fakes import FakeRobot, ScriptedController
from tests.synthetic import scan_from


def forward(now: float) -> Intent:
    return Drive(Twist(0.3, 0.0, 0.0))


class RejectingController:
    """Drives forward, but finds every scan between two times unreadable."""

    def __init__(self, reject_from: float, reject_until: float) -> None:
        self.inner = ScriptedController(forward)
        self.window = (reject_from, reject_until)
        self.decide = self.inner.decide
        self.on_standstill = self.inner.on_standstill

    def perceive(self, scan: LaserScan) -> int | None:
        if self.window[0] <= asyncio.get_running_loop().time() < self.window[1]:
            return None
        return self.inner.perceive(scan)

    @property
    def outcome(self) -> Outcome | None:
        return self.inner.outcome


@pytest.mark.looptime
async def test_rejected_scans_stop_the_base_like_a_silent_laser() -> None:
    cfg = default_config()
    robot = FakeRobot()
    t0 = asyncio.get_running_loop().time()
    runtime = Runtime(robot, RejectingController(t0 + 5.0, t0 + 8.0), cfg)
    loop = asyncio.get_running_loop()
    loop.call_at(t0 + 12.0, runtime.request_stop, EndReason.SIGNAL, "test over")
    await runtime.run()
    limit = cfg.watchdog.stale_after + 1.0 / cfg.runtime.watchdog_hz + 2.0 / cfg.runtime.perception_hz
    cmds = [(e.t - t0, e.twist) for e in robot.commands()]
    assert all(tw.is_zero() for t, tw in cmds if 5.0 + limit <= t < 8.0)
    assert any(not tw.is_zero() for t, tw in cmds if 2.0 <= t < 5.0)
    assert any(not tw.is_zero() for t, tw in cmds if 8.0 + limit <= t < 12.0)


def test_the_brain_skips_an_unreadable_scan_and_logs_it_sparingly(caplog: pytest.LogCaptureFixture) -> None:
    cfg: Config = default_config()
    brain = make_controller(cfg, "pledge", np.random.default_rng(0))
    good = scan_from([(-5.0, -0.5, 5.0, -0.5), (-5.0, 0.5, 5.0, 0.5)], Pose2D())
    broken = replace(good, angle_increment=math.nan)
    every = cfg.perception.reject_log_every
    with caplog.at_level(logging.INFO, logger="pico.perception"):
        assert all(brain.perceive(broken) is None for _ in range(3 * every + 5))
        assert brain.perceive(good) is not None
        assert brain.perceive(good) is not None
    lines = [r.getMessage() for r in caplog.records]
    assert len(lines) == 1 + 3 + 1  # the first, one per `every`, and the recovery once
    assert lines[0] == "scan rejected (1 so far): angle_increment is nan"
    assert lines[-1] == f"scans usable again after {3 * every + 5} rejected"
