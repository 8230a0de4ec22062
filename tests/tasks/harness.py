"""PICO as an ideal holonomic base among synthetic walls, closed through the brain and the actuator.

No simulator, no event loop: each control tick the scan is cast from the
true pose, the brain perceives it and decides, the actuator turns the intent
into a command, and the pose moves by that command (within the limits) for
one tick. Odometry is the true pose. Enough to watch the state machine work
on scans with known geometry.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from pico.actuation import Actuator
from pico.brain import Brain, make_controller
from pico.intent import Intent
from pico.runtime.guard import limit_twist
from pico.tasks.manager import TaskManager
from pico.tasks.states import State
from pico.types import Odometry, Pose2D, wrap_angle
from sim.config import SimRunConfig, default_sim_run_config
from tests.perception.scenes import Wall
from tests.synthetic import scan_from


@dataclass
class Kinematic:
    walls: list[Wall]
    pose: Pose2D
    cfg: SimRunConfig = field(default_factory=default_sim_run_config)
    strategy: str = "pledge"
    dt: float = 0.05
    stuck: bool = False  # the wheels spin: commands move nothing
    on_bell: Callable[[Kinematic], None] | None = None
    t: float = 0.0
    bells: list[float] = field(default_factory=list)
    intents: list[tuple[float, Intent]] = field(default_factory=list)
    states: list[tuple[float, State]] = field(default_factory=list)
    poses: list[Pose2D] = field(default_factory=list)

    def __post_init__(self) -> None:
        self.brain: Brain[TaskManager[Any]] = make_controller(
            self.cfg, self.strategy, np.random.default_rng(0)
        )
        self.actuator = Actuator(self.cfg.actuation)

    @property
    def state(self) -> State:
        return self.brain.tasks.state

    def step(self) -> None:
        scan = scan_from(self.walls, self.pose, noise=0.005, stamp=self.t)
        sight = self.brain.perceive(scan)
        odom = Odometry(self.pose.x, self.pose.y, wrap_angle(self.pose.a), self.t)
        intent = self.brain.tasks.tick(self.t, sight, odom, self.actuator.feedback)
        self.intents.append((self.t, intent))
        cmd = self.actuator.command(intent, odom, self.t)
        if cmd.ring_bell:
            self.bells.append(self.t)
            if self.on_bell is not None:
                self.on_bell(self)
        limits = self.cfg.limits
        tw = limit_twist(cmd.twist.vx, cmd.twist.vy, cmd.twist.va, limits.max_speed, limits.max_turn_rate)
        if not self.stuck:
            self.pose = self.pose.compose(Pose2D(tw.vx * self.dt, tw.vy * self.dt, tw.va * self.dt))
        self.t += self.dt
        if not self.states or self.states[-1][1] is not self.state:
            self.states.append((self.t, self.state))
        self.poses.append(self.pose)

    def run(self, seconds: float, until: Callable[[Kinematic], bool] | None = None) -> None:
        end = self.t + seconds
        while self.t < end and not (until is not None and until(self)):
            self.step()

    def visited(self) -> list[State]:
        return [s for _, s in self.states]

    def min_clearance(self) -> float:
        """The smallest distance from PICO's outline to any wall over the run (sampled outline)."""
        hx, hy = 0.5 * self.cfg.sim.robot.footprint_x, 0.5 * self.cfg.sim.robot.footprint_y
        u = np.linspace(-1.0, 1.0, 9)
        outline = np.concatenate(
            [np.stack([u * hx, np.full_like(u, s * hy)], 1) for s in (-1, 1)]
            + [np.stack([np.full_like(u, s * hx), u * hy], 1) for s in (-1, 1)]
        )
        w = np.array(self.walls, dtype=np.float64)
        a, d = w[:, 0:2], w[:, 2:4] - w[:, 0:2]
        best = math.inf
        for p in self.poses:
            c, s = math.cos(p.a), math.sin(p.a)
            pts = outline @ np.array([[c, s], [-s, c]]) + np.array([p.x, p.y])
            rel = pts[:, None, :] - a[None, :, :]
            k = np.clip(np.einsum("mkj,kj->mk", rel, d) / np.einsum("kj,kj->k", d, d), 0.0, 1.0)
            off = rel - k[:, :, None] * d[None, :, :]
            best = min(best, float(np.sqrt(np.einsum("mkj,mkj->mk", off, off)).min()))
        return best
