"""Test doubles at the robot IO boundary: a robot that answers in loop time."""

from __future__ import annotations

import asyncio
import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from pico.controller import Inputs, Outcome
from pico.intent import HALT, Intent
from pico.robotio.base import RobotIO
from pico.types import LaserScan, Odometry, Twist


@dataclass
class Event:
    kind: str  # "cmd", "door", "close", or a test's mark ("fault", "done", ...)
    t: float
    twist: Twist = field(default_factory=Twist)


class FakeRobot(RobotIO):
    """A point robot in an empty world: integrates commands, publishes at fixed rates.

    Every command that reaches the boundary is recorded with its loop time, and
    every poll of the laser and of ok() too, so tests count stage rates at the
    robot rather than trusting the runtime's own counters.
    ``laser_on``/``odom_on`` switch the streams off to simulate a silent sensor.
    """

    def __init__(self, scan_hz: float = 30.0, odom_hz: float = 50.0, beams: int = 1000) -> None:
        self.scan_period, self.odom_period = 1.0 / scan_hz, 1.0 / odom_hz
        self.beams = beams
        self.events: list[Event] = []
        self.laser_polls: list[float] = []
        self.scan_times: list[float] = []  # when a poll returned a scan
        self.laser_on = True
        self.odom_on = True
        self.healthy = True
        self.pose = [0.0, 0.0, 0.0]
        self._cmd = Twist()
        self._t_pose = 0.0
        self._next_scan = 0.0
        self._next_odom = 0.0

    def _now(self) -> float:
        return asyncio.get_running_loop().time()

    def _integrate(self, now: float) -> None:
        dt = now - self._t_pose
        x, y, a = self.pose
        c, s = math.cos(a), math.sin(a)
        self.pose = [
            x + (c * self._cmd.vx - s * self._cmd.vy) * dt,
            y + (s * self._cmd.vx + c * self._cmd.vy) * dt,
            a + self._cmd.va * dt,
        ]
        self._t_pose = now

    def read_laser(self) -> LaserScan | None:
        now = self._now()
        self.laser_polls.append(now)
        if not self.laser_on or now < self._next_scan:
            return None
        # The sensor keeps its own phase: skip to the newest scan that is due.
        self._next_scan += self.scan_period * (1 + math.floor((now - self._next_scan) / self.scan_period))
        inc = 4.0 / (self.beams - 1)
        self.scan_times.append(now)
        return LaserScan(0.01, 10.0, -2.0, 2.0, inc, np.full(self.beams, 2.0, dtype=np.float32), now)

    def read_odometry(self) -> Odometry | None:
        now = self._now()
        if not self.odom_on or now < self._next_odom:
            return None
        self._next_odom += self.odom_period * (1 + math.floor((now - self._next_odom) / self.odom_period))
        self._integrate(now)
        x, y, a = self.pose
        return Odometry(x, y, math.remainder(a, 2 * math.pi), now)

    def send_base_reference(self, vx: float, vy: float, va: float) -> None:
        now = self._now()
        self._integrate(now)
        self._cmd = Twist(vx, vy, va)
        self.events.append(Event("cmd", now, self._cmd))

    def send_open_door_request(self) -> None:
        self.events.append(Event("door", self._now()))

    def ok(self) -> bool:
        return self.healthy

    async def close(self) -> None:
        self.events.append(Event("close", self._now()))

    def mark(self, kind: str) -> None:
        """Note an event (a fault, a stop request) in the robot's timeline, in order."""
        self.events.append(Event(kind, self._now()))

    def commands(self) -> list[Event]:
        return [e for e in self.events if e.kind == "cmd"]


class ScriptedController:
    """A controller whose intent is a function of time; counts what the runtime asks of it."""

    def __init__(
        self, script: Callable[[float], Intent] | None = None, robot: FakeRobot | None = None
    ) -> None:
        self.script: Callable[[float], Intent] = script or (lambda now: HALT)
        self.robot = robot  # marks "fault", "done" and "failed" in its timeline
        self.standstill_calls: list[float] = []
        self.decision_times: list[float] = []
        self.perceived_stamps: list[float] = []  # the stamp of every scan handed to perceive
        self.finish_at = math.inf
        self.fail_at = math.inf
        self.restart_at = math.inf
        self.raise_at = math.inf
        self.raised_at: float | None = None
        self._outcome: Outcome | None = None

    @property
    def perceptions(self) -> int:
        return len(self.perceived_stamps)

    @property
    def decisions(self) -> int:
        return len(self.decision_times)

    def perceive(self, scan: LaserScan) -> int:
        self.perceived_stamps.append(scan.timestamp)
        return int(scan.ranges.size)

    def decide(self, inputs: Inputs[int]) -> Intent:
        self.decision_times.append(inputs.now)
        if inputs.now >= self.raise_at:
            self.raised_at = inputs.now
            self._mark("fault")
            raise RuntimeError("planned failure")
        if inputs.now >= self.finish_at and self._outcome is None:
            self._outcome = Outcome.DONE
            self._mark("done")
        elif inputs.now >= self.fail_at and self._outcome is None:
            self._outcome = Outcome.FAILED
            self._mark("failed")
        elif inputs.now >= self.restart_at and self._outcome is None:
            self._outcome = Outcome.RESTART
            self._mark("restart")
        return self.script(inputs.now)

    def _mark(self, kind: str) -> None:
        if self.robot is not None:
            self.robot.mark(kind)

    def on_standstill(self, now: float) -> None:
        self.standstill_calls.append(now)

    @property
    def outcome(self) -> Outcome | None:
        return self._outcome
