"""Where a plan can get to (``strategy.reach``): the cells reachable from PICO, and the nearest of
them that has a point in sight."""

from __future__ import annotations

import numpy as np

from pico.mapping.grid import BoolArray
from pico.strategy.planner import CostMap, plan
from pico.strategy.reach import nearest_seeing, reachable

R = 0.05


def rooms() -> tuple[CostMap, BoolArray]:
    """3 x 2 m, 5 cm cells, no clearance limit: a wall at x = 1.5 m with a gap at y 0-0.3 m (west
    and east joined), and a closed box of free cells at x 2.5-2.8 m, y 1.5-1.8 m that an unseen
    ring cuts off from the rest."""
    ny, nx = 40, 60
    cost = np.ones((ny, nx))
    walls = np.zeros((ny, nx), dtype=np.bool_)
    walls[6:, 30] = True  # the wall, its gap the bottom six rows
    cost[walls] = np.inf
    cost[28:38, 48:58] = np.inf  # the unseen ring ...
    cost[30:36, 50:56] = 1.0  # ... round the island
    return CostMap(R, (0.0, 0.0), np.full((ny, nx), 1.0), cost, 0.0), walls


def test_the_cells_round_the_wall_are_reached_and_the_island_is_not() -> None:
    costs, _ = rooms()
    reached = reachable(costs, (0.5, 1.5))
    assert reached[35, 10] and reached[35, 40]  # both sides of the wall, through its gap
    assert not reached[32, 52]  # the island
    assert not reached[20, 30]  # the wall itself
    # What the planner finds agrees: a way round the wall, none to the island.
    assert plan(costs, (0.5, 1.5), (2.0, 1.75)) is not None
    assert plan(costs, (0.5, 1.5), (2.62, 1.62)) is None


def test_a_point_on_the_island_is_seen_from_the_nearest_reached_cell_outside_the_ring() -> None:
    costs, walls = rooms()
    at = nearest_seeing(costs, walls, reachable(costs, (0.5, 1.5)), (2.62, 1.62), 1.0)
    assert at is not None
    assert abs(at[0] - 2.62) + abs(at[1] - 1.62) > 0.2  # outside the ring, not on the island
    assert np.hypot(at[0] - 2.62, at[1] - 1.62) < 0.35
    assert plan(costs, (0.5, 1.5), at) is not None


def test_a_reached_cell_behind_a_wall_does_not_see() -> None:
    """The nearest reached cell to a point just east of the wall is across it, 0.1 m off: the one
    that sees it is the nearest on its own side, 0.15 m off."""
    costs, walls = rooms()
    reached = reachable(costs, (0.5, 1.5))
    reached[:, 30:34] = False  # east of the wall, reached from x = 1.7 m on only
    at = nearest_seeing(costs, walls, reached, (1.58, 1.0), 1.0)
    assert at is not None and at[0] > 1.7
    assert nearest_seeing(costs, walls, reached, (1.58, 1.0), 0.12) is None  # only the one behind the wall
