"""The occupancy grid's and the scan matcher's parameters: ``[occupancy]`` and ``[matching]``.

Values live in config.toml only (with unit and reason beside each); these
classes name and type them and bound what is physically sensible.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from pico.config_loader import bounded


@dataclass(frozen=True, slots=True, kw_only=True)
class OccupancyConfig:
    resolution: float = bounded(0.01, 0.5)
    hit_logodds: float = bounded(0.0, 10.0)
    miss_logodds: float = bounded(-10.0, 0.0)
    logodds_min: float = bounded(-20.0, 0.0)
    logodds_max: float = bounded(0.0, 20.0)
    occupied_probability: float = bounded(0.5, 1.0)
    free_probability: float = bounded(0.0, 0.5)
    hit_memory: int = bounded(1, 60000)
    map_range: float = bounded(0.1, 100.0)
    chunk: float = bounded(0.1, 20.0)
    grow_support: int = bounded(1, 10000)
    grow_block: float = bounded(0.01, 10.0)
    max_side: float = bounded(1.0, 200.0)
    wall_baseline: float = bounded(0.0, 10.0)
    walls_stop_beams: bool


@dataclass(frozen=True, slots=True, kw_only=True)
class MatchingConfig:
    field_reach: float = bounded(0.01, 2.0)
    search_xy: float = bounded(0.0, 2.0)
    search_angle: float = bounded(0.0, 45.0)
    angle_step: float = bounded(0.05, 10.0)
    coarse_beams: int = bounded(10, 10000)
    coarse_sigma: float = bounded(0.01, 1.0)
    refine_iterations: int = bounded(0, 100)
    refine_beams: int = bounded(10, 10000)
    normal_window: int = bounded(1, 5)
    robust_scale: float = bounded(0.001, 1.0)
    inlier_distance: float = bounded(0.001, 1.0)
    min_known_beams: int = bounded(1, 10000)
    min_inlier_fraction: float = bounded(0.0, 1.0)
    max_crossing_fraction: float = bounded(0.0, 1.0)
    min_conditioning: float = bounded(0.0, 1.0)
    stray_conditioning: float = bounded(0.0, 1.0)
    heading_stray: float = bounded(0.0, 180.0)
    face_by_normal: bool
    face_fallback: bool
    unseen_face_out: Literal["off", "ground", "share", "tracking"]
    heading_jump: float = bounded(0.0, 180.0)
