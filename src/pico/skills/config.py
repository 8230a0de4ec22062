"""The skills' parameters, loaded from the ``[skills]`` table of config.toml.

Values live in config.toml only (with unit and reason beside each); this
class names and types them and bounds what is physically sensible.
"""

from __future__ import annotations

from dataclasses import dataclass

from pico.config_loader import bounded


@dataclass(frozen=True, slots=True, kw_only=True)
class SkillsConfig:
    # the gap kept around PICO's footprint ([robot])
    clearance: float = bounded(0.0, 1.0)
    # the seed's potential field
    repulsion_gain: float = bounded(0.0, 100.0)
    repulsion_width_correction: float = bounded(0.0, 3.0)
    repulsion_front_half_angle: float = bounded(0.0, 3.2)
    repulsion_influence: float = bounded(0.0, 10.0)
    repulsion_min_gap: float = bounded(0.001, 1.0)
    # the torsional spring and the wall follower
    alignment_gain: float = bounded(0.0, 100.0)
    wall_near: float = bounded(0.0, 5.0)
    wall_far: float = bounded(0.0, 5.0)
    wall_push_gain: float = bounded(0.0, 100.0)
    wall_pull_gain: float = bounded(0.0, 100.0)
    centring_gain: float = bounded(0.0, 100.0)
    side_band: float = bounded(0.0, 2.0)
    # lanes and openings
    open_depth: float = bounded(0.1, 10.0)
    roomy_depth: float = bounded(0.1, 10.0)
    lane_step: float = bounded(0.005, 0.5)
    lane_x_start: float = bounded(-2.0, 2.0)
    lookahead: float = bounded(0.1, 10.0)
    free_margin: float = bounded(0.0, 1.0)
    erosion_beams: int = bounded(0, 20)
    # the finish
    open_range: float = bounded(0.1, 100.0)
    # stalls and oscillations
    stall_window: float = bounded(0.1, 60.0)
    stall_min_progress: float = bounded(0.0, 10.0)
    stall_reversals: int = bounded(1, 100)
    stall_min_swing: float = bounded(0.0, 10.0)
    stall_min_heading_swing: float = bounded(0.0, 3.2)
