"""Where on the outer boundary the exit may still be (``strategy.graph.boundary = "open"``, open40):
the stretches of the walls' bounding box not seen walled, and each node's distance to them."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.graph import GraphNode, JunctionGraph, NodeKind, with_exit_distances
from pico.strategy.perimeter import long_runs, open_edges, reach_field, straight_distance

CFG = default_config()
R = 0.05  # m: the grid's cells in these tests


def test_long_runs_drops_the_short_ones() -> None:
    mask = np.array([1, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1, 1], dtype=np.bool_)
    assert long_runs(mask, 3).tolist() == [0, 0, 0, 0, 0, 1, 1, 1, 1, 0, 1, 1, 1]
    assert (long_runs(mask, 1) == mask).all()
    assert not long_runs(np.zeros(5, dtype=np.bool_), 2).any()


def walled_room(gap: slice | None = None, hole: int | None = None) -> np.ndarray:
    """A 40 x 60 cell mask of a room's outline (rows 0 and 39, columns 0 and 59), with ``gap``
    columns of the top wall (row 39) missing and one cell ``hole`` missing from its bottom wall."""
    wall = np.zeros((40, 60), dtype=np.bool_)
    wall[0, :] = wall[39, :] = True
    wall[:, 0] = wall[:, 59] = True
    if gap is not None:
        wall[39, gap] = False
    if hole is not None:
        wall[0, hole] = False
    return wall


def test_a_room_walled_all_round_has_no_open_edge() -> None:
    assert open_edges(walled_room(), (0, 40, 0, 60), band=3, gap=8).shape == (0, 2)


def test_a_gap_in_the_outer_wall_is_open_and_a_missing_cell_is_not() -> None:
    edges = open_edges(walled_room(gap=slice(20, 40), hole=30), (0, 40, 0, 60), band=3, gap=8)
    assert (edges[:, 0] == 40).all()  # on the top edge's line only: the hole is too short
    assert np.allclose(np.sort(edges[:, 1]), np.arange(20, 40) + 0.5)


def test_a_wall_inside_the_band_counts_and_one_beyond_it_does_not() -> None:
    wall = walled_room(gap=slice(20, 40))
    wall[37, 20:40] = True  # the outer wall 2 cells in (turned a little): walled within a band of 3
    assert open_edges(wall, (0, 40, 0, 60), band=3, gap=8).shape == (0, 2)
    wall[37, 20:40], wall[34, 20:40] = False, True  # 5 cells in: the next wall, not the outer one
    assert len(open_edges(wall, (0, 40, 0, 60), band=3, gap=8)) == 20


def test_straight_distance_is_the_nearest_open_point() -> None:
    edges = np.array([[0.0, 0.0], [4.0, 0.0]])
    d = straight_distance(np.array([[1.0, 0.0], [4.0, 3.0]]), edges)
    assert d.tolist() == pytest.approx([1.0, 3.0])
    assert np.isinf(straight_distance(np.array([[1.0, 1.0]]), np.zeros((0, 2)))).all()


def node(x: float, y: float, inside: float) -> GraphNode:
    return GraphNode(NodeKind.FRONTIER, x, y, 0.5, False, False, boundary_distance=inside)


def grid_of(wall: np.ndarray) -> OccupancyGrid:
    lo = CFG.occupancy
    logodds = np.where(wall, lo.logodds_max, lo.logodds_min).astype(np.float32)
    grid = OccupancyGrid(lo)
    grid.replace((0, 0), logodds)
    return grid


def test_with_open_a_node_by_walled_boundary_is_far_from_the_exit() -> None:
    # The room is 3 m x 2 m (x along columns); its top wall (y = 2 m) is open from x = 1 to 2 m.
    wall = walled_room(gap=slice(20, 40))
    grid = grid_of(wall)
    assert grid.resolution == R and grid.origin == (0.0, 0.0)
    graph = JunctionGraph((node(1.5, 1.7, 0.3), node(2.7, 0.3, 0.3), node(3.5, 0.3, -0.5)), ())
    cfg = dataclasses.replace(CFG.strategy.graph, boundary="open", boundary_band=0.15, boundary_gap=0.4)
    near, far, outside = with_exit_distances(graph, grid, wall, cfg).nodes
    assert outside.to_exit == 0.0  # past the box: the boundary is reached
    assert near.to_exit == pytest.approx(0.3, abs=0.01)  # under the gap
    assert far.to_exit == pytest.approx(np.hypot(2.7 - 1.975, 2.0 - 0.3), abs=0.01)  # to the gap's end
    boxed = with_exit_distances(graph, grid, wall, CFG.strategy.graph).nodes
    assert [n.to_exit for n in boxed] == pytest.approx([0.3, 0.3, 0.0])  # the box's depth, as before


def test_with_the_boundary_seen_whole_the_box_depth_stands() -> None:
    wall = walled_room()
    cfg = dataclasses.replace(CFG.strategy.graph, boundary="open", boundary_band=0.15, boundary_gap=0.4)
    graph = JunctionGraph((node(1.5, 1.7, 0.3), node(3.5, 1.0, -0.5)), ())
    inside, outside = with_exit_distances(graph, grid_of(wall), wall, cfg).nodes
    assert inside.to_exit == pytest.approx(0.3) and outside.to_exit == 0.0


def test_the_reach_runs_round_mapped_walls_and_through_unseen_cells() -> None:
    # Open top wall from column 20 to 40; a wall seen whole across the room at row 20 but for
    # columns 50-58: from below it the way to the gap runs round its end.
    wall = walled_room(gap=slice(20, 40))
    wall[20, 1:50] = True
    edges = open_edges(wall, (0, 40, 0, 60), band=3, gap=8)
    steps = reach_field(wall, (0, 40, 0, 60), edges, 5)
    assert steps.shape == (8, 12)
    assert steps[7, 4:8].tolist() == [0.0] * 4  # the gap's own squares
    assert steps[6, 5] == 1.0  # a square below it
    below = steps[2, 5]  # rows 10-14, columns 25-29: under the gap, the wall between
    assert below >= 8.0  # round the wall's end at column 50 (squares 10-11) and back
    assert np.isinf(reach_field(walled_room(), (0, 40, 0, 60), np.zeros((0, 2)), 5)).all()
    closed = wall.copy()
    closed[20, 50:59] = True  # the wall's last stretch seen too: no way from below
    assert np.isinf(reach_field(closed, (0, 40, 0, 60), edges, 5)[2, 5])


def test_with_reach_a_node_behind_a_wall_seen_whole_is_as_far_as_the_way_round() -> None:
    wall = walled_room(gap=slice(20, 40))
    wall[20, 1:50] = True
    cfg = dataclasses.replace(
        CFG.strategy.graph, boundary="reach", boundary_band=0.15, boundary_gap=0.4, boundary_cell=0.25
    )
    graph = JunctionGraph((node(1.5, 1.8, 0.2), node(1.5, 0.6, 0.6)), ())
    above, behind = with_exit_distances(graph, grid_of(wall), wall, cfg).nodes
    assert above.to_exit <= 0.25  # one square from the gap
    straight = with_exit_distances(graph, grid_of(wall), wall, dataclasses.replace(cfg, boundary="open"))
    assert straight.nodes[1].to_exit == pytest.approx(1.4, abs=0.03)
    assert behind.to_exit >= 2.0 > straight.nodes[1].to_exit  # round the wall's end at x = 2.5 m


def test_the_box_is_the_default() -> None:
    assert CFG.strategy.graph.boundary == "box"
