"""Attempt 1's watch for a way out (``strategy.restart = "when_known"``): what the explorer has seen
of the outside and of the door, and whether the grid now holds a way from the start to the outside.

The explorer feeds it every tick; it keeps at most ``MAX_SEEN`` sightings
of the outside, one per ``SEEN_APART`` of their outside points, and
evaluates the way (``strategy.way_out``) only when a sighting or a door
was added, so a cost map and a few plans are made a handful of times per
attempt, not per tick. State, no IO, no clock.
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import numpy as np

from pico.mapping.grid import OccupancyGrid
from pico.strategy.config import PlannerConfig, WayOutConfig
from pico.strategy.way_out import DoorNote, Sighting, WayOut, plan_costs, sightings, way_out
from pico.types import FloatArray, Odometry
from pico.way_notes import WayNotes

MAX_SEEN = 12  # sightings kept: the outside is seen through one or two exits, from a few places
SEEN_APART = 0.5  # m between the outside points of two sightings kept
DOOR_LOOK = 2.0  # m along the facing in which the door's cells are looked for on the grid
DOOR_AHEAD = 0.65  # m from PICO's centre to a door it rang at, when the grid no longer shows it: the dead end stop (0.45 m) and the half-length


class WayWatch:
    def __init__(self, cfg: WayOutConfig, planner: PlannerConfig) -> None:
        self.cfg = cfg
        self.planner = planner
        self.start: tuple[float, float] | None = None
        self.seen: list[Sighting] = []
        self.doors: list[DoorNote] = []
        self._rung: DoorNote | None = None
        self._changed = False

    def see(self, grid: OccupancyGrid, voids: FloatArray, odom: Odometry) -> None:
        """Take one tick's runs of no-return beams (``way_out.void_runs``) seen from ``odom``."""
        if self.start is None:
            self.start = (odom.x, odom.y)
        if len(self.seen) >= MAX_SEEN:
            return
        doors = self.doors if self._rung is None else [*self.doors, self._rung]
        if keep_new(self.seen, sightings(grid, voids, (odom.x, odom.y), odom.a, doors=doors, cfg=self.cfg)):
            self._changed = True

    def rang(self, grid: OccupancyGrid, stand: tuple[float, float], facing: float, front: float) -> None:
        """PICO rings from ``stand`` facing ``facing`` with ``front`` (m) free ahead: the door, if it
        opens, is the wall ahead, found on the grid now while it is mapped shut."""
        x, y = door_centre(grid, stand, facing, front)
        self._rung = DoorNote(stand[0], stand[1], facing, x, y)

    def opened(self) -> None:
        """The door rung at last opened."""
        if self._rung is not None:
            self.doors.append(self._rung)
            self._rung = None
            self._changed = True

    def known(self, grid: OccupancyGrid) -> WayOut | None:
        """The way out if one is known, evaluated only after something new was seen."""
        if not self._changed or self.start is None or not self.seen:
            return None
        self._changed = False
        costs = plan_costs(grid, self.doors, self.seen, self.planner, self.cfg)
        return way_out(costs, self.start, self.seen, self.doors, self.cfg)

    def notes(self) -> WayNotes:
        return WayNotes(tuple(self.doors), tuple(self.seen))


def keep_new(seen: list[Sighting], found: Iterable[Sighting]) -> int:
    """Add to ``seen`` each of ``found`` whose outside point lies ``SEEN_APART`` from every one kept;
    how many were added (the callers stop looking once ``MAX_SEEN`` are kept)."""
    added = 0
    for s in found:
        if all(math.dist((s.out_x, s.out_y), (o.out_x, o.out_y)) > SEEN_APART for o in seen):
            seen.append(s)
            added += 1
    return added


def door_centre(
    grid: OccupancyGrid, stand: tuple[float, float], facing: float, front: float
) -> tuple[float, float]:
    """The door's centre: the first wall cell of the grid ahead of ``stand`` along ``facing`` (the
    door as mapped while shut), else ``front`` ahead."""
    ux, uy = math.cos(facing), math.sin(facing)
    t = np.arange(0.0, DOOR_LOOK, 0.5 * grid.resolution)
    ix, iy = grid.cells(stand[0] + t * ux, stand[1] + t * uy)
    ny, nx = grid.shape
    inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
    hit = np.zeros(t.shape, dtype=bool)
    hit[inside] = grid.occupied()[iy[inside], ix[inside]]
    d = float(t[np.argmax(hit)]) if hit.any() else front
    return (stand[0] + d * ux, stand[1] + d * uy)
