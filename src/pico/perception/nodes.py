"""Nodes (the 2017 design's landmarks) and the walls that connect them.

A node is a corner or an end of a wall, in the robot frame:

- CORNER, cause RIGHT_ANGLE: two walls meet at about 90 degrees.
- CORNER, cause SPIKE: a surface ends where the scan jumps to something
  farther (or to no return): a real edge of a wall, the design's SPIKE test.
- END: the visible part of a wall stops without the wall ending there:
  hidden behind a nearer surface, at the scan's edge, at clutter, or seen
  so edge-on that the wall may well go on between two beams.

Two detectors share this vocabulary. ``nodes_from_segments`` (the default)
places corners at the intersection of consecutive fitted segments, which
tolerates noise and missing beams; ``nodes_from_beams`` is the design's own
per-beam method (SPIKE and the 90-degree test with neighbours at a set
distance). IDs run from right to left in scan order, and two consecutive
nodes on one continuous surface are connected by a wall.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass

import numpy as np

from pico.perception.direction import snap
from pico.perception.params import PerceptionConfig
from pico.perception.runs import EndKind, IntArray, Runs
from pico.perception.scan import BoolArray, CleanScan
from pico.perception.segments import Segment
from pico.types import FloatArray

SEARCH_STEPS = 11
"""Binary-search passes for the 90-degree test's neighbours: 2**11 beams covers any run."""


class NodeType(enum.Enum):
    CORNER = "corner"
    END = "end"


class NodeCause(enum.Enum):
    RIGHT_ANGLE = "right_angle"  # two walls meet at about 90 degrees
    SPIKE = "spike"  # the surface ends at a range jump to something farther or to no return
    OCCLUDED = "occluded"  # a nearer surface hides the rest of the wall
    GRAZING = "grazing"  # seen so edge-on that its end cannot be placed (segment detector only)
    SCAN_EDGE = "scan_edge"  # the wall leaves the laser's field of view
    CLUTTER = "clutter"  # the wall is interrupted by points that fit no wall


NODE_OF_END: dict[EndKind, tuple[NodeType, NodeCause]] = {
    EndKind.JUMP_NEAR: (NodeType.CORNER, NodeCause.SPIKE),
    EndKind.NO_RETURN: (NodeType.CORNER, NodeCause.SPIKE),
    EndKind.JUMP_FAR: (NodeType.END, NodeCause.OCCLUDED),
    EndKind.SCAN_EDGE: (NodeType.END, NodeCause.SCAN_EDGE),
    EndKind.CLUTTER: (NodeType.END, NodeCause.CLUTTER),
}

PRIORITY = {NodeCause.RIGHT_ANGLE: 0, NodeCause.SPIKE: 1}
"""Which node survives when two overlap: a measured corner beats an edge beats an end."""


@dataclass(frozen=True, slots=True)
class Location:
    """A point relative to PICO, both polar (r, phi) and cartesian (x forward, y left)."""

    r: float
    phi: float
    x: float
    y: float

    @classmethod
    def at(cls, x: float, y: float) -> Location:
        return cls(math.hypot(x, y), math.atan2(y, x), x, y)


@dataclass(frozen=True, slots=True)
class Node:
    """A landmark of one scan: a corner or an end of a wall (the 2017 design's Node class)."""

    id: int  # 0 for the rightmost node, counting leftwards in scan order
    type: NodeType
    location: Location
    connections: tuple[int, ...]  # ids of the nodes a wall connects this one to
    lrf_index: int  # the beam closest to the node
    cause: NodeCause
    angle: float | None = None  # angle between the two walls, rad (right-angle corners only)
    concave: bool = False  # right-angle corners: an inside corner, its walls meeting away from PICO


@dataclass(slots=True)
class _Candidate:
    type: NodeType
    cause: NodeCause
    x: float
    y: float
    lrf_index: int
    chain: int  # candidates of one chain lie on one continuous surface, in order
    angle: float | None = None
    concave: bool = False
    order: int = 0  # position in detection order, the tie-break between overlapping nodes


def nodes_from_segments(
    segments: tuple[Segment, ...], dominant: float | None, increment: float, params: PerceptionConfig
) -> tuple[Node, ...]:
    """Corners where consecutive segments meet at about 90 degrees, plus the segments' free ends.

    ``increment`` is the scan's angle between beams: a free end seen so
    edge-on that the next beam would land more than ``edge_resolution``
    farther along the wall is no edge that can be placed (GRAZING), however
    clean the jump after it.
    """
    found: list[_Candidate] = []
    chain = -1

    def free_end(seg: Segment, kind: EndKind, x: float, y: float, index: int) -> _Candidate:
        node, cause = NODE_OF_END[kind]
        if cause is NodeCause.SPIKE and _unresolved(x, y, seg.angle, increment, params.edge_resolution):
            node, cause = NodeType.END, NodeCause.GRAZING
        return _Candidate(node, cause, x, y, index, chain)

    for i, seg in enumerate(segments):
        if seg.start_kind is not EndKind.JOINED:
            chain += 1
            found.append(free_end(seg, seg.start_kind, seg.x0, seg.y0, seg.start_index))
        if seg.end_kind is EndKind.JOINED and i + 1 < len(segments):
            corner = _right_angle(seg, segments[i + 1], dominant, params)
            if corner is not None:
                x, y, angle, concave = corner
                found.append(
                    _Candidate(
                        NodeType.CORNER, NodeCause.RIGHT_ANGLE, x, y, seg.end_index, chain, angle, concave
                    )
                )
        elif seg.end_kind is not EndKind.JOINED:
            found.append(free_end(seg, seg.end_kind, seg.x1, seg.y1, seg.end_index))
    return _finish(found, params)


