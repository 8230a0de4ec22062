"""Line segments from the runs of a scan: split-and-merge, total-least-squares fits.

1. ``pico.perception.runs`` cuts the valid points into runs, one
   continuous surface each.
2. Each run is split at the point farthest from its chord until every
   piece lies within ``split_tolerance`` of its chord (iterative end-point
   fit on a stack, a few numpy operations per piece).
3. Neighbouring pieces that are collinear are merged again, a short piece
   cut across a corner (a split a few beams off it) is given back to the
   two walls, and every piece is fitted by total least squares from summed
   moments (one ``np.add.reduceat`` for all pieces).

Each segment records how both its ends terminate (``EndKind``: joined to
the next segment, or as its run ends), which the node detector turns into
corner and end nodes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.perception.params import PerceptionConfig
from pico.perception.runs import EndKind, IntArray, Runs
from pico.perception.scan import BoolArray
from pico.types import FloatArray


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
    bounds = [*start.tolist(), m]
    stack = [(bounds[i], bounds[i + 1] - 1) for i in range(len(bounds) - 2, -1, -1)]
    out: list[int] = []
    while stack:
        s, e = stack.pop()
        if e - s < 2:
            out.append(s)
            continue
        # Only the ends are read as Python floats: converting every point (tolist) cost more.
        x0, y0 = float(x[s]), float(y[s])
        dx, dy = float(x[e]) - x0, float(y[e]) - y0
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
    unequal = vxx - vyy
    angle = 0.5 * np.arctan2(2.0 * vxy, unequal)
    return LineFits(n, cx, cy, angle, _rms(n, vxx, vyy, vxy, unequal))


def _rms(n: FloatArray, vxx: FloatArray, vyy: FloatArray, vxy: FloatArray, unequal: FloatArray) -> FloatArray:
    """Root-mean-square distance from the line: the smaller principal spread, per point."""
    spread = np.hypot(0.5 * unequal, vxy)
    least = np.maximum(0.5 * (vxx + vyy) - spread, 0.0)
    return np.sqrt(least / n)


def _union_rms(moments: FloatArray) -> FloatArray:
    """``fit_lines(moments).rms`` without the angles (the merge test reads only the spread)."""
    n, sx, sy, sxx, syy, sxy = moments
    cx, cy = sx / n, sy / n
    vxx, vyy, vxy = sxx - n * cx * cx, syy - n * cy * cy, sxy - n * cx * cy
    return _rms(n, vxx, vyy, vxy, vxx - vyy)


def extract_segments(runs: Runs, params: PerceptionConfig) -> tuple[Segment, ...]:
    """The straight walls of the runs (see ``find_runs``), in scan order (right to left)."""
    if runs.beam.size < max(params.segment_min_points, 2):
        return ()
    x, y = runs.x, runs.y
    starts = split_pieces(x, y, runs.start, params.split_tolerance)
    table = _moment_table(x, y)
    moments = np.add.reduceat(table, starts, axis=1)
    run_of = runs.start.searchsorted(starts, side="right") - 1
    fits = fit_lines(moments)
    keep = _not_merged(moments, fits, run_of, params)
    if not keep.all():
        starts, moments = starts[keep], np.add.reduceat(moments, keep.nonzero()[0], axis=1)
        run_of, fits = run_of[keep], fit_lines(moments)
    dissolved = _dissolve_chamfers(x, y, starts, fits, run_of=run_of, params=params)
    if dissolved.size != starts.size:
        starts, moments = dissolved, np.add.reduceat(table, dissolved, axis=1)
        run_of = runs.start.searchsorted(starts, side="right") - 1
        fits = fit_lines(moments)
    return _build(runs, starts, fits, run_of, params)


def _moment_table(x: FloatArray, y: FloatArray) -> FloatArray:
    """The rows 1, x, y, x^2, y^2, xy of every point, written in place (np.stack cost more)."""
    table = np.empty((6, x.size))
    table[0] = 1.0
    table[1], table[2] = x, y
    np.multiply(x, x, out=table[3])
    np.multiply(y, y, out=table[4])
    np.multiply(x, y, out=table[5])
    return table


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
    # The run and turn tests first, on Python ints and floats (the same turns to the bit, as in
    # ``_not_merged``): most scans have no piece between two of its run that turn by more than
    # 45 degrees, and then the chords are not needed.
    runs, angles = run_of.tolist(), fits.angle.tolist()
    bent = [
        p
        for p in range(1, k_count - 1)
        if runs[p - 1] == runs[p] == runs[p + 1]
        and abs(_wrap_half_turn_float(angles[p + 1] - angles[p - 1])) > 0.25 * math.pi
    ]
    if not bent:
        return starts
    ends = np.concatenate((starts[1:] - 1, [x.size - 1]))
    chord = np.hypot(x[ends] - x[starts], y[ends] - y[starts])
    candidates = [p for p in bent if chord[p] < 2.0 * params.corner_max_offset]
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
    # A handful of pieces: their runs and turns as Python ints and floats (Python's % on floats is
    # numpy's remainder, so the same turns to the bit). Most scans have no pair of one run
    # turning by less than merge_angle (neighbours meet at corners), and then the union fits,
    # some 15 numpy calls, are not needed.
    runs, angles = run_of.tolist(), fits.angle.tolist()
    straight = math.radians(params.merge_angle)
    maybe = [
        k
        for k in range(1, len(runs))
        if runs[k] == runs[k - 1] and abs(_wrap_half_turn_float(angles[k] - angles[k - 1])) < straight
    ]
    if maybe:
        union_rms = _union_rms(moments[:, 1:] + moments[:, :-1]).tolist()
        for k in maybe:
            keep[k] = not union_rms[k - 1] < 0.5 * params.split_tolerance
    return keep


def _wrap_half_turn_float(a: float) -> float:
    """The angle of an undirected line wrapped to [-pi/2, pi/2). Python's ``%`` on floats is
    numpy's remainder (C's fmod, then the divisor's sign), so this is the array form's value."""
    return (a + 0.5 * math.pi) % math.pi - 0.5 * math.pi


def _build(
    runs: Runs, starts: IntArray, fits: LineFits, run_of: IntArray, params: PerceptionConfig
) -> tuple[Segment, ...]:
    x, y, m = runs.x, runs.y, runs.x.size
    ends = np.concatenate((starts[1:] - 1, [m - 1]))
    # A scan has a handful of pieces: the arithmetic per piece runs on Python floats (the same
    # IEEE operations as numpy's, so the same bits), the trigonometry stays in numpy.
    s_l, e_l, run_l = starts.tolist(), ends.tolist(), run_of.tolist()
    xs, ys, xe, ye = x[starts].tolist(), y[starts].tolist(), x[ends].tolist(), y[ends].tolist()
    ux_l, uy_l = np.cos(fits.angle).tolist(), np.sin(fits.angle).tolist()
    cx_l, cy_l = fits.cx.tolist(), fits.cy.tolist()
    keep: list[int] = []
    lines: list[tuple[float, float, float, float]] = []  # ux, uy, t0, t1 of each kept piece
    for k in range(len(s_l)):
        ux, uy, cx, cy = ux_l[k], uy_l[k], cx_l[k], cy_l[k]
        # Direct each line from its first point to its last, and project both onto it.
        if (xe[k] - xs[k]) * ux + (ye[k] - ys[k]) * uy < 0:
            ux, uy = -ux, -uy
        t0 = (xs[k] - cx) * ux + (ys[k] - cy) * uy
        t1 = (xe[k] - cx) * ux + (ye[k] - cy) * uy
        if e_l[k] - s_l[k] + 1 >= params.segment_min_points and t1 - t0 >= params.segment_min_length:
            keep.append(k)
            lines.append((ux, uy, t0, t1))
    if not keep:
        return ()
    angles = np.arctan2(np.array([u[1] for u in lines]), np.array([u[0] for u in lines])).tolist()
    first_beam, last_beam, rms = runs.beam[starts].tolist(), runs.beam[ends].tolist(), fits.rms.tolist()
    kinds = _segment_end_kinds(runs, s_l, e_l, keep, run_l, join_gap=params.join_max_gap)
    out = []
    for k, (ux, uy, t0, t1), angle, (first, last) in zip(keep, lines, angles, kinds, strict=True):
        cx, cy = cx_l[k], cy_l[k]
        out.append(
            Segment(
                first_beam[k],
                last_beam[k],
                cx + t0 * ux,
                cy + t0 * uy,
                cx + t1 * ux,
                cy + t1 * uy,
                cx,
                cy,
                angle,
                rms[k],
                e_l[k] - s_l[k] + 1,
                run_l[k],
                first,
                last,
            )
        )
    return tuple(out)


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
