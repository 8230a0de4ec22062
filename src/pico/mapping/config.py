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
    match_every: int = bounded(1, 1000)
    grid_every: int = bounded(1, 1000)
    field_every: int = bounded(1, 1000)
    lost_after: int = bounded(1, 10000)
    fusion_drift: float = bounded(0.0, 1.0)
