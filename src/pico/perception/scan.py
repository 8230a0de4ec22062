"""One scan, cleaned once: the header checked, the returns masked, lone wild readings removed.

Perception, the skills and the map all read a laser scan through the
``CleanScan`` made here, so there is one meaning of "a return", one outlier
filter and one cache of beam directions:

* the header must describe the array: beams, a finite increment no finer
  than any laser's, a field of view of at most a full turn that covers the
  array to within one beam (drivers round ``angle_max`` either way), range limits
  ``0 <= range_min < range_max`` within any laser's reach. A scan that fails
  is ``Rejected`` with the reason; the controller then acts as if no new scan
  came. Beam ``i`` is at ``angle_min + i * angle_increment`` (the LaserScan
  contract);
* a reading is a return when it is finite and in ``[range_min, range_max)``;
  every other reading is "no return" and reads ``range_max`` (the 2017 design
  treats a miss as far away);
* a lone reading is mended: a beam whose two neighbours agree (within
  ``step``) while it is farther than ``step`` from them (an outlier inside a
  wall, a dropout read as far, a phantom return in open space) takes their
  mean. Neighbours that disagree (a corner, a range jump, a grazing wall)
  leave the beam alone, so no real edge moves, and noise below ``step`` is
  left to the segment fits;
* a lone spike inward is mended too: a beam nearer than both neighbours by
  more than ``step`` and by more than they differ from each other takes the
  nearer neighbour's range. Between neighbours that disagree (looking down a
  side corridor at a far, oblique wall) a wild reading was otherwise kept,
  and one such beam closed a side lane and moved a junction 0.3 m (gen:42,
  degraded profile). No wall is that thin: one beam spans 1 cm at 2.5 m, and
  a wall end seen end-on is 5 cm or more. A beam on a grazing wall beside a
  dropout is not a spike, since a dropout reads ``range_max``, so its
  neighbours differ by more than its own step. After both rules, a beam is a
  return exactly when its range is below ``range_max``;
* with ``past_dropouts`` (``perception.mend_past_dropouts``), a return whose
  neighbour on one side is a lone no-return beam (a dropout) is tested
  against the return beyond it instead: a dropout reads ``range_max``, so a
  wild reading beside one never had two neighbours that agree, nor one
  nearer than the other by less than their spread, and neither rule mended
  it. On the harsh profile (5% dropouts, 3% wild readings) about a tenth of
  the wild readings sit beside a dropout; in one scan two such (0.02 m and
  0.20 m) and a wild pair put three returns in the front lane of an open
  corridor, which made it a dead end and the next scan a door opened (gen:7,
  12, 36, 45 traced, Pledge; docs/controller.md "harsh27"). A grazing
  wall beside a dropout stays as it was: the return beyond lies farther
  along the wall, so the neighbours still disagree by more than the beam
  differs from the nearer one.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.types import FloatArray, LaserScan, returns_mask

BoolArray = npt.NDArray[np.bool_]

MAX_BEAMS = 100_000
"""More beams than any laser gives: a header implying more is broken."""

MAX_RANGE = 1000.0
"""m; farther than any laser reaches: a larger range_max is a broken header."""

MIN_INCREMENT = 1e-5
"""rad (0.0006 degrees) between beams, finer than any laser: a smaller increment is a broken header."""


@dataclass(frozen=True, slots=True, eq=False)
class Beams:
    """Directions of every beam of one scan header (robot frame, index 0 rightmost)."""

    angle_min: float
    increment: float  # rad between neighbouring beams
    angles: FloatArray
    cos: FloatArray
    sin: FloatArray

    @property
    def n(self) -> int:
        return int(self.angles.size)


@functools.lru_cache(maxsize=8)
def beams_for(angle_min: float, increment: float, n: int) -> Beams:
    """The beams of a header: the same for every scan of one laser, so computed once (read-only)."""
    angles = angle_min + increment * np.arange(n, dtype=np.float64)
    for a in (angles, cos := np.cos(angles), sin := np.sin(angles)):
        a.flags.writeable = False
    return Beams(angle_min, increment, angles, cos, sin)


@dataclass(frozen=True, slots=True, eq=False)
class CleanScan:
    """A scan after cleaning: every beam's range and point, and which beams are returns."""

    timestamp: float
    range_max: float
    beams: Beams
    ranges: FloatArray  # m, no return = range_max
    valid: BoolArray  # the beam is a return (ranges < range_max)
    x: FloatArray  # m, robot frame, every beam (no-return beams at range_max)
    y: FloatArray

    @property
    def size(self) -> int:
        return int(self.ranges.size)

    @property
    def angles(self) -> FloatArray:
        return self.beams.angles

    @property
    def increment(self) -> float:
        return self.beams.increment

    def with_ranges(self, ranges: FloatArray) -> CleanScan:
        """The same scan with other ranges for its returns (smoothing); no-return beams stay far."""
        r = np.where(self.valid, ranges, self.range_max)
        return CleanScan(
            self.timestamp, self.range_max, self.beams, r, self.valid, r * self.beams.cos, r * self.beams.sin
        )