def _unresolved(x: float, y: float, wall_angle: float, increment: float, resolution: float) -> bool:
    """Would the next beam past (x, y) meet the wall more than ``resolution`` farther along?

    Beams a small angle apart land ``r * increment / sin(a)`` apart along a
    wall that the beam meets at angle ``a``.
    """
    r = math.hypot(x, y)
    along = abs(math.sin(wall_angle - math.atan2(y, x)))
    return r * increment > resolution * along


def _right_angle(
    a: Segment, b: Segment, dominant: float | None, params: PerceptionConfig
) -> tuple[float, float, float, bool] | None:
    """The corner between two joined segments, when they meet at about 90 degrees.

    The turn from ``a`` to ``b`` is measured on the fitted directions; when
    both segments lie along the dominant axes, their snapped directions are
    used instead (a short wall's own fit is the noisier estimate). The
    corner is where the lines cross, which must be near where the points
    meet: two lines that cross far away form no corner here.
    """
    ua, ub = a.angle, b.angle
    sa, sb = snap(ua, dominant, params.snap_tolerance), snap(ub, dominant, params.snap_tolerance)
    turn = _wrap(ub - ua)
    tolerance = math.radians(params.corner_angle_tolerance)
    if sa is not None and sb is not None:
        snapped = _wrap(sb - sa)
        if abs(abs(snapped) - 0.5 * math.pi) > 0.01 or abs(abs(turn) - 0.5 * math.pi) > tolerance:
            return None
        ua, ub, turn = sa, sb, snapped
    elif abs(abs(turn) - 0.5 * math.pi) > tolerance:
        return None
    cross = math.sin(ub - ua)
    # Line a: (cx_a, cy_a) + t (cos ua, sin ua); solve for the point on line b.
    dx, dy = b.cx - a.cx, b.cy - a.cy
    t = (dx * math.sin(ub) - dy * math.cos(ub)) / cross
    x, y = a.cx + t * math.cos(ua), a.cy + t * math.sin(ua)
    mx, my = 0.5 * (a.x1 + b.x0), 0.5 * (a.y1 + b.y0)
    if math.hypot(x - mx, y - my) > params.corner_max_offset:
        return None
    return x, y, abs(turn), turn > 0.0


def nodes_from_beams(points: CleanScan, runs: Runs, params: PerceptionConfig) -> tuple[Node, ...]:
    """The design's per-beam detector: run ends (SPIKE, scan edges) and the 90-degree test."""
    found: list[_Candidate] = []
    corner_at, cosines, concave = right_angle_test(
        runs, params.right_angle_distance, params.right_angle_tolerance
    )
    corners = iter(corner_at.nonzero()[0])
    nxt = next(corners, None)
    for run in range(runs.start.size):
        s, e = int(runs.start[run]), int(runs.end[run])
        kind, cause = NODE_OF_END[runs.start_kind[run]]
        found.append(_Candidate(kind, cause, float(runs.x[s]), float(runs.y[s]), int(runs.beam[s]), run))
        while nxt is not None and nxt <= e:
            k = int(nxt)
            angle = math.acos(max(-1.0, min(1.0, float(cosines[k]))))
            found.append(
                _Candidate(
                    NodeType.CORNER,
                    NodeCause.RIGHT_ANGLE,
                    float(runs.x[k]),
                    float(runs.y[k]),
                    int(runs.beam[k]),
                    run,
                    angle,
                    bool(concave[k]),
                )
            )
            nxt = next(corners, None)
        kind, cause = NODE_OF_END[runs.end_kind[run]]
        found.append(_Candidate(kind, cause, float(runs.x[e]), float(runs.y[e]), int(runs.beam[e]), run))
    return _finish(found, params)


