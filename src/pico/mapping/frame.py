"""The map -> odom correction: a rigid transform that composes with each odometry sample.

The ROS pattern: odometry is smooth but drifts; localisation estimates the
transform from the odometry frame into the map frame, and the pose in the map
is that transform applied to the newest odometry. So a fast consumer (the
50 Hz actuation) corrects the newest odometry with the newest estimate, and a
slow estimator (one update per scan) never holds it up.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pico.types import Odometry, wrap_angle


@dataclass(frozen=True, slots=True)
class MapFromOdom:
    """map_pose = (x, y) + R(a) * odom_position, heading odom heading + a."""

    x: float = 0.0
    y: float = 0.0
    a: float = 0.0

    def apply(self, odom: Odometry) -> Odometry:
        c, s = math.cos(self.a), math.sin(self.a)
        return Odometry(
            self.x + c * odom.x - s * odom.y,
            self.y + s * odom.x + c * odom.y,
            wrap_angle(odom.a + self.a),
            odom.timestamp,
        )

    def turned_about(self, px: float, py: float, angle: float) -> MapFromOdom:
        """This correction followed by a rotation of the map by ``angle`` about the map point (px, py).

        Turning about where PICO stands corrects its heading without moving it.
        """
        c, s = math.cos(angle), math.sin(angle)
        dx, dy = self.x - px, self.y - py
        return MapFromOdom(px + c * dx - s * dy, py + s * dx + c * dy, self.a + angle)
