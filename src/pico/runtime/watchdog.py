"""The watchdog: stale sensors stop the base; a robot that stands still is made to move.

The rules fail an attempt after 30 s of standing still, door waits included.
Two levels make that impossible whatever the task manager does: after
``standstill_after`` the task manager is asked to move (it knows how to do so
safely); after ``standstill_force_after`` the watchdog wiggles the base on the
spot itself, a motion that needs no map and moves PICO's corners by < 1 cm.
"""

from __future__ import annotations

import enum
import logging
import math
from dataclasses import dataclass

from pico.config import WatchdogConfig
from pico.types import Odometry, Twist, wrap_angle

log = logging.getLogger("pico.runtime.watchdog")


class Standstill(enum.Enum):
    MOVING = "moving"
    ASK = "ask"  # tell the task manager to move
    FORCE = "force"  # the watchdog moves the base itself


@dataclass(slots=True)
class StandstillMonitor:
    """Pure: fed odometry and the time, says when the robot has been still too long."""

    cfg: WatchdogConfig
    _anchor: Odometry | None = None
    _anchor_time: float = 0.0
    _asked: bool = False

    def update(self, now: float, odom: Odometry) -> Standstill:
        if self._anchor is None or self._moved(odom):
            self._rearm(now, odom)
            return Standstill.MOVING
        still_for = now - self._anchor_time
        if still_for >= self.cfg.standstill_force_after:
            self._rearm(now, odom)  # count afresh from the forced motion
            return Standstill.FORCE
        if still_for >= self.cfg.standstill_after and not self._asked:
            self._asked = True
            return Standstill.ASK
        return Standstill.MOVING

    def still_for(self, now: float) -> float:
        return 0.0 if self._anchor is None else now - self._anchor_time

    def _moved(self, odom: Odometry) -> bool:
        a = self._anchor
        assert a is not None
        return (
            math.hypot(odom.x - a.x, odom.y - a.y) > self.cfg.standstill_distance
            or abs(wrap_angle(odom.a - a.a)) > self.cfg.standstill_rotation
        )

    def _rearm(self, now: float, odom: Odometry) -> None:
        self._anchor, self._anchor_time, self._asked = odom, now, False


def wiggle(cfg: WatchdogConfig, t_since_start: float) -> Twist | None:
    """The forced motion: left for wiggle_time, then right as long; None once done."""
    if t_since_start < cfg.wiggle_time:
        return Twist(0.0, 0.0, cfg.wiggle_rate)
    if t_since_start < 2.0 * cfg.wiggle_time:
        return Twist(0.0, 0.0, -cfg.wiggle_rate)
    return None
