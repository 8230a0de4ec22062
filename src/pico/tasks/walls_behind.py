"""The map's walls around PICO that the laser cannot see: what the follower minds behind it.

The laser sees the front half; turning round a wall's end PICO swung its back corner into the end
it no longer saw. The explorer hands the follower (and the run-out's guard) these walls besides the
live scan. A pure function over the grid: no state, no clock.
"""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
import numpy.typing as npt

from pico.mapping.grid import QUADRANTS, BoolArray, IntArray, OccupancyGrid, logodds_of
from pico.types import FloatArray, Odometry

Ends = Literal["off", "cell", "unseen"]


def behind(
    grid: OccupancyGrid,
    scan_x: FloatArray,
    scan_y: FloatArray,
    odom: Odometry,
    reach: float,
    *,
    ends: Ends,
    end_reach: float = 0.0,
    body: tuple[float, float] = (0.0, 0.0),
) -> tuple[FloatArray, FloatArray]:
    """The map's walls within ``reach`` of PICO outside the laser's field of view, in the robot frame:
    the follower's outline cap and turning room know what PICO passed. Turning round a wall's end,
    it swung its back corner into the end it could no longer see (gen:32: 0.024 m). Only outside
    the view: in it the live scan has the last word (an opened door is still a wall on the map).

    ``ends``: "off", each cell counts at its mean return. "cell": a wall's end cell (``_ends``)
    counts as its square's point nearest PICO: the map saw one face of the wall, and the end's corner
    on the unseen face lies up to a wall's thickness across (86: 0.088 m, the follower's point 3.6 cm
    off it). "unseen": the same, but along an axis on which all the cell's returns came from one side,
    the point stays on the material's side of their mean: a face the laser saw is where it was seen
    (``_unseen_bounds``).

    ``body`` (half length, half width, m): the points inside PICO's own outline are left out. PICO
    stands there, so the map's wall is stale: the cells of a door it opened and stands in, which the
    turning room moved it straight away from, into the door's jamb (clean gen:13 with boundary
    "reach": 0.004 m)."""
    return behind_each(grid, scan_x, scan_y, odom, reach, each=(ends,), end_reach=end_reach, body=body)[0]


def behind_each(
    grid: OccupancyGrid,
    scan_x: FloatArray,
    scan_y: FloatArray,
    odom: Odometry,
    reach: float,
    *,
    each: tuple[Ends, ...],
    end_reach: float = 0.0,
    body: tuple[float, float] = (0.0, 0.0),
) -> list[tuple[FloatArray, FloatArray]]:
    """``behind`` for each of the ``ends`` in ``each``, the window's walls found once: the follower's
    turning room and its translation's caps may each want their own (``memory_ends`` "turning")."""
    empty = (np.zeros(0), np.zeros(0))
    if grid.logodds.size == 0 or scan_x.size == 0:
        return [empty for _ in each]
    r = grid.resolution
    ix, iy = grid.cells(np.array([odom.x]), np.array([odom.y]))
    k = math.ceil(reach / r)
    ny, nx = grid.shape
    r0, r1 = max(0, int(iy[0]) - k), min(ny, int(iy[0]) + k + 1)
    c0, c1 = max(0, int(ix[0]) - k), min(nx, int(ix[0]) + k + 1)
    if r0 >= r1 or c0 >= c1:
        return [empty for _ in each]
    # The window only, and a cell more each way for the ends' neighbours (nothing past the grid's
    # edge): the whole grid's mask each tick cost more than the follower.
    q0, q1, p0, p1 = max(0, r0 - 1), min(ny, r1 + 1), max(0, c0 - 1), min(nx, c1 + 1)
    occ: BoolArray = np.zeros((r1 - r0 + 2, c1 - c0 + 2), dtype=np.bool_)
    occ[q0 - r0 + 1 : q1 - r0 + 1, p0 - c0 + 1 : p1 - c0 + 1] = grid.logodds[q0:q1, p0:p1] > logodds_of(
        grid.cfg.occupied_probability
    )
    rows, cols = np.nonzero(occ[1:-1, 1:-1])
    sight = float(np.max(np.abs(np.arctan2(scan_y, scan_x))))
    # Only cells whose square may hold a point outside the view within reach go on: the points (mean
    # returns, or a square's point nearest PICO) lie in their squares. Most of the window lies in
    # view, and its cells' points and ends were most of the cost.
    # Only an end's point may lie past its square; with every set "off" the squares are exact.
    pad = end_reach if any(ends != "off" for ends in each) else 0.0
    rows, cols = _maybe_behind(grid, rows, cols, (r0, c0), odom=odom, sight=sight, reach=reach, pad=pad)
    if rows.size == 0:
        return [empty for _ in each]
    pts = grid.wall_points((rows + r0) * nx + cols + c0)
    out = []
    for ends in each:
        at = pts
        if ends != "off":
            at = _nearest_at_ends(
                grid,
                occ,
                (rows, cols),
                (r0, c0),
                pts,
                odom=odom,
                unseen=ends == "unseen",
                end_reach=end_reach,
            )
        out.append(_outside_view(at, odom, sight, reach, body))
    return out


