"""Tunables of recording, the live view and rendering (values in config.toml, [telemetry])."""

from __future__ import annotations

from dataclasses import dataclass

from pico.config_loader import bounded


@dataclass(frozen=True, slots=True, kw_only=True)
class TelemetryConfig:
    live_port: int = bounded(1, 65535)
    record_period: float = bounded(0.01, 5.0)
    live_period: float = bounded(0.01, 5.0)
    map_period: float = bounded(0.05, 60.0)
    pose_period: float = bounded(0.0, 10.0)
    percept_period: float = bounded(0.0, 10.0)
    render_scale: float = bounded(5.0, 500.0)
    render_margin: float = bounded(0.0, 10.0)
    render_max_px: int = bounded(200, 8000)
