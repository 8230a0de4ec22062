"""The skills' parameter objects, built from the run's configuration.

Each value is taken or derived here once: PICO's footprint from ``[robot]``,
the rest from ``[skills]``. The task manager's factories reuse these.
"""

from __future__ import annotations

from pico.config import Config
from pico.skills.lanes import LaneParams
from pico.skills.repulsion import RepulsionParams
from pico.skills.stall import StallParams
from pico.skills.view import ViewParams


def lane_width(cfg: Config) -> float:
    """m; the lane PICO needs: its width plus the clearance on both sides."""
    return cfg.robot.width + 2.0 * cfg.skills.clearance


def lane_params(cfg: Config) -> LaneParams:
    k = cfg.skills
    width = lane_width(cfg)
    return LaneParams(
        lane_width=width,
        near_depth=0.5 * width,  # a side lane starts at the edge of PICO's own lane
        open_depth=k.open_depth,
        roomy_depth=k.roomy_depth,
        step=k.lane_step,
        x_start=k.lane_x_start,
        lookahead=k.lookahead,
        free_margin=k.free_margin,
    )


def repulsion_params(cfg: Config) -> RepulsionParams:
    k = cfg.skills
    return RepulsionParams(
        gain=k.repulsion_gain,
        width_correction=k.repulsion_width_correction,
        front_half_angle=k.repulsion_front_half_angle,
        influence=k.repulsion_influence,
        min_gap=k.repulsion_min_gap,
        half_length=cfg.robot.half_length,
        half_width=cfg.robot.half_width,
    )


def view_params(cfg: Config) -> ViewParams:
    k = cfg.skills
    return ViewParams(
        lanes=lane_params(cfg),
        repulsion=repulsion_params(cfg),
        side_band=k.side_band,
        erosion=k.erosion_beams,
        open_range=k.open_range,
    )


def stall_params(cfg: Config) -> StallParams:
    k = cfg.skills
    return StallParams(
        window=k.stall_window,
        min_progress=k.stall_min_progress,
        reversals=k.stall_reversals,
        min_swing=k.stall_min_swing,
        min_heading_swing=k.stall_min_heading_swing,
    )
