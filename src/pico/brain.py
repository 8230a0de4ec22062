"""The controller the runtime drives: perception and the corridor view per scan, the task manager per tick.

``make_controller(cfg, strategy_name, rng)`` builds it from the run's
configuration; the only randomness is ``rng`` (random mouse's choices).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pico.config import Config
from pico.controller import Inputs, Outcome
from pico.intent import Intent
from pico.perception.pipeline import perceive_clean
from pico.perception.scan import CleanScan, Rejected, clean_scan
from pico.scan_rejects import RejectLog
from pico.skills.alignment import nearest_right_wall_error
from pico.skills.params import view_params
from pico.skills.view import corridor_view
from pico.strategy import make_strategy
from pico.tasks.manager import Sight, TaskManager
from pico.tasks.params import manager_params
from pico.types import LaserScan


class Brain:
    """The 2017 design's controller: pure perception per scan, the task manager per tick."""

    def __init__(self, cfg: Config, tasks: TaskManager[Any]) -> None:
        self.cfg = cfg
        self.tasks = tasks
        self._view = view_params(cfg)
        self._rejects = RejectLog(cfg.perception.reject_log_every)

    def perceive(self, scan: LaserScan) -> Sight | None:
        """What one scan shows; None for a scan whose header is unusable (as if none had come)."""
        cleaned = clean_scan(scan, self.cfg.perception.range_step)
        if isinstance(cleaned, Rejected):
            self._rejects.rejected(cleaned.reason)
            return None
        self._rejects.accepted()
        percept = perceive_clean(cleaned, self.cfg.perception)
        view = corridor_view(cleaned, heading_error(cleaned, percept.dominant_direction), self._view)
        return Sight(view, any(d.robot_in_area for d in percept.doors))

    def decide(self, inputs: Inputs[Sight]) -> Intent:
        sight = None if inputs.percept is None else inputs.percept.value
        odom = None if inputs.odometry is None else inputs.odometry.value
        return self.tasks.tick(inputs.now, sight, odom, inputs.feedback)

    def on_standstill(self, now: float) -> None:
        self.tasks.request_nudge()

    @property
    def outcome(self) -> Outcome | None:
        return Outcome.DONE if self.tasks.outcome_done else None


def heading_error(scan: CleanScan, dominant_direction: float | None) -> float:
    """PICO's heading minus the nearest maze axis (rad).

    Perception's dominant direction is the maze's axes in the robot frame,
    from every wall seen: the heading error is minus that. Without it, the
    seed's nearest right wall; without that, PICO is taken as aligned.
    """
    if dominant_direction is not None:
        return -dominant_direction
    correction = nearest_right_wall_error(np.where(scan.valid, scan.ranges, np.inf), scan.beams)
    return 0.0 if correction is None else -correction


def make_controller(cfg: Config, strategy_name: str, rng: np.random.Generator) -> Brain:
    """The controller for one attempt; ``strategy_name`` "" means the configured default."""
    strategy = make_strategy(strategy_name or cfg.strategy.name, rng)
    return Brain(cfg, TaskManager(strategy, manager_params(cfg)))