def _maybe_behind(
    grid: OccupancyGrid,
    rows: IntArray,
    cols: IntArray,
    corner: tuple[int, int],
    *,
    odom: Odometry,
    sight: float,
    reach: float,
    pad: float,
) -> tuple[IntArray, IntArray]:
    """The cells (rows, cols of the window whose first cell is the grid's ``corner``) whose square,
    grown by ``pad``, may hold a point within ``reach`` of PICO and more than ``sight`` off its
    heading: the centre within reach plus half the grown square's diagonal, and off the heading by
    more than sight less the angle that half diagonal spans (every cell PICO's centre is that near)."""
    r, (ox, oy) = grid.resolution, grid.origin
    dx = ox + r * (cols + corner[1] + 0.5) - odom.x
    dy = oy + r * (rows + corner[0] + 0.5) - odom.y
    half = (0.5 * r + pad) * math.sqrt(2.0)
    d = np.hypot(dx, dy)
    c, s = math.cos(odom.a), math.sin(odom.a)
    off = np.abs(np.arctan2(-s * dx + c * dy, c * dx + s * dy))  # the robot frame's bearing
    spread = np.arcsin(half / np.maximum(d, half))
    keep = (d <= reach + half) & ((d <= half) | (off > sight - spread))
    return rows[keep], cols[keep]


def _outside_view(
    pts: FloatArray, odom: Odometry, sight: float, reach: float, body: tuple[float, float]
) -> tuple[FloatArray, FloatArray]:
    """``pts`` (map frame) in the robot frame, those within ``reach`` and more than ``sight`` rad
    off the heading (outside the laser's view) alone, and none inside the ``body`` rectangle (half
    length, half width about the centre)."""
    dx, dy = pts[:, 0] - odom.x, pts[:, 1] - odom.y
    c, s = math.cos(odom.a), math.sin(odom.a)
    x, y = c * dx + s * dy, -s * dx + c * dy
    keep = (np.hypot(x, y) <= reach) & (np.abs(np.arctan2(y, x)) > sight)
    keep &= (np.abs(x) >= body[0]) | (np.abs(y) >= body[1])
    return x[keep], y[keep]


def _open_sides(occ: BoolArray, rows: IntArray, cols: IntArray) -> BoolArray:
    """Per occupied cell (rows, cols of ``occ`` less its one-cell border), (N, 4): whether it has no
    occupied neighbour (of the three on that side) to its west, east, south and north."""
    r, c = rows + 1, cols + 1

    def side(dr: tuple[int, ...], dc: tuple[int, ...]) -> BoolArray:
        hit: BoolArray = np.zeros(rows.shape, dtype=np.bool_)
        for a, b in zip(dr, dc, strict=True):
            hit |= occ[r + a, c + b]
        return hit

    sides = (
        side((-1, 0, 1), (-1, -1, -1)),
        side((-1, 0, 1), (1, 1, 1)),
        side((-1, -1, -1), (-1, 0, 1)),
        side((1, 1, 1), (-1, 0, 1)),
    )
    opened: BoolArray = ~np.column_stack(sides)
    return opened


def _ends(opened: BoolArray) -> BoolArray:
    """Which cells, by their open sides (``_open_sides``), are no wall's middle: no occupied
    neighbour on both of two opposite sides, along x or along y. A straight wall's end, a convex
    corner or a lone cell: where the wall's true outline may reach past the returns the map kept."""
    ends: BoolArray = opened[:, 0] | opened[:, 1]
    ends &= opened[:, 2] | opened[:, 3]
    return ends


