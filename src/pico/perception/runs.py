"""Runs: the valid points of a scan cut into continuous surfaces.

A run ends where the scan jumps (two neighbouring returns farther apart than
``jump_distance``: the 2017 design's SPIKE) or where more than
``max_dropout_gap`` beams in a row return nothing. Three things keep one
wall one run although its beams are not perfect:

- a few missing beams (dropouts) are stepped over;
- a few wild readings inside a wall, whose neighbours on both sides meet
  up, are dropped (``clutter_points``);
- a wall seen edge-on, far away, whose returns are sparse but evenly
  spaced along one line, is not cut between them (the grazing test).

Each run records how both its ends terminate (``EndKind``).
"""

from __future__ import annotations

import bisect
import enum
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.perception.params import PerceptionConfig
from pico.perception.scan import BoolArray, CleanScan
from pico.types import FloatArray

IntArray = npt.NDArray[np.intp]

GRAZING_LOOKAROUND = 3
"""Points on either side of a range jump used to tell a grazing wall from a real jump."""

GRAZING_EVEN = 3.0
"""The spacings of returns on the line side of a grazing gap agree within this factor."""

GRAZING_GROWTH = 2.0
"""Along a wall seen edge-on the spacing of returns s grows by about (1 + s / r)**2 per beam,
under 1.5 unless the wall is seen almost exactly along its length; a wider gap is a real one."""


class EndKind(enum.Enum):
    """How a run or a segment ends."""

    JOINED = "joined"  # the surface continues into the neighbouring segment
    JUMP_NEAR = "jump_near"  # the scan continues farther away: the surface really ends here
    JUMP_FAR = "jump_far"  # a nearer surface hides the rest: the end of what is seen
    NO_RETURN = "no_return"  # next to beams with no return: nothing else within range
    SCAN_EDGE = "scan_edge"  # the first or last beam of the scan
    CLUTTER = "clutter"  # next to points too few or scattered to be a wall


@dataclass(frozen=True, slots=True, eq=False)
class Runs:
    """The valid points (in scan order) and the runs they form."""

    beam: IntArray  # beam index of each valid point
    x: FloatArray
    y: FloatArray
    r: FloatArray
    start: IntArray  # first point of each run (index into the arrays above)
    end: IntArray  # last point of each run, inclusive
    start_kind: list[EndKind]
    end_kind: list[EndKind]


def find_runs(points: CleanScan, params: PerceptionConfig) -> Runs:
    """Cut the valid points into continuous surfaces."""
    beam = points.valid.nonzero()[0]
    x, y, r = points.x[beam], points.y[beam], points.ranges[beam]
    cut = _cuts(beam, x, y, params)
    if params.clutter_points > 0 and beam.size:
        keep = ~_bridgeable_clutter(beam, x, y, cut, params)
        if not keep.all():
            beam, x, y, r = beam[keep], x[keep], y[keep], r[keep]
            cut = _cuts(beam, x, y, params)
    at = cut.nonzero()[0]
    start = np.concatenate(([0], at + 1)).astype(np.intp) if beam.size else np.zeros(0, np.intp)
    end = np.concatenate((at, [beam.size - 1])).astype(np.intp) if beam.size else np.zeros(0, np.intp)
    start_kind, end_kind = _run_end_kinds(
        beam, r, start, end, beams=points.size, max_gap=params.max_dropout_gap
    )
    return Runs(beam, x, y, r, start, end, start_kind, end_kind)


def _cuts(beam: IntArray, x: FloatArray, y: FloatArray, params: PerceptionConfig) -> BoolArray:
    """cut[k]: points k and k+1 belong to different surfaces."""
    if beam.size < 2:
        return np.zeros(0, dtype=bool)
    missing = beam[1:] - beam[:-1] > params.max_dropout_gap + 1  # beams skipped (int: exact)
    gap = np.hypot(x[1:] - x[:-1], y[1:] - y[:-1])
    jump = gap > params.jump_distance
    # A grazing wall's gap is at most GRAZING_GROWTH times its neighbour's: test only those.
    # Jumps are a few a scan, so their neighbours are read one by one, not as whole-scan arrays.
    last_gap = gap.size - 1
    candidates = [
        k
        for k in (jump & ~missing).nonzero()[0].tolist()
        if gap[k] <= GRAZING_GROWTH * max(gap[k + 1] if k < last_gap else 0.0, gap[k - 1] if k else 0.0)
    ]
    if candidates:
        # Each candidate looks at the points up to the nearest stretch of no return.
        holes = missing.nonzero()[0].tolist()
        last = beam.size - 1
        for k in candidates:
            h = bisect.bisect_left(holes, k)
            lo = holes[h - 1] + 1 if h > 0 else 0
            hi = holes[h] if h < len(holes) else last
            a, b = max(lo, k - GRAZING_LOOKAROUND), min(hi, k + 1 + GRAZING_LOOKAROUND)
            if _grazing(x[a : b + 1].tolist(), y[a : b + 1].tolist(), k + 1 - a, params.split_tolerance):
                jump[k] = False
    return missing | jump


