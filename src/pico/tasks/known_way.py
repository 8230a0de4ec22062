"""Attempt 2: drive the known way out of a loaded map, ring where it crosses the door, get out.

What ``--strategy tremaux`` runs when the map it starts from holds a way out
(``WayNotes.knows_a_way``: attempt 1 saw the outside and ended with a
restart). Per control tick, in the map frame the loaded map fixes (PICO
starts at the start pose, the localiser matches against the loaded grid
from the first scan):

- at the first tick, the shortest way with clearance from where PICO stands
  to the outside (``strategy.way_out``) on the map alone: the localiser
  cleared the door attempt 1 saw open, so the map holds its gap, where the
  door is; a note says where attempt 1 believed it was, and a ring on the
  pass can credit the wrong candidate (gen:26: 2.6 m off, its box a way
  through a wall). Only when the map alone has no way, the noted doors'
  boxes are made passable;
- each leg driven by the holonomic follower at the limits, corners at
  ``way_out.corner_speed``; a leg ends at the stand of the next door the
  way crosses, or outside;
- where every corner of PICO's outline first comes within ``ring_reach`` of
  the noted door's centre (the explorer's test; a way coming in at a slant
  is farther from the door than its length along the way says, gen:3), and
  at the latest ``ring_distance`` along the way before it enters the door's
  box: stand still, ring, and drive on towards the door while it opens
  (5 s), so the wait overlaps the last metre; the door counts open when the laser sees the lane free
  past it or PICO is through (``tasks.door_wait`` at most; then it rings
  once more from where it stands, at the leaf, and then it is blocked);
- held still ``stall_time`` by the follower: the way is planned again from
  there (twice at most);
- a return on the way ahead where the map had free, before any ring, a
  door noted farther on or not: the world changes between attempts only by
  its door, closed again on the restart, so attempt 1 saw through this door
  open (it rang within 1.3 m of it at another candidate, gen:40) without
  noting it, or noted it at that other candidate (gen:29: 1 m past). PICO
  drives on to ``ring_distance`` before the blocking face and rings there,
  as at a door noted, if it has not rung yet (the rules' one door; the
  door not opening: as below);
- blocked (a return on the way ahead once that ring is spent, the follower
  held still after that, the progress watchdog, the door not opening, no
  way planned): the explorer takes over from there, on the same map; so it does at the end of the way, where its
  exit watch and run-out finish the attempt.

State, no IO, no clock: ``now`` comes with each tick.
"""

from __future__ import annotations

import enum
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pico.intent import HALT, ActuationFeedback, Drive, Intent, RingBell
from pico.mapping.grid import OccupancyGrid
from pico.skills.follow import FollowParams, follow, point_at, points_at, progress
from pico.strategy.config import PlannerConfig, WayOutConfig
from pico.strategy.way_out import DoorNote, door_crossing, plan_costs, way_out
from pico.tasks.door_ring import in_ring_reach
from pico.tasks.explore import Explorer
from pico.tasks.manager import DoorParams, Sight
from pico.types import FloatArray, Odometry
from pico.way_notes import WayNotes

log = logging.getLogger("pico.tasks.known_way")

_FACE_TOLERANCE = 0.05  # rad: facing the door this well is facing it (as the explorer)
_STILL = 0.02  # m/s and rad/s: a command below both holds PICO still
_REPLANS = 2  # times the way is planned again from where the follower got wedged, before exploring
_SEEN_PAST = 0.5  # m: the lane ahead free this far past the door means it is open (the leaf is 5 cm)


@dataclass(frozen=True, slots=True)
class KnownWayParams:
    way: WayOutConfig
    planner: PlannerConfig
    follow: FollowParams  # the explorer's, with the known way's corner speed
    door: DoorParams
    max_turn_rate: float  # rad/s
    ring_reach: float  # m: every corner of the outline this near the door's centre rings


class Phase(enum.Enum):
    DRIVE = "drive"  # along the way (to where it rings, or out)
    RING = "ring"  # ringing (the actuator stands PICO still first)
    THROUGH = "through"  # on along the way while the door opens
    EXPLORE = "explore"  # the explorer drives: the way is done or blocked


