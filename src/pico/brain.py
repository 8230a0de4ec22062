"""The controller the runtime drives: perception and the corridor view per scan, the task manager per tick.

``make_controller(cfg, strategy_name, rng)`` builds it from the run's
configuration; the only randomness is ``rng`` (random mouse's choices).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pico.config import Config
from pico.controller import Inputs, Outcome
from pico.intent import Intent
from pico.mapping.anchor import AxisSighting, HeadingAnchor, axis_support
from pico.mapping.history import OdometryHistory
from pico.mapping.params import anchor_params
from pico.perception.pipeline import Percept, perceive
from pico.skills.alignment import nearest_right_wall_error
from pico.skills.beams import beams_of, returns
from pico.skills.params import view_params
from pico.skills.view import corridor_view
from pico.strategy import make_strategy
from pico.tasks.manager import Sight, TaskManager
from pico.tasks.params import manager_params
from pico.types import LaserScan, Odometry, Pose2D


class Brain:
    """The 2017 design's controller: pure perception per scan, the task manager per tick.

    The task manager sees odometry through the heading anchor's map -> odom
    correction (``to_map``), so its legs, junctions and turns, and Pledge's
    counter with them, are measured in the maze's frame.
    """

    def __init__(self, cfg: Config, tasks: TaskManager[Any]) -> None:
        self.cfg = cfg
        self.tasks = tasks
        self._view = view_params(cfg)
        self.anchor = HeadingAnchor(anchor_params(cfg))
        self._history = OdometryHistory(cfg.mapping.odometry_kept)
        self._odom: Odometry | None = None
        self._fused_seq = 0

    def perceive(self, scan: LaserScan) -> Sight:
        percept = perceive(scan, self.cfg.perception)
        view = corridor_view(scan, heading_error(scan, percept.dominant_direction), self._view)
        return Sight(view, any(d.robot_in_area for d in percept.doors), axes_seen(percept, self.cfg))

    def decide(self, inputs: Inputs[Sight]) -> Intent:
        if inputs.odometry is not None:
            self._odom = inputs.odometry.value
            self._history.add(self._odom)
        sample = inputs.percept
        if sample is not None and sample.seq != self._fused_seq:
            self._fused_seq = sample.seq
            axes = sample.value.axes
            then = self._history.pose_at(axes.stamp)
            if then is not None:
                self.anchor.observe(axes, then)
        sight = None if sample is None else sample.value
        odom = None if self._odom is None else self.to_map(self._odom)
        return self.tasks.tick(inputs.now, sight, odom, inputs.feedback)

    def to_map(self, odom: Odometry) -> Odometry:
        """``odom`` in the map frame, by the newest correction (the actuator's rotations use it too)."""
        return self.anchor.correction.apply(odom)

    @property
    def pose_estimate(self) -> Pose2D | None:
        """The newest pose in the map frame, for recordings."""
        if self._odom is None:
            return None
        p = self.to_map(self._odom)
        return Pose2D(p.x, p.y, p.a)

    def on_standstill(self, now: float) -> None:
        self.tasks.request_nudge()

    def on_no_progress(self, now: float) -> None:
        self.tasks.request_replan(now + self.cfg.watchdog.progress_escape_time)

    @property
    def outcome(self) -> Outcome | None:
        return Outcome.DONE if self.tasks.outcome_done else None


def heading_error(scan: LaserScan, dominant_direction: float | None) -> float:
    """PICO's heading minus the nearest maze axis (rad).

    Perception's dominant direction is the maze's axes in the robot frame,
    from every wall seen: the heading error is minus that. Without it, the
    seed's nearest right wall; without that, PICO is taken as aligned.
    """
    if dominant_direction is not None:
        return -dominant_direction
    correction = nearest_right_wall_error(returns(scan), beams_of(scan))
    return 0.0 if correction is None else -correction


def axes_seen(percept: Percept, cfg: Config) -> AxisSighting:
    """The maze's axes in this scan, with the wall length that supports them."""
    d = percept.dominant_direction
    segments = percept.segments
    support = axis_support(
        [g.angle for g in segments],
        [g.length for g in segments],
        d,
        math.radians(cfg.perception.snap_tolerance),
    )
    return AxisSighting(d, support, percept.timestamp)


def make_controller(cfg: Config, strategy_name: str, rng: np.random.Generator) -> Brain:
    """The controller for one attempt; ``strategy_name`` "" means the configured default."""
    strategy = make_strategy(strategy_name or cfg.strategy.name, rng)
    return Brain(cfg, TaskManager(strategy, manager_params(cfg)))
