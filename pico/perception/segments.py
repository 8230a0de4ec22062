"""Line segments from an ordered scan: runs, split-and-merge, total-least-squares fits.

1. The valid points are cut into *runs* (one continuous surface each) at
   range jumps and at stretches of no return; a few missing or wild beams
   inside a wall (dropouts, outliers) do not cut it.
2. Each run is split at the point farthest from its chord until every
   piece lies within ``split_tolerance`` of its chord (iterative end-point
   fit on a stack, a few numpy operations per piece).
3. Neighbouring pieces that are collinear are merged again, a short piece
   cut across a corner (a split a few beams off it) is given back to the
   two walls, and every piece is fitted by total least squares from summed
   moments (one ``np.add.reduceat`` for all pieces).

Each segment records how both its ends terminate (``EndKind``), which the
node detector turns into corner and end nodes.
"""

from __future__ import annotations

import bisect
import enum
import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.perception.params import PerceptionConfig
from pico.perception.preprocess import BoolArray, ScanPoints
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
    """How a segment's end terminates."""

    JOINED = "joined"  # the surface continues into the neighbouring segment
    JUMP_NEAR = "jump_near"  # the scan continues farther away: the surface really ends here
    JUMP_FAR = "jump_far"  # a nearer surface hides the rest: the end of what is seen
    NO_RETURN = "no_return"  # next to beams with no return: nothing else within range
    SCAN_EDGE = "scan_edge"  # the first or last beam of the scan
    CLUTTER = "clutter"  # next to points too few or scattered to be a wall


@dataclass(frozen=True, slots=True)
class Segment:
    """A straight piece of wall in the robot frame, from its rightmost to its leftmost beam."""

    start_index: int  # beam index of the first (rightmost) point
    end_index: int  # beam index of the last point
    x0: float  # first point projected onto the fitted line
    y0: float
    x1: float  # last point projected onto the fitted line
    y1: float
    cx: float  # centroid of the points: the fitted line passes through it
    cy: float
    angle: float  # direction from (x0, y0) to (x1, y1), rad
    rms: float  # root-mean-square distance of the points from the line, m
    points: int
    run: int  # segments of one run belong to one continuous surface
    start_kind: EndKind
    end_kind: EndKind

    @property
    def length(self) -> float:
        return math.hypot(self.x1 - self.x0, self.y1 - self.y0)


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


def find_runs(points: ScanPoints, params: PerceptionConfig) -> Runs:
    """Cut the valid points into continuous surfaces."""
    beam = np.flatnonzero(points.valid)
    x, y, r = points.x[beam], points.y[beam], points.ranges[beam]
    cut = _cuts(beam, x, y, params)
    if params.clutter_points > 0 and beam.size:
        keep = ~_bridgeable_clutter(beam, x, y, cut, params)
        if not keep.all():
            beam, x, y, r = beam[keep], x[keep], y[keep], r[keep]
            cut = _cuts(beam, x, y, params)
    at = np.flatnonzero(cut)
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
    missing = beam[1:] - beam[:-1] - 1 > params.max_dropout_gap
    gap = np.hypot(x[1:] - x[:-1], y[1:] - y[:-1])
    jump = gap > params.jump_distance
    # A grazing wall's gap is at most GRAZING_GROWTH times its neighbour's: test only those.
    step = np.zeros_like(gap)
    step[:-1] = gap[1:]
    step[1:] = np.maximum(step[1:], gap[:-1])
    candidates = np.flatnonzero(jump & ~missing & (gap <= GRAZING_GROWTH * step)).tolist()
    if candidates:
        # Each candidate looks at the points up to the nearest stretch of no return.
        holes = np.flatnonzero(missing).tolist()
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
    at = np.flatnonzero(cut).tolist()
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
    for i in range(start.size):
        s, e = int(start[i]), int(end[i])
        if i == 0:
            starts.append(EndKind.SCAN_EDGE if beam[s] <= max_gap else EndKind.NO_RETURN)
        else:
            starts.append(_boundary_kind(beam, r, s, int(end[i - 1]), max_gap))
        if i == start.size - 1:
            ends.append(EndKind.SCAN_EDGE if beams - 1 - beam[e] <= max_gap else EndKind.NO_RETURN)
        else:
            ends.append(_boundary_kind(beam, r, e, int(start[i + 1]), max_gap))
    return starts, ends


