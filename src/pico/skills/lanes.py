"""Where PICO fits: free lanes ahead and to the sides, from what one scan has seen free.

Everything here works in the *aligned frame*: the robot frame turned by the
heading error so that x runs along the maze axis PICO is driving on. A lane
is a rectangle as wide as PICO plus its clearance on both sides:

* the front lane runs straight ahead; the first return inside it is the
  free distance ahead (the lane holds the laser, so nothing in it can hide
  behind something outside it);
* a side lane at column x runs from PICO's side outward, centred on x: the
  lane PICO would drive along after turning there. It is *open* (a gap in
  the wall) if every sample in it out to ``open_depth`` has been seen free,
  the beam towards the sample reaching beyond it, and *roomy* (PICO could go
  that way) if that holds out to ``roomy_depth``. A corner in front of the
  lane casts a shadow over its far part, so an opening seen from afar
  appears later than it is and shrinks to its real place as PICO comes
  closer.

An opening is a run of open side lanes that starts after a column where a
wall (or its shadow) was seen: a run that starts at the back of the window
is the corridor PICO has just come from, not a way to turn into (the seed
drives on "clear of the corner" for the same reason).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.skills.beams import Beams
from pico.types import FloatArray

BoolArray = npt.NDArray[np.bool_]


@dataclass(frozen=True, slots=True)
class LaneParams:
    lane_width: float  # m; PICO's width plus its clearance on both sides
    near_depth: float  # m from PICO's centre where a side lane starts
    open_depth: float  # m from PICO's centre a side lane must be free to, to count as open
    roomy_depth: float  # m it must be free to for PICO to be able to go that way
    step: float  # m between samples, both ways
    x_start: float  # m; first side-lane column (aligned frame)
    lookahead: float  # m; last side-lane column
    free_margin: float  # m a beam must reach beyond a sample for it to be free


@dataclass(frozen=True, slots=True)
class Opening:
    """A gap in the wall on one side, in aligned-frame x (m).

    ``near`` is the end of the wall before the gap, ``far`` the start of the
    wall after it, or inf when that wall has not been seen yet.
    """

    near: float
    far: float

    @property
    def width(self) -> float:
        return self.far - self.near


@dataclass(frozen=True, slots=True, eq=False)
class _Grid:
    columns: FloatArray  # (J,) centre x of each side lane
    cell_x: FloatArray  # (C,) x of the sample columns, C = J + 2 * half
    depths: FloatArray  # (K,) depth of the sample rows
    half: int  # sample columns on either side of a lane's centre
    # The samples in polar form, aligned frame, (2, K, C) for right and left. Turning
    # the frame by the heading error only shifts their angles, so this is computed once.
    angle: FloatArray
    distance: FloatArray
    roomy_rows: int  # the rows a roomy lane must be free in (depths up to roomy_depth)


@functools.lru_cache(maxsize=4)
def _grid(p: LaneParams) -> _Grid:
    half = max(1, round(0.5 * p.lane_width / p.step))
    j = max(1, math.floor((p.lookahead - p.x_start) / p.step + 1e-9) + 1)
    columns = np.asarray(p.x_start + p.step * np.arange(j), dtype=np.float64)
    cell_x = np.asarray(p.x_start + p.step * np.arange(-half, j + half), dtype=np.float64)
    k = max(1, math.floor((p.open_depth - p.near_depth) / p.step + 1e-9) + 1)
    depths = np.asarray(p.near_depth + p.step * np.arange(k), dtype=np.float64)
    depths[-1] = p.open_depth  # the last row is exactly the depth a lane must reach
    ax = np.broadcast_to(cell_x[None, None, :], (2, k, cell_x.size))
    ay = np.array([-1.0, 1.0])[:, None, None] * depths[None, :, None]
    angle, distance = np.arctan2(ay, ax), np.hypot(ax, ay)
    for a in (columns, cell_x, depths, angle, distance):
        a.flags.writeable = False
    roomy_rows = max(1, int(np.count_nonzero(depths <= p.roomy_depth + 1e-9)))
    return _Grid(columns, cell_x, depths, half, angle, distance, roomy_rows)


def lane_columns(p: LaneParams) -> FloatArray:
    """The centre x of every side-lane column (aligned frame)."""
    return _grid(p).columns


def seen_free(
    reach: FloatArray, beams: Beams, angle: FloatArray, distance: FloatArray, margin: float
) -> tuple[BoolArray, BoolArray]:
    """For query points in polar form (robot frame): (seen free, inside the field of view).

    ``reach`` is how far each beam saw free space (no return = its far
    limit). A point is seen free when both beams either side of it reach
    ``margin`` beyond it.
    """
    f = (angle - beams.angle_min) / beams.increment
    visible = (f >= 0.0) & (f <= beams.n - 1)
    i0 = np.clip(f, 0, beams.n - 1).astype(np.intp)
    i1 = np.minimum(i0 + 1, beams.n - 1)
    free = visible & (np.minimum(reach[i0], reach[i1]) >= distance + margin)
    return free, visible


@dataclass(frozen=True, slots=True, eq=False)
class SideLanes:
    """Per side-lane column (aligned frame): open (a gap), roomy (PICO can go), or blocked.

    ``open`` lanes are free to ``open_depth``: deeper than a corridor's own
    walls, so a run of them is a gap in the wall. ``roomy`` lanes are free to
    ``roomy_depth``: PICO, turned there, could drive on a little before it
    stopped again; in a room every side is roomy though none is a gap.
    """

    columns: FloatArray
    open: BoolArray  # (2, J): right (row 0) and left (row 1)
    roomy: BoolArray  # (2, J)
    blocked: BoolArray  # (2, J): something was seen within open_depth

    def open_at(self, row: int, x: float) -> bool | None:
        """The open lane of the column nearest ``x``; None beyond the first or last column."""
        j = self._column(x)
        return None if j is None else bool(self.open[row, j])

    def roomy_at(self, row: int, x: float) -> bool | None:
        """The roomy lane of the column nearest ``x``; None beyond the first or last column."""
        j = self._column(x)
        return None if j is None else bool(self.roomy[row, j])

    def _column(self, x: float) -> int | None:
        c = self.columns
        step = float(c[1] - c[0]) if c.size > 1 else 1.0
        j = round((x - float(c[0])) / step)
        return j if 0 <= j < c.size else None


def side_lanes(reach: FloatArray, beams: Beams, heading_error: float, p: LaneParams) -> SideLanes:
    """Which side lanes are open and roomy on the right and on the left, one scan."""
    g = _grid(p)
    # aligned -> robot frame: a direction in the aligned frame is heading_error less in PICO's
    free, visible = seen_free(reach, beams, g.angle - heading_error, g.distance, p.free_margin)
    # An unseen sample (outside the field of view, beside PICO's back) counts
    # as free: PICO has just been there. The lane's far row must be seen,
    # though, and a beam to it passes the rest of the lane.
    seen_bad = visible & ~free
    width = 2 * g.half + 1

    def lane_free(rows: int) -> tuple[npt.NDArray[np.bool_], npt.NDArray[np.int64]]:
        bad_in_lane = _window_sum(np.sum(seen_bad[:, :rows, :], axis=1), width)
        unseen_in_lane = _window_sum((~visible[:, rows - 1, :]).astype(np.int64), width)
        return (bad_in_lane == 0) & (unseen_in_lane == 0), bad_in_lane

    is_open, bad_deep = lane_free(g.depths.size)
    is_roomy, _ = lane_free(g.roomy_rows)
    return SideLanes(g.columns, is_open, is_roomy, bad_deep > 0)


def _window_sum(a: npt.NDArray[np.int64], width: int) -> npt.NDArray[np.int64]:
    """Sums of ``width`` consecutive entries along the last axis (valid part only)."""
    c = np.concatenate([np.zeros((*a.shape[:-1], 1), dtype=np.int64), np.cumsum(a, axis=-1)], axis=-1)
    result: npt.NDArray[np.int64] = c[..., width:] - c[..., :-width]
    return result


def openings(lanes: SideLanes, side_row: int, p: LaneParams) -> list[Opening]:
    """The openings on one side (row 0 right, 1 left), nearest first, from the lane columns.

    Edges are the lane's: a lane at the first open column just clears the
    wall before it, so that wall ends half a lane width before the column
    (within a sample step); likewise after the last one.
    """
    is_open = lanes.open[side_row]
    blocked = lanes.blocked[side_row]
    x = lanes.columns
    half = 0.5 * p.lane_width
    edges = np.flatnonzero(np.diff(np.concatenate([[0], is_open.astype(np.int8), [0]])))
    result: list[Opening] = []
    for first, stop in zip(edges[::2], edges[1::2], strict=True):
        if first == 0 or not blocked[first - 1]:
            continue  # not bounded behind by a wall that was seen
        last = stop - 1
        far = float(x[last]) + half if stop < x.size and blocked[stop] else math.inf
        result.append(Opening(float(x[first]) - half, far))
    return result


def refine_edges(opening: Opening, ax: FloatArray, ay: FloatArray, side: int, p: LaneParams) -> Opening:
    """Edges from the returns themselves, free of the lane samples' shadow and step.

    The wall before the gap ends at the last return beside it (on ``side``,
    no deeper than a lane must be free, at most a step past the lane
    estimate); the wall after it starts at the first return after the gap.
    Points are in the aligned frame.
    """
    depth = side * ay
    beside = (depth > 0.5 * p.lane_width - p.step) & (depth <= p.open_depth)
    before = beside & (ax <= opening.near + p.step)
    near = float(np.max(ax[before])) if np.any(before) else opening.near
    far = opening.far
    if math.isfinite(far):
        after = beside & (ax >= far - p.step) & (ax > near)
        if np.any(after):
            far = float(np.min(ax[after]))
    return Opening(near, far)


# Returns a front needs before it counts. Two wild readings side by side
# survive the 3-beam median (1% outliers: about one scan in a hundred has such
# a pair in the front lane), and one pair ahead made a dead end of an open
# corridor; a real wall or a wall end seen end-on gives more within 3 m.
_FRONT_RETURNS = 3


def front_free(ax: FloatArray, ay: FloatArray, lane_width: float, limit: float) -> float:
    """Free distance straight ahead in the front lane: the third-nearest return in it (or ``limit``)."""
    ahead = ax[(ax > 0.0) & (np.abs(ay) <= 0.5 * lane_width)]
    if ahead.size < _FRONT_RETURNS:
        return limit
    return float(np.partition(ahead, _FRONT_RETURNS - 1)[_FRONT_RETURNS - 1])


def side_distance(ax: FloatArray, ay: FloatArray, side: int, band: float) -> float:
    """Distance to the nearest return beside PICO (|x| <= band) on ``side`` (inf if none)."""
    depth = side * ay
    beside = (np.abs(ax) <= band) & (depth > 0.0)
    return float(np.min(depth[beside])) if np.any(beside) else math.inf
