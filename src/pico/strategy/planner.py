"""Shortest paths with clearance on the occupancy grid, simplified to waypoints.

The cost of a cell grows as its clearance (the distance from its centre to
the nearest wall face, ``mapping.clearance``) falls below ``soft_clearance``;
below ``hard_clearance`` (PICO's half-width, the rules' 0.1 m and a margin)
a cell cannot be entered at all. Unseen cells are not entered either: a plan
runs through what the laser has seen free. A* over the 8-connected cells
(pyastar2d: 50 times faster than a heapq A* in Python, measured in
docs/strategy.md) finds the cheapest cell path; the waypoints are then the fewest
corners such that every straight leg keeps ``hard_clearance`` all along it
(sampled at half a cell), which is what a holonomic follower drives.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass

import numpy as np
import pyastar2d

from pico.mapping.clearance import face_clearance
from pico.mapping.grid import BoolArray, IntArray, OccupancyGrid
from pico.strategy.config import PlannerConfig
from pico.types import FloatArray


@dataclass(frozen=True, slots=True, eq=False)
class CostMap:
    """The grid as the planner sees it: per cell, the clearance (m) and the cost per cell crossed."""

    resolution: float
    origin: tuple[float, float]
    clearance: FloatArray  # (ny, nx) m to the nearest wall face
    cost: FloatArray  # (ny, nx) >= 1 per cell length; inf where unseen or not free
    hard_clearance: float

    def cell(self, x: float, y: float) -> tuple[int, int]:
        """(row, column) of a map-frame point."""
        return (
            math.floor((y - self.origin[1]) / self.resolution),
            math.floor((x - self.origin[0]) / self.resolution),
        )

    def square(self, at: tuple[float, float], radius: float) -> tuple[slice, slice]:
        """Rows and columns of the cells within ``radius`` (m, a square) of ``at``, clipped to the
        grid: empty when it lies off the grid."""
        row, col = self.cell(*at)
        k = math.ceil(radius / self.resolution)
        ny, nx = self.cost.shape
        return (
            slice(min(ny, max(0, row - k)), max(0, min(ny, row + k + 1))),
            slice(min(nx, max(0, col - k)), max(0, min(nx, col + k + 1))),
        )

    def centres(
        self, square: tuple[slice, slice], rows: IntArray, cols: IntArray
    ) -> tuple[FloatArray, FloatArray]:
        """Map-frame centres (x, y) of the cells at ``rows``, ``cols`` of ``square`` (``square``)."""
        r = self.resolution
        xs: FloatArray = self.origin[0] + (cols + square[1].start + 0.5) * r
        ys: FloatArray = self.origin[1] + (rows + square[0].start + 0.5) * r
        return xs, ys

    def clearance_at(self, points: FloatArray) -> FloatArray:
        """Clearance at map-frame points (N, 2); 0 outside the grid."""
        return self._at(self.clearance, points, 0.0)

    def cost_at(self, points: FloatArray) -> FloatArray:
        """Cost per metre at map-frame points (N, 2); inf outside the grid."""
        return self._at(self.cost, points, np.inf)

    def _at(self, table: FloatArray, points: FloatArray, outside: float) -> FloatArray:
        r = self.resolution
        col = np.floor((points[:, 0] - self.origin[0]) / r).astype(np.intp)
        row = np.floor((points[:, 1] - self.origin[1]) / r).astype(np.intp)
        ny, nx = table.shape
        inside = (row >= 0) & (row < ny) & (col >= 0) & (col < nx)
        out = np.full(len(points), outside)
        out[inside] = table[row[inside], col[inside]]
        return out


@dataclass(frozen=True, slots=True, eq=False)
class Plan:
    waypoints: FloatArray  # (K, 2) map frame, from the start to the goal
    length: float  # m along the waypoints
    min_clearance: float  # m, the least clearance along the legs


def cost_map(grid: OccupancyGrid, cfg: PlannerConfig) -> CostMap:
    reach = max(cfg.soft_clearance, cfg.hard_clearance) + grid.resolution
    clearance = face_clearance(grid.occupied(), grid.resolution, reach)
    shortfall = np.clip((cfg.soft_clearance - clearance) / cfg.soft_clearance, 0.0, 1.0)
    cost = 1.0 + cfg.clearance_weight * shortfall
    cost[~grid.free()] = np.inf
    return CostMap(grid.resolution, grid.origin, clearance, cost, cfg.hard_clearance)


def plan(costs: CostMap, start: tuple[float, float], goal: tuple[float, float]) -> Plan | None:
    """The cheapest way from ``start`` to ``goal`` (map frame), or None when the goal is out of reach.

    The start may be nearer a wall than the hard clearance (PICO brushed one): the plan then
    leaves it through cells no nearer than the start, by the cheapest way.
    """
    floor = start_floor(costs, start)
    if costs.clearance_at(np.array([goal]))[0] < costs.hard_clearance:
        return None
    cells = _astar(costs, costs.cell(*start), costs.cell(*goal), floor)
    if cells is None:
        return None
    r, (ox, oy) = costs.resolution, costs.origin
    rc = np.array(cells, dtype=np.float64)
    centres = np.column_stack((ox + (rc[:, 1] + 0.5) * r, oy + (rc[:, 0] + 0.5) * r))
    centres[0], centres[-1] = start, goal
    waypoints = simplify(costs, centres, floor)
    legs = np.diff(waypoints, axis=0)
    samples = _samples(waypoints, 0.5 * r)
    inner = samples[1:-1] if len(samples) > 2 else samples
    return Plan(
        waypoints, float(np.hypot(legs[:, 0], legs[:, 1]).sum()), float(costs.clearance_at(inner).min())
    )


def simplify(costs: CostMap, path: FloatArray, floor: float) -> FloatArray:
    """The fewest of the path's points such that each straight leg between them keeps the hard
    clearance (the first leg ``floor``, for a start too near a wall) and costs no more than the
    stretch of path it replaces: the legs keep the distance from walls the cost bought."""
    point_cost = costs.cost_at(path)
    seg = np.hypot(*np.diff(path, axis=0).T)
    spent = np.concatenate(([0.0], np.cumsum(0.5 * (point_cost[:-1] + point_cost[1:]) * seg)))
    keep = [0]
    i, n = 0, len(path)
    while i < n - 1:

        def fits(j: int, i: int = i) -> bool:
            hard = floor if i == 0 else costs.hard_clearance
            return _leg_fits(costs, path[i], path[j], hard, spent[j] - spent[i])

        # Gallop to a leg that does not fit, then bisect: a few checks per waypoint, not one per cell.
        good, step = i + 1, 1
        while good + step < n and fits(good + step):
            good, step = good + step, 2 * step
        bad = min(good + step, n)
        while bad - good > 1:
            mid = (good + bad) // 2
            if fits(mid):
                good = mid
            else:
                bad = mid
        keep.append(good)
        i = good
    out: FloatArray = path[keep]
    return out


def _leg_fits(costs: CostMap, a: FloatArray, b: FloatArray, floor: float, budget: float) -> bool:
    samples = _samples(np.stack((a, b)), 0.5 * costs.resolution)
    if not (costs.clearance_at(samples[1:]) >= floor).all():
        return False
    c = costs.cost_at(samples)
    step = float(np.hypot(*(b - a))) / (len(samples) - 1)
    # Slack for sampling a leg finer than the cells it replaces: 5 % and a cell's length.
    return float((0.5 * (c[:-1] + c[1:])).sum() * step) <= 1.05 * budget + costs.resolution


def _samples(points: FloatArray, step: float) -> FloatArray:
    """Points along the polyline at most ``step`` apart, its corners included."""
    out = [points[:1]]
    for a, b in itertools.pairwise(points):
        k = max(1, math.ceil(float(np.hypot(*(b - a))) / step))
        t = np.arange(1, k + 1)[:, None] / k
        out.append(a + t * (b - a))
    samples: FloatArray = np.concatenate(out)
    return samples


def enterable(costs: CostMap, start: tuple[int, int], floor: float) -> BoolArray:
    """The cells a plan from the cell ``start`` may enter: seen free with the hard clearance, and,
    within the hard clearance of the start, with ``floor`` (room to get clear of a wall)."""
    ny, nx = costs.cost.shape
    iy, ix = np.ogrid[0:ny, 0:nx]
    reach = costs.hard_clearance / costs.resolution + 1.0
    escape = (iy - start[0]) ** 2 + (ix - start[1]) ** 2 <= reach * reach
    out: BoolArray = np.isfinite(costs.cost) & (
        (costs.clearance >= costs.hard_clearance) | (escape & (costs.clearance >= floor))
    )
    return out


def start_floor(costs: CostMap, start: tuple[float, float]) -> float:
    """The least clearance a plan from ``start`` keeps near it: the start's own, when PICO brushed a wall."""
    return min(costs.hard_clearance, float(costs.clearance_at(np.array([start]))[0]))


def _astar(
    costs: CostMap, start: tuple[int, int], goal: tuple[int, int], floor: float
) -> list[tuple[int, int]] | None:
    """The cheapest 8-connected cell path through cells with the hard clearance, and, within the
    hard clearance of the start, cells with ``floor``: enough room to get clear of a wall.

    pyastar2d charges a step the cost of the cell it enters, diagonal or not; the legs that
    ``simplify`` makes of the path are what PICO drives, and those it prices by length.
    """
    ny, nx = costs.cost.shape
    if not (0 <= start[0] < ny and 0 <= start[1] < nx and 0 <= goal[0] < ny and 0 <= goal[1] < nx):
        return None
    weights = np.where(enterable(costs, start, floor), costs.cost, np.inf).astype(np.float32)
    if not (math.isfinite(weights[goal]) and math.isfinite(weights[start])):
        return None
    cells = pyastar2d.astar_path(weights, start, goal, allow_diagonal=True)
    if cells is None:
        return None
    return [(int(r), int(c)) for r, c in cells]
