"""The heading anchored on the maze: each scan's wall directions correct odometry's heading.

Maze walls are roughly axis aligned, so the maze's axes are fixed in the map
frame. Perception finds them in the robot frame (the dominant direction d);
PICO's heading in the map is then ``axis - d`` modulo 90 degrees. The axes'
angle in the map is learned from the first scans (a layout may be rotated by
a few degrees); after that each scan is one measurement of the heading:

- predicted: odometry's heading at the scan's time plus the correction;
- unwrapped to the nearest of the four candidates, so the innovation lies
  within +-45 degrees (odometry drifts far less than that between scans);
- gated: a scan with little wall along its dominant direction (a room, the
  open space past the exit) or an innovation beyond the gate (clutter, a
  diagonal wall taken for an axis) is not used;
- fused with a constant gain (a complementary filter): odometry carries the
  heading between scans, the walls pull it back, noise is averaged.

The correction turns the map about PICO's position at the scan's time, so
fixing the heading does not move PICO. Only the heading is observed here;
the position's drift is left to scan matching.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from pico.mapping.frame import MapFromOdom
from pico.types import Odometry

QUARTER = 0.5 * math.pi


@dataclass(frozen=True, slots=True)
class AnchorParams:
    gain: float  # share of each accepted innovation taken into the correction
    gate: float  # rad: a larger innovation is rejected
    min_support: float  # m of wall along the dominant direction a scan needs to count
    learn_scans: int  # scans that fix the maze's axes in the map at the start


@dataclass(frozen=True, slots=True)
class AxisSighting:
    """What one scan says about the maze's axes."""

    direction: float | None  # the maze's axes in the robot frame, rad in [-pi/4, pi/4)
    support: float  # m of wall along that direction
    stamp: float  # s: the scan's time
    scatter: float = math.inf  # rad: its walls' length-weighted RMS about the axes (``axis_scatter``)
    walls: float = 0.0  # their effective number (by length)


def axis_support(
    angles: Sequence[float], lengths: Sequence[float], direction: float | None, window: float
) -> float:
    """Metres of wall within ``window`` rad of the axes at ``direction`` (any of the four)."""
    if direction is None or not angles:
        return 0.0
    off = fold(np.asarray(angles, dtype=np.float64) - direction)
    return float(np.asarray(lengths, dtype=np.float64)[np.abs(off) <= window].sum())


def axis_scatter(
    angles: Sequence[float], lengths: Sequence[float], direction: float | None, window: float
) -> tuple[float, float]:
    """The walls within ``window`` of the axes at ``direction``: their length-weighted RMS about
    the axes (rad) and their effective number, (sum w)^2 / sum w^2; (inf, 0) for fewer than two.

    Exact walls scatter by their fit's noise alone, jittered ones by the jitter: the figure says
    which kind of maze the axes come from, without the map (docs/mapping.md).
    """
    if direction is None or len(angles) < 2:
        return math.inf, 0.0
    off = fold(np.asarray(angles, dtype=np.float64) - direction)
    w = np.asarray(lengths, dtype=np.float64)
    near = np.abs(off) <= window
    w, off = w[near], off[near]
    if w.size < 2 or w.sum() <= 0.0:
        return math.inf, 0.0
    rms = math.sqrt(float(w @ (off * off)) / float(w.sum()))
    return rms, float(w.sum()) ** 2 / float(w @ w)


def fold(a: np.ndarray | float) -> np.ndarray:
    """Angles modulo 90 degrees, into [-pi/4, pi/4)."""
    return np.asarray((np.asarray(a) + 0.5 * QUARTER) % QUARTER - 0.5 * QUARTER, dtype=np.float64)


class HeadingAnchor:
    """The map -> odom correction, kept by the maze's axes."""

    def __init__(self, p: AnchorParams) -> None:
        self.p = p
        self.correction = MapFromOdom()
        self.axis: float | None = None  # the maze's axes in the map frame, rad in [-pi/4, pi/4)
        self.accepted = 0
        self.rejected = 0
        self._learn = np.zeros(2)  # support-weighted sum of (cos, sin) of 4 x axis: the four axes coincide
        self._learned = 0
        self.sighted: float | None = None  # rad: the heading the last scan's axes gave, None if not used

    def observe(self, sighting: AxisSighting, odom: Odometry) -> bool:
        """Fuse one scan, with ``odom`` the odometry pose at its time; True when it was used."""
        d = sighting.direction
        self.sighted = None
        if d is None or sighting.support < self.p.min_support or not math.isfinite(d):
            self.rejected += 1
            return False
        predicted = odom.a + self.correction.a
        if self.axis is None:
            self._learn_axis(predicted + d, sighting.support)
            self.accepted += 1
            return True
        innovation = float(fold(self.axis - d - predicted))
        if abs(innovation) > self.p.gate:
            self.rejected += 1
            return False
        self.sighted = predicted + innovation
        here = self.correction.apply(odom)
        self.correction = self.correction.turned_about(here.x, here.y, self.p.gain * innovation)
        self.accepted += 1
        return True

    def _learn_axis(self, axis: float, weight: float) -> None:
        self._learn += weight * np.array([math.cos(4.0 * axis), math.sin(4.0 * axis)])
        self._learned += 1
        if self._learned >= self.p.learn_scans:
            self.axis = float(fold(math.atan2(self._learn[1], self._learn[0]) / 4.0))
