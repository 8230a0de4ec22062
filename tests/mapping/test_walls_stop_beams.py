"""``occupancy.walls_stop_beams``: wild readings past a mapped wall clear nothing behind it, a wall gone still clears."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pico.mapping.grid import OccupancyGrid
from pico.types import Pose2D
from sim.config import default_sim_run_config
from tests.mapping.scenes import laser
from tests.sim.sim_builders import make_world, room_walls

CFG = default_sim_run_config()
ROOM = room_walls(2.0, 1.5)
# A wall across the whole room at x = -1: the part x > -1 is never seen from the views at x = -1.6.
# The grid grows in 2 m chunks from the returns, so it holds [-2, 0] behind the wall too.
DIVIDER = np.array([[-1.0, -1.55, -1.0, 1.55, 0.05]])
VIEWS = [Pose2D(-1.6, y, a) for y in (-0.9, 0.0, 0.9) for a in (0.0, math.pi / 4, -math.pi / 4)]


def grid_of(stop: bool) -> OccupancyGrid:
    return OccupancyGrid(dataclasses.replace(CFG.occupancy, walls_stop_beams=stop))


def scan_into(grid: OccupancyGrid, walls: np.ndarray, rounds: int, seed: int, outlier: float) -> None:
    las = laser(make_world(walls), CFG.sim.laser, seed=seed, outlier=outlier)
    for _ in range(rounds):
        for pose in VIEWS:
            grid.integrate(las.scan(pose, 0.0), pose)


def free_in(grid: OccupancyGrid, x0: float, x1: float) -> int:
    """Free cells with x0 < x < x1, |y| < 1.4."""
    ox, oy = grid.origin
    r = grid.resolution
    ny, nx = grid.shape
    xs = ox + (np.arange(nx) + 0.5) * r
    ys = oy + (np.arange(ny) + 0.5) * r
    region = (ys[:, None] > -1.4) & (ys[:, None] < 1.4) & (xs[None, :] > x0) & (xs[None, :] < x1)
    return int(np.count_nonzero(grid.free() & region))


def free_behind(grid: OccupancyGrid) -> int:
    """Free cells in the unseen part the grid holds, clear of the divider's own cells."""
    return free_in(grid, -0.85, -0.05)


def free_in_front(grid: OccupancyGrid) -> int:
    """Free cells in the part the views see, clear of the walls' cells."""
    return free_in(grid, -1.95, -1.1)


def test_wild_readings_through_a_mapped_wall_clear_nothing_behind_it() -> None:
    walls = np.concatenate([ROOM, DIVIDER])
    off, on = grid_of(False), grid_of(True)
    scan_into(off, walls, rounds=20, seed=4, outlier=0.03)
    scan_into(on, walls, rounds=20, seed=4, outlier=0.03)
    # Without the rule the 3% of wild readings make free ground where the laser never saw.
    assert free_behind(off) > 500
    # With it, a handful from the first scans, before the wall had its two hits.
    assert free_behind(on) < free_behind(off) / 50
    # In front of the wall the room is mapped as before.
    assert free_in_front(on) >= free_in_front(off) - 5


def test_a_wall_that_has_gone_fades_and_the_ground_behind_it_clears() -> None:
    grid = grid_of(True)
    scan_into(grid, np.concatenate([ROOM, DIVIDER]), rounds=5, seed=6, outlier=0.0)
    assert free_behind(grid) == 0
    # The divider is gone (a door opened): its cells take each beam's miss, fade, then pass the beams.
    scan_into(grid, ROOM, rounds=4, seed=7, outlier=0.0)
    assert free_behind(grid) > 300


def test_by_default_wild_readings_clear_nothing_behind_a_mapped_wall() -> None:
    """On since stop 29 (docs/bench.md, def29): set back to off, this fails."""
    shipped = OccupancyGrid(CFG.occupancy)
    scan_into(shipped, np.concatenate([ROOM, DIVIDER]), rounds=20, seed=4, outlier=0.03)
    assert free_behind(shipped) < 50
