"""The explorer's watch for headway: following or pushing, PICO moves, or its goal is left aside.

The runtime's standstill call comes only after 12 s, and its nudge handed PICO back to the same
path (gen:3 and gen:29 stood 400 s at one spot). State, no IO, no clock: ``now`` comes with each
call.
"""

from __future__ import annotations

import logging
import math

from pico.strategy.config import ExploreConfig
from pico.types import Odometry

log = logging.getLogger("pico.tasks.headway")

_PAUSE = 0.5  # s between two checks that means PICO rang, waited or let Pledge drive meanwhile


class HeadwayWatch:
    def __init__(self, cfg: ExploreConfig) -> None:
        self.cfg = cfg
        self._since: tuple[float, float, float] | None = None  # x, y, since: where PICO last made headway
        self._checked = -math.inf

    def stalled(self, now: float, odom: Odometry) -> bool:
        """Whether PICO moved less than ``stall_distance`` in the last ``stall_time`` of following
        (then the watch starts afresh from here). A pause in following is no stall."""
        e = self.cfg
        fresh = self._checked < now - _PAUSE
        self._checked = now
        if (
            fresh
            or self._since is None
            or math.hypot(odom.x - self._since[0], odom.y - self._since[1]) > e.stall_distance
        ):
            self._since = (odom.x, odom.y, now)
            return False
        if now - self._since[2] < e.stall_time:
            return False
        log.info(
            "%.2f s: no headway for %.0f s at (%.2f, %.2f): the goal left aside",
            now,
            e.stall_time,
            odom.x,
            odom.y,
        )
        self._since = (odom.x, odom.y, now)
        return True
