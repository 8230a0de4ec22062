"""The simulator's parameters, loaded from the ``[sim.*]`` tables of config.toml.

Values live in config.toml only (with unit and reason beside each); these
classes give them names and types. Defaults are PICO as the EMC simulator
modelled it.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Literal

from pico.config import Config, config_layers
from pico.config_loader import bounded, build


@dataclass(frozen=True, slots=True, kw_only=True)
class LaserConfig:
    beams: int = bounded(1, 100000)
    angle_min: float = bounded(-3.1416, 3.1416)
    angle_max: float = bounded(-3.1416, 3.1416)
    range_min: float = bounded(0.0, 100.0)
    range_max: float = bounded(0.0, 100.0)
    noise: float = bounded(0.0, 1.0)
    rate_hz: float = bounded(0.1, 1000.0)
    miss: Literal["zero", "inf", "nan"]
    dropout_probability: float = bounded(0.0, 1.0)
    dropout_value: Literal["zero", "nan"]
    outlier_probability: float = bounded(0.0, 1.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class OdometryConfig:
    model: Literal["uncertain", "exact"]
    rate_hz: float = bounded(0.1, 1000.0)
    wheel_distance: float = bounded(0.01, 1.0)
    wheel_factor_spread: float = bounded(0.0, 0.5)
    resample_period: float = bounded(0.01, 3600.0)
    drift_per_metre: float = bounded(0.0, 1.0)
    drift_per_radian: float = bounded(0.0, 1.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotConfig:
    footprint_x: float = bounded(0.01, 2.0)
    footprint_y: float = bounded(0.01, 2.0)
    acceleration_limit: float = bounded(0.0, 100.0)
    angular_acceleration_limit: float = bounded(0.0, 100.0)
    physics_rate_hz: float = bounded(1.0, 10000.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class DoorConfig:
    bell_radius: float = bounded(0.0, 10.0)
    open_time: float = bounded(0.0, 60.0)
    still_speed: float = bounded(0.0, 1.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class RefereeConfig:
    standstill_limit: float = bounded(0.1, 3600.0)
    standstill_speed: float = bounded(0.0, 1.0)
    time_budget: float = bounded(1.0, 86400.0)
    attempts: int = bounded(1, 100)
    max_speed: float = bounded(0.0, 10.0)
    max_turn_rate: float = bounded(0.0, 10.0)
    limit_tolerance: float = bounded(0.0, 1.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class MicromouseConfig:
    pitch: float = bounded(0.1, 10.0)
    wall_thickness: float = bounded(0.001, 1.0)
    task: Literal["escape"]


@dataclass(frozen=True, slots=True, kw_only=True)
class HeightmapConfig:
    resolution: float = bounded(0.001, 1.0)
    finish_margin: float = bounded(0.0, 10.0)
    max_pixels: int = bounded(1, 1_000_000_000)


@dataclass(frozen=True, slots=True, kw_only=True)
class OracleConfig:
    robot_radius: float = bounded(0.0, 2.0)
    grid: float = bounded(0.005, 1.0)
    speed: float = bounded(0.01, 10.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class GeneratorConfig:
    cols: int = bounded(3, 40)
    rows: int = bounded(3, 40)
    cell_min: float = bounded(0.9, 1.5)
    cell_max: float = bounded(0.9, 1.5)
    wall_thickness: float = bounded(0.005, 0.3)
    door_thickness: float = bounded(0.005, 0.3)
    extra_openings: int = bounded(0, 1000)
    open_space: float = bounded(0.0, 10.0)
    rotation_min: float = bounded(0.0, 45.0)
    rotation_max: float = bounded(0.0, 45.0)
    jitter: float = bounded(0.0, 0.1)
    start_door_distance: float = bounded(0.0, 100.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class SimConfig:
    laser: LaserConfig
    odometry: OdometryConfig
    robot: RobotConfig
    door: DoorConfig
    referee: RefereeConfig
    micromouse: MicromouseConfig
    heightmap: HeightmapConfig
    oracle: OracleConfig
    generator: GeneratorConfig


@dataclass(frozen=True, slots=True, kw_only=True)
class SimRunConfig(Config):
    """A simulated run's configuration: the controller's ``Config`` and the simulator's ``[sim.*]``.

    It is composed where the simulator is chosen (``--sim``, ``bench``,
    ``serve-sim``, ``world``), so the robot's ``Config`` knows nothing of it.
    """

    sim: SimConfig


def load_sim_run_config(files: list[Path] | None = None, overrides: list[str] | None = None) -> SimRunConfig:
    """The same layers as ``pico.config.load_config``, every ``[sim.*]`` key checked too."""
    return build(SimRunConfig, config_layers(files, overrides))


def default_sim_run_config() -> SimRunConfig:
    return load_sim_run_config()
