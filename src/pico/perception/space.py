"""Space recognition: is there room to the left, to the front and to the right?

As in the 2017 design: three beams of ``space_beam_width`` degrees centred
on +90, 0 and -90 degrees; a side is free unless some reading in its beam is
closer than the threshold. The front threshold is separate (the design kept
it slightly smaller so that PICO reacts to a wall ahead later, which makes
wall following smoother). A beam with no return counts as far away.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from pico.perception.params import PerceptionConfig
from pico.perception.scan import Beams, CleanScan


@dataclass(frozen=True, slots=True)
class Space:
    left: bool
    front: bool
    right: bool
    left_distance: float  # nearest reading in the left beam, m (0 when the scan does not cover it)
    front_distance: float
    right_distance: float


def recognise_space(points: CleanScan, params: PerceptionConfig) -> Space:
    half = 0.5 * math.radians(params.space_beam_width)
    left = _nearest(points, 0.5 * math.pi, half)
    front = _nearest(points, 0.0, half)
    right = _nearest(points, -0.5 * math.pi, half)
    return Space(
        left=left > params.space_side_threshold,
        front=front > params.space_front_threshold,
        right=right > params.space_side_threshold,
        left_distance=left,
        front_distance=front,
        right_distance=right,
    )


def _nearest(points: CleanScan, centre: float, half_width: float) -> float:
    """The nearest reading in a beam; 0 when no beam of the scan points that way.

    A direction the laser does not cover is not known to be free.
    """
    lo, hi = _window(points.beams, centre, half_width)
    if hi <= lo:
        return 0.0
    return float(points.ranges[lo:hi].min())


@functools.lru_cache(maxsize=16)
def _window(beams: Beams, centre: float, half_width: float) -> tuple[int, int]:
    """The beams [lo, hi) within ``half_width`` of ``centre``: the same for every scan of one header."""
    lo, hi = np.searchsorted(beams.angles, (centre - half_width, centre + half_width), side="left")
    return int(lo), int(hi)
