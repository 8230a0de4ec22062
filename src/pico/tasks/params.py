"""The task manager's parameter objects, built from the run's configuration.

Each value is taken or derived here once: speed limits from ``[limits]``, the
rotation's tolerance and floor from ``[actuation]`` (the task manager closes
turns on the move with the same ones), PICO's footprint from ``[robot]``, the
lane width from the skills, the rest from ``[skills]`` and ``[tasks]``.
"""

from __future__ import annotations

from dataclasses import replace

from pico.config import Config
from pico.skills.follow import FollowParams
from pico.skills.params import lane_width, stall_params
from pico.skills.turn_sweep import SweepParams
from pico.tasks.clearing import ClearParams
from pico.tasks.explore_params import ExploreParams
from pico.tasks.finish import FinishParams
from pico.tasks.junctions import JunctionParams
from pico.tasks.known_way import KnownWayParams
from pico.tasks.manager import DoorParams, ManagerParams
from pico.tasks.motion import DriveParams
from pico.tasks.turning import TurnParams


def drive_params(cfg: Config) -> DriveParams:
    k, t = cfg.skills, cfg.tasks
    return DriveParams(
        max_speed=cfg.limits.max_speed,
        max_turn_rate=cfg.limits.max_turn_rate,
        braking=t.braking,
        approach_speed=t.approach_speed,
        stop_tolerance=t.stop_tolerance,
        max_lateral_speed=t.max_lateral_speed,
        wall_near=k.wall_near,
        wall_far=k.wall_far,
        wall_reach=k.open_depth,  # the wall follower looks as far as a side lane must be free to be open
        push_gain=k.wall_push_gain,
        pull_gain=k.wall_pull_gain,
        centring_gain=k.centring_gain,
        repulsion_scale=t.repulsion_scale,
        alignment_gain=k.alignment_gain,
        half_length=cfg.robot.half_length,
        half_width=cfg.robot.half_width,
        safety_margin=t.safety_margin,
        safety_deceleration=t.safety_deceleration,
    )


def junction_params(cfg: Config) -> JunctionParams:
    t = cfg.tasks
    return JunctionParams(
        lane_width=lane_width(cfg),
        turn_wall_distance=t.turn_wall_distance,
        dead_end_distance=t.dead_end_distance,
        front_open_distance=t.front_open_distance,
        tolerance=t.junction_tolerance,
        forget_behind=t.forget_behind,
    )


def turn_params(cfg: Config) -> TurnParams:
    t = cfg.tasks
    return TurnParams(
        travel=t.turn_travel,
        gain=t.turn_gain,
        tolerance=cfg.actuation.rotate_tolerance,
        min_rate=cfg.actuation.rotate_min_rate,
        sweep_radius=cfg.robot.half_diagonal,
        margin=t.rotate_margin,
        travel_margin=t.outline_margin,
    )


def clear_params(cfg: Config) -> ClearParams:
    t = cfg.tasks
    return ClearParams(
        gain=t.clear_gain,
        max_speed=t.back_off_speed,
        time=t.back_off_time,
        tolerance=t.stop_tolerance,  # the same slack as a stop point's
    )


def door_params(cfg: Config) -> DoorParams:
    t = cfg.tasks
    return DoorParams(
        wait=t.door_wait,
        open_distance=t.door_open_distance,
        open_hold=t.door_open_hold,
        width_min=t.door_width_min,
        width_max=t.door_width_max,
        revisit_radius=t.door_revisit_radius,
        margin=t.outline_margin,
    )


def finish_params(cfg: Config) -> FinishParams:
    t = cfg.tasks
    return FinishParams(
        open_fraction=t.finish_open_fraction,
        hold=t.finish_hold,
        run_out=t.finish_run_out,
        clear=t.finish_clear,
        confirm_void=t.finish_confirm_void,
    )


def manager_params(cfg: Config) -> ManagerParams:
    t = cfg.tasks
    return ManagerParams(
        drive=drive_params(cfg),
        junctions=junction_params(cfg),
        stall=stall_params(cfg),
        turn=turn_params(cfg),
        door=door_params(cfg),
        clear=clear_params(cfg),
        finish=finish_params(cfg),
        commit_distance=t.commit_distance,
        max_reverse=t.max_reverse,
        align_tolerance=t.align_tolerance,
        nudge_angle=t.nudge_angle,
    )


def follow_params(cfg: Config) -> FollowParams:
    """The path follower: the limits, the task manager's braking and safety, ``[strategy.follow]``."""
    t, f = cfg.tasks, cfg.strategy.follow
    return FollowParams(
        max_speed=cfg.limits.max_speed,
        max_turn_rate=cfg.limits.max_turn_rate,
        lookahead=f.lookahead,
        braking=t.braking,
        corner_speed=f.corner_speed,
        goal_tolerance=f.goal_tolerance,
        turn_gain=f.turn_gain,
        see_angle=f.see_angle,
        blind_speed=f.blind_speed,
        repulsion_scale=t.repulsion_scale,
        half_length=cfg.robot.half_length,
        half_width=cfg.robot.half_width,
        safety_margin=f.safety_margin,
        safety_deceleration=t.safety_deceleration,
        turn_check=f.turn_check,
    )


def sweep_params(cfg: Config) -> SweepParams:
    """A spell's rotation among returns: slowed to keep the follower's margin, moving off the walls at back-off speed."""
    return SweepParams(
        half_length=cfg.robot.half_length,
        half_width=cfg.robot.half_width,
        margin=cfg.strategy.follow.safety_margin,
        horizon=cfg.strategy.explore.spell_turn_horizon,
        slack=cfg.strategy.explore.spell_turn_slack,
        escape_speed=cfg.tasks.back_off_speed,
    )


def explore_params(cfg: Config) -> ExploreParams:
    s = cfg.strategy
    return ExploreParams(
        explore=s.explore,
        graph=s.graph,
        tremaux=s.tremaux,
        planner=s.planner,
        way_out=s.way_out,
        follow=follow_params(cfg),
        sweep=sweep_params(cfg),
        drive=drive_params(cfg),
        door=door_params(cfg),
        clear=clear_params(cfg),
        finish=finish_params(cfg),
        nudge_angle=cfg.tasks.nudge_angle,
        resolution=cfg.occupancy.resolution,
    )


def known_way_params(cfg: Config) -> KnownWayParams:
    """Attempt 2's: the explorer's follower with the known way's corner speed."""
    w = cfg.strategy.way_out
    return KnownWayParams(
        way=w,
        planner=replace(
            cfg.strategy.planner, soft_clearance=w.soft_clearance, clearance_weight=w.clearance_weight
        ),
        follow=replace(follow_params(cfg), corner_speed=w.corner_speed),
        door=door_params(cfg),
        max_turn_rate=drive_params(cfg).max_turn_rate,
        ring_reach=cfg.strategy.explore.ring_reach,
    )
