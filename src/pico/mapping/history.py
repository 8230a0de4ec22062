"""Recent odometry, to know the pose at a scan's time (a scan is older than the newest odometry)."""

from __future__ import annotations

import collections

from pico.types import Odometry, wrap_angle

EXTRAPOLATE = (
    0.05  # s: a scan's lead over the newest odometry beyond this (a silent wheel link) is not guessed at
)


class OdometryHistory:
    """The last ``kept`` odometry samples; ``pose_at`` interpolates between them."""

    def __init__(self, kept: int) -> None:
        # (stamp, x, y, unwrapped heading): interpolating the unwrapped heading crosses -pi/pi right
        self._samples: collections.deque[tuple[float, float, float, float]] = collections.deque(maxlen=kept)

    def add(self, odom: Odometry) -> None:
        """Take a sample; an older or repeated one is ignored."""
        if not self._samples:
            self._samples.append((odom.timestamp, odom.x, odom.y, odom.a))
            return
        t, _, _, a = self._samples[-1]
        if odom.timestamp > t:
            self._samples.append((odom.timestamp, odom.x, odom.y, a + wrap_angle(odom.a - a)))

    def pose_at(self, stamp: float) -> Odometry | None:
        """The odometry pose at ``stamp``, interpolated; None when no sample is that old or none is kept.

        A stamp newer than the newest sample is extrapolated from the newest
        two, by at most ``EXTRAPOLATE`` (odometry arrives at 50 Hz, a scan is
        ahead of it by up to a tick: turning at 1.2 rad/s, 20 ms are 1.4
        degrees, too much to ignore); beyond that the newest is held.
        """
        samples = self._samples
        if not samples:
            return None
        newer = samples[-1]
        if stamp >= newer[0]:
            if len(samples) < 2 or samples[-2][0] >= newer[0]:
                return Odometry(newer[1], newer[2], wrap_angle(newer[3]), stamp)
            older = samples[-2]
            k = min(stamp - newer[0], EXTRAPOLATE) / (newer[0] - older[0])
            x, y, a = (newer[i] + k * (newer[i] - older[i]) for i in (1, 2, 3))
            return Odometry(x, y, wrap_angle(a), stamp)
        for older in reversed(samples):
            if older[0] <= stamp:
                k = (stamp - older[0]) / (newer[0] - older[0])
                x, y, a = (older[i] + k * (newer[i] - older[i]) for i in (1, 2, 3))
                return Odometry(x, y, wrap_angle(a), stamp)
            newer = older
        return None