def _boundary_kind(beam: IntArray, r: FloatArray, here: int, other: int, max_gap: int) -> EndKind:
    if abs(int(beam[other]) - int(beam[here])) - 1 > max_gap:
        return EndKind.NO_RETURN
    return EndKind.JUMP_NEAR if r[here] < r[other] else EndKind.JUMP_FAR


def split_pieces(x: FloatArray, y: FloatArray, start: IntArray, tolerance: float) -> IntArray:
    """Split every run at its point farthest from the chord until all fit the tolerance.

    ``start`` holds the first point of each run (runs tile the arrays); the
    result holds the first point of each piece, the split point ending the
    piece before it. Each piece costs a handful of numpy operations on a
    view of its points (the signed distance from the chord is a linear
    function of the point, so its extremes are an argmax and an argmin),
    which measured faster than splitting all pieces of a level together.
    """
    m = x.size
    xl, yl = x.tolist(), y.tolist()
    bounds = [*start.tolist(), m]
    stack = [(bounds[i], bounds[i + 1] - 1) for i in range(len(bounds) - 2, -1, -1)]
    out: list[int] = []
    while stack:
        s, e = stack.pop()
        if e - s < 2:
            out.append(s)
            continue
        x0, y0 = xl[s], yl[s]
        dx, dy = xl[e] - x0, yl[e] - y0
        chord = math.hypot(dx, dy)
        if chord < 1e-9:  # the run returns to where it began: split at its farthest point
            k = int(np.hypot(x[s : e + 1] - x0, y[s : e + 1] - y0).argmax())
            worst = math.inf
        else:
            d = x[s : e + 1] * dy - y[s : e + 1] * dx
            c = x0 * dy - y0 * dx
            hi, lo = int(d.argmax()), int(d.argmin())
            k, worst = (hi, float(d[hi]) - c) if d[hi] - c >= c - d[lo] else (lo, c - float(d[lo]))
            worst /= chord
        if worst <= tolerance or not 0 < k < e - s:
            out.append(s)
            continue
        stack.append((s + k + 1, e))
        stack.append((s, s + k))
    return np.array(out, dtype=np.intp)


@dataclass(frozen=True, slots=True, eq=False)
class LineFits:
    """Total-least-squares lines of consecutive pieces (one entry per piece)."""

    n: FloatArray
    cx: FloatArray
    cy: FloatArray
    angle: FloatArray  # of the principal axis, in (-pi/2, pi/2]
    rms: FloatArray


def fit_lines(moments: FloatArray) -> LineFits:
    """Lines from the summed moments (n, sx, sy, sxx, syy, sxy) of each piece, shape (6, K)."""
    n, sx, sy, sxx, syy, sxy = moments
    cx, cy = sx / n, sy / n
    vxx, vyy, vxy = sxx - n * cx * cx, syy - n * cy * cy, sxy - n * cx * cy
    angle = 0.5 * np.arctan2(2.0 * vxy, vxx - vyy)
    spread = np.hypot(0.5 * (vxx - vyy), vxy)
    least = np.maximum(0.5 * (vxx + vyy) - spread, 0.0)
    return LineFits(n, cx, cy, angle, np.sqrt(least / n))


