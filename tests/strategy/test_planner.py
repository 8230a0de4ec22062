"""Paths with clearance on a small maze's grid: the shortest way that keeps PICO off the walls."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pico.config import default_config
from pico.strategy.planner import _samples, cost_map, plan
from tests.strategy.test_graph import corridor_grid, maze_grid

CFG = default_config().strategy.planner


def test_the_way_into_the_pocket_goes_round_below_and_keeps_its_clearance() -> None:
    costs = cost_map(maze_grid(), CFG)
    found = plan(costs, (0.5, -0.5), (2.5, -1.5))
    assert found is not None
    # Down the left column, along the bottom row, up into the pocket: 2 + 2 + 1 m less the cut corners.
    assert 4.3 <= found.length <= 5.0
    assert found.min_clearance >= CFG.hard_clearance
    dense = _samples(found.waypoints, 0.01)
    assert costs.clearance_at(dense[1:-1]).min() >= CFG.hard_clearance
    assert (dense[:, 1] < -2.0).any()  # it went by the bottom row
    assert 3 <= len(found.waypoints) <= 6  # corners, not cells


def test_no_plan_into_walls_unseen_cells_or_past_a_gap_too_narrow() -> None:
    costs = cost_map(maze_grid(), CFG)
    assert plan(costs, (0.5, -0.5), (1.0, -1.0)) is None  # a wall post
    assert plan(costs, (0.5, -0.5), (4.6, -2.5)) is None  # past the exit, never seen
    narrow = cost_map(corridor_grid(0.6), CFG)
    assert plan(narrow, (1.0, 0.8), (3.0, 0.8)) is None  # 0.6 m leaves 0.3 m a side: less than 0.32


def test_the_cost_keeps_the_path_in_the_middle_of_a_wide_corridor() -> None:
    grid = corridor_grid(1.5)  # walls' inner faces at y = 0.55 and 2.0
    middle = 0.5 * (0.55 + 2.0)
    costs = cost_map(grid, CFG)
    found = plan(costs, (1.0, 1.0), (3.2, 1.0))  # both ends 0.45 m from the lower wall
    assert found is not None
    dense = _samples(found.waypoints, 0.05)
    far = (dense[:, 0] > 1.8) & (dense[:, 0] < 2.4)
    assert np.abs(dense[far, 1] - middle).max() <= 0.35
    flat = cost_map(grid, dataclasses.replace(CFG, clearance_weight=0.0))
    straight = plan(flat, (1.0, 1.0), (3.2, 1.0))
    assert straight is not None and len(straight.waypoints) == 2
    assert found.length > straight.length == pytest.approx(2.2, abs=0.01)


def test_a_start_too_near_a_wall_is_left_by_the_nearest_clear_cells() -> None:
    costs = cost_map(corridor_grid(1.5), CFG)
    found = plan(costs, (1.5, 0.7), (3.0, 1.3))  # the start 0.15 m from the lower wall
    assert found is not None
    assert costs.clearance_at(found.waypoints[1:2])[0] >= CFG.hard_clearance
