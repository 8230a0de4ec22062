"""Dead ends whose end wall is the maze's outer wall, read off the wall cells' maze-aligned box."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind
from pico.strategy.outer import aligned_box, edge_depths, outer_ends, outline_cells

OCC = default_config().occupancy
BAND = default_config().strategy.graph.outer_band


def turned_rectangle(turn: float, w: float = 6.0, h: float = 4.0) -> np.ndarray:
    """Points every 5 cm round a w x h rectangle, turned by ``turn`` rad about the origin."""
    s = np.arange(0.0, 1.0, 0.05 / (2 * (w + h)))
    p = s * 2 * (w + h)
    x = np.where(p < w, p, np.where(p < w + h, w, np.where(p < 2 * w + h, 2 * w + h - p, 0.0)))
    y = np.where(p < w, 0.0, np.where(p < w + h, p - w, np.where(p < 2 * w + h, h, 2 * (w + h) - p)))
    c, sn = math.cos(turn), math.sin(turn)
    return np.column_stack((c * x - sn * y, sn * x + c * y))


@pytest.mark.parametrize("deg", [-7.0, -2.5, 0.0, 3.0])
def test_the_least_area_box_finds_the_heading_a_rectangle_is_turned_by(deg: float) -> None:
    frame = aligned_box(turned_rectangle(math.radians(deg)))
    assert frame is not None
    a, (u0, u1, v0, v1) = frame
    assert math.degrees(a) == pytest.approx(deg, abs=0.25)
    assert (u1 - u0, v1 - v0) == pytest.approx((6.0, 4.0), abs=0.05)
    # A point 0.1 m inside the turned rectangle's bottom edge, at its middle.
    c, s = math.cos(math.radians(deg)), math.sin(math.radians(deg))
    assert edge_depths(frame, 3.0 * c - 0.1 * s, 3.0 * s + 0.1 * c).min() == pytest.approx(0.1, abs=0.03)


def test_no_box_round_the_first_scans_few_walls() -> None:
    assert aligned_box(turned_rectangle(0.0, 1.5, 1.0)) is None
    assert aligned_box(np.zeros((2, 2))) is None


def test_the_outline_cells_give_the_box_of_all_wall_cells() -> None:
    """A maze-like wall grid (every fifth row and column, with gaps) turned by 3 degrees: the outline
    cells are under a third of the wall cells, and the box fitted to them is the box of all."""
    n = 120
    i, j = np.indices((n, n))
    x, y = j * 0.05, i * 0.05
    c, s = math.cos(math.radians(3.0)), math.sin(math.radians(3.0))
    u, v = c * x + s * y, -s * x + c * y  # the layout's own axes
    lines = (np.floor(u / 0.5) != np.floor((u - 0.05) / 0.5)) | (
        np.floor(v / 0.5) != np.floor((v - 0.05) / 0.5)
    )
    wall = lines & (u > 0.3) & (u < 5.0) & (v > 0.3) & (v < 5.0) & ((i * 7 + j * 3) % 11 != 0)
    rows, cols = outline_cells(wall)
    every_r, every_c = np.nonzero(wall)
    assert 3 * len(rows) < len(every_r)
    box_all = aligned_box(np.column_stack((every_c * 0.05, every_r * 0.05)).astype(np.float64))
    box_outline = aligned_box(np.column_stack((cols * 0.05, rows * 0.05)).astype(np.float64))
    assert box_all is not None and box_outline is not None
    assert box_outline[0] == box_all[0]
    assert box_outline[1] == pytest.approx(box_all[1])


def maze(end_wall_x: float) -> tuple[JunctionGraph, OccupancyGrid]:
    """A 4 x 3 m walled room (x 0-4, y 0-3) with a dead end running +x along y = 1.5 from a junction
    at x = 1 to its end node at x = end_wall_x - 0.3; its end wall at ``end_wall_x``: the outer
    wall at 4.0, an inner one (a wall across the room) below it."""
    grid = OccupancyGrid(OCC)
    r = grid.resolution
    logodds = np.full((80, 100), OCC.logodds_min, dtype=np.float32)  # x, y from -0.5 m, 5 cm cells
    x = -0.5 + (np.arange(100) + 0.5) * r
    y = -0.5 + (np.arange(80) + 0.5) * r
    outline = (
        (
            ((x[None, :] >= 0.0) & (x[None, :] < 0.05))
            | ((x[None, :] >= 3.95) & (x[None, :] < 4.0))
            | ((y[:, None] >= 0.0) & (y[:, None] < 0.05))
            | ((y[:, None] >= 2.95) & (y[:, None] < 3.0))
        )
        & (x[None, :] >= 0.0)
        & (x[None, :] < 4.0)
        & (y[:, None] >= 0.0)
        & (y[:, None] < 3.0)
    )
    logodds[outline] = OCC.logodds_max
    across = (
        (x[None, :] >= end_wall_x)
        & (x[None, :] < end_wall_x + 0.05)
        & (y[:, None] > 1.0)
        & (y[:, None] < 2.0)
    )
    logodds[across] = OCC.logodds_max
    grid.replace((-10, -10), logodds)
    end = end_wall_x - 0.3
    pts = np.column_stack((np.arange(1.0, end + 0.001, 0.05), np.full(round((end - 1.0) / 0.05) + 1, 1.5)))
    nodes = (
        GraphNode(NodeKind.JUNCTION, 1.0, 1.5, 0.5, False, False, 1.0),
        GraphNode(NodeKind.DEAD_END, end, 1.5, 0.3, False, False, 1.0, door_candidate=True),
    )
    return JunctionGraph(nodes, (GraphEdge(0, 1, end - 1.0, pts),)), grid


def test_a_dead_end_into_the_outer_wall_is_marked_one_into_an_inner_wall_not() -> None:
    outer = outer_ends(*maze(3.95), BAND)
    inner = outer_ends(*maze(3.2), BAND)
    assert outer.nodes[1].outer_wall and not inner.nodes[1].outer_wall
    assert not outer.nodes[0].outer_wall  # junctions are never marked
    assert outer.nodes[1].door_candidate  # only dearer, still a candidate


def test_outer_cost_is_off_by_default() -> None:
    assert (
        default_config().strategy.tremaux.outer_cost == 0.0
    )  # docs/strategy.md, outer41: the micromouse set lost


def test_an_edge_of_the_box_that_few_wall_cells_line_is_no_outer_wall() -> None:
    """The room without its east wall, its north and south walls seen only to x = 3.5: the box's
    east edge is the dead end's own end wall, an inner wall perhaps (the first walls seen), which
    lines a third of that edge: not the outer wall."""
    graph, grid = maze(3.95)
    r = grid.resolution
    x = -0.5 + (np.arange(100) + 0.5) * r
    y = -0.5 + (np.arange(80) + 0.5) * r
    logodds = grid.logodds.copy()
    east = (x[None, :] >= 3.5) & ~((x[None, :] >= 3.95) & (y[:, None] > 1.0) & (y[:, None] < 2.0))
    logodds[np.broadcast_to(east, logodds.shape)] = OCC.logodds_min
    grid.replace((-10, -10), logodds)
    assert not outer_ends(graph, grid, BAND).nodes[1].outer_wall