def extract_segments(runs: Runs, params: PerceptionConfig) -> tuple[Segment, ...]:
    """The straight walls of the runs (see ``find_runs``), in scan order (right to left)."""
    if runs.beam.size < max(params.segment_min_points, 2):
        return ()
    x, y = runs.x, runs.y
    starts = split_pieces(x, y, runs.start, params.split_tolerance)
    table = np.stack((np.ones_like(x), x, y, x * x, y * y, x * y))
    moments = np.add.reduceat(table, starts, axis=1)
    run_of = np.searchsorted(runs.start, starts, side="right") - 1
    fits = fit_lines(moments)
    keep = _not_merged(moments, fits, run_of, params)
    if not keep.all():
        starts, moments = starts[keep], np.add.reduceat(moments, np.flatnonzero(keep), axis=1)
        run_of, fits = run_of[keep], fit_lines(moments)
    dissolved = _dissolve_chamfers(x, y, starts, fits, run_of=run_of, params=params)
    if dissolved.size != starts.size:
        starts, moments = dissolved, np.add.reduceat(table, dissolved, axis=1)
        run_of = np.searchsorted(runs.start, starts, side="right") - 1
        fits = fit_lines(moments)
    return _build(runs, starts, fits, run_of, params)


def _dissolve_chamfers(
    x: FloatArray,
    y: FloatArray,
    starts: IntArray,
    fits: LineFits,
    *,
    run_of: IntArray,
    params: PerceptionConfig,
) -> IntArray:
    """Give the points of a short piece cut across a corner back to the two walls.

    When a split lands a few beams off a corner, the next split cuts the
    corner off as a short slanted piece (a chamfer) and the corner is lost.
    A short piece between two pieces of its run that turn by more than 45
    degrees, whose lines cross near it, is such a chamfer: each of its
    points goes to the nearer of the two lines (one boundary, at the least
    total distance), and the piece is gone.
    """
    k_count = starts.size
    if k_count < 3:
        return starts
    ends = np.append(starts[1:] - 1, x.size - 1)
    chord = np.hypot(x[ends] - x[starts], y[ends] - y[starts])
    turn = np.abs(_wrap_half_turn(fits.angle[2:] - fits.angle[:-2]))
    middle = np.arange(1, k_count - 1)
    candidates = middle[
        (run_of[:-2] == run_of[1:-1])
        & (run_of[2:] == run_of[1:-1])
        & (chord[1:-1] < 2.0 * params.corner_max_offset)
        & (turn > 0.25 * math.pi)
    ].tolist()
    if not candidates:
        return starts
    new_starts = starts.tolist()
    gone: set[int] = set()
    for p in candidates:
        if p - 1 in gone:
            continue
        a, b = p - 1, p + 1
        ca, sa = math.cos(fits.angle[a]), math.sin(fits.angle[a])
        cb, sb = math.cos(fits.angle[b]), math.sin(fits.angle[b])
        cross = ca * sb - sa * cb
        dx, dy = fits.cx[b] - fits.cx[a], fits.cy[b] - fits.cy[a]
        t = (dx * sb - dy * cb) / cross
        if (
            math.hypot(fits.cx[a] + t * ca - fits.cx[p], fits.cy[a] + t * sa - fits.cy[p])
            > params.corner_max_offset
        ):
            continue
        s, e = int(starts[p]), int(ends[p])
        px, py = x[s : e + 1], y[s : e + 1]
        to_a = np.abs((px - fits.cx[a]) * sa - (py - fits.cy[a]) * ca)
        to_b = np.abs((px - fits.cx[b]) * sb - (py - fits.cy[b]) * cb)
        # cost[j]: the first j points go to a, the rest to b
        cost = np.concatenate(([0.0], np.cumsum(to_a))) + np.concatenate((np.cumsum(to_b[::-1])[::-1], [0.0]))
        new_starts[b] = s + int(np.argmin(cost))
        gone.add(p)
    return np.array([v for i, v in enumerate(new_starts) if i not in gone], dtype=np.intp)


def _not_merged(moments: FloatArray, fits: LineFits, run_of: IntArray, params: PerceptionConfig) -> BoolArray:
    """Which pieces start a wall: False for those that continue the piece before in one straight line."""
    keep = np.ones(run_of.size, dtype=bool)
    if run_of.size < 2:
        return keep
    same_run = run_of[1:] == run_of[:-1]
    turn = np.abs(_wrap_half_turn(fits.angle[1:] - fits.angle[:-1]))
    union = fit_lines(moments[:, 1:] + moments[:, :-1])
    keep[1:] = ~(
        same_run & (turn < math.radians(params.merge_angle)) & (union.rms < 0.5 * params.split_tolerance)
    )
    return keep


