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
from pico.perception.pipeline import perceive_clean
from pico.perception.scan import CleanScan, Rejected, clean_scan
from pico.scan_rejects import RejectLog
from pico.skills.alignment import nearest_right_wall_error
from pico.skills.lanes import LaneParams
from pico.skills.repulsion import RepulsionParams
from pico.skills.stall import StallParams
from pico.skills.view import ViewParams, corridor_view
from pico.strategy import make_strategy
from pico.tasks.finish import FinishParams
from pico.tasks.junctions import JunctionParams
from pico.tasks.manager import DoorParams, ManagerParams, Sight, TaskManager
from pico.tasks.motion import DriveParams
from pico.tasks.turning import TurnParams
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


def view_params(cfg: Config) -> ViewParams:
    k = cfg.skills
    half_lane = 0.5 * k.robot_width + k.clearance
    return ViewParams(
        lanes=LaneParams(
            lane_width=2.0 * half_lane,
            near_depth=half_lane,
            open_depth=k.open_depth,
            roomy_depth=k.roomy_depth,
            step=k.lane_step,
            x_start=k.lane_x_start,
            lookahead=k.lookahead,
            free_margin=k.free_margin,
        ),
        repulsion=RepulsionParams(
            gain=k.repulsion_gain,
            width_correction=k.repulsion_width_correction,
            front_half_angle=k.repulsion_front_half_angle,
            influence=k.repulsion_influence,
            min_gap=k.repulsion_min_gap,
            half_length=0.5 * k.robot_length,
            half_width=0.5 * k.robot_width,
        ),
        side_band=k.side_band,
        erosion=k.erosion_beams,
        open_range=k.open_range,
    )


def manager_params(cfg: Config) -> ManagerParams:
    k, t = cfg.skills, cfg.tasks
    lane_width = k.robot_width + 2.0 * k.clearance
    return ManagerParams(
        drive=DriveParams(
            max_speed=cfg.limits.max_speed,
            max_turn_rate=cfg.limits.max_turn_rate,
            braking=t.braking,
            approach_speed=t.approach_speed,
            stop_tolerance=t.stop_tolerance,
            max_lateral_speed=t.max_lateral_speed,
            wall_near=k.wall_near,
            wall_far=k.wall_far,
            wall_reach=k.open_depth,
            push_gain=k.wall_push_gain,
            pull_gain=k.wall_pull_gain,
            centring_gain=k.centring_gain,
            repulsion_scale=t.repulsion_scale,
            alignment_gain=k.alignment_gain,
            half_length=0.5 * k.robot_length,
            half_width=0.5 * k.robot_width,
            safety_margin=t.safety_margin,
            safety_deceleration=t.safety_deceleration,
        ),
        junctions=JunctionParams(
            lane_width=lane_width,
            turn_wall_distance=t.turn_wall_distance,
            dead_end_distance=t.dead_end_distance,
            front_open_distance=t.front_open_distance,
            tolerance=t.junction_tolerance,
            forget_behind=t.forget_behind,
        ),
        stall=StallParams(
            window=k.stall_window,
            min_progress=k.stall_min_progress,
            reversals=k.stall_reversals,
            min_swing=k.stall_min_swing,
            min_heading_swing=k.stall_min_heading_swing,
        ),
        turn=TurnParams(
            travel=t.turn_travel,
            gain=t.turn_gain,
            tolerance=cfg.actuation.rotate_tolerance,
            min_rate=cfg.actuation.rotate_min_rate,
            sweep_radius=math.hypot(0.5 * k.robot_length, 0.5 * k.robot_width),
            margin=t.rotate_margin,
            back_off_speed=t.back_off_speed,
            back_off_time=t.back_off_time,
        ),
        door=DoorParams(
            wait=t.door_wait,
            open_distance=t.door_open_distance,
            width_min=t.door_width_min,
            width_max=t.door_width_max,
            revisit_radius=t.door_revisit_radius,
        ),
        finish=FinishParams(
            open_fraction=t.finish_open_fraction,
            hold=t.finish_hold,
            run_out=t.finish_run_out,
            clear=t.finish_clear,
            confirm_void=t.finish_confirm_void,
        ),
        commit_distance=t.commit_distance,
        max_reverse=t.max_reverse,
        align_tolerance=t.align_tolerance,
        nudge_angle=t.nudge_angle,
    )
