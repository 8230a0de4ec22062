"""The outside seen, as the last goal: once the laser has looked out through an opening and the map
holds no goal, PICO drives out through it rather than hand Pledge a spell.

Tremaux went to frontiers only, and a frontier is where free cells meet unseen ones. Past an exit a
beam maps nothing (``way_out``), so the exit is a frontier only while unseen cells border it inside
the grid: on micromouse AAMC23Maze the exit lay on the grid's own edge (a 16 m maze round a start
at its centre, the grid in 2 m blocks: its west edge at -8.0 m, the outer wall's face 2.5 cm inside
it), the corridor to it free up to the edge, no frontier there, and after 1020 s "0 frontiers"; out
of time at 1200 s with 477 m driven (docs/strategy.md, "exit33"). The outside had been in the
laser's view down that corridor.

So the explorer keeps what it has seen of the outside (``way_out.sightings``: a run of beams
without a return whose middle ray leaves the mapped walls' box clear of walls, through an opening
PICO fits), at most ``way_watch.MAX_SEEN`` as attempt 1's watch for a restart does, and when a rebuild finds no goal at all, before a spell of
Pledge, plans from where PICO is to the nearest outside point through free cells and the wedges
the laser saw through (``way_out.way_out``, as attempt 2's known way). Only then: before every
frontier, a long view past the small box of walls a big maze shows at first read as the outside,
and the micromouse sample went 2.37 -> 2.76 x the oracle. A sighting the map no longer allows
(``still_out``: a wall mapped across it, or the box grown past its outside point) is dropped, and
one driven towards ``TRIES`` times without PICO getting out is too. State, no IO, no clock.
"""

from __future__ import annotations

import math

from pico.mapping.grid import OccupancyGrid
from pico.strategy.config import PlannerConfig, WayOutConfig
from pico.strategy.way_out import Sighting, WayOut, plan_costs, sightings, still_out, wall_box, way_out
from pico.tasks.way_watch import MAX_SEEN, keep_new
from pico.types import FloatArray, Odometry

TRIES = 3  # drives towards one sighting before it is given up: a long way may outlast its push


class OutsideGoal:
    def __init__(self, cfg: WayOutConfig, planner: PlannerConfig) -> None:
        self.cfg = cfg
        self.planner = planner
        self.seen: list[Sighting] = []
        self._tries: list[int] = []

    def see(self, grid: OccupancyGrid, voids: FloatArray, odom: Odometry) -> None:
        """Take one tick's runs of no-return beams (``way_out.void_runs``) seen from ``odom``."""
        if not len(voids) or len(self.seen) >= MAX_SEEN:
            return
        added = keep_new(self.seen, sightings(grid, voids, (odom.x, odom.y), odom.a, doors=[], cfg=self.cfg))
        self._tries.extend([0] * added)

    def way(self, grid: OccupancyGrid, odom: Odometry) -> WayOut | None:
        """The way from PICO out to the nearest outside seen that the map still allows; None if none.
        Counts as a try of the sighting it leads to."""
        self._drop(grid)
        if not self.seen:
            return None
        best = way_out(
            plan_costs(grid, [], self.seen, self.planner, self.cfg), (odom.x, odom.y), self.seen, [], self.cfg
        )
        if best is None:
            return None
        end = best.waypoints[-1]
        k = min(range(len(self.seen)), key=lambda i: math.dist((self.seen[i].out_x, self.seen[i].out_y), end))
        self._tries[k] += 1
        return best

    def _drop(self, grid: OccupancyGrid) -> None:
        box = wall_box(grid)
        keep = [i for i, s in enumerate(self.seen) if self._tries[i] < TRIES and still_out(grid, s, box)]
        self.seen = [self.seen[i] for i in keep]
        self._tries = [self._tries[i] for i in keep]
