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
    enclosing_loops: bool
    side_frontier: float = bounded(0.0, 5.0)
    pinhole: float = bounded(0.0, 0.5)
    sliver: float = bounded(0.0, 0.5)
    sealed_pockets: bool
    boundary: Literal["box", "open", "reach"]
    boundary_band: float = bounded(0.0, 2.0)
    boundary_gap: float = bounded(0.0, 2.0)
    boundary_cell: float = bounded(0.05, 1.0)
    outer_band: float = bounded(0.0, 1.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class TremauxConfig:
    """``[strategy.tremaux]``: the choice among the passages Trémaux's marks allow."""

    boundary_weight: float = bounded(0.0, 10.0)
    ring: Literal["last", "by_cost", "passing"]
    ring_cost: float = bounded(0.0, 100.0)
    pass_cost: float = bounded(0.0, 100.0)
    ring_growth: float = bounded(0.0, 100.0)
    outer_cost: float = bounded(0.0, 100.0)
    order: Literal["nearest", "hand"]
    tour_weight: float = bounded(0.0, 2.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class PlannerConfig:
    """``[strategy.planner]``: paths with clearance on the grid."""

    hard_clearance: float = bounded(0.05, 1.0)
    soft_clearance: float = bounded(0.05, 2.0)
    clearance_weight: float = bounded(0.0, 100.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class FollowConfig:
    """``[strategy.follow]``: the holonomic path follower (``skills.follow``)."""

    lookahead: float = bounded(0.05, 3.0)
    corner_speed: float = bounded(0.05, 0.5)
    goal_tolerance: float = bounded(0.01, 1.0)
    turn_gain: float = bounded(0.1, 19.0)
    see_angle: float = bounded(0.3, 2.0)
    blind_speed: float = bounded(0.0, 0.5)
    safety_margin: float = bounded(0.0, 0.5)
    turn_check: Literal["circle", "outline", "both"]


@dataclass(frozen=True, slots=True, kw_only=True)
class ExploreConfig:
    """``[strategy.explore]``: the map-based controller that ``--strategy tremaux`` runs."""

    rebuild_period: float = bounded(0.1, 10.0)
    arrive_radius: float = bounded(0.05, 2.0)
    look_on_time: float = bounded(0.0, 5.0)
    blocked_time: float = bounded(1.0, 420.0)
    mark_radius: float = bounded(0.05, 1.0)
    keep_bonus: float = bounded(0.0, 10.0)
    keep_ratio: float = bounded(0.1, 1.0)
    keep_radius: float = bounded(0.0, 5.0)
    lost_hold: float = bounded(0.0, 60.0)
    stall_time: float = bounded(1.0, 60.0)
    stall_distance: float = bounded(0.01, 1.0)
    memory_reach: float = bounded(0.0, 2.0)
    memory_ends: Literal["off", "cell", "unseen", "turning"]
    memory_end_reach: float = bounded(0.0, 0.2)
    spell_turn_horizon: float = bounded(0.05, 2.0)
    spell_turn_slack: float = bounded(0.001, 0.05)
    beyond_depth: float = bounded(0.0, 3.0)
    stranded_tries: int = bounded(0, 100)
    stranded_by_cost: bool
    stranded_doors: bool
    reach_free: bool
    frontier_sight: float = bounded(0.0, 3.0)
    door_push: float = bounded(0.1, 5.0)
    ring_reach: float = bounded(0.3, 1.3)
    door_watch: float = bounded(0.0, 30.0)
    doubt_seen_door: bool
    ring_again: bool
    look_overdue: bool
    watch_standing: bool
    beside_reach: float = bounded(0.0, 3.0)
    beside_look: float = bounded(0.0, 20.0)
    outside_reach: float = bounded(0.0, 5.0)
    outside_hold: float = bounded(0.0, 10.0)
    exit_frontier_reach: float = bounded(0.0, 5.0)
    outside_goal: bool


@dataclass(frozen=True, slots=True, kw_only=True)
class WayOutConfig:
    """``[strategy.way_out]``: when a way out is known (``strategy.way_out``) and how attempt 2 drives it."""

    min_beams: int = bounded(2, 1000)
    min_width: float = bounded(0.1, 5.0)
    wedge_inset: float = bounded(0.0, 1.0)
    out_distance: float = bounded(0.1, 5.0)
    door_half_width: float = bounded(0.1, 2.0)
    door_depth: float = bounded(0.01, 1.0)
    ring_cost: float = bounded(0.0, 100.0)
    linger: float = bounded(0.0, 20.0)
    block_distance: float = bounded(0.1, 5.0)
    block_clearance: float = bounded(0.05, 1.0)
    stall_time: float = bounded(0.1, 30.0)
    ring_distance: float = bounded(0.1, 1.2)
    corner_speed: float = bounded(0.05, 0.5)
    soft_clearance: float = bounded(0.05, 2.0)
    clearance_weight: float = bounded(0.0, 100.0)


@dataclass(frozen=True, slots=True, kw_only=True)
class StrategyConfig:
    name: Literal["pledge", "random", "tremaux"]
    restart: Literal["never", "on_failure", "when_known"]
    graph: GraphConfig
    tremaux: TremauxConfig
    planner: PlannerConfig
    follow: FollowConfig
    explore: ExploreConfig
    way_out: WayOutConfig
