"""Attempt 2: drive the known way out of a loaded map, ring where it crosses the door, get out.

What ``--strategy tremaux`` runs when the map it starts from holds a way out
(``WayNotes.knows_a_way``: attempt 1 saw the outside and ended with a
restart). Per control tick, in the map frame the loaded map fixes (PICO
starts at the start pose, the localiser matches against the loaded grid
from the first scan):

- at the first tick, the shortest way with clearance from where PICO stands
  to the outside (``strategy.way_out``, the doors seen open passable);
- each leg driven by the holonomic follower at the limits, corners at
  ``way_out.corner_speed``; a leg ends at the stand of the next door the
  way crosses, or outside;
- at a door: face it, stand still, ring, and drive on as soon as the laser
  sees it open (``tasks.door_wait`` at most), then plan the rest from there;
- blocked (a return on the way ahead where the map had free, the progress
  watchdog, the door not opening, no way planned): the explorer takes over
  from there, on the same map; so it does at the end of the way, where its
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
from pico.skills.follow import FollowParams, follow, point_at, progress
from pico.strategy.config import PlannerConfig, WayOutConfig
from pico.strategy.planner import CostMap, plan
from pico.strategy.way_out import DoorNote, plan_costs, way_out
from pico.tasks.explore import Explorer
from pico.tasks.manager import DoorParams, Sight
from pico.types import FloatArray, Odometry, Twist, wrap_angle
from pico.way_notes import WayNotes

log = logging.getLogger("pico.tasks.known_way")

_FACE_TOLERANCE = 0.05  # rad: facing the door this well is facing it (as the explorer)


@dataclass(frozen=True, slots=True)
class KnownWayParams:
    way: WayOutConfig
    planner: PlannerConfig
    follow: FollowParams  # the explorer's, with the known way's corner speed and safety margin
    door: DoorParams
    max_turn_rate: float  # rad/s


class Phase(enum.Enum):
    DRIVE = "drive"  # along a leg
    FACE = "face"  # at a door's stand, turning to it
    RING = "ring"  # ringing (the actuator stands PICO still first)
    WAIT = "wait"  # for the laser to see the door open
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
        self._costs: CostMap | None = None
        self._leg: FloatArray | None = None
        self._door: int | None = None  # the door the current leg ends at
        self._rung: set[int] = set()
        self._since = 0.0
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
            return self._explore(now, sight, odom, feedback)
        if self.phase is Phase.DRIVE:
            return self._drive(now, sight, odom, feedback)
        return self._at_door(now, sight, odom, feedback)

    def request_nudge(self) -> None:
        if self._explorer is not None:
            self._explorer.request_nudge()

    def request_replan(self, until: float) -> None:
        """No progress along the known way: it is blocked; explore from here."""
        if self.phase is Phase.EXPLORE and self._explorer is not None:
            self._explorer.request_replan(until)
        elif self.phase is Phase.DRIVE:
            log.info("no progress along the known way: exploring from here")
            self.phase = Phase.EXPLORE

    # -- the way ------------------------------------------------------------------------------------------

    def _plan_leg(self, now: float, odom: Odometry) -> bool:
        """The next leg from here: to the stand of the next door not rung, or out. False: no way."""
        doors, seen = list(self.notes.doors), list(self.notes.seen)
        if self._costs is None:  # made afresh after each door: the grid now shows what lies beyond it
            self._costs = plan_costs(self._grid(), doors, seen, self.p.planner, self.p.way)
        ahead = [d for i, d in enumerate(doors) if i not in self._rung]
        way = way_out(self._costs, (odom.x, odom.y), seen, ahead, self.p.way)
        if way is None:
            log.warning("%.2f s: the loaded map holds no way out from here: exploring", now)
            return False
        if way.doors:
            index = doors.index(ahead[way.doors[0]])
            d = doors[index]
            to_door = plan(self._costs, (odom.x, odom.y), (d.stand_x, d.stand_y))
            if to_door is None:
                log.warning(
                    "%.2f s: no way to the door's stand at (%.2f, %.2f): exploring", now, d.stand_x, d.stand_y
                )
                return False
            self._leg, self._door = to_door.waypoints, index
            log.info(
                "%.2f s: the known way: %.1f m to the door, %.1f m in all", now, to_door.length, way.length
            )
        else:
            self._leg, self._door = way.waypoints, None
            log.info("%.2f s: the known way out: %.1f m", now, way.length)
        return True

    def _drive(self, now: float, sight: Sight, odom: Odometry, feedback: ActuationFeedback) -> Intent:
        leg = self._leg
        assert leg is not None
        view = sight.view
        if blocked(leg, odom, view.x, view.y, self.p.way):
            log.info("%.2f s: the known way is blocked at (%.2f, %.2f): exploring", now, odom.x, odom.y)
            self.phase = Phase.EXPLORE
            return self._explore(now, sight, odom, feedback)
        twist = follow(leg, (odom.x, odom.y, odom.a), view.x, view.y, push=view.repulsion, p=self.p.follow)
        if twist is not None:
            return Drive(twist)
        self._leg = None
        if self._door is None:
            log.info("%.2f s: at the end of the known way: the explorer finishes", now)
            self.phase = Phase.EXPLORE
            return self._explore(now, sight, odom, feedback)
        self.phase, self._since = Phase.FACE, now
        return HALT

    def _at_door(self, now: float, sight: Sight, odom: Odometry, feedback: ActuationFeedback) -> Intent:
        assert self._door is not None
        d: DoorNote = self.notes.doors[self._door]
        if self.phase is Phase.FACE:
            err = wrap_angle(d.facing - odom.a)
            if abs(err) > _FACE_TOLERANCE:
                rate = max(-self.p.max_turn_rate, min(self.p.max_turn_rate, self.p.follow.turn_gain * err))
                return Drive(Twist(0.0, 0.0, rate))
            self._token += 1
            self.phase, self._since = Phase.RING, now
            self.rings += 1
            log.info("%.2f s: at the door: ringing", now)
        if self.phase is Phase.RING:
            if feedback.completed_token != self._token:
                return RingBell(self._token)
            self.phase, self._since = Phase.WAIT, now
        if sight.view.stamp > self._since and sight.view.front >= self.p.door.open_distance:
            log.info("%.2f s: the door is open after %.1f s", now, now - self._since)
            self._rung.add(self._door)
            self.phase, self._door, self._costs = Phase.DRIVE, None, None
            return HALT
        if now - self._since < self.p.door.wait:
            return HALT
        log.warning("%.2f s: the door did not open: exploring", now)
        self.phase = Phase.EXPLORE
        return HALT

    def _explore(
        self, now: float, sight: Sight | None, odom: Odometry | None, feedback: ActuationFeedback
    ) -> Intent:
        if self._explorer is None:
            self._explorer = self._make_explorer()
        intent = self._explorer.tick(now, sight, odom, feedback)
        self.outcome_done = self._explorer.outcome_done
        self.restart_wanted = self._explorer.restart_wanted
        return intent


def blocked(leg: FloatArray, odom: Odometry, x: FloatArray, y: FloatArray, cfg: WayOutConfig) -> bool:
    """Whether a return (robot frame) lies within ``block_clearance`` of the next ``block_distance`` of
    the leg (map frame): a wall where the map had free."""
    if x.size == 0:
        return False
    where = progress(leg, odom.x, odom.y)
    s = np.arange(where.along, min(where.along + cfg.block_distance, where.along + where.to_go), 0.05)
    if s.size == 0:
        return False
    ahead = np.array([point_at(leg, float(v)) for v in s])
    c, sn = math.cos(odom.a), math.sin(odom.a)
    mx, my = odom.x + c * x - sn * y, odom.y + sn * x + c * y
    d = np.hypot(ahead[:, None, 0] - mx[None, :], ahead[:, None, 1] - my[None, :])
    return bool((d < cfg.block_clearance).any())
