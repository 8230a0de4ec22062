"""Dead ends whose end wall is the maze's outer wall: the door is the least likely there.

The door closes the way to the exit, which is an opening in the outer wall:
behind the door the maze goes on to it. Behind an outer wall lies the
outside, so a dead end whose end wall is the outer wall closes no way on
(were it the door, the door would be the exit). The boundary term of the
frontier heuristic counted such dead ends the nearest to the exit, and they
were rung first: on clean gen:151-200, 12 of the 16 rings that found no door
in twelve runs stood at end walls 0.08-0.42 m inside the walls' box, the
doors at 0.62-1.64 m (docs/strategy.md, "outer41").

The outer wall is read off the map's wall cells: their bounding box in the
frame the maze's walls run along (the least-area box over headings within
``_TURN`` of the map's axes: a layout turned 3 degrees leaves an axis-aligned
box's edge by 0.4 m over 8 m), and an end wall within ``band`` of that box's
edge, where wall cells line at least half that edge (``_EDGE_COVER``): early
in a run the farthest wall seen may be an inner one. The mark only makes a
candidate dearer (``strategy.tremaux.outer_cost``): it is rung once the
cheaper ones are.

Pure numpy on the occupancy grid; no IO.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from pico.mapping.grid import BoolArray, IntArray, OccupancyGrid
from pico.strategy.beyond import end_wall
from pico.strategy.graph import JunctionGraph, NodeKind
from pico.types import FloatArray

# rad: the maze's walls may run this far off the map's axes (the start faces along a corridor to
# within a few degrees; generated layouts are turned 2-3), searched in steps of _TURN_STEP.
_TURN = math.radians(10.0)
_TURN_STEP = math.radians(0.25)
# m: a box narrower than this either way is no maze's outline yet (the first scans).
_LEAST_SIDE = 2.0
# An edge of the box is the outer wall only where wall cells line at least this share of it (in
# _BIN stretches): early on an edge is the farthest wall seen, an inner one perhaps; an outer wall
# seen along a corridor or two lines most of its side, broken only by the exit.
_EDGE_COVER = 0.5
_BIN = 0.25

Frame = tuple[float, tuple[float, float, float, float]]  # heading, (u min, u max, v min, v max)


def outline_cells(wall: BoolArray) -> tuple[IntArray, IntArray]:
    """(rows, cols) of the wall cells first and last in their row: a cell with wall cells on both
    sides in its row lies between them, so every vertex of the cells' convex hull is among these,
    and a box fitted to them is the box of all (a few hundred cells, not tens of thousands)."""
    nx = wall.shape[1]
    rows = np.flatnonzero(wall.any(axis=1))
    first = wall[rows].argmax(axis=1)
    last = nx - 1 - wall[rows, ::-1].argmax(axis=1)
    return np.concatenate((rows, rows)), np.concatenate((first, last))


def cell_points(grid: OccupancyGrid, rows: IntArray, cols: IntArray) -> FloatArray:
    """The map-frame centres ((N, 2)) of the grid's cells at ``rows``, ``cols``."""
    r, (ox, oy) = grid.resolution, grid.origin
    return np.column_stack((ox + (cols + 0.5) * r, oy + (rows + 0.5) * r))


def aligned_box(points: FloatArray) -> Frame | None:
    """The least-area box round ``points`` ((N, 2) map frame) over headings within ``_TURN`` of the
    map's axes: the heading and the box's extent along it (u) and across (v); None for fewer than
    three points or a box under ``_LEAST_SIDE`` either way."""
    if len(points) < 3:
        return None
    turns = np.arange(-_TURN, _TURN + 0.5 * _TURN_STEP, _TURN_STEP)
    c, s = np.cos(turns), np.sin(turns)
    u = points[:, :1] * c + points[:, 1:] * s  # (N, K)
    v = -points[:, :1] * s + points[:, 1:] * c
    du = u.max(axis=0) - u.min(axis=0)
    dv = v.max(axis=0) - v.min(axis=0)
    k = int(np.argmin(du * dv))
    if du[k] < _LEAST_SIDE or dv[k] < _LEAST_SIDE:
        return None
    return float(turns[k]), (
        float(u[:, k].min()),
        float(u[:, k].max()),
        float(v[:, k].min()),
        float(v[:, k].max()),
    )


def edge_depths(frame: Frame, x: float, y: float) -> FloatArray:
    """m from the map-frame point (x, y) inside each edge of the box ``frame`` (u min, u max, v min,
    v max; negative outside it)."""
    a, (u0, u1, v0, v1) = frame
    u = x * math.cos(a) + y * math.sin(a)
    v = -x * math.sin(a) + y * math.cos(a)
    return np.array([u - u0, u1 - u, v - v0, v1 - v])


def wall_frame(grid: OccupancyGrid, wall: BoolArray) -> Frame | None:
    """The maze-aligned box of the map's wall cells ``wall``."""
    return aligned_box(cell_points(grid, *outline_cells(wall)))


def edge_cover(frame: Frame, points: FloatArray, band: float) -> FloatArray:
    """For each edge of the box ``frame`` (u min, u max, v min, v max), the share of its ``_BIN``
    stretches holding a point of ``points`` ((N, 2) map frame) within ``band`` inside it."""
    a, (u0, u1, v0, v1) = frame
    c, s = math.cos(a), math.sin(a)
    u = points[:, 0] * c + points[:, 1] * s
    v = -points[:, 0] * s + points[:, 1] * c
    cover = np.zeros(4)
    for k, (depth, along, lo, hi) in enumerate(
        ((u - u0, v, v0, v1), (u1 - u, v, v0, v1), (v - v0, u, u0, u1), (v1 - v, u, u0, u1))
    ):
        bins = max(1, math.ceil((hi - lo) / _BIN))
        near = along[depth <= band]
        idx = np.clip(((near - lo) / _BIN).astype(np.intp), 0, bins - 1)
        cover[k] = np.unique(idx).size / bins
    return cover


def outer_ends(graph: JunctionGraph, grid: OccupancyGrid, band: float) -> JunctionGraph:
    """The graph with ``outer_wall`` set on the dead ends whose end wall (``beyond.end_wall``) lies
    within ``band`` of an edge of the wall cells' maze-aligned box that wall cells line for at least
    ``_EDGE_COVER`` of its length."""
    ends = [i for i, n in enumerate(graph.nodes) if n.kind is NodeKind.DEAD_END]
    if not ends:
        return graph
    occupied = grid.occupied()
    frame = wall_frame(grid, occupied)
    if frame is None:
        return graph
    cover = edge_cover(frame, cell_points(grid, *np.nonzero(occupied)), band)
    nodes = list(graph.nodes)
    for i in ends:
        wall = end_wall(grid, graph, i, occupied)
        if wall is None:
            continue
        depths = edge_depths(frame, *wall)
        k = int(np.argmin(depths))
        if depths[k] <= band and cover[k] >= _EDGE_COVER:
            nodes[i] = replace(nodes[i], outer_wall=True)
    return JunctionGraph(tuple(nodes), graph.edges)
