"""Which dead ends may hold the door: those whose end wall hides ground the map has not seen.

The door closes a corridor that goes on behind it. A dead end whose end
wall has free ground right behind it on the map closes nothing PICO could
not see into: ringing there is a wasted stop and wait (gen:1 rang six
candidates perception found when they were goals beside the frontiers,
gen:8 eight dead ends once none was left). The test looks along the end's
outward direction: the first occupied cell within reach is the end wall,
and the cells ``depth`` beyond it must hold no free one. An end with no
wall found in reach is not judged (kept). ``door_axis`` finds where a dead
end runs, from its side walls, for the push through its door once opened.

Pure numpy on the occupancy grid; no IO.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from pico.mapping.grid import BoolArray, OccupancyGrid
from pico.strategy.graph import GraphNode, JunctionGraph, NodeKind
from pico.types import FloatArray

_STEP = 0.025  # m between samples along the ray: half a 5 cm cell, so no cell is skipped
# rad: an axis from the side walls this far off the heading from the end node to its wall is no
# dead end's axis (a chord ran out of the dead end); the off-axis node's heading was 17 degrees off.
_AXIS_OFF = math.radians(35.0)
# m each way across a dead end a chord looks for a side wall: half the rules' widest door (1.5 m)
# and a cell and a half of slack for a chord at a slant.
_SIDE_REACH = 0.9


def outward(graph: JunctionGraph, node: int) -> tuple[float, float]:
    """The unit direction from an end node's corridor out through the end (into the unseen, or to
    the end wall): along its edge's last half metre."""
    edges = graph.incident(node)
    if not edges:
        return (1.0, 0.0)
    e = graph.edges[edges[0]]
    pts = e.points if e.b == node else e.points[::-1]
    n = graph.nodes[node]
    back = pts[max(0, len(pts) - 11)]
    dx, dy = n.x - float(back[0]), n.y - float(back[1])
    norm = math.hypot(dx, dy)
    if norm < 1e-6:
        return (1.0, 0.0)
    return (dx / norm, dy / norm)


def _along(
    grid: OccupancyGrid,
    masks: tuple[BoolArray, ...],
    start: tuple[float, float],
    u: tuple[float, float],
    length: float,
) -> tuple[FloatArray, list[BoolArray]]:
    """Samples every ``_STEP`` from ``start`` along the unit direction ``u`` up to ``length`` (m): their
    distances, and each mask's cells at them (False off the grid)."""
    s = np.arange(0.0, length + _STEP, _STEP)
    ix, iy = grid.cells(start[0] + s * u[0], start[1] + s * u[1])
    ny, nx = grid.shape
    inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
    values = []
    for mask in masks:
        v = np.zeros(s.size, dtype=bool)
        v[inside] = mask[iy[inside], ix[inside]]
        values.append(v)
    return s, values


def end_wall(
    grid: OccupancyGrid, graph: JunctionGraph, node: int, occupied: BoolArray
) -> tuple[float, float] | None:
    """The map-frame point where the ray out through end ``node`` first meets an occupied cell (its end
    wall's face, to a cell), or None when no wall lies within the node's clearance and half a metre."""
    n = graph.nodes[node]
    ux, uy = outward(graph, node)
    s, (occ,) = _along(grid, (occupied,), (n.x, n.y), (ux, uy), n.clearance + 0.5)
    hits = np.flatnonzero(occ)
    if hits.size == 0:
        return None
    d = float(s[hits[0]])
    return (n.x + d * ux, n.y + d * uy)


def ring_wall(grid: OccupancyGrid, graph: JunctionGraph, node: int) -> tuple[float, float]:
    """The end wall of the door candidate ``node``, where a ring on the pass measures its reach to: its
    mapped face, else its clearance out past the node."""
    wall = end_wall(grid, graph, node, grid.occupied())
    if wall is not None:
        return wall
    n = graph.nodes[node]
    ux, uy = outward(graph, node)
    return (n.x + n.clearance * ux, n.y + n.clearance * uy)


def seen_beyond(
    grid: OccupancyGrid,
    graph: JunctionGraph,
    node: int,
    *,
    occupied: BoolArray,
    free: BoolArray,
    depth: float,
) -> bool:
    """Whether the map shows free ground within ``depth`` behind the end wall of end ``node``."""
    n = graph.nodes[node]
    ux, uy = outward(graph, node)
    reach = n.clearance + 0.5  # the wall lies about the node's clearance ahead; slack for a rough end
    s, (occ, fre) = _along(grid, (occupied, free), (n.x, n.y), (ux, uy), reach + depth)
    walls = np.flatnonzero(occ & (s <= reach))
    if walls.size == 0:
        return False
    wall = s[walls[0]]
    past = (s > wall) & (s <= wall + depth) & ~occ
    # Free ground behind the wall, past its own cells (a 5-10 cm wall is 1-3 cells thick).
    return bool(np.any(fre & past & (s >= wall + 2.0 * grid.resolution)))


