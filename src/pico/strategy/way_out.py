"""Whether a way out of the maze is known, and which: pure numpy on the occupancy grid.

The grid cannot show the outside: a beam without a return updates nothing
(docs/mapping.md), so past the exit the map stays unknown. What shows the
outside is the laser seeing nothing: a run of beams without a return whose
middle ray leaves the walls' bounding box without crossing a wall, through
an opening (between the returns that bound the run) wide enough for PICO (``void_runs`` per scan, ``sighting`` per run). Such
a sighting is kept as the place PICO saw it from, the point
``out_distance`` past the box along the middle ray, and the run's half
angle: the wedge between its edge rays is free space the laser saw through.

A way out is then known (``way_out``) when the planner finds a path with
its clearance from the start to a sighting's outside point, through the
grid's free cells and the sightings' wedges (each wedge made free a cell
inside its edge rays: the walls beside them are mapped, from their returns,
and the planner keeps its clearance from them). A door PICO saw open counts as passable
(its cells are made free, ``passable``) and each door whose box the way
crosses adds
``ring_cost`` metres: the ring and the wait.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from pico.mapping.grid import BoolArray, OccupancyGrid
from pico.strategy.config import PlannerConfig, WayOutConfig
from pico.strategy.planner import CostMap, cost_map, plan
from pico.types import FloatArray


@dataclass(frozen=True, slots=True)
class Sighting:
    """The outside seen: from (x, y), a wedge of ``half`` either side of the ray out to (out_x, out_y)."""

    x: float
    y: float
    out_x: float
    out_y: float
    half: float  # rad


@dataclass(frozen=True, slots=True)
class DoorNote:
    """A door seen open: where PICO stood to ring, the heading that faced it, its centre (map frame)."""

    stand_x: float
    stand_y: float
    facing: float  # rad
    x: float
    y: float


@dataclass(frozen=True, slots=True, eq=False)
class WayOut:
    waypoints: FloatArray  # (K, 2) map frame: the start, the planner's corners, the outside point
    length: float  # m
    doors: tuple[int, ...]  # indices of the doors the way crosses, in the order it crosses them
    cost: float  # m: the length plus the rings


def void_runs(valid: BoolArray, angles: FloatArray, ranges: FloatArray, min_beams: int) -> FloatArray:
    """Runs of at least ``min_beams`` consecutive beams without a return: (K, 4) of the run's middle
    angle and half its angular width (rad, robot frame), the width of the opening it looks through
    and that opening's distance along the middle ray (m): between the returns that bound it, NaN
    at the edge of the laser's view."""
    n = len(valid)
    gap = np.zeros(n + 2, dtype=np.int8)  # 1 at a beam without a return, 0 beyond both ends
    np.logical_not(valid, out=gap[1:-1], casting="unsafe")
    edges = gap[1:] - gap[:-1]
    first = (edges == 1).nonzero()[0]
    last = (edges == -1).nonzero()[0] - 1
    keep = last - first + 1 >= min_beams
    if not keep.any():  # most scans inside the maze: none, and the rest would be some 20 calls on nothing
        return np.empty((0, 4))
    first, last = first[keep], last[keep]
    a0, a1 = angles[first], angles[last]
    before, after = np.maximum(first - 1, 0), np.minimum(last + 1, n - 1)
    bounded = (first > 0) & (last < n - 1)
    x0, y0 = ranges[before] * np.cos(angles[before]), ranges[before] * np.sin(angles[before])
    x1, y1 = ranges[after] * np.cos(angles[after]), ranges[after] * np.sin(angles[after])
    width = np.where(bounded, np.hypot(x1 - x0, y1 - y0), np.nan)
    mid = 0.5 * (a0 + a1)
    depth = 0.5 * ((x0 + x1) * np.cos(mid) + (y0 + y1) * np.sin(mid))
    return np.column_stack((mid, 0.5 * (a1 - a0), width, np.where(bounded, depth, np.nan)))


def wall_box(grid: OccupancyGrid) -> tuple[float, float, float, float] | None:
    """The wall cells' bounding box (x0, y0, x1, y1), map frame; None before any wall."""
    rows, cols = np.nonzero(grid.occupied())
    if rows.size == 0:
        return None
    r, (ox, oy) = grid.resolution, grid.origin
    return (ox + cols.min() * r, oy + rows.min() * r, ox + (cols.max() + 1) * r, oy + (rows.max() + 1) * r)


