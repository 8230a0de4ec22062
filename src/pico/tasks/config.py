"""The task manager's parameters, loaded from the ``[tasks]`` table of config.toml."""

from __future__ import annotations

from dataclasses import dataclass

from pico.config_loader import bounded


@dataclass(frozen=True, slots=True, kw_only=True)
class TasksConfig:
    # driving along a leg
    braking: float = bounded(0.01, 100.0)
    approach_speed: float = bounded(0.0, 0.5)
    stop_tolerance: float = bounded(0.001, 0.5)
    max_lateral_speed: float = bounded(0.0, 0.5)
    repulsion_scale: float = bounded(0.0, 10.0)
    safety_margin: float = bounded(0.0, 0.5)
    safety_deceleration: float = bounded(0.01, 100.0)
    # junctions
    commit_distance: float = bounded(0.0, 5.0)
    max_reverse: float = bounded(0.0, 1.0)
    turn_wall_distance: float = bounded(0.2, 2.0)
    dead_end_distance: float = bounded(0.2, 2.0)
    front_open_distance: float = bounded(0.0, 10.0)
    junction_tolerance: float = bounded(0.0, 1.0)
    forget_behind: float = bounded(0.0, 100.0)
    # turning on the spot
    align_tolerance: float = bounded(0.0, 0.5)
    rotate_margin: float = bounded(0.0, 1.0)
    outline_margin: float = bounded(0.0, 1.0)
    clear_gain: float = bounded(0.0, 19.0)
    turn_travel: float = bounded(0.0, 2.0)
    turn_gain: float = bounded(0.0, 19.0)
    back_off_speed: float = bounded(0.0, 0.5)
    back_off_time: float = bounded(0.0, 30.0)
    # the door
    door_wait: float = bounded(0.0, 25.0)
    door_open_distance: float = bounded(0.0, 10.0)
    door_open_hold: float = bounded(0.0, 5.0)
    door_width_min: float = bounded(0.0, 10.0)
    door_width_max: float = bounded(0.0, 10.0)
    door_revisit_radius: float = bounded(0.0, 10.0)
    # the finish
    finish_open_fraction: float = bounded(0.0, 1.0)
    finish_hold: float = bounded(0.0, 60.0)
    finish_run_out: float = bounded(0.0, 100.0)
    finish_clear: float = bounded(0.0, 10.0)
    finish_confirm_void: float = bounded(0.0, 1.0)
    # the watchdog's call to move
    nudge_angle: float = bounded(0.0, 1.0)
