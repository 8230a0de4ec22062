"""The task manager's short memory of odometry: heading unwrapped, recent poses, a pose at a past time.

A scan is older than the newest odometry by up to a scan period; placing the
openings it shows along the leg needs where PICO was when it was taken.
Rotations are counted on the unwrapped heading (each increment wrapped to
(-pi, pi], so crossing the odometry's -pi/pi seam counts right, as the seed
fixed it). The stall verdict looks at the poses of the last window.
"""

from __future__ import annotations

import collections

import numpy as np

from pico.types import FloatArray, Odometry, wrap_angle

_KEPT = 16  # odometry samples kept for interpolation: at 50 Hz, 0.3 s, more than a scan's age


class OdometryTrack:
    def __init__(self, window: float) -> None:
        self._window = window
        self._recent: collections.deque[Odometry] = collections.deque(maxlen=_KEPT)
        self._poses: collections.deque[tuple[float, float, float, float]] = collections.deque()
        self.heading = 0.0  # unwrapped: radians turned since the first sample, plus its heading

    def add(self, odom: Odometry) -> None:
        """Take a sample (an older or repeated one is ignored)."""
        if self._recent:
            if odom.timestamp <= self._recent[-1].timestamp:
                return
            self.heading += wrap_angle(odom.a - self._recent[-1].a)
        else:
            self.heading = odom.a
        self._recent.append(odom)
        self._poses.append((odom.timestamp, odom.x, odom.y, self.heading))
        # Keep the newest sample that is at least a window old, so a verdict sees a whole window.
        while len(self._poses) > 1 and odom.timestamp - self._poses[1][0] >= self._window:
            self._poses.popleft()

    def position_at(self, stamp: float) -> tuple[float, float]:
        """Where PICO was at ``stamp``, interpolated (the nearest end outside the samples kept)."""
        recent = self._recent
        newest = recent[-1]
        if stamp >= newest.timestamp:
            return newest.x, newest.y
        newer = newest
        for older in reversed(list(recent)[:-1]):
            if older.timestamp <= stamp:
                k = (stamp - older.timestamp) / max(newer.timestamp - older.timestamp, 1e-9)
                return older.x + k * (newer.x - older.x), older.y + k * (newer.y - older.y)
            newer = older
        return recent[0].x, recent[0].y

    def window(self) -> tuple[FloatArray, FloatArray, FloatArray, FloatArray]:
        """The poses of the last window: time, x, y, unwrapped heading."""
        if not self._poses:
            empty = np.zeros(0)
            return empty, empty, empty, empty
        h = np.array(self._poses)
        return h[:, 0], h[:, 1], h[:, 2], h[:, 3]

    def restart_window(self) -> None:
        """Forget the poses so far: a new stretch of driving is judged on its own."""
        self._poses.clear()
