"""The door told open by the outside seen near after a ring (``tasks.outside_seen``), on a synthetic
corridor whose right end opens to the unseen: told only after a ring's door would be open, only
when seen on every scan for the hold, only near, never through a mapped wall."""

from __future__ import annotations

import math

import numpy as np

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.tasks.outside_seen import OutsideWatch
from pico.types import FloatArray, Odometry

CFG = default_config()
WAY = CFG.strategy.way_out
REACH, HOLD = 1.5, 0.5
NEAR = Odometry(2.5, 1.0, 0.0, 0.0)  # 1.05 m before the opening, facing it
FAR = Odometry(1.0, 1.0, 0.0, 0.0)  # 2.55 m before it
# What the laser shows from NEAR and from FAR: the end's corners bound a run without a return,
# 1.1 m apart (middle angle, half width, the opening's width and distance).
RUN_NEAR: FloatArray = np.array([[0.0, math.atan2(0.55, 1.05), 1.1, 1.05]])
RUN_FAR: FloatArray = np.array([[0.0, math.atan2(0.55, 2.55), 1.1, 2.55]])
NONE: FloatArray = np.zeros((0, 4))


def corridor(open_end: bool) -> OccupancyGrid:
    """A corridor 1.2 m wide from x = 0.5 to 3.5 m (inner faces at y = 0.45 and 1.55), closed on the
    left; its right end open to the unseen (the exit) or a wall (the door mapped shut, or none)."""
    lo = CFG.occupancy
    logodds = np.zeros((40, 90), dtype=np.float32)
    logodds[8:33, 10:71] = lo.logodds_min
    logodds[8, 10:71] = logodds[32, 10:71] = lo.logodds_max
    logodds[8:33, 10] = lo.logodds_max
    if not open_end:
        logodds[8:33, 70] = lo.logodds_max
    grid = OccupancyGrid(lo)
    grid.replace((0, 0), logodds)
    return grid


def test_the_outside_seen_near_on_every_scan_for_the_hold_after_a_ring_tells_the_door_open() -> None:
    grid, w = corridor(True), OutsideWatch(WAY, REACH, HOLD)
    assert w.see(10.0, grid, RUN_NEAR, NEAR, None) is None  # no ring made: no door can be open
    assert w.see(10.0, grid, RUN_NEAR, NEAR, 12.0) is None  # the ring's door not yet open
    assert w.see(12.0, grid, RUN_NEAR, NEAR, 12.0) is None  # seen first: the hold begins
    assert w.see(12.3, grid, RUN_NEAR, NEAR, 12.0) is None
    assert w.see(12.4, grid, NONE, NEAR, 12.0) is None  # one scan without it: the hold begins again
    assert w.see(12.8, grid, RUN_NEAR, NEAR, 12.0) is None
    seen = w.see(13.3, grid, RUN_NEAR, NEAR, 12.0)
    assert seen is not None
    assert seen.out_x > 3.55 and abs(seen.out_y - 1.0) < 0.01  # out past the box, straight ahead


def test_the_outside_is_not_told_far_off_through_a_mapped_wall_or_with_the_watch_off() -> None:
    open_end, closed = corridor(True), corridor(False)
    far, wall, off = (
        OutsideWatch(WAY, REACH, HOLD),
        OutsideWatch(WAY, REACH, HOLD),
        OutsideWatch(WAY, 0.0, HOLD),
    )
    for t in np.arange(12.0, 14.0, 0.05):
        assert far.see(float(t), open_end, RUN_FAR, FAR, 12.0) is None  # 2.55 m off: farther than reach
        assert wall.see(float(t), closed, RUN_NEAR, NEAR, 12.0) is None  # dropouts through a wall
        assert off.see(float(t), open_end, RUN_NEAR, NEAR, 12.0) is None
