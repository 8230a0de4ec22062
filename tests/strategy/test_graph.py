"""The junction graph of a small maze's grid has the maze's junctions, dead ends, loop and exit."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import BoolArray, OccupancyGrid
from pico.strategy.graph import JunctionGraph, NodeKind, _through_free, build_graph, mark_doors
from pico.types import FloatArray
from sim.geometry import point_segment_distance
from tests.synthetic import ascii_walls

CFG = default_config()
# A loop round the top, the left and the bottom of a closed pocket; the pocket is
# a dead end entered from below; the exit is the bottom row's open right side.
MAZE = """
+--+--+--+--+
|           |
+  +--+--+  +
|  |     |  |
+  +--+  +  +
|
+--+--+--+--+
"""
PITCH = 1.0
EXIT = (4.0, -2.5)
POCKET_END = (1.5, -1.5)


def rotated(x: Any, y: Any, angle: float) -> tuple[Any, Any]:
    """Points (floats or arrays) turned by ``angle`` about the origin."""
    c, s = math.cos(angle), math.sin(angle)
    return (c * x - s * y, s * x + c * y)


def maze_grid(angle: float = 0.0, resolution: float = 0.05) -> OccupancyGrid:
    """The maze's walls rasterised: walls occupied, the inside free, outside never seen."""
    walls = np.array(ascii_walls(MAZE, PITCH), dtype=np.float64)
    for k in (0, 2):
        walls[:, k], walls[:, k + 1] = rotated(walls[:, k], walls[:, k + 1], angle)
    cell0 = (-20, -80)
    ny, nx = 100, 120
    iy, ix = np.mgrid[0:ny, 0:nx]
    x = (cell0[0] + ix + 0.5) * resolution
    y = (cell0[1] + iy + 0.5) * resolution
    pts = np.column_stack((x.ravel(), y.ravel()))
    dist = point_segment_distance(pts, walls[:, 0:2], walls[:, 2:4]).min(axis=1).reshape(ny, nx)
    # inside the maze's rotated outline
    u, v = rotated(x, y, -angle)
    inside = (u > 0) & (u < 4 * PITCH) & (v < 0) & (v > -3 * PITCH)
    logodds = np.zeros((ny, nx), dtype=np.float32)
    logodds[inside] = CFG.occupancy.logodds_min
    logodds[dist <= 0.5 * resolution + 0.025] = CFG.occupancy.logodds_max  # 5 cm walls
    grid = OccupancyGrid(CFG.occupancy)
    grid.replace(cell0, logodds)
    return grid


def near(graph: JunctionGraph, kind: NodeKind, point: tuple[float, float], within: float) -> list[int]:
    return [
        i for i in graph.of_kind(kind) if math.dist((graph.nodes[i].x, graph.nodes[i].y), point) <= within
    ]


@pytest.mark.parametrize("angle_deg", [0.0, 4.0])
def test_the_graph_of_a_small_maze_has_its_junctions_dead_end_loop_and_exit(angle_deg: float) -> None:
    angle = math.radians(angle_deg)
    graph = build_graph(maze_grid(angle), CFG.strategy.graph)
    kinds = [n.kind for n in graph.nodes]
    assert kinds.count(NodeKind.JUNCTION) == 2, graph.nodes
    assert kinds.count(NodeKind.DEAD_END) == 1, graph.nodes
    assert kinds.count(NodeKind.FRONTIER) == 1, graph.nodes
    assert graph.loops == 1 and len(graph.edges) == 4
    for cell in ((2.5, -2.5), (3.5, -2.5)):  # the junctions: below the pocket, and at the exit
        assert near(graph, NodeKind.JUNCTION, rotated(*cell, angle), 0.35)
    assert near(graph, NodeKind.DEAD_END, rotated(*POCKET_END, angle), 0.5)
    (exit_node,) = near(graph, NodeKind.FRONTIER, rotated(*EXIT, angle), 0.6)
    assert graph.nodes[exit_node].exit_candidate
    # The loop round the pocket is 2 + 2 + 3 + 2 pitches long (less its cut corners) from junction to junction;
    # the direct corridor between the two junctions one pitch.
    lengths = sorted(e.length for e in graph.edges if graph.nodes[e.a].kind is graph.nodes[e.b].kind)
    assert lengths[0] == pytest.approx(1.0, abs=0.2)
    assert lengths[1] == pytest.approx(9.0, abs=0.5)
    assert all(n.clearance >= CFG.strategy.graph.clearance for n in graph.nodes)
    assert not any(n.open_space for n in graph.nodes)  # 1 m corridors


def test_a_dead_end_near_a_recognised_door_is_a_door_candidate() -> None:
    graph = build_graph(maze_grid(), CFG.strategy.graph)
    marked = mark_doors(graph, np.array([[1.5, -1.05], [9.0, 9.0]]), CFG.strategy.graph.door_radius)
    assert [n.door_candidate for n in marked.nodes] == [n.kind is NodeKind.DEAD_END for n in graph.nodes]
    far = mark_doors(graph, np.array([[9.0, 9.0]]), CFG.strategy.graph.door_radius)
    assert not any(n.door_candidate for n in far.nodes)