def sighting(
    grid: OccupancyGrid,
    box: tuple[float, float, float, float],
    at: tuple[float, float],
    heading: float,
    run: tuple[float, float, float, float],
    *,
    doors: list[DoorNote],
    cfg: WayOutConfig,
) -> Sighting | None:
    """The outside, if the void run ``run`` (``void_runs``: middle angle, half width, opening, its distance) seen
    from ``at`` with ``heading`` (map frame) shows it: its middle ray leaves ``box`` without crossing a
    wall cell (a door's cells do not count: the door may be mapped shut and be open now), and the
    opening it looks through (where the laser's view ends: its width where it leaves the box) is
    ``min_width`` wide."""
    x, y = at
    a = heading + run[0]
    ux, uy = math.cos(a), math.sin(a)
    x0, y0, x1, y1 = box
    if not (x0 <= x <= x1 and y0 <= y <= y1):
        return None  # PICO is outside already: the exit watch, not a restart
    # Slab test: the distance along the ray to the box's edge it leaves through.
    tx = (x1 - x) / ux if ux > 1e-12 else (x0 - x) / ux if ux < -1e-12 else math.inf
    ty = (y1 - y) / uy if uy > 1e-12 else (y0 - y) / uy if uy < -1e-12 else math.inf
    t = min(tx, ty)
    opening = run[2] if math.isfinite(run[2]) else 2.0 * t * math.sin(run[1])
    if opening < cfg.min_width:
        return None
    px, py, wall = walls_along(grid, (x, y), (ux, uy), t)
    if (wall & ~in_doors(px, py, doors, cfg)).any():
        return None  # through a wall: a dropout, not the outside
    # Out past the box, and past the opening: the box may end at a door, the opening beyond it.
    d = max(t, run[3] if math.isfinite(run[3]) else 0.0) + cfg.out_distance
    return Sighting(x, y, x + d * ux, y + d * uy, run[1])


