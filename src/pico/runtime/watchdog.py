"""The watchdog: stale sensors stop the base; a robot that stands still is made to move,
one that moves without getting anywhere is asked for another plan.

The rules fail an attempt after 30 s of standing still, door waits included.
Two levels make that impossible whatever the task manager does: after
``standstill_after`` the task manager is asked to move (it knows how to do so
safely); after ``standstill_force_after`` the watchdog wiggles the base on the
spot itself, a motion that needs no map and moves PICO's corners by < 1 cm.

Moving is not progress: a controller can shuttle back and forth in a pocket
for the whole attempt, never still long enough for the standstill rule. The
progress monitor sees that as a window of ``progress_window`` seconds in
which PICO drove at least ``progress_min_path`` yet every position stayed
within ``progress_radius`` of their centre: no new ground covered.
"""

from __future__ import annotations

import collections
import enum
import logging
import math
from dataclasses import dataclass, field

import numpy as np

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


_CHECK_SHARE = 0.025  # of the window between two whole-window tests (0.5 s of a 20 s window)


@dataclass(slots=True)
class ProgressMonitor:
    """Pure: fed odometry and the time, says when PICO has been moving without covering new ground."""

    cfg: WatchdogConfig
    # (time, x, y, path length driven up to here), oldest first: a little more than one window
    _trail: collections.deque[tuple[float, float, float, float]] = field(default_factory=collections.deque)
    _checked_at: float = -math.inf

    def update(self, now: float, odom: Odometry) -> bool:
        """True once per window of motion without progress (then the window starts afresh)."""
        trail = self._trail
        path = 0.0
        if trail:
            _, x, y, path = trail[-1]
            path += math.hypot(odom.x - x, odom.y - y)
        trail.append((now, odom.x, odom.y, path))
        window = self.cfg.progress_window
        # Keep the newest sample that is at least a window old, so a verdict sees a whole window.
        while len(trail) > 1 and now - trail[1][0] >= window:
            trail.popleft()
        if now - trail[0][0] < window or path - trail[0][3] < self.cfg.progress_min_path:
            return False
        radius = self.cfg.progress_radius
        if math.hypot(odom.x - trail[0][1], odom.y - trail[0][2]) > 2.0 * radius:
            return False  # two points this far apart fit no circle of the radius: the usual case, cheaply
        if now - self._checked_at < _CHECK_SHARE * window:
            return False  # the whole-window test costs ~0.4 ms: a verdict a little late costs nothing
        self._checked_at = now
        xy = np.array([(p[1], p[2]) for p in trail])
        spread = float(np.hypot(*(xy - xy.mean(axis=0)).T).max())
        if spread > radius:
            return False
        trail.clear()
        trail.append((now, odom.x, odom.y, 0.0))
        return True


def wiggle(cfg: WatchdogConfig, t_since_start: float) -> Twist | None:
    """The forced motion: left for wiggle_time, then right as long; None once done."""
    if t_since_start < cfg.wiggle_time:
        return Twist(0.0, 0.0, cfg.wiggle_rate)
    if t_since_start < 2.0 * cfg.wiggle_time:
        return Twist(0.0, 0.0, -cfg.wiggle_rate)
    return None