def right_angle_test(
    runs: Runs, distance: float, tolerance_deg: float
) -> tuple[BoolArray, FloatArray, BoolArray]:
    """The 90-degree test at every point: (is a corner, cos of the angle, concave).

    For each point, the previous and next points of its run that lie at
    least ``distance`` away are found (a binary search on the index offset,
    all points at once). By the cosine rule the angle at the point follows
    from the three distances; it is 90 degrees exactly when Pythagoras
    holds. Only the best point of each stretch that passes is a corner.
    """
    m = runs.x.size
    if m == 0:
        return np.zeros(0, bool), np.zeros(0), np.zeros(0, bool)
    run_id = np.repeat(np.arange(runs.start.size), runs.end - runs.start + 1)
    first, last = runs.start[run_id], runs.end[run_id]
    k = np.arange(m)
    nxt = _neighbour_at(runs.x, runs.y, k, last - k, distance=distance, sign=+1)
    prv = _neighbour_at(runs.x, runs.y, k, k - first, distance=distance, sign=-1)
    ok = (nxt >= 0) & (prv >= 0)
    n, p = np.where(ok, nxt, k), np.where(ok, prv, k)
    ax, ay = runs.x[p] - runs.x, runs.y[p] - runs.y
    bx, by = runs.x[n] - runs.x, runs.y[n] - runs.y
    a2, b2 = ax * ax + ay * ay, bx * bx + by * by
    c2 = (runs.x[n] - runs.x[p]) ** 2 + (runs.y[n] - runs.y[p]) ** 2
    cos = np.where(ok, (a2 + b2 - c2) / (2.0 * np.sqrt(np.maximum(a2 * b2, 1e-18))), 1.0)
    passing = ok & (np.abs(cos) < math.sin(math.radians(tolerance_deg)))
    concave = (-ax) * by - (-ay) * bx > 0.0
    best = np.zeros(m, dtype=bool)
    if passing.any():
        # One corner per stretch of passing points: the one nearest 90 degrees.
        at = passing.nonzero()[0]
        new = np.concatenate(([True], (np.diff(at) > 1) | (run_id[at][1:] != run_id[at][:-1])))
        group = np.cumsum(new) - 1
        score = np.abs(cos[at])
        low = np.minimum.reduceat(score, new.nonzero()[0])
        hit = at[score == low[group]]
        hit_group = group[np.searchsorted(at, hit)]
        best[hit[np.concatenate(([True], hit_group[1:] != hit_group[:-1]))]] = True
    return best, cos, concave


def _neighbour_at(
    x: FloatArray, y: FloatArray, k: IntArray, room: IntArray, *, distance: float, sign: int
) -> IntArray:
    """Index of the first point at least ``distance`` from each point k, within ``room`` steps; -1 if none."""
    hi = np.maximum(room, 0)
    far = k + sign * hi
    found = (hi >= 1) & (np.hypot(x[far] - x, y[far] - y) >= distance)
    # Points without such a neighbour search the empty range [0, 0]: j stays k.
    lo = found.astype(np.intp)
    hi = np.where(found, hi, 0)
    for _ in range(SEARCH_STEPS):
        if not (lo < hi).any():
            break
        mid = (lo + hi) // 2
        j = k + sign * mid
        reached = np.hypot(x[j] - x, y[j] - y) >= distance
        hi = np.where(reached, mid, hi)
        lo = np.where(reached, lo, mid + 1)
    return np.where(found, k + sign * hi, -1)


def _finish(found: list[_Candidate], params: PerceptionConfig) -> tuple[Node, ...]:
    """Drop nodes on the robot and overlapping ones, number them, connect them."""
    hx, hy = params.footprint.half_length, params.footprint.half_width
    found = [c for c in found if not (abs(c.x) <= hx and abs(c.y) <= hy)]
    for i, c in enumerate(found):
        c.order = i
    found = _suppress_overlaps(found, params.node_overlap_radius)
    found.sort(key=lambda c: (c.lrf_index, c.order))
    links: list[list[int]] = [[] for _ in found]
    for i in range(1, len(found)):
        if found[i].chain == found[i - 1].chain:
            links[i].append(i - 1)
            links[i - 1].append(i)
    return tuple(
        Node(
            id=i,
            type=c.type,
            location=Location.at(c.x, c.y),
            connections=tuple(links[i]),
            lrf_index=c.lrf_index,
            cause=c.cause,
            angle=c.angle,
            concave=c.concave,
        )
        for i, c in enumerate(found)
    )


def _suppress_overlaps(found: list[_Candidate], radius: float) -> list[_Candidate]:
    """Keep one node of each cluster closer than ``radius``, by priority then scan order."""
    if len(found) < 2 or radius <= 0.0:
        return found
    kept: list[_Candidate] = []
    hypot = math.hypot
    for c in sorted(found, key=lambda c: (PRIORITY.get(c.cause, 2), c.order)):
        x, y = c.x, c.y
        for k in kept:
            if hypot(x - k.x, y - k.y) < radius:
                break
        else:
            kept.append(c)
    return kept


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def walls_of(nodes: tuple[Node, ...]) -> tuple[tuple[int, int], ...]:
    """Each wall once, as the ids (lower first) of the two nodes it connects."""
    return tuple((n.id, j) for n in nodes for j in n.connections if j > n.id)