def _nearest_at_ends(
    grid: OccupancyGrid,
    occ: BoolArray,
    cells: tuple[IntArray, IntArray],
    corner: tuple[int, int],
    pts: FloatArray,
    *,
    odom: Odometry,
    unseen: bool,
    end_reach: float,
) -> FloatArray:
    """``pts`` (map frame, one per cell (rows, cols) of the window whose first cell is the grid's row
    and column ``corner``) with each end cell's (``_ends``) replaced by its square's point nearest PICO,
    the square grown by ``end_reach`` on each side with no occupied neighbour (the wall may run on
    into a cell the map has not marked); with ``unseen``, by that of the part of the grown square
    ``_unseen_bounds`` leaves."""
    rows, cols = cells
    r0, c0 = corner
    opened = _open_sides(occ, rows, cols)
    ends = _ends(opened)
    if not ends.any():
        return pts
    r = grid.resolution
    ox, oy = grid.origin
    x0, y0 = ox + r * (cols[ends] + c0), oy + r * (rows[ends] + r0)
    grow = end_reach * opened[ends]
    lo = np.column_stack((x0 - grow[:, 0], y0 - grow[:, 2]))
    hi = np.column_stack((x0 + r + grow[:, 1], y0 + r + grow[:, 3]))
    if unseen:
        flat = (rows[ends] + r0) * grid.shape[1] + cols[ends] + c0
        lo, hi = _unseen_bounds(grid.hit_scans.reshape(-1, QUADRANTS)[flat], pts[ends], lo, hi)
    out = pts.copy()
    out[ends, 0] = np.clip(odom.x, lo[:, 0], hi[:, 0])
    out[ends, 1] = np.clip(odom.y, lo[:, 1], hi[:, 1])
    return out


def _unseen_bounds(
    scans: npt.NDArray[np.uint16], mean: FloatArray, lo: FloatArray, hi: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """The cells' squares (``lo``, ``hi``: (W, 2) corners, map frame) cut at their mean returns
    ``mean`` along each axis on which every return came from one side (``scans``: the cells'
    ``hit_scans`` rows, by the quadrant of the beam's direction, ``grid.quadrant``): beams all going
    +x met the material's face turned to -x, so it lies at x >= their mean, and the square's part
    in front of it is free, seen through. A wall seen from one side keeps its seen face; its
    unseen face and its end may lie anywhere in the rest of the square (86)."""
    lo, hi = lo.copy(), hi.copy()
    seen = scans > 0
    # quadrant = 2 (dx > 0) + (dy > 0): axis 0 (x) splits {2, 3} from {0, 1}, axis 1 (y) {1, 3} from {0, 2}
    for axis, plus in ((0, (2, 3)), (1, (1, 3))):
        minus = tuple(q for q in range(QUADRANTS) if q not in plus)
        up = seen[:, plus].any(axis=1)
        down = seen[:, minus].any(axis=1)
        lo[:, axis] = np.where(up & ~down, np.maximum(lo[:, axis], mean[:, axis]), lo[:, axis])
        hi[:, axis] = np.where(down & ~up, np.minimum(hi[:, axis], mean[:, axis]), hi[:, axis])
    return lo, hi


def scan_and_walls_behind(
    grid: OccupancyGrid,
    view_x: FloatArray,
    view_y: FloatArray,
    odom: Odometry,
    reach: float,
    *,
    ends: Ends,
    end_reach: float = 0.0,
    body: tuple[float, float] = (0.0, 0.0),
) -> tuple[FloatArray, FloatArray]:
    """The live scan's points and, after them, the map's walls behind PICO (robot frame), none inside
    ``body`` (``behind``): what the follower and the run-out's guard keep their margin from."""
    return scan_and_walls_behind_each(
        grid, view_x, view_y, odom, reach, each=(ends,), end_reach=end_reach, body=body
    )[0]


def scan_and_walls_behind_each(
    grid: OccupancyGrid,
    view_x: FloatArray,
    view_y: FloatArray,
    odom: Odometry,
    reach: float,
    *,
    each: tuple[Ends, ...],
    end_reach: float = 0.0,
    body: tuple[float, float] = (0.0, 0.0),
) -> list[tuple[FloatArray, FloatArray]]:
    """``scan_and_walls_behind`` for each of the ``ends`` in ``each`` (``behind_each``)."""
    return [
        (np.concatenate((view_x, bx)), np.concatenate((view_y, by)))
        for bx, by in behind_each(
            grid, view_x, view_y, odom, reach, each=each, end_reach=end_reach, body=body
        )
    ]