def corridor_grid(width: float, resolution: float = 0.05) -> OccupancyGrid:
    """A 3 m corridor ``width`` wide, closed at its left end, open at its right end to the unseen."""
    n_y = round(width / resolution) + 2
    logodds = np.full((n_y + 20, 100), 0.0, dtype=np.float32)
    logodds[10 : 10 + n_y, 10:70] = CFG.occupancy.logodds_min
    logodds[10, 10:70] = logodds[9 + n_y, 10:70] = CFG.occupancy.logodds_max  # side walls
    logodds[10 : 10 + n_y, 10] = CFG.occupancy.logodds_max  # the closed end
    grid = OccupancyGrid(CFG.occupancy)
    grid.replace((0, 0), logodds)
    return grid


@pytest.mark.parametrize("width", [0.8, 1.5, 2.5])
def test_a_wide_dead_end_is_one_end_and_one_frontier_whatever_its_width(width: float) -> None:
    graph = build_graph(corridor_grid(width), CFG.strategy.graph)
    assert sorted(n.kind.value for n in graph.nodes) == ["dead end", "frontier"], graph.nodes
    assert len(graph.edges) == 1
    assert graph.nodes[graph.of_kind(NodeKind.DEAD_END)[0]].open_space == (width / 2 > 1.0)


def test_unseen_space_behind_a_dead_ends_wall_does_not_make_it_a_frontier() -> None:
    grid = corridor_grid(0.8)
    logodds = grid.logodds.copy()
    logodds[10:28, 4:10] = CFG.occupancy.logodds_min  # seen free behind the closed end, then unseen
    grid.replace(grid.cell0, logodds)
    graph = build_graph(grid, CFG.strategy.graph)
    assert sorted(n.kind.value for n in graph.nodes) == ["dead end", "frontier"], graph.nodes


def test_a_generated_maze_has_one_frontier_its_exit_on_the_outer_boundary() -> None:
    from sim.config import default_sim_run_config
    from sim.generate import generate

    world = generate(3, default_sim_run_config().sim.generator)  # rotated a few degrees, 5 x 5 cells
    x0, y0, x1, y1 = world.bbox()
    r = 0.05
    cell0 = (math.floor(x0 / r) - 10, math.floor(y0 / r) - 10)
    ny, nx = math.ceil((y1 - y0) / r) + 20, math.ceil((x1 - x0) / r) + 20
    iy, ix = np.mgrid[0:ny, 0:nx]
    x, y = (cell0[0] + ix + 0.5) * r, (cell0[1] + iy + 0.5) * r
    points = np.column_stack((x.ravel(), y.ravel()))
    dist = (
        point_segment_distance(points, world.walls[:, 0:2], world.walls[:, 2:4]).min(axis=1).reshape(ny, nx)
    )
    logodds = np.zeros((ny, nx), dtype=np.float32)
    logodds[(x > x0) & (x < x1) & (y > y0) & (y < y1)] = CFG.occupancy.logodds_min  # the box's corners too
    logodds[dist <= 0.5 * r + 0.5 * float(world.walls[:, 4].max())] = CFG.occupancy.logodds_max
    grid = OccupancyGrid(CFG.occupancy)
    grid.replace(cell0, logodds)
    graph = build_graph(grid, CFG.strategy.graph)
    (exit_node,) = graph.of_kind(NodeKind.FRONTIER)  # none behind the outer walls, in the box's corners
    assert graph.nodes[exit_node].exit_candidate and graph.nodes[exit_node].boundary_distance <= 0.5
    assert graph.loops >= 1 and len(graph.of_kind(NodeKind.JUNCTION)) >= 3


def _steps_through_free(seed: BoolArray, free: BoolArray, reach: float, resolution: float) -> FloatArray:
    """Breadth first from the seeds over 8-connected free cells, a cell's length a step."""
    ny, nx = seed.shape
    dist = np.full(seed.shape, np.inf)
    ring = [(int(r), int(c)) for r, c in zip(*np.nonzero(seed), strict=True)]
    for r, c in ring:
        dist[r, c] = 0.0
    k, steps = 0, math.ceil(reach / resolution)
    while ring and k < steps:
        k += 1
        nxt = []
        for r, c in ring:
            for dr in (-1, 0, 1):
                for dc in (-1, 0, 1):
                    q = (r + dr, c + dc)
                    if 0 <= q[0] < ny and 0 <= q[1] < nx and free[q] and dist[q] == np.inf:
                        dist[q] = k * resolution
                        nxt.append(q)
        ring = nxt
    return dist


def test_the_walk_through_free_cells_is_a_breadth_first_search() -> None:
    rng = np.random.default_rng(3)
    for _ in range(200):
        ny, nx = (int(v) for v in rng.integers(1, 25, 2))
        free = rng.random((ny, nx)) < rng.uniform(0.2, 1.0)
        seed = free & (rng.random((ny, nx)) < 0.05)
        reach = float(rng.uniform(0.0, 1.0))
        got = _through_free(seed, free, reach, 0.05)
        assert np.array_equal(got, _steps_through_free(seed, free, reach, 0.05))