class KnownWay:
    """Attempt 2's task: the known way out, the explorer behind it."""

    def __init__(
        self,
        p: KnownWayParams,
        notes: WayNotes,
        grid: Callable[[], OccupancyGrid],
        explorer: Callable[[], Explorer],
    ) -> None:
        self.p = p
        self.notes = notes
        self._grid = grid
        self._make_explorer = explorer
        self._explorer: Explorer | None = None
        self.phase = Phase.DRIVE
        self.outcome_done = False
        self.restart_wanted = False
        self.rings = 0
        self._leg: FloatArray | None = None
        self._rest: FloatArray | None = None  # the way past the ring point
        # A door (noted, or guessed where the way is shut) lies on the way, not yet open.
        self._door_ahead = False
        self._door_at = 0.0  # m along the leg being driven (past the ring point) to the door
        self._door_centre: tuple[float, float] | None = None  # the noted door ahead, until rung
        self._since = 0.0
        self._moving = 0.0  # when the follower last asked for motion
        self._rang_again = False
        self._replans = 0
        self._token = 0

    @property
    def way_notes(self) -> WayNotes:
        return self.notes

    def tick(
        self, now: float, sight: Sight | None, odom: Odometry | None, feedback: ActuationFeedback
    ) -> Intent:
        if self.phase is Phase.EXPLORE:
            return self._explore(now, sight, odom, feedback)
        if sight is None or odom is None:
            return HALT
        if self._leg is None and self.phase is Phase.DRIVE and not self._plan_leg(now, odom):
            self.phase = Phase.EXPLORE  # once: a plan costs tens of ms, not one per tick
            return self._explore(now, sight, odom, feedback)
        if self.phase is Phase.RING:
            return self._ring(now, feedback)
        return self._drive(now, sight, odom, feedback)

    def request_nudge(self) -> None:
        if self._explorer is not None:
            self._explorer.request_nudge()

    def request_replan(self, until: float) -> None:
        """No progress along the known way: it is blocked; explore from here."""
        if self.phase is Phase.EXPLORE and self._explorer is not None:
            self._explorer.request_replan(until)
        elif self.phase in (Phase.DRIVE, Phase.THROUGH):
            log.info("no progress along the known way: exploring from here")
            self.phase = Phase.EXPLORE

    # -- the way ------------------------------------------------------------------------------------------

    def _plan_leg(self, now: float, odom: Odometry) -> bool:
        """The way from here: to where it comes ``ring_distance`` near its first door, then the rest;
        or all of it. False: no way."""
        seen, here, doors = list(self.notes.seen), (odom.x, odom.y), list[DoorNote]()
        way = way_out(
            plan_costs(self._grid(), doors, seen, self.p.planner, self.p.way), here, seen, doors, self.p.way
        )
        if way is None:  # the map alone has no gap where the door is: through the doors noted
            doors = list(self.notes.doors)
            costs = plan_costs(self._grid(), doors, seen, self.p.planner, self.p.way)
            way = way_out(costs, here, seen, doors, self.p.way)
        if way is None:
            log.warning("%.2f s: the loaded map holds no way out from here: exploring", now)
            return False
        if way.doors:
            self._door_ahead = True
            d = doors[way.doors[0]]
            self._door_centre = (d.x, d.y)
            self._door_at = door_crossing(way.waypoints, d, self.p.way)
            ring = max(0.0, self._door_at - self.p.way.ring_distance)  # along the way: nearer still
            self._leg, self._rest = cut(way.waypoints, 0.0, ring), cut(way.waypoints, ring, math.inf)
            self._door_at -= ring
            log.info("%.2f s: the known way: %.1f m, the door %.1f m along: ringing %.1f m before it", now,
                     way.length, ring + self._door_at, self._door_at)  # fmt: skip
        else:
            self._leg, self._door_ahead = way.waypoints, False
            log.info("%.2f s: the known way out: %.1f m", now, way.length)
        return True

    def _drive(self, now: float, sight: Sight, odom: Odometry, feedback: ActuationFeedback) -> Intent:
        leg = self._leg
        assert leg is not None
        view = sight.view
        through = self.phase is Phase.THROUGH
        if through and self._door_open(now, sight, odom, leg):
            self.phase, self._moving, through = Phase.DRIVE, now, False
        if through and now - self._since > self.p.door.wait:
            if not self._rang_again:
                # Refused, most likely: rung from a little too far. PICO has come up to the leaf since.
                log.warning("%.2f s: the door did not open: ringing again from here", now)
                self._rang_again, self._rest = True, leg
                return self._ring_now(now)
            log.warning("%.2f s: the door did not open: exploring", now)
            self.phase = Phase.EXPLORE
            return self._explore(now, sight, odom, feedback)
        # Towards the door while it opens, its leaf is on the way: no block, no stall until it is open.
        hit = None if through else blocked_at(leg, odom, view.x, view.y, self.p.way)
        if hit is not None and self.rings == 0:  # the world has one door: this is it, noted or not
            self._guess_door(now, leg, hit, odom)
            leg = self._leg
            assert leg is not None
        elif hit is not None:
            log.info("%.2f s: the known way is blocked at (%.2f, %.2f): exploring", now, odom.x, odom.y)
            self.phase = Phase.EXPLORE
            return self._explore(now, sight, odom, feedback)
        if not through and self._door_ahead and self._in_reach(odom):
            log.info("%.2f s: in reach of the door, %.1f m before it along the way: ringing", now,
                     self._door_at + progress(leg, odom.x, odom.y).to_go)  # fmt: skip
            self._ring_from(leg, odom)
            return self._ring_now(now)
        twist = follow(leg, (odom.x, odom.y, odom.a), view.x, view.y, push=view.repulsion, p=self.p.follow)
        if twist is not None:
            if through or twist.speed > _STILL or abs(twist.va) > _STILL:
                self._moving = now
            elif now - self._moving > self.p.way.stall_time and self._replans < _REPLANS:
                # The follower is wedged on this path (a sharp turn near a wall): a way from here.
                log.info("%.2f s: held still at (%.2f, %.2f): planning again", now, odom.x, odom.y)
                self._replans += 1
                self._leg, self._rest, self._door_ahead, self._moving = None, None, False, now
                self._door_centre = None  # the next plan names its own door, if any
                return HALT
            elif now - self._moving > self.p.way.stall_time:
                log.info("%.2f s: held still at (%.2f, %.2f): exploring", now, odom.x, odom.y)
                self.phase = Phase.EXPLORE
                return self._explore(now, sight, odom, feedback)
            return Drive(twist)
        if self.phase is Phase.DRIVE and self._door_ahead and self._rest is not None:
            log.info("%.2f s: %.1f m before the door: ringing", now, self._door_at)
            return self._ring_now(now)
        log.info("%.2f s: at the end of the known way: the explorer finishes", now)
        self.phase = Phase.EXPLORE
        return self._explore(now, sight, odom, feedback)

    def _in_reach(self, odom: Odometry) -> bool:
        """Whether every corner of PICO's outline is within ``ring_reach`` of the noted door ahead."""
        c, f = self._door_centre, self.p.follow
        return c is not None and in_ring_reach(odom, c, self.p.ring_reach, f.half_length, f.half_width)

    def _ring_from(self, leg: FloatArray, odom: Odometry) -> None:
        assert self._rest is not None
        self._rest, self._door_at = way_on_from(leg, self._rest, self._door_at, odom.x, odom.y)

    def _guess_door(self, now: float, leg: FloatArray, hit: float, odom: Odometry) -> None:
        """The way is blocked ``hit`` m along ``leg`` where the map had free, before any ring: the
        door, shut again (a door noted farther on was noted in the wrong place). The leg ends ``ring_distance`` before its face (a blocking return lies up to
        ``block_clearance`` past ``hit``), or here if PICO is nearer; the rest goes through it."""
        w = self.p.way
        here = progress(leg, odom.x, odom.y).along
        ring = max(here, hit + w.block_clearance - w.ring_distance)
        self._door_ahead, self._door_centre = True, None
        on = cut(leg, ring, math.inf)
        if self._rest is not None:  # the leg led to a noted door's ring: the way on goes past it
            on = np.vstack((on, self._rest[1:]))
        self._leg, self._rest = cut(leg, 0.0, ring), on
        self._door_at = hit + w.block_clearance - ring
        log.info("%.2f s: the known way is shut at (%.2f, %.2f), where the map had free: the door, "
                 "closed again; ringing %.1f m before it", now, *point_at(leg, hit), self._door_at)  # fmt: skip

    def _ring_now(self, now: float) -> Intent:
        self.phase, self._since, self._door_centre = Phase.RING, now, None
        self._token += 1
        self.rings += 1
        return RingBell(self._token)

    def _ring(self, now: float, feedback: ActuationFeedback) -> Intent:
        """Stand still and ring (the actuator stops PICO first); then on towards the door."""
        if feedback.completed_token != self._token:
            return RingBell(self._token)
        self.phase, self._since, self._leg, self._rest = Phase.THROUGH, now, self._rest, None
        self._moving = now
        return HALT

    def _door_open(self, now: float, sight: Sight, odom: Odometry, leg: FloatArray) -> bool:
        """Whether the door is seen open (the lane ahead free ``_SEEN_PAST`` beyond it) or passed."""
        along = progress(leg, odom.x, odom.y).along
        passed = along > self._door_at + self.p.door.margin
        seen = sight.view.stamp > self._since and along + sight.view.front > self._door_at + _SEEN_PAST
        if passed or seen:
            log.info("%.2f s: the door is open, %.1f s after the ring", now, now - self._since)
            self._door_ahead = False
        return passed or seen

    def _explore(
        self, now: float, sight: Sight | None, odom: Odometry | None, feedback: ActuationFeedback
    ) -> Intent:
        if self._explorer is None:
            self._explorer = self._make_explorer()
        intent = self._explorer.tick(now, sight, odom, feedback)
        self.outcome_done = self._explorer.outcome_done
        self.restart_wanted = self._explorer.restart_wanted
        return intent


