"""The door told open by the outside seen near after a ring (``tasks.outside_seen``), on a synthetic
corridor whose right end opens to the unseen: told only after a ring's door would be open, only
when seen on every scan for the hold, only near, never through a mapped wall."""

from __future__ import annotations

import math
from types import SimpleNamespace
from typing import cast

import numpy as np

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.pledge import Pledge
from pico.tasks.explore import Explorer
from pico.tasks.explore_mode import Mode
from pico.tasks.finish import RunOut
from pico.tasks.manager import Sight, TaskManager
from pico.tasks.outside_seen import OutsideWatch, in_mapped_room
from pico.tasks.params import explore_params, manager_params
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


def test_the_explorer_told_so_counts_the_door_found_and_drives_out_towards_the_outside() -> None:
    """gen:10, 40, 49: past a door opened out of view, in the exit's cell the graph shows a dead end."""
    grid = corridor(True)
    e = Explorer(
        explore_params(CFG), lambda: grid, lambda: False, lambda: TaskManager(Pledge(), manager_params(CFG))
    )
    outside = cast(Sight, SimpleNamespace(voids=RUN_NEAR))  # the explorer reads only the void runs here
    hold, wait = CFG.strategy.explore.outside_hold, CFG.tasks.door_wait
    e._rang(10.0)  # a ring's request at 10 s: its door, if one, is open from 10 s + the wait
    assert not e._outside_seen(10.0 + wait - 0.1, outside, NEAR)
    ticks = [10.0 + wait + 0.05 * k for k in range(round(hold / 0.05) + 1)]
    assert not any(e._outside_seen(t, outside, NEAR) for t in ticks[:-1])
    assert e._outside_seen(ticks[-1], outside, NEAR)
    assert e.door_found and e.mode is Mode.PUSH and not e.rung_on_pass.unconfirmed
    assert e._push is not None and e._push[-1][0] > 3.55  # straight out, past the walls' box


def test_the_map_holds_pico_in_a_room_when_no_void_run_leaves_its_walls_clear() -> None:
    """``in_mapped_room``: inside the walls' box with every beam without a return running into a
    mapped wall, PICO is in a room; a run through the open end shows the outside; past the box it
    is out whatever the runs show."""
    assert in_mapped_room(corridor(False), RUN_NEAR, NEAR, WAY)
    assert not in_mapped_room(corridor(True), RUN_NEAR, NEAR, WAY)
    assert in_mapped_room(corridor(True), NONE, NEAR, WAY)  # nothing void: nothing says out
    assert not in_mapped_room(corridor(False), RUN_NEAR, Odometry(4.5, 1.0, 0.0, 0.0), WAY)


def test_the_run_out_ends_the_run_only_outside_the_walls_it_mapped() -> None:
    """Micromouse ``empty``: run out into a 16 m arena, the scan near its corners was empty enough
    to read out and the run ended inside the maze. Out, PICO stands past the mapped walls' box."""
    grid = corridor(False)
    empty = cast(Sight, SimpleNamespace(view=SimpleNamespace(void_fraction=1.0)))  # nothing in reach
    for at, done in ((NEAR, False), (Odometry(4.5, 1.0, 0.0, 0.0), True)):
        e = Explorer(
            explore_params(CFG),
            lambda: grid,
            lambda: False,
            lambda: TaskManager(Pledge(), manager_params(CFG)),
        )
        e.mode, e._run_out = Mode.FINISH, RunOut(0.0, CFG.tasks.finish_run_out, (at.x, at.y))  # run out
        e._finish(30.0, empty, at)
        assert e.outcome_done is done
        assert (e.mode is Mode.FINISH) is done  # inside: explores on, the watch strict
        assert e._exit.strict is not done
