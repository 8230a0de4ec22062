"""The seed's angle correction: a torsional spring to the nearest wall on the right.

The shortest range on the right is perpendicular to the nearest right wall,
so its angle minus -90 degrees is how far PICO is turned away from that
wall; a rotation rate proportional to it brings PICO parallel again.

Where the nearest right return is a corner rather than a wall (at every
junction) that angle is wrong, so the task manager feeds the same spring
with the heading error from perception's dominant direction of all walls
seen, and uses the seed's estimate where that is missing.
"""

from __future__ import annotations

import math

import numpy as np

from pico.perception.scan import Beams
from pico.types import FloatArray


def nearest_right_wall_error(returned: FloatArray, beams: Beams) -> float | None:
    """The seed's correction: angle of the shortest right-side range minus -90 degrees (rad).

    Positive means "turn counter-clockwise by this much to be parallel to
    the right wall". ``returned`` holds no-return beams as inf (see
    ``CleanScan.valid``); None when no right-side beam has a return.
    """
    right = beams.angles < 0.0
    if not np.any(right):
        return None
    r = np.where(right, returned, np.inf)
    i = int(np.argmin(r))
    if not math.isfinite(float(r[i])):
        return None
    return float(beams.angles[i]) + math.pi / 2.0


def torsion_rate(correction: float, gain: float, max_rate: float) -> float:
    """The torsional spring: a rotation rate proportional to the correction, within the limit."""
    return max(-max_rate, min(max_rate, gain * correction))
