"""The reference path: the shortest way out for a disc that holds PICO.

The oracle knows the whole maze, so its time is the yardstick a run is
compared with (``oracle_time_s`` in the report). It plans for a disc of
``robot_radius`` on a grid of ``grid`` metres:

1. A cell is blocked when its centre is closer than the radius to a wall
   (exact distance to each wall rectangle, so inflation costs nothing extra).
   The robot's footprint is not a disc, so a valid start may lie closer than
   the radius to a wall; near the start, cells at least that clear are free.
   Doors count as **open** by default: the robot can have them opened, and
   a closed door would make the reference time of every door maze infinite.
   ``doors_open=False`` plans as if they stayed shut.
2. The finish region is every free cell from which the whole disc is past
   the finish: outside the bounding box grown by margin + radius, or on the
   finished side of the line by at least the radius.
3. Dijkstra over 8-connected cells (straight step 1, diagonal sqrt 2, no
   cutting past a blocked corner), vectorised as a wavefront: every open
   cell within one step of the nearest is final at once, because no move
   is shorter than one step. The loop runs once per cell of path length,
   not once per cell of free space.
4. The cell path is pulled tight by line of sight over free cells, which
   removes the grid's 45-degree staircase (up to 8 % too long) and gives a
   polyline close to the true shortest path.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.maze import FinishKind, World, door_rows, wall_rectangles
from pico.types import FloatArray
from sim.config import OracleConfig

BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.intp]

_SQRT2 = math.sqrt(2.0)


@dataclass(frozen=True, slots=True, eq=False)
class OraclePath:
    """The shortest way out: its length (m), the time at the oracle's speed (s), and the polyline."""

    length_m: float
    time_s: float
    polyline: FloatArray  # (N, 2) world points, start first, last point inside the finish region


@dataclass(frozen=True, slots=True, eq=False)
class Grid:
    """Cell (i, j) has its centre at (x0 + i * cell, y0 + j * cell); arrays are indexed [i, j]."""

    x0: float
    y0: float
    cell: float
    shape: tuple[int, int]

    def centres(self) -> tuple[FloatArray, FloatArray]:
        i, j = np.indices(self.shape, dtype=np.float64)
        return self.x0 + i * self.cell, self.y0 + j * self.cell

    def index_of(self, x: FloatArray, y: FloatArray) -> tuple[IntArray, IntArray]:
        i = np.rint((np.asarray(x) - self.x0) / self.cell).astype(np.intp)
        j = np.rint((np.asarray(y) - self.y0) / self.cell).astype(np.intp)
        return np.clip(i, 0, self.shape[0] - 1), np.clip(j, 0, self.shape[1] - 1)


@functools.lru_cache(maxsize=16)
def shortest_path(world: World, cfg: OracleConfig, *, doors_open: bool = True) -> OraclePath | None:
    """The shortest way from the start into the finish region, or None when there is none.

    Memoised: a World is immutable and hashed by identity, and the loader's
    check, the description and the session's report all ask for the same path.
    """
    radius = cfg.robot_radius
    obstacles = world.walls if doors_open else np.concatenate([world.walls, door_rows(world.doors)])
    grid = _grid_for(world, cfg.grid, radius)
    free = _free_cells(world, obstacles, grid, radius)
    if free is None:
        return None
    finish = _finish_region(world, grid, radius) & free
    si, sj = (int(v) for v in grid.index_of(np.array(world.start.x), np.array(world.start.y)))
    start = si * grid.shape[1] + sj
    found = _wavefront(free.reshape(-1), finish.reshape(-1), start, grid.shape[1])
    if found is None:
        return None
    dist, goal = found
    cells = _descend(dist, free.reshape(-1), goal, start, grid.shape[1])
    xs, ys = grid.centres()
    points = np.stack([xs.reshape(-1)[cells], ys.reshape(-1)[cells]], axis=1)
    points[0] = (world.start.x, world.start.y)
    polyline = _pull_tight(points, free, grid)
    polyline = _nearest_end(polyline, finish, free, grid)
    length = float(np.linalg.norm(np.diff(polyline, axis=0), axis=1).sum())
    polyline.flags.writeable = False  # shared by every caller of the memoised result
    return OraclePath(length_m=length, time_s=length / cfg.speed, polyline=polyline)


