"""The candidates rung on the pass (``strategy.tremaux.ring = "passing"``): watched, and looked back at.

PICO rings at a door candidate's end wall and drives on at once; the door, if it was one, opens 5 s
later. Until a candidate is seen open or shut the live scan watches its end wall (``door_watch``
turns the laser back to it while PICO drives on); with no goal left PICO drives back to the one it
can tell soonest and looks, and (``look_overdue``) so it does at once for one whose watch ran out
without a verdict. The dead ends a ring may have opened besides its candidate (``tasks.door_beside``)
are kept the same way (with ``beside_look`` also looked into at once when the way there is short).
Where the way on would take the end wall out of view before the door could open (``watch_holds``),
the explorer has PICO stand and look at once (``watch_standing``). What a door seen open means for
the way on (back to it and through) is the explorer's. State, no IO, no clock: ``now`` comes with each call.
"""

from __future__ import annotations

import logging
import math

from pico.mapping.grid import BoolArray, OccupancyGrid, segment_clear
from pico.skills.follow import point_at
from pico.tasks.door_ring import PassRing, door_seen_open
from pico.tasks.explore_params import ExploreParams
from pico.tasks.manager import Sight
from pico.types import FloatArray, Odometry, Twist, wrap_angle

log = logging.getLogger("pico.tasks.explore")

_LOOK_TIME = 2.0  # s PICO looks at a candidate rung on the pass at the least: turning to it takes 1-2 s
_IN_FRONT = 0.0  # cos of the widest angle off the candidate's axis it may be seen open from: its line
# cos of the widest angle off that axis it may be seen shut from: farther off, the beams towards the end
# wall's middle graze the dead end's side wall beside it and end as near as a shut door would (degraded
# gen:34, turn_check "both": the door opened 5 s after a ring, and its end wall's mapped middle, 0.28 m
# off the door's centre, read shut from 77 degrees off the axis; the run ran out of time)
_SHUT_FRONT = 0.5


class PassWatch:
    """The candidates rung on the pass, neither seen open nor seen shut since the door would have opened,
    and the one PICO drives back to or stands looking at."""

    def __init__(self, p: ExploreParams) -> None:
        self.p = p
        self.unconfirmed: list[PassRing] = []
        self.look: PassRing | None = None
        self.look_until = -math.inf
        self.beside: list[
            PassRing
        ] = []  # dead ends the ring may have opened besides its candidate, not yet looked at

    def rung(self, r: PassRing, beside: bool = False) -> None:
        """``r`` rung; ``beside``: a dead end a ring may have opened besides its candidate
        (``tasks.door_beside``), watched as a candidate is and looked into when the way there is short
        (``beside_due``)."""
        self.unconfirmed.append(r)
        if beside:
            self.beside.append(r)

    def beside_due(self) -> list[PassRing]:
        """The dead ends beside a ring not yet told open or shut, nor looked into or given up."""
        self.beside = [r for r in self.beside if r in self.unconfirmed]
        return self.beside

    def skip_beside(self) -> None:
        """The way to look into them is long: they are only watched, and looked at with no goal left."""
        self.beside = []

    def forget(self) -> None:
        """The door is found: no candidate is watched or looked at any more."""
        self.unconfirmed, self.look, self.beside = [], None, []

    def face(self, now: float, odom: Odometry) -> float | None:
        """The heading that keeps the laser on the earliest watched candidate's end wall (its door opens
        first) for ``door_watch`` after its ring, while PICO drives on; None when none is watched."""
        watched = [r for r in self.unconfirmed if now - r.since <= self.p.explore.door_watch]
        if not watched:
            return None
        wall = watched[0].wall
        return math.atan2(wall[1] - odom.y, wall[0] - odom.x)

    def seen_open(self, now: float, sight: Sight, odom: Odometry) -> PassRing | None:
        """The candidate the live scan sees through from in front (``in_front``), if any. One seen shut
        ``tasks.door_wait`` after its request was no door, and is watched no more."""
        pts, wait = sight.points, self.p.door.wait
        stamp, beams = pts.stamp, (pts.angles, pts.no_return)
        still: list[PassRing] = []
        for r in self.unconfirmed:
            seen = door_seen_open(pts.local, odom, r.wall, beams) if stamp > r.since else None
            if seen is True and in_front(r, odom):
                return r
            if seen is False and stamp >= r.since + wait and in_front(r, odom, _SHUT_FRONT):
                log.info("%.2f s: the candidate rung at %.1f s is shut: no door", now, r.since)
                continue
            still.append(r)
        self.unconfirmed = still
        return None

    def overdue(self, now: float) -> list[PassRing]:
        """The candidates watched their whole ``door_watch`` and seen neither open nor shut: the door, if
        one of them was it, opened out of the laser's view while PICO drove on."""
        return [r for r in self.unconfirmed if now - r.since > self.p.explore.door_watch]

    def soonest(self, now: float, odom: Odometry, among: list[PassRing] | None = None) -> PassRing | None:
        """The candidate (of ``among``, else of all not confirmed but the dead ends beside a ring) that
        can be told soonest, the drive there or the wait until its door would be open, taken as the one
        to look at (None when none is left). A dead end beside a ring is a guess, not a candidate: in a
        maze without a door a look back at it has no bound on its way (the micromouse sample's
        portugal-2019-qualifier: 90 s for one, then out of time), so it is only watched, or looked into
        at once with ``beside_look``."""
        left = [r for r in self.unconfirmed if not r.beside] if among is None else among
        if not left:
            return None
        wait, speed = self.p.door.wait, self.p.follow.max_speed
        self.look = min(
            left,
            key=lambda r: max(math.dist(r.node, (odom.x, odom.y)) / speed, r.since + wait - now),
        )
        return self.look

    def begin_look(self, now: float) -> None:
        assert self.look is not None
        self.look_until = max(now + _LOOK_TIME, self.look.since + self.p.door.wait + 0.5)

    def looking(self, now: float, odom: Odometry) -> Twist | None:
        """Turn to the end wall and stand until the door would have opened; the watch says if it did.
        Then the candidate counts shut, no longer looked at (None: choose the goal again)."""
        r = self.look
        assert r is not None
        if now >= self.look_until or r not in self.unconfirmed:
            if r in self.unconfirmed:
                log.info("%.2f s: the candidate rung at %.1f s was not seen open", now, r.since)
            self.unconfirmed = [u for u in self.unconfirmed if u is not r]
            self.look = None
            return None
        err = wrap_angle(math.atan2(r.wall[1] - odom.y, r.wall[0] - odom.x) - odom.a)
        rate = max(
            -self.p.drive.max_turn_rate, min(self.p.drive.max_turn_rate, self.p.follow.turn_gain * err)
        )
        return Twist(0.0, 0.0, rate)


