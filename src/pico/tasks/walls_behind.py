"""The map's walls around PICO that the laser cannot see: what the follower minds behind it.

The laser sees the front half; turning round a wall's end PICO swung its back corner into the end
it no longer saw. The explorer hands the follower (and the run-out's guard) these walls besides the
live scan. A pure function over the grid: no state, no clock.
"""

from __future__ import annotations

import math

import numpy as np

from pico.mapping.grid import BoolArray, IntArray, OccupancyGrid, logodds_of
from pico.types import FloatArray, Odometry


def behind(
    grid: OccupancyGrid,
    scan_x: FloatArray,
    scan_y: FloatArray,
    odom: Odometry,
    reach: float,
    *,
    end_corners: bool,
) -> tuple[FloatArray, FloatArray]:
    """The map's walls within ``reach`` of PICO outside the laser's field of view, in the robot frame:
    the follower's outline cap and turning room know what PICO passed. Turning round a wall's end,
    it swung its back corner into the end it could no longer see (gen:32: 0.024 m). Only outside
    the view: in it the live scan has the last word (an opened door is still a wall on the map).

    ``end_corners``: a wall's end cell (``_ends``) counts as its square's point nearest PICO, not its
    mean return: the map saw one face of the wall, and the end's corner on the unseen face lies up
    to a wall's thickness across (86: 0.088 m, the follower's point 3.6 cm off it)."""
    if grid.logodds.size == 0 or scan_x.size == 0:
        return np.zeros(0), np.zeros(0)
    r = grid.resolution
    ix, iy = grid.cells(np.array([odom.x]), np.array([odom.y]))
    k = math.ceil(reach / r)
    ny, nx = grid.shape
    r0, r1 = max(0, int(iy[0]) - k), min(ny, int(iy[0]) + k + 1)
    c0, c1 = max(0, int(ix[0]) - k), min(nx, int(ix[0]) + k + 1)
    if r0 >= r1 or c0 >= c1:
        return np.zeros(0), np.zeros(0)
    # The window only, and a cell more each way for the ends' neighbours (nothing past the grid's
    # edge): the whole grid's mask each tick cost more than the follower.
    q0, q1, p0, p1 = max(0, r0 - 1), min(ny, r1 + 1), max(0, c0 - 1), min(nx, c1 + 1)
    occ = np.pad(
        grid.logodds[q0:q1, p0:p1] > logodds_of(grid.cfg.occupied_probability),
        ((1 - (r0 - q0), 1 - (q1 - r1)), (1 - (c0 - p0), 1 - (p1 - c1))),
    )
    rows, cols = np.nonzero(occ[1:-1, 1:-1])
    if rows.size == 0:
        return np.zeros(0), np.zeros(0)
    pts = grid.wall_points((rows + r0) * nx + cols + c0)
    if end_corners:
        pts = _nearest_at_ends(grid, occ, (rows, cols), (r0, c0), pts, odom=odom)
    dx, dy = pts[:, 0] - odom.x, pts[:, 1] - odom.y
    c, s = math.cos(odom.a), math.sin(odom.a)
    x, y = c * dx + s * dy, -s * dx + c * dy
    sight = float(np.max(np.abs(np.arctan2(scan_y, scan_x))))
    keep = (np.hypot(x, y) <= reach) & (np.abs(np.arctan2(y, x)) > sight)
    return x[keep], y[keep]


def _ends(occ: BoolArray, rows: IntArray, cols: IntArray) -> BoolArray:
    """Which of the occupied cells (rows, cols of ``occ`` less its one-cell border) are no wall's
    middle: no occupied neighbour (of the eight) on both of two opposite sides, along x or along y.
    A straight wall's end, a convex corner or a lone cell: where the wall's true outline may reach
    past the returns the map kept."""
    r, c = rows + 1, cols + 1

    def side(dr: tuple[int, ...], dc: tuple[int, ...]) -> BoolArray:
        hit: BoolArray = np.zeros(rows.shape, dtype=np.bool_)
        for a, b in zip(dr, dc, strict=True):
            hit |= occ[r + a, c + b]
        return hit

    west, east = side((-1, 0, 1), (-1, -1, -1)), side((-1, 0, 1), (1, 1, 1))
    south, north = side((-1, -1, -1), (-1, 0, 1)), side((1, 1, 1), (-1, 0, 1))
    ends: BoolArray = ~((west & east) | (south & north))
    return ends


def _nearest_at_ends(
    grid: OccupancyGrid,
    occ: BoolArray,
    cells: tuple[IntArray, IntArray],
    corner: tuple[int, int],
    pts: FloatArray,
    *,
    odom: Odometry,
) -> FloatArray:
    """``pts`` (map frame, one per cell (rows, cols) of the window whose first cell is the grid's row
    and column ``corner``) with each end cell's (``_ends``) replaced by its square's point nearest PICO."""
    rows, cols = cells
    r0, c0 = corner
    ends = _ends(occ, rows, cols)
    if not ends.any():
        return pts
    r = grid.resolution
    ox, oy = grid.origin
    x0, y0 = ox + r * (cols[ends] + c0), oy + r * (rows[ends] + r0)
    out = pts.copy()
    out[ends, 0] = np.clip(odom.x, x0, x0 + r)
    out[ends, 1] = np.clip(odom.y, y0, y0 + r)
    return out


def scan_and_walls_behind(
    grid: OccupancyGrid,
    view_x: FloatArray,
    view_y: FloatArray,
    odom: Odometry,
    reach: float,
    *,
    end_corners: bool,
) -> tuple[FloatArray, FloatArray]:
    """The live scan's points and, after them, the map's walls behind PICO (robot frame): what the
    follower and the run-out's guard keep their margin from."""
    bx, by = behind(grid, view_x, view_y, odom, reach, end_corners=end_corners)
    return np.concatenate((view_x, bx)), np.concatenate((view_y, by))