def _free_cells(world: World, obstacles: FloatArray, grid: Grid, radius: float) -> BoolArray | None:
    """Cells the disc's centre may occupy; None when the start itself is inside a wall."""
    at_start = clearance_map(obstacles, Grid(world.start.x, world.start.y, grid.cell, (1, 1)), radius)[0, 0]
    if at_start == 0.0:
        return None
    clearance = clearance_map(obstacles, grid, radius)
    free = clearance >= radius
    si, sj = (int(v) for v in grid.index_of(np.array(world.start.x), np.array(world.start.y)))
    if not free[si, sj]:
        # The start is closer than the radius to a wall (PICO's footprint is not a
        # disc), or its cell's centre is: near the start, any cell at least as
        # clear as the start is free, so the disc can move away from the wall.
        x, y = grid.centres()
        near = np.hypot(x - world.start.x, y - world.start.y) <= radius + grid.cell
        free |= near & (clearance >= min(at_start, radius))
        free[si, sj] = True
    # The ring of cells at the grid's edge stays blocked, so a neighbour index never wraps around.
    free[[0, -1], :] = False
    free[:, [0, -1]] = False
    return free


def _grid_for(world: World, cell: float, radius: float) -> Grid:
    """A grid over the maze, the start and any finish line, with room for the finish region."""
    xmin, ymin, xmax, ymax = world.bbox()
    xs = [xmin, xmax, world.start.x, world.finish.a[0], world.finish.b[0]]
    ys = [ymin, ymax, world.start.y, world.finish.a[1], world.finish.b[1]]
    if world.finish.kind is not FinishKind.LINE:
        xs, ys = xs[:3], ys[:3]
    pad = world.finish.margin + 2.0 * radius + 3.0 * cell
    x0, y0 = min(xs) - pad, min(ys) - pad
    nx = math.ceil((max(xs) + pad - x0) / cell) + 1
    ny = math.ceil((max(ys) + pad - y0) / cell) + 1
    return Grid(x0=x0, y0=y0, cell=cell, shape=(nx, ny))


def clearance_map(rows: FloatArray, grid: Grid, reach: float) -> FloatArray:
    """Distance from each cell centre to the nearest thick segment, exact up to ``reach``
    (cells farther than ``reach`` from every segment read +inf)."""
    clearance = np.full(grid.shape, np.inf)
    for corners in wall_rectangles(rows):
        centre = corners.mean(axis=0)
        side_u, side_v = corners[1] - corners[0], corners[3] - corners[0]
        half_u, half_v = 0.5 * float(np.hypot(*side_u)), 0.5 * float(np.hypot(*side_v))
        u = side_u / (2.0 * half_u) if half_u > 0 else np.array([1.0, 0.0])
        lo = np.floor((corners.min(axis=0) - reach - [grid.x0, grid.y0]) / grid.cell).astype(int)
        hi = np.ceil((corners.max(axis=0) + reach - [grid.x0, grid.y0]) / grid.cell).astype(int) + 1
        i0, j0 = max(lo[0], 0), max(lo[1], 0)
        i1, j1 = min(hi[0], grid.shape[0]), min(hi[1], grid.shape[1])
        if i0 >= i1 or j0 >= j1:
            continue
        px = grid.x0 + np.arange(i0, i1)[:, None] * grid.cell - centre[0]
        py = grid.y0 + np.arange(j0, j1)[None, :] * grid.cell - centre[1]
        du = np.maximum(np.abs(px * u[0] + py * u[1]) - half_u, 0.0)
        dv = np.maximum(np.abs(py * u[0] - px * u[1]) - half_v, 0.0)
        window = clearance[i0:i1, j0:j1]
        np.minimum(window, np.hypot(du, dv), out=window)
    return clearance


def _finish_region(world: World, grid: Grid, radius: float) -> BoolArray:
    x, y = grid.centres()
    f = world.finish
    if f.kind is FinishKind.OUTSIDE_BBOX:
        xmin, ymin, xmax, ymax = world.bbox()
        grow = f.margin + radius
        return (x < xmin - grow) | (x > xmax + grow) | (y < ymin - grow) | (y > ymax + grow)
    (ax, ay), (bx, by) = f.a, f.b
    length = math.hypot(bx - ax, by - ay)
    if length == 0.0:
        return np.zeros(grid.shape, dtype=bool)
    ux, uy = (bx - ax) / length, (by - ay) / length
    along = (x - ax) * ux + (y - ay) * uy
    left = ux * (y - ay) - uy * (x - ax)
    return (left >= radius) & (along >= radius) & (along <= length - radius)


_STEPS = ((1, 0), (-1, 0), (0, 1), (0, -1), (1, 1), (1, -1), (-1, 1), (-1, -1))


