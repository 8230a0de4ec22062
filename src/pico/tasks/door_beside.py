"""The dead ends a ring on the pass may have opened besides the candidate it was meant for.

The rules (and ``sim/doors.py``) open any closed door with all of PICO within the bell's reach of
it, not only the one PICO meant: on gen:21, 40 and 49 the ring granted was made for the cell beside
the door's dead end, its candidate was rightly seen shut, and the door opened out of the laser's
view (the door's dead end often not yet on the map); PICO explored on for 60-170 s before it came
back. So the rings made are kept (the corners of PICO as it rang), and every dead end the graph
shows, then or later, whose end wall, taken as a segment across the dead end, lies within ``reach``
of every corner of one of them is one that ring may have opened: the explorer watches it as it
watches a candidate rung on the pass and drives to look into it when the way there is short.
State, no IO, no clock.
"""

from __future__ import annotations

import math

import numpy as np

from pico.mapping.grid import OccupancyGrid
from pico.strategy.beyond import end_wall, outward
from pico.strategy.graph import JunctionGraph, NodeKind
from pico.tasks.door_ring import PassRing, corners
from pico.types import FloatArray, Odometry


class BesideRings:
    """The rings made so far, and the dead ends already taken as possibly opened by one of them."""

    def __init__(self, reach: float, rung_radius: float) -> None:
        self.reach = reach
        self.rung_radius = rung_radius  # a dead end this near a ring's place or one taken already is that one
        self.rings: list[tuple[float, FloatArray]] = []  # when, and PICO's corners (4, 2) as it rang
        self.taken: list[tuple[float, float]] = []

    def rang(self, since: float, odom: Odometry, half_length: float, half_width: float) -> None:
        self.rings.append((since, np.array(corners(odom, half_length, half_width))))

    def opened_maybe(
        self, graph: JunctionGraph, grid: OccupancyGrid, rung_at: list[tuple[float, float]]
    ) -> list[PassRing]:
        """The dead ends of ``graph`` not rung (within ``rung_radius`` of ``rung_at``) nor taken before,
        with an end wall mapped, whose end wall's segment (the mapped face, the node's clearance either side, square to the way
        out) has every corner of PICO at one of the rings within ``reach``: each as a ring on the pass
        made at that ring's moment (watched, and looked into, as the candidate rung there is)."""
        out: list[PassRing] = []
        if not self.rings or self.reach <= 0.0:
            return out
        occupied = grid.occupied()
        for i, n in enumerate(graph.nodes):
            at = (n.x, n.y)
            if n.kind is not NodeKind.DEAD_END:
                continue
            if any(math.dist(at, p) <= self.rung_radius for p in (*rung_at, *self.taken)):
                continue
            wall = end_wall(grid, graph, i, occupied)
            if (
                wall is None
            ):  # no wall mapped at its end: no shut door either (gen:11: the start's back, unseen)
                continue
            ux, uy = outward(graph, i)
            since = [t for t, pts in self.rings if _farthest(pts, wall, (-uy, ux), n.clearance) <= self.reach]
            if since:
                self.taken.append(at)
                out.append(PassRing(at, wall, math.atan2(uy, ux), -1, since[-1], asked=True, beside=True))
        return out


def _farthest(pts: FloatArray, mid: tuple[float, float], along: tuple[float, float], half: float) -> float:
    """The largest distance of ``pts`` (K, 2) to the segment ``mid`` +- ``half`` x ``along`` (a unit vector)."""
    rel = pts - np.array(mid)
    t = np.clip(rel @ np.array(along), -half, half)
    near = np.array(mid) + t[:, None] * np.array(along)
    return float(np.hypot(*(pts - near).T).max())
