"""Per-beam geometry shared by the skills, and the seed's reading of "no return".

A scan's beam directions depend only on its header, so their sines and
cosines are computed once per header (cached) instead of once per scan.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from pico.types import FloatArray, LaserScan


@dataclass(frozen=True, slots=True, eq=False)
class Beams:
    """Directions of every beam of one scan header (robot frame, index 0 rightmost)."""

    angle_min: float
    increment: float
    angles: FloatArray
    cos: FloatArray
    sin: FloatArray

    @property
    def n(self) -> int:
        return int(self.angles.size)


@functools.lru_cache(maxsize=8)
def beams_for(angle_min: float, increment: float, n: int) -> Beams:
    angles = angle_min + increment * np.arange(n, dtype=np.float64)
    for a in (angles, cos := np.cos(angles), sin := np.sin(angles)):
        a.flags.writeable = False
    return Beams(angle_min, increment, angles, cos, sin)


def beams_of(scan: LaserScan) -> Beams:
    return beams_for(scan.angle_min, scan.angle_increment, int(scan.ranges.size))


def far_ranges(scan: LaserScan) -> FloatArray:
    """Ranges with every reading that is no return set to the far limit.

    The seed sets readings below 0.01 m (a miss in the 2017 simulator) to
    10 m; NaN, inf and readings beyond range_max mean the same here.
    """
    r = scan.ranges.astype(np.float64)
    bad = ~np.isfinite(r) | (r < scan.range_min) | (r > scan.range_max)
    return np.where(bad, scan.range_max, r)


def despeckle(far: FloatArray) -> FloatArray:
    """Each range as the median of itself and its two neighbours.

    A lone wild reading (an outlier, or a dropout read as far) is replaced by
    its neighbours' range, while a real step in range (a corner, a wall's
    end) stays where it is: a median moves no edge. Walls seen end-on span
    several beams at any range that matters, so nothing real is lost.
    """
    if far.size < 3:
        return far
    a, b, c = far[:-2], far[1:-1], far[2:]
    mid = np.maximum(np.minimum(a, b), np.minimum(np.maximum(a, b), c))
    result: FloatArray = np.concatenate([far[:1], mid, far[-1:]])
    return result


def returns(scan: LaserScan) -> FloatArray:
    """Ranges with no-return beams as +inf (they carry no point)."""
    return np.where(scan.valid(), scan.ranges.astype(np.float64), np.inf)


@functools.lru_cache(maxsize=8)
def footprint_extent(beams: Beams, half_length: float, half_width: float) -> FloatArray:
    """Distance from the laser (the robot's centre) to the footprint's edge along each beam."""
    with np.errstate(divide="ignore"):
        along_x = half_length / np.abs(beams.cos)
        along_y = half_width / np.abs(beams.sin)
    result: FloatArray = np.minimum(along_x, along_y)
    result.flags.writeable = False
    return result
