"""The exit's opening as a frontier that stays one (``strategy.explore.exit_frontier_reach``, exitfr26):
a frontier PICO reached from which the scan showed the outside is not seen through, and standing at
it PICO is sent out through the opening, once; a frontier without a sighting is seen through as
before. On the synthetic corridor of ``test_outside_seen``, whose right end opens to the unseen."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pico.config import Config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.graph import NodeKind, build_graph
from pico.strategy.passes import PassMarks
from pico.strategy.pledge import Pledge
from pico.strategy.way_out import Sighting
from pico.tasks.explore import Explorer
from pico.tasks.explore_mode import Mode
from pico.tasks.goal_choice import Choice, GoalChoice
from pico.tasks.manager import TaskManager
from pico.tasks.params import explore_params, manager_params
from pico.types import FloatArray, Odometry
from tests.tasks.test_outside_seen import CFG, corridor

GRID = corridor(True)
AT = Odometry(3.2, 1.0, 0.0, 0.0)  # at the corridor's frontier (3.23, 1.03), facing the opening
# What the laser shows from AT: the end's corners 0.3 m ahead bound a run without a return.
RUN_AT: FloatArray = np.array([[0.0, math.atan2(0.55, 0.3), 1.1, 0.3]])
SEEN = Sighting(AT.x, AT.y, 4.35, 1.0, math.atan2(0.55, 0.3))


def with_reach(reach: float) -> Config:
    x = dataclasses.replace(CFG.strategy.explore, exit_frontier_reach=reach)
    return dataclasses.replace(CFG, strategy=dataclasses.replace(CFG.strategy, explore=x))


def choose(c: GoalChoice, now: float, outside: Sighting | None) -> Choice:
    return first_choice(c, now, GRID, AT, outside)


def first_choice(
    c: GoalChoice, now: float, grid: OccupancyGrid, at: Odometry, outside: Sighting | None = None
) -> Choice:
    """The choice from ``at`` with nothing walked, rung or driven to yet."""
    return c.choose(
        now,
        grid,
        at,
        doors=[],
        passes=PassMarks(c.p.resolution, c.p.explore.mark_radius),
        rung_at=[],
        door_found=False,
        current=None,
        outside=outside,
    )


def frontier_kinds(c: GoalChoice) -> list[NodeKind]:
    """What the choice makes of the corridor's frontier node: still a frontier, or seen through."""
    graph = c._seen_through(build_graph(GRID, c.p.graph))
    return [n.kind for n in graph.nodes if n.x > 3.0]


def test_a_frontier_reached_with_the_outside_seen_stays_a_frontier_one_without_is_seen_through() -> None:
    graph = build_graph(GRID, explore_params(CFG).graph)
    (end,) = [(n.x, n.y) for n in graph.nodes if n.kind is NodeKind.FRONTIER]
    seen, blind = GoalChoice(explore_params(CFG)), GoalChoice(explore_params(CFG))
    seen.reached(end, SEEN)
    blind.reached(end, None)
    assert frontier_kinds(seen) == [NodeKind.FRONTIER]  # past an exit the laser maps nothing
    assert frontier_kinds(blind) == [NodeKind.DEAD_END]  # seen as far as it goes, as before


def test_standing_at_it_the_choice_sends_pico_out_once_then_it_is_seen_through() -> None:
    c = GoalChoice(explore_params(CFG))
    first = choose(c, 10.0, SEEN)
    assert first.out is SEEN and first.at is not None and math.dist(first.at, (AT.x, AT.y)) < 0.1
    again = choose(c, 11.0, SEEN)  # the push did not get out: no second push from here
    assert again.out is None and frontier_kinds(c) == [NodeKind.DEAD_END]
    recorded = GoalChoice(explore_params(CFG))
    recorded.reached(first.at, SEEN)  # reached by the follower: the sighting kept from then
    assert choose(recorded, 10.0, None).out is SEEN


def test_without_the_outside_seen_the_frontier_reached_is_seen_through_as_before() -> None:
    c = GoalChoice(explore_params(CFG))
    got = choose(c, 10.0, None)
    assert got.out is None and got.reached_frontier and frontier_kinds(c) == [NodeKind.DEAD_END]


def test_the_explorer_reaching_it_pushes_out_past_the_walls_box_and_not_with_the_reach_off() -> None:
    def explorer(cfg: Config) -> Explorer:
        p = explore_params(cfg)
        return Explorer(p, lambda: GRID, lambda: False, lambda: TaskManager(Pledge(), manager_params(cfg)))

    on, off = explorer(with_reach(1.5)), explorer(with_reach(0.0))
    assert on._outside_near(RUN_AT, AT) is not None and off._outside_near(RUN_AT, AT) is None
    on._rebuild(10.0, AT, RUN_AT)
    assert on.mode is Mode.PUSH and on._after_door and not on.door_found
    assert on._push is not None and on._push[-1][0] > 3.55  # straight out, past the walls' box
    off._rebuild(10.0, AT, RUN_AT)
    assert off.mode is not Mode.PUSH
    far: FloatArray = np.array([[0.0, math.atan2(0.55, 2.5), 1.1, 2.5]])  # the same end from 2.5 m
    assert on._outside_near(far, Odometry(0.7, 1.0, 0.0, 0.0)) is None  # farther than the reach


def test_by_default_the_outside_seen_as_far_as_a_long_exit_corridors_last_frontier_counts() -> None:
    """reach28: the last frontiers of a long corridor to the exit are reached 1.8-2.3 m short of the
    outside seen (chubu2017 with memory_ends "cell"; portugal-2019-qualifier 2.24 m, out at 403 s
    instead of 624 s); at 1.5 m each was counted seen through and the corridor a dead end."""

    def explorer(cfg: Config) -> Explorer:
        p = explore_params(cfg)
        return Explorer(p, lambda: GRID, lambda: False, lambda: TaskManager(Pledge(), manager_params(cfg)))

    at = Odometry(1.25, 1.0, 0.0, 0.0)  # the outside seen 2.3 m off through the corridor's open end
    run: FloatArray = np.array([[0.0, math.atan2(0.55, 3.5 - at.x), 1.1, 3.5 - at.x]])
    assert explorer(CFG)._outside_near(run, at) is not None
    assert explorer(with_reach(1.5))._outside_near(run, at) is None
    far = Odometry(0.9, 1.0, 0.0, 0.0)  # 2.65 m off: past the default's reach still
    assert explorer(CFG)._outside_near(np.array([[0.0, math.atan2(0.55, 2.6), 1.1, 2.6]]), far) is None