def in_front(r: PassRing, odom: Odometry, cos_off: float = _IN_FRONT) -> bool:
    """Whether PICO sees the candidate's end wall from the dead end's side of the wall's line, within
    the angle off the dead end's axis whose cosine is ``cos_off`` (0: anywhere on that side).
    From beside or beyond the wall's line the beams towards its middle pass the wall's edge and run on:
    gen:26 took a wall 4.4 m off, seen from past its line, for the door open, drove through the wall
    that was there and handed 60 s to Pledge."""
    dx, dy = odom.x - r.wall[0], odom.y - r.wall[1]
    d = math.hypot(dx, dy)
    if d < 1e-6:
        return True
    return -(dx * math.cos(r.facing) + dy * math.sin(r.facing)) / d >= cos_off


def watch_holds(path: FloatArray, grid: OccupancyGrid, r: PassRing, reaches: tuple[float, ...]) -> bool:
    """Whether PICO, at each of ``reaches`` metres along the way on (``path``, from its place), still
    sees the end wall of the candidate ``r`` it just rang, as the watch needs it to for a verdict:
    from in front (``_SHUT_FRONT``) and with no mapped wall between. Round the corner out of a dead
    end it does not. The laser's field is left out: the follower holds its heading up to 1.25 rad
    off the way towards the wall (``face``), which driving straight away leaves the wall 1.89 rad
    off it, inside the laser's 2 rad (micromouse sd1p01 told a candidate shut so at 44.4 s). But
    straight away the side ``face`` turns to is a tie that the heading's noise breaks anew each
    tick, and the wall can fall out of the field (degraded gen:28 at 26 s: 122-178 degrees off):
    then the watch gives no verdict and the candidate is looked back at, as without the stand."""
    walls = grid.occupied()
    for reach in reaches:
        at = point_at(path, reach)
        if not in_front(r, Odometry(at[0], at[1], 0.0, 0.0), _SHUT_FRONT) or not in_sight(
            walls, grid, at, r.wall
        ):
            return False
    return True


def in_sight(
    walls: BoolArray, grid: OccupancyGrid, a: tuple[float, float], wall: tuple[float, float]
) -> bool:
    """No cell of ``walls`` (``grid``'s lattice) between ``a`` and a cell and a half short of ``wall``
    (the wall's own cells are walls)."""
    d = math.dist(a, wall)
    short = 1.5 * grid.resolution
    if d <= short:
        return True
    k = 1.0 - short / d
    end = (a[0] + k * (wall[0] - a[0]), a[1] + k * (wall[1] - a[1]))
    return segment_clear(walls, grid.resolution, grid.origin, a, end)
