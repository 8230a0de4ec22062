"""The explorer's ring at a door candidate: face the end wall, make room, ring, wait for the door.

As the task manager does at a dead end, in the map frame. The ring is a small state machine stepped
once per tick; what it means for the rest of the explorer (the marks of where it rang, the watch
for a way out, the push through the open door) the explorer does on the step's event. State, no
IO, no clock: ``now`` comes with each step.
"""

from __future__ import annotations

import enum
import logging
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from pico.intent import HALT, ActuationFeedback, Drive, Intent, RingBell
from pico.mapping.grid import BoolArray
from pico.skills.view import CorridorView
from pico.tasks.clearing import Outline, clearing_move
from pico.tasks.explore_params import ExploreParams
from pico.types import FloatArray, Odometry, Twist, wrap_angle

log = logging.getLogger("pico.tasks.door_ring")

_FACE_TOLERANCE = 0.05  # rad: facing the end wall this well is facing it (the door lies square across it)


class RingEvent(enum.Enum):
    NONE = "none"  # the ring goes on
    OPENED = "opened"  # the door opened: through it
    GAVE_UP = "gave_up"  # no door here: the wait ran out


@dataclass(slots=True)
class Ring:
    """A ring in progress at a door candidate."""

    facing: float  # map-frame heading that faces the end wall
    since: float
    phase: str = "facing"  # facing -> clearing -> ringing -> waiting
    token: int = -1


def ring_step(
    r: Ring,
    now: float,
    view: CorridorView,
    odom: Odometry,
    feedback: ActuationFeedback,
    *,
    p: ExploreParams,
    rings_here: Callable[[Ring], int],
) -> tuple[Intent, RingEvent]:
    """One tick of the ring ``r`` (advanced in place) on this scan's ``view``: what to do, and what
    happened.

    ``rings_here`` is called once, as the bell is asked for: the explorer notes where it rang and
    gives the bell's token (its nudges take theirs from the same count)."""
    d, dp = p.door, p.drive
    if r.phase == "facing":
        err = wrap_angle(r.facing - odom.a)
        if abs(err) > _FACE_TOLERANCE and now - r.since < p.clear.time:
            rate = max(-dp.max_turn_rate, min(dp.max_turn_rate, p.follow.turn_gain * err))
            return Drive(Twist(0.0, 0.0, rate)), RingEvent.NONE
        r.phase, r.since = "clearing", now
    if r.phase == "clearing":
        footprint = Outline(dp.half_length, dp.half_width, 0.0)
        away = clearing_move(view, footprint, d.margin, p.clear, dp)
        if away is not None and now - r.since < p.clear.time:
            return Drive(away), RingEvent.NONE
        token = rings_here(r)
        r.phase, r.since, r.token = "ringing", now, token
    if r.phase == "ringing":
        if feedback.completed_token != r.token:
            return RingBell(r.token), RingEvent.NONE
        r.phase, r.since = "waiting", now
        log.info("%.2f s: rang the bell; waiting up to %.1f s", now, d.wait)
    if view.stamp > r.since and view.front >= d.open_distance:
        log.info("%.2f s: the door is open: through it", now)
        return HALT, RingEvent.OPENED
    if now - r.since < d.wait:
        return HALT, RingEvent.NONE
    return HALT, RingEvent.GAVE_UP


# -- the ring on the pass (strategy.tremaux.ring = "passing") ------------------------------------------

_FIELD_EDGE = 1.95  # rad: the laser sees +-2 rad; the outermost beams are left to the cleaning's edge
_MIN_SPAN = 0.04  # rad of the door's window in view for a verdict: ten beams
_NOISE = 2  # returns short of the door a window may hold and still see through it (wild readings)
_WINDOW = 0.15  # m either side of the door's centre the check looks through: inside the rules' 0.5 m door
_ASK_TIME = 2.0  # s the base may take to stand still for the request: a stop takes a few ticks
_PAST = 0.3  # m past the end wall's mapped face a return must lie to count as seen through
# share of the window's beams that, running on past the wall or seeing nothing, tell it open: a shut
# door ends all but the wild readings and dropouts (3% on the degraded profile) at its face
_OPEN_SHARE = 0.5


