"""The push through a door rung on the pass runs along the dead end's axis, found from its side walls,
not along the heading from an end node that sits off the axis (degraded gen:34)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.beyond import door_axis
from pico.tasks.door_push import DOOR_CHORDS, back_and_through
from pico.tasks.door_ring import PassRing
from pico.types import Odometry

OCC = default_config().occupancy
TILT = math.radians(-4.0)  # the dead end's axis in the map: walls only roughly axis aligned
HALF = 0.55  # m from the axis to each side wall's face: a 1.1 m corridor
DEPTH = 1.2  # m from the dead end's mouth to its end wall (one maze cell)
END = (2.0, 1.0)  # the end wall's middle (map frame)


def dead_end(side_walls: bool = True) -> OccupancyGrid:
    """A dead end along ``TILT`` whose end wall's middle is ``END``: free inside, walls 5 cm thick."""
    grid = OccupancyGrid(OCC)
    r = grid.resolution
    n = 80
    logodds = np.zeros((n, n), dtype=np.float32)  # 4 m square from (0, -1)
    cx = (np.arange(n) + 0.5) * r
    cy = -1.0 + (np.arange(n) + 0.5) * r
    x, y = np.meshgrid(cx, cy)
    c, s = math.cos(TILT), math.sin(TILT)
    u = (x - END[0]) * c + (y - END[1]) * s  # along the axis, 0 at the end wall's face
    v = -(x - END[0]) * s + (y - END[1]) * c  # across it
    inside = (u > -DEPTH) & (u < 0.0)
    logodds[inside & (np.abs(v) < HALF)] = OCC.logodds_min
    if side_walls:
        logodds[inside & (np.abs(v) >= HALF) & (np.abs(v) < HALF + 0.05)] = OCC.logodds_max
    logodds[(u >= 0.0) & (u < 0.05) & (np.abs(v) < HALF + 0.05)] = OCC.logodds_max  # the end wall
    grid.replace((0, -20), logodds)
    return grid


def off_axis_ring() -> PassRing:
    """The candidate as a ring on the pass saw it (degraded gen:34): its end node 0.15 m off the axis,
    turned towards a corner, and the end wall's point found out from there 0.3 m off the middle,
    18 degrees off square."""
    c, s = math.cos(TILT), math.sin(TILT)
    node = (END[0] - 0.45 * c - 0.15 * s, END[1] - 0.45 * s + 0.15 * c)
    wall = (END[0] - 0.3 * s, END[1] + 0.3 * c)
    facing = math.atan2(wall[1] - node[1], wall[0] - node[0])
    assert abs(math.degrees(facing - TILT)) > 15.0
    return PassRing(node, wall, facing, token=1, since=0.0)


def test_the_axis_and_the_middle_of_the_end_wall_come_from_the_side_walls() -> None:
    r = off_axis_ring()
    found = door_axis(dead_end(), r.wall, r.facing, DOOR_CHORDS)
    assert found is not None
    (mx, my), axis = found
    assert math.hypot(mx - END[0], my - END[1]) < 0.04
    assert abs(math.degrees(axis - TILT)) < 4.0


def across_axis(p: tuple[float, float]) -> float:
    """How far ``p`` lies from the dead end's axis line."""
    return abs(-(p[0] - END[0]) * math.sin(TILT) + (p[1] - END[1]) * math.cos(TILT))


@pytest.mark.parametrize("with_axis", [True, False], ids=["along the axis", "the node's facing"])
def test_the_push_through_the_door_keeps_to_the_axis_where_the_nodes_facing_runs_into_a_wall(
    with_axis: bool,
) -> None:
    # Past the door the exit cell's side walls go on from the dead end's: 2 m on along the node's
    # facing ends 0.85 m off the axis, through the wall; along the axis it stays in the middle.
    r = off_axis_ring()
    axis = door_axis(dead_end(), r.wall, r.facing, DOOR_CHORDS)
    odom = Odometry(1.0, 1.0, 0.0, 0.0)
    path = back_and_through(None, odom, r, 2.0, axis if with_axis else None)
    beyond = (float(path[-1, 0]), float(path[-1, 1]))
    if with_axis:
        assert across_axis(beyond) < 0.15  # inside a corridor's middle, PICO's 0.2 m half-width clear
    else:
        assert across_axis(beyond) > HALF  # the old way: into the side wall


def test_no_side_walls_in_reach_no_axis() -> None:
    r = off_axis_ring()
    assert door_axis(dead_end(side_walls=False), r.wall, r.facing, DOOR_CHORDS) is None
