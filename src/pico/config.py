"""The one configuration of a run: config.toml loaded into frozen dataclasses.

The values live only in config.toml (each with its unit and the reason for
it); these classes name and type them and bound what is physically sensible.
Layers: the shipped config.toml, then ``--config FILE``, then ``--set``.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from pathlib import Path

from pico.config_loader import Layers, bounded, build
from pico.footprint import RobotConfig
from pico.mapping.config import MappingConfig
from pico.mapping.grid_params import MatchingConfig, OccupancyConfig
from pico.perception.params import PerceptionConfig
from pico.skills.config import SkillsConfig
from pico.strategy.config import StrategyConfig
from pico.tasks.config import TasksConfig
from pico.telemetry.config import TelemetryConfig


@dataclass(frozen=True, slots=True, kw_only=True)
class RuntimeConfig:
    sense_hz: float = bounded(0.1, 1000.0)
    perception_hz: float = bounded(0.1, 1000.0)
    control_hz: float = bounded(0.1, 1000.0)
    actuation_hz: float = bounded(0.1, 1000.0)
    watchdog_hz: float = bounded(0.1, 1000.0)
    overrun_log_interval: float = bounded(0.0, 3600.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class LimitsConfig:
    max_speed: float = bounded(0.0, 0.5)
    max_turn_rate: float = bounded(0.0, 1.2)


@dataclass(frozen=True, slots=True, kw_only=True)
class WatchdogConfig:
    stale_after: float = bounded(0.01, 60.0)
    standstill_after: float = bounded(1.0, 25.0)
    standstill_distance: float = bounded(0.0, 1.0)
    standstill_rotation: float = bounded(0.0, 3.2)
    standstill_force_after: float = bounded(1.0, 28.0)
    wiggle_rate: float = bounded(0.0, 1.2)
    wiggle_time: float = bounded(0.1, 5.0)
    startup_grace: float = bounded(0.0, 60.0)
    progress_window: float = bounded(1.0, 420.0)
    progress_radius: float = bounded(0.0, 5.0)
    progress_min_path: float = bounded(0.0, 100.0)
    progress_escape_time: float = bounded(0.0, 420.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class ActuationConfig:
    rotate_tolerance: float = bounded(0.0, 0.5)
    rotate_gain: float = bounded(0.0, 100.0)
    rotate_min_rate: float = bounded(0.0, 1.2)


@dataclass(frozen=True, slots=True, kw_only=True)
class Config:
    robot: RobotConfig
    runtime: RuntimeConfig
    limits: LimitsConfig
    watchdog: WatchdogConfig
    actuation: ActuationConfig
    perception: PerceptionConfig
    skills: SkillsConfig
    strategy: StrategyConfig
    tasks: TasksConfig
    mapping: MappingConfig
    telemetry: TelemetryConfig
    occupancy: OccupancyConfig
    matching: MatchingConfig


def shipped_config_path() -> Path:
    """config.toml beside the program, else the copy bundled into the binary.

    On the robot the repository's config.toml sits next to ./pico, so an edit
    there takes effect without a rebuild; the bundled copy is the fallback
    for a binary moved elsewhere.
    """
    exe_dir = Path(sys.argv[0]).resolve().parent if getattr(sys, "frozen", False) else None
    candidates = [exe_dir / "config.toml"] if exe_dir else []
    candidates.append(Path(__file__).resolve().parents[2] / "config.toml")  # src/pico/config.py -> repo
    bundle = getattr(sys, "_MEIPASS", None)
    if bundle:
        candidates.append(Path(bundle) / "config.toml")
    for path in candidates:
        if path.is_file():
            return path
    return candidates[-1]


# Top-level tables of config.toml that the robot's Config does not own: the
# simulator's ``[sim.*]``, which sim/config.py loads (and checks) when a
# simulation is chosen, so the robot path neither imports ``sim`` nor chokes on them.
SIM_TABLES = ("sim",)


def config_layers(files: list[Path] | None = None, overrides: list[str] | None = None) -> Layers:
    """The shipped defaults, then each file, then each ``key=value`` override."""
    layers = Layers()
    layers.add_file(shipped_config_path())
    for path in files or []:
        layers.add_file(path)
    for assignment in overrides or []:
        layers.add_override(assignment)
    return layers


def load_config(files: list[Path] | None = None, overrides: list[str] | None = None) -> Config:
    """The controller's configuration; the ``[sim.*]`` tables are left to the simulator."""
    return build(Config, config_layers(files, overrides), foreign=SIM_TABLES)


def default_config() -> Config:
    return load_config()