def walls_along(
    grid: OccupancyGrid, at: tuple[float, float], unit: tuple[float, float], length: float
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """Points every half cell along the ray from ``at`` along ``unit`` for ``length`` m, and which of
    them lie in a wall cell of the grid (none outside it)."""
    steps = np.arange(0.0, length, 0.5 * grid.resolution)
    px, py = at[0] + steps * unit[0], at[1] + steps * unit[1]
    ix, iy = grid.cells(px, py)
    ny, nx = grid.shape
    wall = np.zeros(steps.shape, dtype=bool)
    inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
    wall[inside] = grid.occupied()[iy[inside], ix[inside]]
    return px, py, wall


def still_out(grid: OccupancyGrid, s: Sighting, box: tuple[float, float, float, float] | None) -> bool:
    """Whether the map still allows ``s``: its outside point past the walls' box (the maze may go on
    there: walls mapped since grew the box), and no wall cell mapped since across its middle ray."""
    if box is not None:
        x0, y0, x1, y1 = box
        if x0 <= s.out_x <= x1 and y0 <= s.out_y <= y1:
            return False
    length = math.hypot(s.out_x - s.x, s.out_y - s.y)
    ux, uy = (s.out_x - s.x) / max(length, 1e-12), (s.out_y - s.y) / max(length, 1e-12)
    return not bool(walls_along(grid, (s.x, s.y), (ux, uy), length)[2].any())


def sightings(
    grid: OccupancyGrid,
    voids: FloatArray,
    at: tuple[float, float],
    heading: float,
    *,
    doors: list[DoorNote],
    cfg: WayOutConfig,
) -> Iterator[Sighting]:
    """Every void run of one scan (``void_runs``) seen from ``at`` with ``heading`` that shows the
    outside (``sighting``), in the runs' order; none while the map has no walls to box it."""
    if not len(voids):
        return
    box = wall_box(grid)
    if box is None:
        return
    for run in voids:
        s = sighting(
            grid,
            box,
            at,
            heading,
            (float(run[0]), float(run[1]), float(run[2]), float(run[3])),
            doors=doors,
            cfg=cfg,
        )
        if s is not None:
            yield s


def in_doors(x: FloatArray, y: FloatArray, doors: list[DoorNote], cfg: WayOutConfig) -> BoolArray:
    """Which points lie in a door's box: ``door_half_width`` across its facing, ``door_depth`` along
    it, about its centre."""
    out = np.zeros(np.shape(x), dtype=bool)
    for d in doors:
        c, s = math.cos(d.facing), math.sin(d.facing)
        along = (x - d.x) * c + (y - d.y) * s
        across = -(x - d.x) * s + (y - d.y) * c
        out |= (np.abs(along) <= cfg.door_depth) & (np.abs(across) <= cfg.door_half_width)
    return out


def passable(
    grid: OccupancyGrid, doors: list[DoorNote], seen: list[Sighting], cfg: WayOutConfig, inset: float
) -> OccupancyGrid:
    """A copy of ``grid``, grown to hold the outside points, with the doors' cells (``in_doors``) and
    the sightings' wedges free, the wedges' cells only where they keep ``inset`` from the edge rays."""
    r = grid.resolution
    ny, nx = grid.shape
    c0x, c0y = grid.cell0
    xs = [c0x * r, (c0x + nx) * r] + [v for s in seen for v in (s.x, s.out_x)]
    ys = [c0y * r, (c0y + ny) * r] + [v for s in seen for v in (s.y, s.out_y)]
    lo = (math.floor(min(xs) / r) - 2, math.floor(min(ys) / r) - 2)
    hi = (math.ceil(max(xs) / r) + 2, math.ceil(max(ys) / r) + 2)
    logodds = np.zeros((hi[1] - lo[1], hi[0] - lo[0]), dtype=np.float32)
    logodds[c0y - lo[1] : c0y - lo[1] + ny, c0x - lo[0] : c0x - lo[0] + nx] = grid.logodds
    cx = (lo[0] + np.arange(logodds.shape[1]) + 0.5) * r
    cy = (lo[1] + np.arange(logodds.shape[0]) + 0.5) * r
    gx, gy = np.meshgrid(cx, cy)
    free = in_doors(gx, gy, doors, cfg)
    for s in seen:
        length = math.hypot(s.out_x - s.x, s.out_y - s.y)
        ux, uy = (s.out_x - s.x) / length, (s.out_y - s.y) / length
        along = (gx - s.x) * ux + (gy - s.y) * uy
        across = np.abs(-(gx - s.x) * uy + (gy - s.y) * ux)
        room = along * math.sin(s.half) - across * math.cos(s.half)  # to the nearer edge ray
        wedge = (along > 0.0) & (along <= length + r) & (room >= inset)
        free |= wedge & ~(logodds > 0.0)  # what the laser saw through is free, unless mapped a wall since
    logodds[free] = grid.cfg.logodds_min
    out = OccupancyGrid(grid.cfg)
    out.replace(lo, logodds)
    return out


def way_out(
    costs: CostMap,
    start: tuple[float, float],
    seen: list[Sighting],
    doors: list[DoorNote],
    cfg: WayOutConfig,
) -> WayOut | None:
    """The cheapest known way from ``start`` to a sighting's outside point, or None; ``costs`` made
    from the grid ``passable`` with those doors and sightings."""
    best: WayOut | None = None
    for s in seen:
        way = plan(costs, start, (s.out_x, s.out_y))
        if way is None:
            continue
        crossed = crossings(way.waypoints, doors, cfg)
        cost = way.length + cfg.ring_cost * len(crossed)
        if best is None or cost < best.cost:
            best = WayOut(way.waypoints, way.length, crossed, cost)
    return best


def crossings(points: FloatArray, doors: list[DoorNote], cfg: WayOutConfig) -> tuple[int, ...]:
    """The doors whose box (``in_doors``) the polyline passes through, in the order it reaches them."""
    if not doors:
        return ()
    _, path = dense(points)
    first = []
    for i, d in enumerate(doors):
        inside = np.flatnonzero(in_doors(path[:, 0], path[:, 1], [d], cfg))
        if inside.size:
            first.append((int(inside[0]), i))
    return tuple(i for _, i in sorted(first))


def door_crossing(points: FloatArray, door: DoorNote, cfg: WayOutConfig) -> float:
    """How far along the polyline (m) it enters the door's box; where it passes nearest the door's
    centre if it never does."""
    s, path = dense(points)
    inside = np.flatnonzero(in_doors(path[:, 0], path[:, 1], [door], cfg))
    k = int(inside[0]) if inside.size else int(np.argmin(np.hypot(path[:, 0] - door.x, path[:, 1] - door.y)))
    return float(s[k])


def dense(points: FloatArray, step: float = 0.05) -> tuple[FloatArray, FloatArray]:
    """The polyline sampled at most ``step`` apart, its corners included: arc lengths and points."""
    samples, at = [points[:1]], [np.zeros(1)]
    done = 0.0
    for a, b in itertools.pairwise(points):
        length = float(np.hypot(*(b - a)))
        k = max(1, math.ceil(length / step))
        t = np.arange(1, k + 1) / k
        samples.append(a + t[:, None] * (b - a))
        at.append(done + t * length)
        done += length
    return np.concatenate(at), np.concatenate(samples)


def plan_costs(
    grid: OccupancyGrid,
    doors: list[DoorNote],
    seen: list[Sighting],
    planner: PlannerConfig,
    cfg: WayOutConfig,
) -> CostMap:
    """The planner's cost map with the doors seen open passable and the outside seen free."""
    return cost_map(passable(grid, doors, seen, cfg, cfg.wedge_inset), planner)