def blocked_at(
    leg: FloatArray, odom: Odometry, x: FloatArray, y: FloatArray, cfg: WayOutConfig
) -> float | None:
    """Where (m along the leg, map frame) the next ``block_distance`` of it first comes within
    ``block_clearance`` of a return (robot frame): a wall where the map had free. None: clear."""
    where = progress(leg, odom.x, odom.y)
    # The way ahead lies within off + block_distance of PICO: returns beyond that and the clearance
    # cannot be near it, and most of a scan is (a tenth of the work on a 1000-beam scan).
    near = np.hypot(x, y) < where.off + cfg.block_distance + cfg.block_clearance
    x, y = x[near], y[near]
    if x.size == 0:
        return None
    s = np.arange(where.along, min(where.along + cfg.block_distance, where.along + where.to_go), 0.05)
    if s.size == 0:
        return None
    ahead = points_at(leg, s)
    c, sn = math.cos(odom.a), math.sin(odom.a)
    mx, my = odom.x + c * x - sn * y, odom.y + sn * x + c * y
    d = np.hypot(ahead[:, None, 0] - mx[None, :], ahead[:, None, 1] - my[None, :])
    near_way = (d < cfg.block_clearance).any(axis=1)
    return float(s[int(np.argmax(near_way))]) if near_way.any() else None


def way_on_from(
    leg: FloatArray, rest: FloatArray, door_at: float, x: float, y: float
) -> tuple[FloatArray, float]:
    """Ringing at (x, y), short of the end of ``leg`` (where ``rest`` begins, its door ``door_at`` m along
    it): the way on through the door from PICO's nearest point on the leg, and the door's distance along it."""
    where = progress(leg, x, y)
    return np.vstack((cut(leg, where.along, math.inf), rest[1:])), door_at + where.to_go


def cut(way: FloatArray, start: float, end: float) -> FloatArray:
    """The stretch of the polyline ``way`` between ``start`` and ``end`` m along it."""
    leg = np.diff(way, axis=0)
    at = np.concatenate(([0.0], np.cumsum(np.hypot(leg[:, 0], leg[:, 1]))))
    end = min(end, float(at[-1]))
    inner = way[(at > start) & (at < end)]
    out: FloatArray = np.vstack((point_at(way, start), inner, point_at(way, end)))
    return out
