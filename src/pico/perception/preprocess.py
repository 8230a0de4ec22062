"""Scan preprocessing: which beams carry a return, outlier rejection, smoothing, points.

A reading outside [range_min, range_max] or not finite is "no return"; the
2017 design treats it as far away, so its range reads ``range_max`` here
(the space beams rely on that) but it is never a point of a wall.

A header that disagrees with the array is resolved in favour of the
laser's field of view: beam ``i`` is at ``angle_min + i * angle_increment``
(the LaserScan contract) and beams past ``angle_max`` are dropped, as is
everything of a scan whose header is unusable (non-finite, no span).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from numpy.lib.stride_tricks import sliding_window_view

from pico.perception.params import PerceptionConfig
from pico.types import FloatArray, LaserScan

BoolArray = npt.NDArray[np.bool_]

MAX_BEAMS = 100_000
"""More beams than any laser gives: a header implying more is treated as broken."""


@dataclass(frozen=True, slots=True, eq=False)
class ScanPoints:
    """A scan's beams in the robot frame (x forward, y left), index 0 = rightmost.

    ``ranges`` is float64 with every "no return" set to ``range_max``;
    ``valid`` marks the beams that are points of some surface.
    """

    angles: FloatArray
    ranges: FloatArray
    valid: BoolArray
    x: FloatArray
    y: FloatArray
    range_max: float
    increment: float  # rad between neighbouring beams

    @property
    def size(self) -> int:
        return int(self.ranges.size)


def usable_beams(scan: LaserScan) -> int:
    """How many leading beams of ``scan`` lie inside its header's field of view."""
    a0, a1, inc = scan.angle_min, scan.angle_max, scan.angle_increment
    rmin, rmax = scan.range_min, scan.range_max
    if not all(math.isfinite(v) for v in (a0, a1, inc, rmin, rmax)):
        return 0
    if inc <= 0.0 or a1 < a0 or rmax <= max(rmin, 0.0):
        return 0
    implied = math.floor((a1 - a0) / inc + 0.5) + 1
    if implied > MAX_BEAMS:
        return 0
    return min(int(scan.ranges.size), implied)


def empty_points(range_max: float = 0.0) -> ScanPoints:
    z = np.zeros(0)
    return ScanPoints(z, z, np.zeros(0, dtype=bool), z, z, range_max, 0.0)


def preprocess(scan: LaserScan, params: PerceptionConfig) -> ScanPoints:
    """The scan as points with a validity mask; never raises on bad input."""
    n = usable_beams(scan)
    if n == 0:
        return empty_points(scan.range_max if math.isfinite(scan.range_max) else 0.0)
    raw = scan.ranges[:n].astype(np.float64)
    with np.errstate(invalid="ignore"):
        valid = np.isfinite(raw) & (raw >= scan.range_min) & (raw <= scan.range_max)
    ranges = np.where(valid, raw, scan.range_max)
    if params.range_step > 0.0:
        valid = valid & ~isolated_outliers(ranges, valid, params.range_step)
    if params.filter_window > 1:
        ranges = smooth(ranges, valid, params.filter_window, params.range_step)
    ranges = np.where(valid, ranges, scan.range_max)
    angles, cos, sin = beam_directions(scan.angle_min, scan.angle_increment, n)
    return ScanPoints(angles, ranges, valid, ranges * cos, ranges * sin, scan.range_max, scan.angle_increment)


@functools.lru_cache(maxsize=4)
def beam_directions(angle_min: float, increment: float, n: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Angles, cosines and sines of a header's beams: the same for every scan of one laser."""
    angles = angle_min + increment * np.arange(n, dtype=np.float64)
    out = (angles, np.cos(angles), np.sin(angles))
    for a in out:
        a.flags.writeable = False  # shared between scans
    return out


def isolated_outliers(ranges: FloatArray, valid: BoolArray, step: float) -> BoolArray:
    """Beams that disagree with both neighbours while the neighbours agree.

    A single wild reading in a wall (a laser outlier) would otherwise split
    the wall into two with a spurious range jump between them. Neighbours
    that themselves differ by more than ``step`` (a range jump, a grazing
    wall) leave the beam alone, so real edges and corners survive.
    """
    out = np.zeros(ranges.size, dtype=bool)
    if ranges.size < 3:
        return out
    left, mid, right = ranges[:-2], ranges[1:-1], ranges[2:]
    checked = valid[:-2] & valid[1:-1] & valid[2:]
    agree = np.abs(right - left) < step
    off = np.abs(mid - 0.5 * (left + right)) > step
    out[1:-1] = checked & agree & off
    return out


def smooth(ranges: FloatArray, valid: BoolArray, window: int, step: float) -> FloatArray:
    """Moving average of the ranges that never mixes a return with a miss or a jump.

    Each beam averages the valid beams of its window whose range is within
    ``step`` of its own, so corners and range jumps stay sharp and a no
    return never pulls a wall outward. Even windows grow by one (centred).
    """
    half = window // 2
    if half == 0 or ranges.size == 0:
        return ranges
    pad_r = np.pad(ranges, half)
    pad_v = np.pad(valid, half)
    win_r = sliding_window_view(pad_r, 2 * half + 1)
    win_v = sliding_window_view(pad_v, 2 * half + 1)
    use = win_v & (np.abs(win_r - ranges[:, None]) <= step)
    count = use.sum(axis=1)
    total = np.where(use, win_r, 0.0).sum(axis=1)
    return np.where(valid & (count > 0), total / np.maximum(count, 1), ranges)
