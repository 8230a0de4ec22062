"""The map's walls behind PICO (``tasks.walls_behind``): the cells dropped before their points are
made could hold no point the follower minds."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.tasks.walls_behind import _maybe_behind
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
