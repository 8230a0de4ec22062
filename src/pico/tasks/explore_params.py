"""The tremaux explorer's parameters: one frozen object, built from the configuration by
``tasks.params``, shared by the explorer and its parts (the door ring, the goal choice)."""

from __future__ import annotations

from dataclasses import dataclass

from pico.skills.follow import FollowParams
from pico.skills.turn_sweep import SweepParams
from pico.strategy.config import ExploreConfig, GraphConfig, PlannerConfig, TremauxConfig, WayOutConfig
from pico.tasks.clearing import ClearParams
from pico.tasks.finish import FinishParams
from pico.tasks.manager import DoorParams
from pico.tasks.motion import DriveParams


@dataclass(frozen=True, slots=True)
class ExploreParams:
    explore: ExploreConfig
    graph: GraphConfig
    tremaux: TremauxConfig
    planner: PlannerConfig
    way_out: WayOutConfig  # the outside seen (tasks.outside_seen), as the way watch takes it
    follow: FollowParams
    sweep: SweepParams  # how a spell's rotation is slowed among returns (``pledge_spell``)
    drive: DriveParams
    door: DoorParams
    clear: ClearParams
    finish: FinishParams
    nudge_angle: float  # rad turned when the watchdog calls
    resolution: float  # m, the grid's cell: Trémaux's marks are kept on the same lattice
