"""Whether a way out is known, on a small synthetic grid: known, not known, only through the door."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.way_out import DoorNote, Sighting, plan_costs, sighting, void_runs, wall_box, way_out

CFG = default_config()
WAY, PLANNER = CFG.strategy.way_out, CFG.strategy.planner
R = CFG.occupancy.resolution
START = (1.0, 1.0)


def corridor(end: str) -> OccupancyGrid:
    """A corridor 1.2 m wide from x = 0.5 to 3.5 m (walls' inner faces at y = 0.45 and 1.55), closed
    on the left; its right end ``open`` (the exit, the unseen beyond), ``wall`` or ``door`` (a door
    mapped shut: a wall on the grid)."""
    lo = CFG.occupancy
    logodds = np.zeros((40, 90), dtype=np.float32)
    logodds[8:33, 10:71] = lo.logodds_min
    logodds[8, 10:71] = logodds[32, 10:71] = lo.logodds_max
    logodds[8:33, 10] = lo.logodds_max
    if end in ("wall", "door"):
        logodds[8:33, 70] = lo.logodds_max
    grid = OccupancyGrid(lo)
    grid.replace((0, 0), logodds)
    return grid


DOOR = DoorNote(3.0, 1.0, 0.0, 3.525, 1.0)  # rung from 0.5 m before the right end, facing it
# The laser at START sees nothing 12 degrees either side of the corridor's axis: the far end's
# corners bound the run, 1.1 m apart, 2.55 m ahead.
RUN = (0.0, math.radians(12.0), 1.1, 2.55)


def test_a_way_out_is_known_through_the_opening_the_laser_saw_nothing_through() -> None:
    grid = corridor("open")
    box = wall_box(grid)
    assert box is not None
    seen = sighting(grid, box, START, 0.0, RUN, doors=[], cfg=WAY)
    assert seen is not None
    assert seen.out_x == pytest.approx(3.55 + WAY.out_distance, abs=0.01)  # past the box and the opening
    way = way_out(plan_costs(grid, [], [seen], PLANNER, WAY), START, [seen], [], WAY)
    assert way is not None
    assert way.waypoints[-1] == pytest.approx([seen.out_x, seen.out_y])
    assert way.length == pytest.approx(seen.out_x - START[0], abs=0.05)  # straight out along the middle
    assert way.doors == () and way.cost == pytest.approx(way.length)


def test_no_way_out_is_known_without_seeing_the_outside_through_an_opening_wide_enough() -> None:
    closed = corridor("wall")
    box = wall_box(closed)
    assert box is not None
    # Beams through a mapped wall (dropouts) show no outside; nor does a slit PICO does not fit.
    assert sighting(closed, box, START, 0.0, RUN, doors=[], cfg=WAY) is None
    open_end = corridor("open")
    narrow = (0.0, math.radians(3.0), 0.3, 2.55)
    assert sighting(open_end, box, START, 0.0, narrow, doors=[], cfg=WAY) is None
    # No sighting, no way, however open the map; a sighting the map since walled off is no way either.
    assert way_out(plan_costs(open_end, [], [], PLANNER, WAY), START, [], [], WAY) is None
    old = Sighting(1.0, 1.0, 4.35, 1.0, math.radians(12.0))
    assert way_out(plan_costs(closed, [], [old], PLANNER, WAY), START, [old], [], WAY) is None


def test_a_way_only_through_the_door_needs_the_door_seen_open_and_costs_its_ring() -> None:
    grid = corridor("door")
    box = wall_box(grid)
    assert box is not None
    assert sighting(grid, box, START, 0.0, RUN, doors=[], cfg=WAY) is None  # the door as a wall
    seen = sighting(grid, box, START, 0.0, RUN, doors=[DOOR], cfg=WAY)  # seen through it, open
    assert seen is not None
    assert way_out(plan_costs(grid, [], [seen], PLANNER, WAY), START, [seen], [], WAY) is None
    way = way_out(plan_costs(grid, [DOOR], [seen], PLANNER, WAY), START, [seen], [DOOR], WAY)
    assert way is not None
    assert way.doors == (0,)
    assert way.cost == pytest.approx(way.length + WAY.ring_cost)


def test_no_void_run_is_an_empty_table_of_four_columns() -> None:
    angles = np.radians(np.arange(-30.0, 31.0, 1.0))
    valid = np.ones(angles.size, dtype=bool)
    valid[3:5] = False  # a dropout only
    runs = void_runs(valid, angles, np.full(angles.size, 2.0), WAY.min_beams)
    assert runs.shape == (0, 4) and runs.dtype == np.float64


def test_void_runs_are_the_runs_of_beams_without_a_return_and_the_opening_between_their_bounds() -> None:
    angles = np.radians(np.arange(-30.0, 31.0, 1.0))
    valid = np.ones(angles.size, dtype=bool)
    valid[25:36] = False  # -5 .. +5 degrees: a run of 11
    valid[3:5] = False  # a pair: a dropout
    ranges = np.full(angles.size, 2.0)
    runs = void_runs(valid, angles, ranges, WAY.min_beams)
    assert runs.shape == (1, 4)
    middle, half, width, depth = runs[0]
    assert middle == pytest.approx(0.0, abs=1e-9) and half == pytest.approx(math.radians(5.0))
    assert width == pytest.approx(2 * 2.0 * math.sin(math.radians(6.0)))  # between the returns at +-6
    assert depth == pytest.approx(2.0 * math.cos(math.radians(6.0)))