def plausible_doors(graph: JunctionGraph, grid: OccupancyGrid, depth: float) -> JunctionGraph:
    """The graph with ``door_candidate`` cleared on the candidates whose end wall has seen ground behind."""
    occupied, free = grid.occupied(), grid.free()
    nodes = tuple(
        replace(n, door_candidate=False)
        if n.door_candidate and seen_beyond(grid, graph, i, occupied=occupied, free=free, depth=depth)
        else n
        for i, n in enumerate(graph.nodes)
    )
    return JunctionGraph(nodes, graph.edges)


def _first_hit(
    grid: OccupancyGrid, occupied: BoolArray, start: tuple[float, float], u: tuple[float, float]
) -> float | None:
    """Metres from ``start`` along ``u`` to the first occupied cell within ``_SIDE_REACH``, or None."""
    s, (occ,) = _along(grid, (occupied,), start, u, _SIDE_REACH)
    hits = np.flatnonzero(occ)
    return float(s[hits[0]]) if hits.size else None


def door_axis(
    grid: OccupancyGrid, wall: tuple[float, float], facing: float, insets: tuple[float, float]
) -> tuple[tuple[float, float], float] | None:
    """The middle of a dead end's end wall and the heading out along the corridor's axis, from its
    side walls on the map: the middles of two chords across the dead end, ``insets`` (m) short of
    the end wall point ``wall`` (the nearer first), lie on the axis. The end node a ring measures
    from may sit off the axis (a skeleton's end turns into a corner), and the heading from it to
    its end wall was 17 degrees off (degraded gen:34: a push through the door along it slid past
    the exit cell's wall). The chords are drawn square to ``facing`` first, then square to the
    axis they gave (a chord at a slant still halves the corridor, but nearer the end wall it may
    meet the wall itself). None when a chord finds no side wall within ``_SIDE_REACH`` either
    way, or the axis is far off ``facing`` (then the caller keeps ``wall`` and ``facing``)."""
    occupied = grid.occupied()
    axis, middle = facing, wall
    for _ in range(2):
        ux, uy = math.cos(axis), math.sin(axis)
        middles = []
        for inset in insets:
            at = (wall[0] - inset * ux, wall[1] - inset * uy)
            left, right = _first_hit(grid, occupied, at, (-uy, ux)), _first_hit(grid, occupied, at, (uy, -ux))
            if left is None or right is None:
                return None
            shift = 0.5 * (left - right)
            middles.append((at[0] - shift * uy, at[1] + shift * ux))
        (near_x, near_y), (far_x, far_y) = middles
        axis = math.atan2(near_y - far_y, near_x - far_x)
        if abs(math.remainder(axis - facing, math.tau)) > _AXIS_OFF:
            return None  # a chord met something else than the dead end's side walls
        # The wall's middle: the nearer chord's middle carried on along the axis to the end wall's line.
        d = (wall[0] - near_x) * math.cos(axis) + (wall[1] - near_y) * math.sin(axis)
        middle = (near_x + d * math.cos(axis), near_y + d * math.sin(axis))
    return middle, axis


def sealed_ends(
    grid: OccupancyGrid, graph: JunctionGraph, exit_margin: float, before: tuple[tuple[float, float], ...]
) -> JunctionGraph:
    """The graph with two kinds of sealed dead end made frontiers again, as they were without sealing:

    - one whose end wall is mapped within its clearance and half a metre: a dead end's shadowed
      corners, into which PICO drives to look as before, since its end wall may be the door and every
      door check reads it from there;
    - one with no sealed end of the last rebuild (``before``) within its clearance: a seal must
      last a rebuild. The laser's view cone and a wall seen from afar can ring a shadow round for one
      scan that the next opens (clean gen:13 at 3.5 s: the goal, a corridor going on, sealed once,
      and the goal choice went 4 m the other way and kept to it).

    A deeper pocket sealed twice (a branch walled all round) holds no door of its own: its door
    would lead on to the exit, so the pocket would not be sealed. It stays a dead end, and a door
    seen in it is perception's (``mark_doors``, ``door_spots``)."""
    if not any(n.sealed for n in graph.nodes):
        return graph
    occupied = grid.occupied()

    def lasting(n: GraphNode) -> bool:
        return any(math.hypot(n.x - x, n.y - y) <= n.clearance for x, y in before)

    nodes = tuple(
        replace(n, kind=NodeKind.FRONTIER, sealed=False, exit_candidate=n.boundary_distance <= exit_margin)
        if n.sealed and (not lasting(n) or end_wall(grid, graph, i, occupied) is not None)
        else n
        for i, n in enumerate(graph.nodes)
    )
    return JunctionGraph(nodes, graph.edges)


def sealed_at(graph: JunctionGraph) -> tuple[tuple[float, float], ...]:
    """Where the graph's sealed ends are, before ``sealed_ends``: what the next rebuild's seals must match."""
    return tuple((n.x, n.y) for n in graph.nodes if n.sealed)
