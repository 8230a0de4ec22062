"""The doors perception recognised, kept in the map frame for the explorer's door candidates.

Perception gives each scan's door end walls in the robot frame; the explorer marks the dead ends near
them as door candidates at every rebuild, so it keeps them all, in the map frame, one per 0.3 m (the
same door seen again from a step further on is not a new one). Pure: no IO, no clock.
"""

from __future__ import annotations

import math

from pico.types import FloatArray, Odometry

_SAME_DOOR = 0.3  # m: a door seen this near one kept is that one again (a step at full speed is 2.5 cm)


def note_doors(doors: list[tuple[float, float]], seen: FloatArray, odom: Odometry) -> None:
    """Add to ``doors`` (map frame) the end walls ``seen`` (robot frame, (N, 2)) not within 0.3 m of one kept."""
    if not len(seen):
        return
    c, s = math.cos(odom.a), math.sin(odom.a)
    for x, y in seen:
        mx, my = odom.x + c * x - s * y, odom.y + s * x + c * y
        if all(math.hypot(mx - a, my - b) > _SAME_DOOR for a, b in doors):
            doors.append((mx, my))
