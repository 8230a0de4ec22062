"""The map's walls around PICO that the laser cannot see: what the follower minds behind it.

The laser sees the front half; turning round a wall's end PICO swung its back corner into the end
it no longer saw. The explorer hands the follower (and the run-out's guard) these walls besides the
live scan. A pure function over the grid: no state, no clock.
"""

from __future__ import annotations

import math

import numpy as np

from pico.mapping.grid import OccupancyGrid, logodds_of
from pico.types import FloatArray, Odometry


def behind(
    grid: OccupancyGrid, scan_x: FloatArray, scan_y: FloatArray, odom: Odometry, reach: float
) -> tuple[FloatArray, FloatArray]:
    """The map's walls within ``reach`` of PICO outside the laser's field of view, in the robot frame:
    the follower's outline cap and turning room know what PICO passed. Turning round a wall's end,
    it swung its back corner into the end it could no longer see (gen:32: 0.024 m). Only outside
    the view: in it the live scan has the last word (an opened door is still a wall on the map)."""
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
    # The window only: the whole grid's mask each tick cost more than the follower.
    rows, cols = np.nonzero(grid.logodds[r0:r1, c0:c1] > logodds_of(grid.cfg.occupied_probability))
    if rows.size == 0:
        return np.zeros(0), np.zeros(0)
    pts = grid.wall_points((rows + r0) * nx + cols + c0)
    dx, dy = pts[:, 0] - odom.x, pts[:, 1] - odom.y
    c, s = math.cos(odom.a), math.sin(odom.a)
    x, y = c * dx + s * dy, -s * dx + c * dy
    sight = float(np.max(np.abs(np.arctan2(scan_y, scan_x))))
    keep = (np.hypot(x, y) <= reach) & (np.abs(np.arctan2(y, x)) > sight)
    return x[keep], y[keep]


def scan_and_walls_behind(
    grid: OccupancyGrid, view_x: FloatArray, view_y: FloatArray, odom: Odometry, reach: float
) -> tuple[FloatArray, FloatArray]:
    """The live scan's points and, after them, the map's walls behind PICO (robot frame): what the
    follower and the run-out's guard keep their margin from."""
    bx, by = behind(grid, view_x, view_y, odom, reach)
    return np.concatenate((view_x, bx)), np.concatenate((view_y, by))