@dataclass(slots=True)
class PassRing:
    """A ring on the pass at a door candidate: stand, ask, and drive on at once; then the laser
    watches the end wall for ``door_watch`` to see whether it was the door."""

    node: tuple[float, float]  # the candidate's end node (map frame): where the marks say it was rung
    wall: tuple[float, float]  # its end wall's mapped face: the door's centre, to a cell
    facing: float  # map-frame heading out through the end
    token: int
    since: float  # when the ring began; after the request, when it was made
    asked: bool = False  # the base stood still and the request went out
    beside: bool = False  # not rung for itself: a dead end a ring may have opened beside its candidate


def in_ring_reach(
    odom: Odometry, wall: tuple[float, float], reach: float, half_length: float, half_width: float
) -> bool:
    """Whether every corner of PICO's outline at ``odom`` lies within ``reach`` of ``wall`` (map frame).
    The rules measure to the door's centre line; the distance to its centre is never less."""
    return all(
        math.hypot(x - wall[0], y - wall[1]) <= reach for x, y in corners(odom, half_length, half_width)
    )


def corners(odom: Odometry, half_length: float, half_width: float) -> list[tuple[float, float]]:
    """The four corners of PICO's outline at ``odom`` (map frame)."""
    c, s = math.cos(odom.a), math.sin(odom.a)
    return [
        (
            odom.x + c * sx * half_length - s * sy * half_width,
            odom.y + s * sx * half_length + c * sy * half_width,
        )
        for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1))
    ]


def door_seen_open(
    local: FloatArray,
    odom: Odometry,
    wall: tuple[float, float],
    beams: tuple[FloatArray, BoolArray] | None = None,
) -> bool | None:
    """Whether this scan's returns (robot frame, (N, 2)) see through the end wall at ``wall`` (map
    frame): the beams towards its middle ``_WINDOW`` either side run ``_PAST`` beyond it; shut when they
    end within ``_PAST`` of it. None when too little of that window is in the laser's view (behind
    PICO, or at the edge of its field), or when a nearer wall hides it.

    ``beams`` (every beam's angle and whether it saw nothing, ``ScanPoints``): then the door is also
    open when ``_OPEN_SHARE`` of the window's beams run on past the wall or see nothing. The mapped
    end wall may lie off the door's centre (0.28 m on degraded gen:34), and then the window's edge
    looks past the door's jamb onto the exit cell's side wall, 0.1-0.2 m behind the door's line:
    those returns are short of ``_PAST`` though most of the window saw through (25 of 137 beams),
    and the open door was read shut as PICO stood looking at it."""
    dx, dy = wall[0] - odom.x, wall[1] - odom.y
    d = math.hypot(dx, dy)
    if d < 0.05:
        return None
    bearing = wrap_angle(math.atan2(dy, dx) - odom.a)
    half = math.atan2(_WINDOW, d)
    lo, hi = max(bearing - half, -_FIELD_EDGE), min(bearing + half, _FIELD_EDGE)
    if hi - lo < _MIN_SPAN:
        return None
    angles = np.arctan2(local[:, 1], local[:, 0])
    ranges = np.hypot(local[:, 0], local[:, 1])
    window = (angles >= lo) & (angles <= hi)
    short = int(np.count_nonzero(window & (ranges < d + _PAST)))
    if short <= _NOISE:
        return True
    if beams is not None and beams[0].size:
        seen = (beams[0] >= lo) & (beams[0] <= hi)
        through = int(np.count_nonzero(seen & beams[1])) + int(np.count_nonzero(window)) - short
        if through >= _OPEN_SHARE * max(int(np.count_nonzero(seen)), 1):
            return True
    # Shut only if the end wall itself is seen: returns well short of it are a nearer wall between
    # (PICO drove on round a corner); on gen:1 such a view, 0.5 s after the door had opened,
    # dropped the door for shut and cost 120 s.
    return False if int(np.count_nonzero(window & (np.abs(ranges - d) < _PAST))) > _NOISE else None


def pass_ring_step(r: PassRing, now: float, feedback: ActuationFeedback) -> Intent | None:
    """One tick of the ring on the pass: the request until the base has made it (it stops PICO first),
    then None: drive on. Nothing waits for the door."""
    if feedback.completed_token == r.token or (not r.asked and now - r.since > _ASK_TIME):
        if not r.asked and feedback.completed_token != r.token:
            log.warning("%.2f s: the base did not stand still to ring: driving on", now)
        if not r.asked:
            r.asked, r.since = True, now
            log.info("%.2f s: rang on the pass; driving on", now)
        return None
    return RingBell(r.token)