def _wrap_half_turn(a: FloatArray) -> FloatArray:
    """Angles of undirected lines wrapped to [-pi/2, pi/2)."""
    return (a + 0.5 * math.pi) % math.pi - 0.5 * math.pi


def _build(
    runs: Runs, starts: IntArray, fits: LineFits, run_of: IntArray, params: PerceptionConfig
) -> tuple[Segment, ...]:
    x, y, m = runs.x, runs.y, runs.x.size
    ends = np.append(starts[1:] - 1, m - 1)
    # Direct each line from its first point to its last, and project both onto it.
    ux, uy = np.cos(fits.angle), np.sin(fits.angle)
    flip = (x[ends] - x[starts]) * ux + (y[ends] - y[starts]) * uy < 0
    ux, uy = np.where(flip, -ux, ux), np.where(flip, -uy, uy)
    t0 = (x[starts] - fits.cx) * ux + (y[starts] - fits.cy) * uy
    t1 = (x[ends] - fits.cx) * ux + (y[ends] - fits.cy) * uy
    accepted = (ends - starts + 1 >= params.segment_min_points) & (t1 - t0 >= params.segment_min_length)
    keep = np.flatnonzero(accepted)
    if keep.size == 0:
        return ()
    cx, cy, ux, uy, t0, t1 = (v[keep] for v in (fits.cx, fits.cy, ux, uy, t0, t1))
    columns = (
        runs.beam[starts[keep]],
        runs.beam[ends[keep]],
        cx + t0 * ux,
        cy + t0 * uy,
        cx + t1 * ux,
        cy + t1 * uy,
        cx,
        cy,
        np.arctan2(uy, ux),
        fits.rms[keep],
        ends[keep] - starts[keep] + 1,
        run_of[keep],
    )
    kinds = _segment_end_kinds(
        runs, starts.tolist(), ends.tolist(), keep.tolist(), run_of.tolist(), join_gap=params.join_max_gap
    )
    rows = zip(*(c.tolist() for c in columns), kinds, strict=True)
    return tuple(Segment(*row[:12], *row[12]) for row in rows)


def _segment_end_kinds(
    runs: Runs, starts: list[int], ends: list[int], keep: list[int], run_of: list[int], *, join_gap: float
) -> list[tuple[EndKind, EndKind]]:
    """How each accepted piece ends: joined to its neighbour, or as its run ends.

    Rejected pieces (too short) between two accepted ones of a run are
    bridged when they span at most ``join_gap``, as are those between an
    accepted piece and its run's end; longer ones are clutter.
    """
    x, y = runs.x, runs.y

    def bridged(a: int, b: int) -> bool:
        return a + 1 == b or math.hypot(float(x[b] - x[a]), float(y[b] - y[a])) <= join_gap

    out: list[tuple[EndKind, EndKind]] = []
    for j, k in enumerate(keep):
        run = run_of[k]
        s, e = starts[k], ends[k]
        prev = keep[j - 1] if j > 0 and run_of[keep[j - 1]] == run else None
        nxt = keep[j + 1] if j + 1 < len(keep) and run_of[keep[j + 1]] == run else None
        if prev is not None:
            first = EndKind.JOINED if bridged(ends[prev], s) else EndKind.CLUTTER
        else:
            run_s = int(runs.start[run])
            first = runs.start_kind[run] if run_s == s or bridged(run_s, s) else EndKind.CLUTTER
        if nxt is not None:
            last = EndKind.JOINED if bridged(e, starts[nxt]) else EndKind.CLUTTER
        else:
            run_e = int(runs.end[run])
            last = runs.end_kind[run] if run_e == e or bridged(e, run_e) else EndKind.CLUTTER
        out.append((first, last))
    return out