@dataclass(frozen=True, slots=True)
class Rejected:
    """A scan whose header cannot be read; ``reason`` says why, for the log."""

    reason: str


def header_fault(scan: LaserScan) -> str | None:
    """Why ``scan``'s header is unusable, or None when it describes its array."""
    n = int(scan.ranges.size)
    fields = {
        "angle_min": scan.angle_min,
        "angle_max": scan.angle_max,
        "angle_increment": scan.angle_increment,
        "range_min": scan.range_min,
        "range_max": scan.range_max,
        "timestamp": scan.timestamp,
    }
    for name, value in fields.items():
        if not math.isfinite(value):
            return f"{name} is {value}"
    if n == 0:
        return "no beams"
    if n > MAX_BEAMS:
        return f"{n} beams, more than any laser gives ({MAX_BEAMS})"
    inc = scan.angle_increment
    if inc <= 0.0:
        return f"angle_increment {inc} is not positive"
    if inc < MIN_INCREMENT:
        return f"angle_increment {inc} rad is finer than any laser ({MIN_INCREMENT:g})"
    if not 0.0 <= scan.range_min < scan.range_max <= MAX_RANGE:
        return f"range limits [{scan.range_min}, {scan.range_max}] m are not 0 <= min < max <= {MAX_RANGE:g}"
    span = scan.angle_max - scan.angle_min
    if span < 0.0 or inc * (n - 1) > 2.0 * math.pi + inc:
        return f"field of view {span} rad with {n} beams of {inc} rad is not within one turn"
    implied = span / inc + 1.0
    if abs(implied - n) > 1.5:
        return f"the header implies {implied:.0f} beams, the scan has {n}"
    return None


def clean_scan(scan: LaserScan, step: float, *, past_dropouts: bool) -> CleanScan | Rejected:
    """The scan cleaned (module docstring; ``step`` in m), or why it cannot be; never raises."""
    fault = header_fault(scan)
    if fault is not None:
        return Rejected(fault)
    raw = scan.ranges.astype(np.float64)
    is_return = returns_mask(raw, scan.range_min, scan.range_max)
    far = np.where(is_return, raw, scan.range_max)
    ranges = mend_lone_readings(far, step, is_return if past_dropouts else None)
    beams = beams_for(scan.angle_min, scan.angle_increment, int(raw.size))
    valid = ranges < scan.range_max
    return CleanScan(
        scan.timestamp, scan.range_max, beams, ranges, valid, ranges * beams.cos, ranges * beams.sin
    )


def empty_scan(timestamp: float = 0.0) -> CleanScan:
    """A scan with no beams: what perception sees of a rejected one (nothing is known free)."""
    beams = beams_for(0.0, 1.0, 0)
    z = beams.angles
    return CleanScan(timestamp, 0.0, beams, z, np.zeros(0, dtype=bool), z, z)


def mend_lone_readings(far: FloatArray, step: float, returns: BoolArray | None) -> FloatArray:
    """Each beam that disagrees by more than ``step`` with two neighbours that agree, as their mean;
    each lone inward spike, as its nearer neighbour (module docstring).

    With ``returns`` (which beams are returns), a return's neighbour that is a lone no-return beam
    is the return beyond it. The end beams have one neighbour and stay as they are.
    """
    if far.size < 3 or step <= 0.0:
        return far
    mid = far[1:-1]
    mended = _mended(far[:-2], mid, far[2:], step)
    if returns is not None:
        # A second chance, never fewer mended: beside the outside (every beam +inf) the beam past a
        # no-return is often another wild reading, which the first test alone sets right.
        left, right = _past_dropouts(far, returns)
        past = _mended(left, mid, right, step)
        mended = np.where(mended != mid, mended, past)
    result: FloatArray = far.copy()
    result[1:-1] = mended
    return result


def _mended(left: FloatArray, mid: FloatArray, right: FloatArray, step: float) -> FloatArray:
    """``mid`` with its lone readings and lone inward spikes mended against ``left`` and ``right``."""
    between = 0.5 * (left + right)
    spread = np.abs(right - left)
    lone = (spread <= step) & (np.abs(mid - between) > step)
    nearer = np.minimum(left, right)
    spike = ~lone & (mid < nearer - np.maximum(spread, step))
    out: FloatArray = np.where(lone, between, np.where(spike, nearer, mid))
    return out


def _past_dropouts(far: FloatArray, returns: BoolArray) -> tuple[FloatArray, FloatArray]:
    """Each inner beam's left and right neighbours, a lone no-return neighbour of a return replaced by
    the return beyond it (a dropout is no surface to compare with)."""
    n = far.size
    i = np.arange(1, n - 1)
    beyond_left, beyond_right = np.maximum(i - 2, 0), np.minimum(i + 2, n - 1)
    own = returns[i]
    skip_left = own & (i >= 2) & ~returns[i - 1] & returns[beyond_left]
    skip_right = own & (i <= n - 3) & ~returns[i + 1] & returns[beyond_right]
    return far[np.where(skip_left, beyond_left, i - 1)], far[np.where(skip_right, beyond_right, i + 1)]