def _neighbour_tables(cols: int) -> tuple[IntArray, FloatArray, IntArray, IntArray]:
    """Flat offsets and costs of the 8 moves, and for each the two orthogonal moves it passes."""
    offsets = np.array([di * cols + dj for di, dj in _STEPS], dtype=np.intp)
    costs = np.array([1.0 if di == 0 or dj == 0 else _SQRT2 for di, dj in _STEPS])
    # A diagonal move passes the two orthogonal cells beside it; a straight move passes only itself.
    side_a = np.array([di * cols if dj else di * cols + dj for di, dj in _STEPS], dtype=np.intp)
    side_b = np.array([dj if di else di * cols + dj for di, dj in _STEPS], dtype=np.intp)
    return offsets, costs, side_a, side_b


def _wavefront(free: BoolArray, finish: BoolArray, start: int, cols: int) -> tuple[FloatArray, int] | None:
    """Dijkstra from ``start`` until a finish cell is final: (distances in cells, that cell)."""
    offsets, costs, side_a, side_b = _neighbour_tables(cols)
    dist = np.full(free.size, np.inf)
    done = np.zeros(free.size, dtype=bool)
    dist[start] = 0.0
    front = np.array([start], dtype=np.intp)
    while front.size:
        d_front = dist[front]
        nearest = d_front.min()
        final = d_front < nearest + 1.0
        band, front = front[final], front[~final]
        done[band] = True
        reached = band[finish[band]]
        if reached.size:
            return dist, int(reached[np.argmin(dist[reached])])
        nb = band[:, None] + offsets
        ok = free[nb] & ~done[nb] & free[band[:, None] + side_a] & free[band[:, None] + side_b]
        cand = (dist[band][:, None] + costs)[ok]
        nb = nb[ok]
        np.minimum.at(dist, nb, cand)
        front = np.unique(np.concatenate([front, nb]))
    return None


def _descend(dist: FloatArray, free: BoolArray, goal: int, start: int, cols: int) -> IntArray:
    """Cells from start to goal, walking back down the distance field by allowed moves."""
    offsets, costs, side_a, side_b = _neighbour_tables(cols)
    path = [goal]
    cell = goal
    while cell != start:
        allowed = free[cell + side_a] & free[cell + side_b]
        through = np.where(allowed, dist[cell + offsets] + costs, np.inf)
        cell = int(cell + offsets[np.argmin(through)])
        path.append(cell)
    return np.array(path[::-1], dtype=np.intp)


def _nearest_end(polyline: FloatArray, finish: BoolArray, free: BoolArray, grid: Grid) -> FloatArray:
    """Move the path's end to the finish point nearest its last corner that is in sight.

    The grid search ends at the finish cell nearest in grid steps, which along
    an oblique approach is not the nearest in metres; a pulled-tight path
    deserves the Euclidean nearest. Pulling again may then drop a corner,
    which moves the last corner, so repeat a few times.
    """
    x, y = grid.centres()
    ends = np.stack([x[finish], y[finish]], axis=1)
    for _ in range(3):
        anchor = polyline[-2] if len(polyline) > 1 else polyline[-1]
        order = np.argsort(np.hypot(ends[:, 0] - anchor[0], ends[:, 1] - anchor[1]))
        best = next((ends[k] for k in order[:64] if _visible(anchor, ends[k], free, grid)), polyline[-1])
        moved = np.vstack([polyline[:-1], best]) if len(polyline) > 1 else polyline
        tightened = _pull_tight(moved, free, grid)
        if len(tightened) == len(polyline) and np.array_equal(tightened, polyline):
            break
        polyline = tightened
    return polyline


def _pull_tight(points: FloatArray, free: BoolArray, grid: Grid) -> FloatArray:
    """Drop every corner that a straight, free line of sight can skip."""
    n = len(points)
    keep = [0]
    i = 0
    while i < n - 1:
        # Largest visible j by bisection; the result is always checked visible, so
        # the polyline stays in free space even where visibility is not monotone.
        lo, hi = i + 1, n - 1
        while lo < hi:
            mid = (lo + hi + 1) // 2
            if _visible(points[i], points[mid], free, grid):
                lo = mid
            else:
                hi = mid - 1
        keep.append(lo)
        i = lo
    return points[keep]


def _visible(a: FloatArray, b: FloatArray, free: BoolArray, grid: Grid) -> bool:
    samples = max(2, math.ceil(float(np.hypot(*(b - a))) / (0.5 * grid.cell)) + 1)
    t = np.linspace(0.0, 1.0, samples)
    i, j = grid.index_of(a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1]))
    return bool(free[i, j].all())
