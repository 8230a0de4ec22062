"""The explorer's ring at a door candidate: face the end wall, make room, ring, wait for the door.

As the task manager does at a dead end, in the map frame. The ring is a small state machine stepped
once per tick; what it means for the rest of the explorer (the marks of where it rang, the watch
for a way out, the push through the open door) the explorer does on the step's event. State, no
IO, no clock: ``now`` comes with each step.
"""

from __future__ import annotations

import enum
import logging
from collections.abc import Callable
from dataclasses import dataclass

from pico.intent import HALT, ActuationFeedback, Drive, Intent, RingBell
from pico.skills.view import CorridorView
from pico.tasks.clearing import Outline, clearing_move
from pico.tasks.explore_params import ExploreParams
from pico.types import Odometry, Twist, wrap_angle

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
