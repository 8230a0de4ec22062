"""Unseen pinholes inside free space count free for the graph (``strategy.graph.pinhole``, pin34:
micromouse killer and japan2014-maze-finals ran out of time with "0 frontiers", the skeleton ringed
round single unseen cells and diagonal chains of them near the exit's corridor end)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.graph import build_graph, pinholes

CFG = default_config()
Holes = list[tuple[int, int]]


def corridor(holes: Holes) -> OccupancyGrid:
    """A corridor 1.05 m wide (rows 10-30, 5 cm cells) closed at x = 0.5 m and seen free up to
    x = 3.0 m, unseen past it; ``holes``: (row, column) cells inside it left unseen."""
    lo = CFG.occupancy
    logodds = np.zeros((40, 100), dtype=np.float32)
    logodds[10:31, 10:60] = lo.logodds_min
    logodds[9, 9:60] = logodds[31, 9:60] = lo.logodds_max
    logodds[9:32, 9] = lo.logodds_max
    for row, col in holes:
        logodds[row, col] = 0.0
    grid = OccupancyGrid(lo)
    grid.replace((0, 0), logodds)
    return grid


def kinds(holes: Holes, pinhole: float, side: float | None = None) -> tuple[list[str], int]:
    """The nodes' kinds along x and the loops; ``side``: the side frontiers' key, else the default."""
    cfg = dataclasses.replace(CFG.strategy.graph, pinhole=pinhole)
    if side is not None:
        cfg = dataclasses.replace(cfg, side_frontier=side)
    graph = build_graph(corridor(holes), cfg)
    return [n.kind.value for n in sorted(graph.nodes, key=lambda n: n.x)], graph.loops


NEAR_THE_END = [
    [(20, 50), (21, 50)],
    [(20, 52), (21, 53), (22, 54)],
    [(20, 55)],
]  # a cell, a pair, a diagonal
MIDWAY = [[(19, 40), (20, 41), (21, 42), (22, 43), (23, 44)], [(20, 45)]]


@pytest.mark.parametrize("holes", NEAR_THE_END)
def test_a_hole_near_the_open_end_no_longer_hides_its_frontier(holes: Holes) -> None:
    # The ring round the hole, no end (at stop 34's side frontiers of 0.5 m: with 0.2 the hole's own
    # border is a side frontier, mouth40).
    assert kinds(holes, 0.0, side=0.5)[0] == ["dead end", "junction"]
    assert kinds(holes, CFG.strategy.graph.pinhole) == (["dead end", "frontier"], 0)


@pytest.mark.parametrize("holes", MIDWAY)
def test_a_hole_midway_makes_no_loop(holes: Holes) -> None:
    assert kinds(holes, 0.0)[1] >= 1
    assert kinds(holes, CFG.strategy.graph.pinhole) == (["dead end", "frontier"], 0)


def test_without_holes_the_key_changes_nothing() -> None:
    assert kinds([], 0.0) == kinds([], CFG.strategy.graph.pinhole) == (["dead end", "frontier"], 0)


def test_only_holes_ringed_by_free_cells_within_reach_are_filled() -> None:
    free = np.zeros((9, 9), dtype=np.bool_)
    wall = np.zeros_like(free)
    free[1:8, 1:8] = True
    free[3:5, 4] = False  # a 2-cell hole: filled with a reach of 2 cells, not of 1
    free[2, 2] = False
    free[2, 1], wall[2, 1] = False, True  # beside a wall: its nearest seen cell leftward is a wall
    assert np.argwhere(pinholes(free, wall, 2)).tolist() == [[3, 4], [4, 4]]
    assert np.argwhere(pinholes(free, wall, 1)).tolist() == []
    # The unseen all round the free square (and past the array's edge) is no hole.
    assert not pinholes(free, wall, 3)[0].any()
