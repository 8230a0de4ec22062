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
    # Between vouched views (``vouch``), the walls' direction the last matches saw them at in the
    # map, not the maze's axes: False, the maze's axes always.
    local_axis: bool = False
    # rad: against the vouched direction a larger innovation is a view of other walls (a door
    # opened on walls with their own tilt), not drift: not used; inf: the gate above alone
    local_gate: float = math.inf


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
        # rad in [-pi/4, pi/4): the walls in view as the last matched views put them in the map
        # (``vouch``); None until a match vouched for one
        self.local: float | None = None

    def vouch(self, sighting: AxisSighting, heading: float) -> None:
        """A match put PICO at ``heading`` (map frame) when it saw ``sighting``: the walls in view
        lie at ``heading + direction`` in the map, which the next scans are anchored to instead of
        the maze's axes (with ``local_axis``).

        A generated maze's walls are off its axes by tenths of a degree, a wall: anchored to the
        axes while matches fail (a door being cleared, a corridor first seen), the heading turned
        to make the walls in view axis-aligned, 0.6 degrees in half a second on degraded gen:46,
        and the walls written after at that heading. The same walls' direction as matches just
        saw it holds the heading instead (docs/mapping.md, "tilt31")."""
        if not self.p.local_axis or not self._usable(sighting):
            return
        assert sighting.direction is not None
        seen = float(fold(heading + sighting.direction))
        if self.local is None:
            self.local = seen
        else:  # the last few views' (the gain's time constant): one view's axes are noisy
            self.local = float(fold(self.local + self.p.gain * float(fold(seen - self.local))))

    def _usable(self, sighting: AxisSighting) -> bool:
        d = sighting.direction
        return d is not None and sighting.support >= self.p.min_support and math.isfinite(d)

    def observe(self, sighting: AxisSighting, odom: Odometry, *, local: bool = True) -> bool:
        """Fuse one scan, with ``odom`` the odometry pose at its time; True when it was used.

        ``local``: the vouched walls' direction may stand for the maze's axes (``vouch``); the
        caller says no where the walls share the axes exactly (a micromouse grid), as the matched
        headings walk there while the axes do not.
        """
        d = sighting.direction
        self.sighted = None
        if d is None or not self._usable(sighting):
            self.rejected += 1
            return False
        predicted = odom.a + self.correction.a
        if self.axis is None:
            self._learn_axis(predicted + d, sighting.support)
            self.accepted += 1
            return True
        vouched = self.local if local else None
        axis, gate = (
            (self.axis, self.p.gate) if vouched is None else (vouched, min(self.p.gate, self.p.local_gate))
        )
        innovation = float(fold(axis - d - predicted))
        if abs(innovation) > gate:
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
