"""Localisation's parameters, loaded from the ``[mapping]`` table of config.toml."""

from __future__ import annotations

from dataclasses import dataclass

from pico.config_loader import bounded


@dataclass(frozen=True, slots=True, kw_only=True)
class MappingConfig:
    heading_gain: float = bounded(0.0, 1.0)
    heading_gate: float = bounded(0.0, 0.785)
    heading_min_support: float = bounded(0.0, 20.0)
    axis_learn_scans: int = bounded(1, 1000)
    odometry_kept: int = bounded(2, 1000)
