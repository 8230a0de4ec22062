"""Per-beam geometry of PICO's outline, shared by the skills.

The beams themselves (directions, cosines, sines, cached per header) and the
one reading of "no return" come with the cleaned scan
(``pico.perception.scan``); what depends on PICO's footprint is cached here
the same way, per header.
"""

from __future__ import annotations

import functools

import numpy as np

from pico.perception.scan import Beams
from pico.types import FloatArray


@functools.lru_cache(maxsize=8)
def footprint_extent(beams: Beams, half_length: float, half_width: float) -> FloatArray:
    """Distance from the laser (the robot's centre) to the footprint's edge along each beam."""
    with np.errstate(divide="ignore", over="ignore"):  # a beam along an axis: inf, the other side wins
        along_x = half_length / np.abs(beams.cos)
        along_y = half_width / np.abs(beams.sin)
    result: FloatArray = np.minimum(along_x, along_y)
    result.flags.writeable = False
    return result
