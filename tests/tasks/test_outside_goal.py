"""The outside seen as a goal: kept, planned out to from where PICO is, dropped once the map says no."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.graph import JunctionGraph
from pico.strategy.pledge import Pledge
from pico.strategy.way_out import Sighting, still_out, wall_box
from pico.tasks.explore import Explorer
from pico.tasks.explore_mode import Mode
from pico.tasks.goal_choice import Choice
from pico.tasks.manager import TaskManager
from pico.tasks.outside_goal import TRIES, OutsideGoal
from pico.tasks.params import explore_params, manager_params
from pico.types import Odometry
from tests.strategy.test_way_out import RUN, START, corridor

CFG = default_config()
WAY, PLANNER = CFG.strategy.way_out, CFG.strategy.planner
AT = Odometry(START[0], START[1], 0.0, 0.0)
VOIDS = np.array([RUN])  # the corridor's open end seen from its start


def seen_from_the_start(grid: OccupancyGrid) -> OutsideGoal:
    goal = OutsideGoal(WAY, PLANNER)
    goal.see(grid, VOIDS, AT)
    return goal


def test_the_outside_seen_through_the_open_end_is_kept_and_a_way_out_planned_from_pico() -> None:
    grid = corridor("open")
    goal = seen_from_the_start(grid)
    assert len(goal.seen) == 1
    goal.see(grid, VOIDS, AT)
    assert len(goal.seen) == 1  # the same outside point once
    way = goal.way(grid, Odometry(2.0, 1.0, 0.0, 1.0))
    assert way is not None
    assert math.dist(tuple(way.waypoints[0]), (2.0, 1.0)) < 0.1  # from where PICO is now
    assert way.waypoints[-1][0] > 3.5  # out past the open end


def test_nothing_is_seen_through_a_closed_end() -> None:
    goal = seen_from_the_start(corridor("wall"))
    assert goal.seen == [] and goal.way(corridor("wall"), AT) is None


def test_a_wall_mapped_across_the_way_since_drops_the_sighting() -> None:
    goal = seen_from_the_start(corridor("open"))
    assert goal.way(corridor("wall"), AT) is None  # the end mapped a wall after all
    assert goal.seen == []


def test_a_sighting_driven_to_without_getting_out_is_given_up_after_its_tries() -> None:
    grid = corridor("open")
    goal = seen_from_the_start(grid)
    for _ in range(TRIES):
        assert goal.way(grid, AT) is not None
    assert goal.way(grid, AT) is None and goal.seen == []


def test_an_outside_point_the_walls_box_has_grown_past_is_not_the_outside() -> None:
    grid = corridor("open")
    s = Sighting(1.0, 1.0, 3.0, 1.0, 0.2)  # its outside point inside the corridor's own box
    assert not still_out(grid, s, wall_box(grid))
    assert still_out(grid, Sighting(1.0, 1.0, 4.5, 1.0, 0.2), wall_box(grid))


def explorer_on(grid: OccupancyGrid, on: bool) -> Explorer:
    cfg = dataclasses.replace(
        CFG,
        strategy=dataclasses.replace(
            CFG.strategy, explore=dataclasses.replace(CFG.strategy.explore, outside_goal=on)
        ),
    )
    return Explorer(
        explore_params(cfg), lambda: grid, lambda: False, lambda: TaskManager(Pledge(), manager_params(cfg))
    )


def test_with_no_goal_left_the_explorer_drives_out_to_the_outside_seen_before_pledge(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The map holds no goal (AAMC23Maze: "0 frontiers" from 1020 s, the exit on the grid's edge), but
    the laser saw the outside: out along the way to it, not a spell of Pledge. With a goal the
    goal comes first (before every frontier, the micromouse sample went 2.37 -> 2.76 x the oracle)."""
    grid = corridor("open")
    nothing = Choice(JunctionGraph((), ()), None, None, None, "0 frontiers")
    for on in (True, False):
        e = explorer_on(grid, on)
        monkeypatch.setattr(e.choice, "choose", lambda *_, **__: nothing)
        e._had_nodes = True  # an empty graph after a graph with nodes: no goal, not the map still coming
        e.outside_goal.see(grid, VOIDS, AT)
        e._rebuild(10.0, AT, VOIDS)
        if on:
            assert e.mode is Mode.PUSH and e._push is not None and e._push[-1][0] > 3.5
        else:
            assert e.mode is Mode.PLEDGE
    e = explorer_on(grid, True)
    e.outside_goal.see(grid, VOIDS, AT)
    e._rebuild(10.0, AT, VOIDS)
    assert e.mode is Mode.FOLLOW and e.goal is not None  # the open end's frontier, as before
