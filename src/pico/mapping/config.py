"""Localisation's parameters, loaded from the ``[mapping]`` table of config.toml."""

from __future__ import annotations

from dataclasses import dataclass

from pico.config_loader import bounded


@dataclass(frozen=True, slots=True, kw_only=True)
class MappingConfig:
    scan_matching: bool
    heading_gain: float = bounded(0.0, 1.0)
    heading_gate: float = bounded(0.0, 0.785)
    heading_min_support: float = bounded(0.0, 20.0)
    axis_learn_scans: int = bounded(1, 1000)
    odometry_kept: int = bounded(2, 1000)
    track_search_xy: float = bounded(0.0, 2.0)
    track_search_angle: float = bounded(0.0, 45.0)
    match_heading_sigma: float = bounded(0.001, 1.0)
    axes_sigma_min: float = bounded(0.0001, 1.0)
    axes_spread_factor: float = bounded(0.0, 1000.0)
    axes_scatter_scans: int = bounded(1, 100000)
    axes_exact_scatter: float = bounded(0.0, 10.0)
    axes_loose_scatter: float = bounded(0.0, 10.0)
    match_every: int = bounded(1, 1000)
    match_travel: float = bounded(0.0, 10.0)
    match_turn: float = bounded(0.0, 360.0)
    match_period: float = bounded(0.0, 60.0)
    grid_every: int = bounded(1, 1000)
    grid_travel: float = bounded(0.0, 10.0)
    grid_turn: float = bounded(0.0, 360.0)
    grid_period: float = bounded(0.0, 60.0)
    field_every: int = bounded(1, 1000)
    lost_after: int = bounded(1, 10000)
    fusion_drift: float = bounded(0.0, 1.0)
    loop_closure: bool
    keyframe_spacing: float = bounded(0.05, 10.0)
    keyframe_angle: float = bounded(1.0, 180.0)
    keyframe_scans: int = bounded(1, 100)
    loop_min_travel: float = bounded(0.0, 1000.0)
    loop_radius: float = bounded(0.1, 20.0)
    chain_drift: float = bounded(0.0001, 1.0)
    chain_heading_drift: float = bounded(0.00001, 1.0)
    loop_sigma_xy: float = bounded(0.001, 1.0)
    loop_sigma_angle: float = bounded(0.01, 45.0)
    loop_max_chi2: float = bounded(0.1, 1000.0)
    loop_iterations: int = bounded(1, 1000)
    loop_rebuild_move: float = bounded(0.0, 1.0)
    loop_min_inliers: float = bounded(0.0, 1.0)
    loop_min_conditioning: float = bounded(0.0, 1.0)
    odometry_bias: bool
    odometry_heading_drift: float = bounded(0.0001, 1.0)
    odometry_bias_walk: float = bounded(0.0, 1.0)
    odometry_bias_sigma: float = bounded(0.0, 1.0)
    odometry_bias_fuse_heading: bool
    write_at_match: bool
    new_ground_at_seed: bool
    door_cleared_at_once: bool
    door_cleared_min_rays: int = bounded(1, 10000)
    open_beam_pin: bool
    open_beam_run: int = bounded(1, 100)
    open_beam_reach: float = bounded(0.1, 10.0)
    open_beam_edge: int = bounded(1, 1000)
    open_beam_shift: float = bounded(0.0, 1.0)
    open_beam_step: float = bounded(0.001, 0.5)
    open_beam_min: int = bounded(1, 10000)
    open_beam_heading: float = bounded(0.0, 90.0)
    open_beam_rate: float = bounded(0.0, 1.0)
    fuse_heading: bool
    fusion_heading_drift: float = bounded(0.0, 1.0)
    fusion_beam_sigma: float = bounded(0.0001, 1.0)
    fusion_heading_floor: float = bounded(0.0, 10.0)
    fusion_heading_gate: float = bounded(0.0, 100.0)