def _grazing(xs: list[float], ys: list[float], gap: int, tolerance: float) -> bool:
    """Is the gap before point ``gap`` the sparse sampling of one wall seen edge-on?

    Far along a wall at a glancing angle neighbouring returns are far apart
    although nothing separates them. Then the points on one side of the gap
    are evenly spaced along a line, and the first point beyond it continues
    that line, onwards, after a gap not much wider than their spacing (the
    wall may end just after it, so the points after that do not matter).
    """
    if gap < len(xs) - gap:
        # Take the line from the longer side, reversed so that it ends at the gap.
        xs, ys, gap = xs[::-1], ys[::-1], len(xs) - gap
    if gap < 2 or gap == len(xs):
        return False
    steps = [math.hypot(xs[i + 1] - xs[i], ys[i + 1] - ys[i]) for i in range(gap - 1)]
    if min(steps) <= 0.0 or max(steps) > GRAZING_EVEN * min(steps):
        return False  # not an even sampling: a corner, clutter or a wild reading on this side
    ax, ay, bx, by = xs[0], ys[0], xs[gap - 1], ys[gap - 1]
    chord = math.hypot(bx - ax, by - ay)
    if chord <= 0.0:
        return False  # even steps that fold back onto the first point: no line
    ux, uy = (bx - ax) / chord, (by - ay) / chord
    if math.hypot(xs[gap] - bx, ys[gap] - by) > GRAZING_GROWTH * steps[-1]:
        return False
    px, py = xs[gap], ys[gap]
    onwards = (px - bx) * ux + (py - by) * uy > 0.0
    return onwards and abs((px - ax) * uy - (py - ay) * ux) < 2.0 * tolerance


def _bridgeable_clutter(
    beam: IntArray, x: FloatArray, y: FloatArray, cut: BoolArray, params: PerceptionConfig
) -> BoolArray:
    """Points of tiny runs that sit inside one wall: a few wild readings, not a surface.

    At most ``clutter_points`` points, in one or more consecutive tiny runs
    (two wild readings are rarely close to each other), whose neighbours on
    both sides meet up (closer than ``jump_distance``, few beams apart)
    interrupt one wall; dropping them keeps the wall one run.
    """
    drop = np.zeros(beam.size, dtype=bool)
    at = cut.nonzero()[0].tolist()
    limit = params.clutter_points
    for i in range(len(at) - 1):  # the stretch after cut i: interior runs only
        first = at[i] + 1
        for j in range(i + 1, len(at)):
            last = at[j]
            if last - first + 1 > limit:
                break
            before, after = first - 1, last + 1
            beams_between = int(beam[after] - beam[before]) - 1
            close = math.hypot(x[after] - x[before], y[after] - y[before]) <= params.jump_distance
            if close and beams_between <= params.max_dropout_gap + limit:
                drop[first : last + 1] = True
                break
    return drop


def _run_end_kinds(
    beam: IntArray, r: FloatArray, start: IntArray, end: IntArray, *, beams: int, max_gap: int
) -> tuple[list[EndKind], list[EndKind]]:
    starts: list[EndKind] = []
    ends: list[EndKind] = []
    # A scan has a handful of runs: their ends' beams and ranges as Python ints and floats
    # (the same values and comparisons) cost fewer numpy scalar reads.
    b0, b1 = beam[start].tolist(), beam[end].tolist()
    r0, r1 = r[start].tolist(), r[end].tolist()
    last = start.size - 1
    for i in range(start.size):
        if i == 0:
            starts.append(EndKind.SCAN_EDGE if b0[i] <= max_gap else EndKind.NO_RETURN)
        else:
            starts.append(_boundary_kind(b0[i], r0[i], b1[i - 1], r1[i - 1], max_gap))
        if i == last:
            ends.append(EndKind.SCAN_EDGE if beams - 1 - b1[i] <= max_gap else EndKind.NO_RETURN)
        else:
            ends.append(_boundary_kind(b1[i], r1[i], b0[i + 1], r0[i + 1], max_gap))
    return starts, ends


def _boundary_kind(here_beam: int, here_r: float, other_beam: int, other_r: float, max_gap: int) -> EndKind:
    if abs(other_beam - here_beam) - 1 > max_gap:
        return EndKind.NO_RETURN
    return EndKind.JUMP_NEAR if here_r < other_r else EndKind.JUMP_FAR
