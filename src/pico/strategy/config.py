"""The strategy's parameters, loaded from the ``[strategy]`` table of config.toml."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

from pico.config_loader import bounded


@dataclass(frozen=True, slots=True, kw_only=True)
class GraphConfig:
    """``[strategy.graph]``: how the junction graph reads the occupancy grid (docs/strategy.md)."""

    clearance: float = bounded(0.05, 1.0)
    open_space_clearance: float = bounded(0.1, 5.0)
    frontier_reach: float = bounded(0.0, 2.0)
    exit_margin: float = bounded(0.0, 5.0)
    door_radius: float = bounded(0.0, 5.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class TremauxConfig:
    """``[strategy.tremaux]``: the choice among the passages Trémaux's marks allow."""

    boundary_weight: float = bounded(0.0, 10.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class PlannerConfig:
    """``[strategy.planner]``: paths with clearance on the grid."""

    hard_clearance: float = bounded(0.05, 1.0)
    soft_clearance: float = bounded(0.05, 2.0)
    clearance_weight: float = bounded(0.0, 100.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class StrategyConfig:
    name: Literal["pledge", "random"]
    restart: Literal["never", "on_failure", "when_known"]
    graph: GraphConfig
    tremaux: TremauxConfig
    planner: PlannerConfig
