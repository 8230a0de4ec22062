"""The explorer's pushes through a door it opened: the paths, and how long each may take.

Behind a door just opened the map still holds the door's cells for a few scans, and shows nothing
beyond until the localiser has cleared them (docs/mapping.md): a rebuild there finds no way on.
So PICO drives on a fixed way first, then chooses again. Pure geometry on the map frame.
"""

from __future__ import annotations

import math

import numpy as np

from pico.tasks.door_ring import PassRing
from pico.types import FloatArray, Odometry

_OUT_PAST = 1.0  # m driven past the opening the outside is seen through: the run-out takes over outside
# m short of the end wall where the push joins the dead end's axis: inside the shortest door's dead
# end (side walls of 0.3 m, the rules) and past the end node, so PICO is square to the door in it.
AXIS_LEAD = 0.2
# m short of the end wall of the two chords across the dead end whose middles give its axis: the
# nearer far enough from the wall that a chord 17 degrees off square meets a side wall before the
# end wall (a 1.2 m dead end), the farther inside a dead end a maze cell deep (1.0-1.35 m in the
# generated mazes; a shallower one's chord may meet no side wall, and the push keeps the node's facing),
# 0.4 m apart so a cell's error in a middle turns the axis by under 4 degrees.
DOOR_CHORDS = (0.35, 0.75)


def push_time(start: float, length: float, max_speed: float) -> float:
    """When a push of ``length`` begun at ``start`` has run out: twice the time at full speed, and a
    second to start."""
    return start + 2.0 * length / max_speed + 1.0


def straight_on(odom: Odometry, heading: float, distance: float) -> FloatArray:
    """From PICO ``distance`` along ``heading``: on through the door it faces."""
    end = (odom.x + distance * math.cos(heading), odom.y + distance * math.sin(heading))
    return np.array([[odom.x, odom.y], end])


def back_and_through(
    way: FloatArray | None,
    odom: Odometry,
    r: PassRing,
    distance: float,
    axis: tuple[tuple[float, float], float] | None = None,
) -> FloatArray:
    """Back to the door rung on the pass ``r`` (the planned ``way`` there, else straight) and
    ``distance`` on past its end wall: along the dead end's ``axis`` (its end wall's middle and
    heading, ``strategy.beyond.door_axis``) from ``AXIS_LEAD`` short of the wall, else from the
    candidate's own wall point and facing (the end node may sit off the axis)."""
    if axis is None:
        beyond = (r.wall[0] + distance * math.cos(r.facing), r.wall[1] + distance * math.sin(r.facing))
        through = np.array([beyond])
    else:
        (mx, my), a = axis
        c, s = math.cos(a), math.sin(a)
        through = np.array([(mx - AXIS_LEAD * c, my - AXIS_LEAD * s), (mx + distance * c, my + distance * s)])
    if way is not None:
        return np.vstack((way, through))
    return np.vstack(([odom.x, odom.y], [r.node], through))


def path_length(path: FloatArray) -> float:
    return float(np.hypot(*np.diff(path, axis=0).T).sum())


def towards_outside(voids: FloatArray, odom: Odometry) -> tuple[FloatArray, float, float] | None:
    """Through a door: towards the widest run of beams without a return (the outside seen), ``_OUT_PAST``
    past the run's depth (1.5 m when it has none, at most 3 m): the path, its length and the run's
    bearing off PICO's heading. None when the scan shows no such run."""
    if not len(voids):
        return None
    mid, _, _, depth = voids[int(np.argmax(voids[:, 1]))]
    reach = (1.5 if math.isnan(depth) else min(float(depth), 3.0)) + _OUT_PAST
    a = odom.a + float(mid)
    end = (odom.x + reach * math.cos(a), odom.y + reach * math.sin(a))
    return np.array([[odom.x, odom.y], end]), reach, float(mid)
