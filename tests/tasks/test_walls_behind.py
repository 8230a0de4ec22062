"""The map's walls behind PICO (``tasks.walls_behind``): the cells dropped before their points are
made could hold no point the follower minds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.tasks.walls_behind import _maybe_behind, behind
from pico.types import Odometry

CFG = default_config()


@pytest.mark.parametrize("pad", [0.0, 0.05])
def test_a_cell_is_dropped_only_if_no_point_of_its_square_lies_behind_pico_within_reach(pad: float) -> None:
    """Every square's points (a 9 x 9 lattice over it grown by ``pad``, the end cells' reach, edges
    included) against the exact test that ``behind`` applies to a point, for random poses and fields
    of view: no square with a point that passes may be dropped; and most squares in view are dropped
    (the cost it saves)."""
    rng = np.random.default_rng(7)
    grid = OccupancyGrid(CFG.occupancy)
    grid.replace((-20, -20), np.zeros((40, 40), dtype=np.float32))
    r, (ox, oy) = grid.resolution, grid.origin
    rows, cols = np.divmod(np.arange(40 * 40), 40)
    u = np.linspace(-pad / r, 1.0 + pad / r, 9)
    lattice_x, lattice_y = (a.ravel() for a in np.meshgrid(u, u))
    dropped_in_view = 0
    for _ in range(20):
        x, y = rng.uniform(-0.3, 0.3, 2)
        odom = Odometry(float(x), float(y), float(rng.uniform(-math.pi, math.pi)), 0.0)
        sight, reach = rng.uniform(1.2, 2.2), rng.uniform(0.3, 0.9)
        kept_rows, kept_cols = _maybe_behind(
            grid, rows, cols, (0, 0), odom=odom, sight=sight, reach=reach, pad=pad
        )
        kept = set(zip(kept_rows.tolist(), kept_cols.tolist(), strict=True))
        c, s = math.cos(odom.a), math.sin(odom.a)
        for row, col in zip(rows.tolist(), cols.tolist(), strict=True):
            dx = ox + r * (col + lattice_x) - odom.x
            dy = oy + r * (row + lattice_y) - odom.y
            x, y = c * dx + s * dy, -s * dx + c * dy
            behind = (np.hypot(x, y) <= reach) & (np.abs(np.arctan2(y, x)) > sight)
            if behind.any():
                assert (row, col) in kept, (odom, sight, reach, row, col)
            elif (np.hypot(x, y) <= reach).all():
                dropped_in_view += (row, col) not in kept
    assert dropped_in_view > 300


def test_the_map_s_walls_inside_pico_s_outline_are_left_out_with_the_body() -> None:
    """PICO stands where the map holds the cells of a door it opened: a wall there is stale, and the
    turning room moved PICO straight away from it into the door's jamb (clean gen:13, boundary
    "reach": 0.004 m). With ``body`` those points go; the wall beyond the outline stays."""
    lo = CFG.occupancy
    logodds = np.full((40, 40), lo.logodds_min, dtype=np.float32)
    logodds[:, 19] = lo.logodds_max  # a wall along y through x = -0.025 m, under PICO's back half
    logodds[:, 14] = lo.logodds_max  # and one 0.275 m behind PICO's centre
    grid = OccupancyGrid(lo)
    grid.replace((-20, -20), logodds)
    odom = Odometry(0.02, 0.0, 0.0, 0.0)  # facing +x: both walls behind the view
    scan_x, scan_y = np.array([1.0, 0.0]), np.array([0.0, 1.0])  # a view of +-90 degrees
    x, _ = behind(grid, scan_x, scan_y, odom, 0.7, ends="off")
    assert np.isclose(x, -0.045, atol=0.02).any() and np.isclose(x, -0.29, atol=0.02).any()
    x, y = behind(grid, scan_x, scan_y, odom, 0.7, ends="off", body=(0.09, 0.19))
    assert not (np.isclose(x, -0.045, atol=0.02) & (np.abs(y) < 0.19)).any()
    assert np.isclose(x, -0.29, atol=0.02).any()
