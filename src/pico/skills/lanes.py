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

from pico.perception.scan import Beams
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
    reach_needed: FloatArray  # (2, K, C) distance + free_margin: how far a beam must reach
    last_rows: tuple[int, int]  # the far row of an open lane and of a roomy one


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
    reach_needed = distance + p.free_margin
    for a in (columns, cell_x, depths, angle, distance, reach_needed):
        a.flags.writeable = False
    roomy_rows = max(1, int(np.count_nonzero(depths <= p.roomy_depth + 1e-9)))
    last_rows = (k - 1, roomy_rows - 1)
    return _Grid(columns, cell_x, depths, half, angle, distance, roomy_rows, reach_needed, last_rows)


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
    return _seen_free(reach, beams, angle, distance + margin)


def _seen_free(
    reach: FloatArray, beams: Beams, angle: FloatArray, needed: FloatArray
) -> tuple[BoolArray, BoolArray]:
    """``seen_free`` with ``needed`` = distance + margin: the side lanes precompute it."""
    last = beams.n - 1
    f = (angle - beams.angle_min) / beams.increment
    visible = (f >= 0.0) & (f <= last)
    np.minimum(np.maximum(f, 0, out=f), last, out=f)  # np.clip, without its wrapper's cost
    # The nearer of each beam and the next, once per beam: one gather per sample instead of two.
    pair = np.empty_like(reach)
    np.minimum(reach[:-1], reach[1:], out=pair[:-1])
    pair[-1:] = reach[-1:]
    free = visible & (pair[f.astype(np.intp)] >= needed)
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
    free, visible = _seen_free(reach, beams, g.angle - heading_error, g.reach_needed)
    # An unseen sample (outside the field of view, beside PICO's back) counts
    # as free: PICO has just been there. The lane's far row must be seen,
    # though, and a beam to it passes the rest of the lane.
    seen_bad = visible & ~free
    # Per column, the bad samples down to the open and the roomy depth, and whether each far
    # row is unseen: (2 counts, 2 depths, 2 sides, C) summed over each lane's width at once.
    # The roomy rows are the open ones' first part: their sum is summed once, and only the two
    # far rows are counted (a cumulative sum over every row cost a fifth of the call).
    open_row, roomy_row = g.last_rows
    counts = np.empty((2, 2, 2, g.cell_x.size), dtype=np.int64)
    np.add.reduce(seen_bad[:, : roomy_row + 1, :], axis=1, out=counts[0, 1])
    np.add.reduce(seen_bad[:, roomy_row + 1 : open_row + 1, :], axis=1, out=counts[0, 0])
    counts[0, 0] += counts[0, 1]
    np.logical_not(visible[:, open_row, :], out=counts[1, 0], casting="unsafe")
    np.logical_not(visible[:, roomy_row, :], out=counts[1, 1], casting="unsafe")
    in_lane = _window_sum(counts, 2 * g.half + 1)
    bad, unseen = in_lane
    free_lane = (bad == 0) & (unseen == 0)
    return SideLanes(g.columns, free_lane[0], free_lane[1], bad[0] > 0)


def _window_sum(a: npt.NDArray[np.int64], width: int) -> npt.NDArray[np.int64]:
    """Sums of ``width`` consecutive entries along the last axis (valid part only)."""
    c = np.empty((*a.shape[:-1], a.shape[-1] + 1), dtype=np.int64)
    c[..., 0] = 0
    np.cumsum(a, axis=-1, out=c[..., 1:])  # written behind the leading zero: no concatenation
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
    padded = np.concatenate([[0], is_open.astype(np.int8), [0]])
    edges = (padded[1:] != padded[:-1]).nonzero()[0].tolist()  # where the lane opens or closes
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
    near = float(ax[before].max()) if before.any() else opening.near
    far = opening.far
    if math.isfinite(far):
        after = beside & (ax >= far - p.step) & (ax > near)
        if after.any():
            far = float(ax[after].min())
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


def side_distances(ax: FloatArray, ay: FloatArray, band: float) -> tuple[float, float]:
    """Distances to the nearest return beside PICO (|x| <= band) on the right and on the left (inf if
    none), sharing the band test."""
    beside = np.abs(ax) <= band
    right = beside & (ay < 0.0)
    left = beside & (ay > 0.0)
    # -ay is RIGHT * ay to the bit: a sign flip is exact
    return (
        float((-ay[right]).min()) if right.any() else math.inf,
        float(ay[left].min()) if left.any() else math.inf,
    )
