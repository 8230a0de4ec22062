"""The door told open by the outside seen near, after a ring: the door the watch never saw.

The rules have exactly one door, and it closes the only way out: while it is shut, no beam from
inside reaches the outside. On clean gen:10 and 49 (and likely 40: its map not printed) a ring on
the pass made for the cell beside the door's dead end opened the door before PICO had ever mapped
it (its cells were unknown, not a wall, when it opened: docs/strategy.md, shut25), so no map change
and no watched wall could tell it. PICO later drove through the open door into the exit's cell; the
graph showed that cell a dead end (past the exit a beam without a return maps nothing, so its
opening is no frontier), PICO rang there, read the wall opposite "shut", and Pledge's spells took
100-230 s with the outside 0.5 m away. What the laser did show is the outside: a run of beams
without a return whose middle ray leaves the walls' box through an opening wide enough for PICO
(``strategy.way_out.sighting``, as the way watch takes it). So, after a ring whose door would be
open, the outside seen within ``outside_reach`` on every scan for ``outside_hold`` means the door
is open and behind PICO or beside it: the explorer counts it found and heads out. The hold and the
near reach keep a scan's dropouts (the degraded profile's wild readings) from counting.
State, no IO, no clock: ``now`` comes with each call.
"""

from __future__ import annotations

import math

from pico.mapping.grid import OccupancyGrid
from pico.strategy.config import WayOutConfig
from pico.strategy.way_out import Sighting, sightings, wall_box
from pico.types import FloatArray, Odometry


class OutsideWatch:
    """Whether the live scan has shown the outside near PICO for long enough, since a ring."""

    def __init__(self, cfg: WayOutConfig, reach: float, hold: float) -> None:
        self.cfg = cfg
        self.reach = reach  # m: the outside (past the box and the opening) this near; 0: off
        self.hold = hold  # s it must be seen on every scan
        self._since: float | None = None  # when it was first seen on the scans since

    def see(
        self,
        now: float,
        grid: OccupancyGrid,
        voids: FloatArray,
        odom: Odometry,
        door_open_from: float | None,
    ) -> Sighting | None:
        """The nearest sighting of the outside on this scan (``voids``: ``way_out.void_runs``) once one
        has been seen on every scan for ``hold``; None before, and while no ring's door could be open
        (``door_open_from``: the earliest ring's request plus the door's wait)."""
        near = (
            nearest_outside(grid, voids, odom, self.cfg, self.reach)
            if self.reach > 0.0 and door_open_from is not None and now >= door_open_from
            else None
        )
        if near is None:
            self._since = None
            return None
        if self._since is None:
            self._since = now
        return near if now - self._since >= self.hold else None


def nearest_outside(
    grid: OccupancyGrid, voids: FloatArray, odom: Odometry, cfg: WayOutConfig, reach: float
) -> Sighting | None:
    """The nearest sighting of the outside on one scan (``voids``: ``way_out.void_runs``) seen from
    ``odom`` whose box edge and opening both lie within ``reach`` of PICO; None if none."""
    best: Sighting | None = None
    best_d = math.inf
    for s in sightings(grid, voids, (odom.x, odom.y), odom.a, doors=[], cfg=cfg):
        # The outside point lies out_distance past both the box's edge and the opening.
        d = math.dist((s.x, s.y), (s.out_x, s.out_y)) - cfg.out_distance
        if d <= reach and d < best_d:
            best, best_d = s, d
    return best


def in_mapped_room(grid: OccupancyGrid, voids: FloatArray, odom: Odometry, cfg: WayOutConfig) -> bool:
    """Whether the map holds PICO in a room though the laser sees nothing round it: PICO inside the
    walls' box and no run of beams without a return (``voids``) leaving it clear of mapped walls. A
    room wider than the laser's reach looks like the outside to the live scan alone."""
    if not inside_walls(grid, odom):
        return False
    return next(sightings(grid, voids, (odom.x, odom.y), odom.a, doors=[], cfg=cfg), None) is None


def inside_walls(grid: OccupancyGrid, odom: Odometry) -> bool:
    """Whether PICO stands inside the mapped walls' bounding box: the maze's own box holds it, so
    outside that one PICO is outside this one too."""
    box = wall_box(grid)
    return box is not None and box[0] <= odom.x <= box[2] and box[1] <= odom.y <= box[3]
