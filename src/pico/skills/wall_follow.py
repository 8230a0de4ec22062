"""The seed's wall follower: a virtual spring to the wall on one side, with a dead band.

Too close to the wall (nearer than ``near``) the wall pushes PICO away; too
far (beyond ``far``) the spring pulls PICO back toward it; in between there is
no force, so PICO does not correct itself all the time. Without a wall in
sight (an infinite distance) there is nothing to be pulled to.
"""

from __future__ import annotations

import math

RIGHT = -1  # side of the robot, as the sign of y in the robot frame
LEFT = 1


def wall_spring(
    distance: float, side: int, *, near: float, far: float, push_gain: float, pull_gain: float
) -> float:
    """Sideways force (positive to the left) from the wall ``distance`` m away on ``side``."""
    if not math.isfinite(distance):
        return 0.0
    if distance < near:
        away = push_gain * (near - distance)
    elif distance > far:
        away = -pull_gain * (distance - far)
    else:
        return 0.0
    return -side * away
