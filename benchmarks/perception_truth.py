"""Ground truth for the perception benchmark, from a world's geometry alone.

Nothing here looks at a scan or at perception's output: the truth comes from
the union of the world's wall and (closed) door rectangles.

- A *corner* is a vertex of that union where the free space turns by about
  90 degrees: concave (an inside corner, free space 90 degrees wide) or
  convex (a wall's outer corner, free space 270 degrees wide). Each has two
  *faces*, the boundary edges leaving it, with their lengths.
- A *dead end* is a pair of concave corners joined by one straight face (the
  end wall) whose other faces (the side walls) leave in the same direction.
  It is *door-shaped* when the rules would allow a door there (end wall
  0.5-1.5 m, side walls at least 0.3 m) and *borderline* when it misses
  that by less than perception's own uncertainty; a world door is the end
  wall of one of them.

Visibility is exact line of sight: a segment from the laser to a point just
off the surface, tested against every rectangle edge.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.maze import World, door_rows, rectangle_edges, wall_rectangles
from pico.types import FloatArray
from sim.geometry import point_segment_distance

BoolArray = npt.NDArray[np.bool_]

PROBE = 0.015  # [m] radius of the ring probed around a vertex: above the mm steps where jittered walls
#                   meet, under a third of the thinnest wall (5 cm), so a wall end still reads as a corner
RING = 32  # directions probed around a vertex (11.25 degrees apart)
BISECTIONS = 8  # refine each face direction to 11.25 / 2**8 degrees
FACE_STEP = 0.02  # [m] resolution of face lengths
FACE_MAX = 2.0  # [m] faces are measured up to this length (longer is "long")
FOLLOW = 0.015  # [m] a followed face may wander this far across itself per step (walls are 5 cm or more)
FOLLOW_TURN = 20.0  # [deg] a face that turns more than this from its start has ended
MERGE = 0.02  # [m] corners closer than this are one (a rectangle corner and an edge crossing at one place)
CORNER_FREE = {True: (60.0, 120.0), False: (240.0, 300.0)}  # free arc (deg) of concave / convex corners
PARALLEL = math.cos(math.radians(15.0))  # side walls of a dead end leave within 15 degrees of each other
TIP_MATCH = 0.06  # [m] a face followed from one corner ends this close to the corner at its other end

DOOR_WIDTH = (0.5, 1.5)  # [m] the rules' end wall
DOOR_DEPTH = 0.3  # [m] the rules' side walls
SLACK = 0.02  # [m] door-shaped within this of the rules (the geometry's own rounding)
BORDERLINE_WIDTH = (0.4, 1.6)  # [m] near enough to the rules that a detection there is no error
BORDERLINE_DEPTH = 0.2


@dataclass(frozen=True, eq=False)
class Geometry:
    """A world's solid rectangles (walls and closed doors) with their edges."""

    rects: FloatArray  # (N, 4, 2), counter-clockwise
    edges: FloatArray  # (4N, 4) x0, y0, x1, y1

    @classmethod
    def of(cls, world: World) -> Geometry:
        rects = wall_rectangles(world.walls)
        if world.doors:
            rects = np.concatenate([rects, wall_rectangles(door_rows(world.doors))])
        return cls(rects, rectangle_edges(rects))

    def occupied(self, points: FloatArray) -> BoolArray:
        """Whether each point (M, 2) lies in some rectangle (boundary included)."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        out = np.zeros(len(pts), dtype=bool)
        a = self.rects  # (N, 4, 2)
        e = np.roll(a, -1, axis=1) - a
        for lo in range(0, len(pts), 4096):  # bounded memory: chunk x N x 4
            p = pts[lo : lo + 4096, None, None, :] - a[None]
            cross: FloatArray = e[None, ..., 0] * p[..., 1] - e[None, ..., 1] * p[..., 0]
            out[lo : lo + 4096] = np.any(np.all(cross >= 0.0, axis=2), axis=1)
        return out

    def visible(self, origin: FloatArray, points: FloatArray, reach: float) -> BoolArray:
        """Whether the segment from ``origin`` to each point crosses no rectangle edge.

        Only edges within ``reach`` of the origin are tested: callers ask
        about points nearer than that.
        """
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
        e = self.edges
        near = (
            (np.minimum(e[:, 0], e[:, 2]) <= origin[0] + reach)
            & (np.maximum(e[:, 0], e[:, 2]) >= origin[0] - reach)
            & (np.minimum(e[:, 1], e[:, 3]) <= origin[1] + reach)
            & (np.maximum(e[:, 1], e[:, 3]) >= origin[1] - reach)
        )
        e = e[near]
        if len(e) == 0 or len(pts) == 0:
            return np.ones(len(pts), dtype=bool)
        ax, ay, bx, by = (c[None, :] for c in e.T)
        px, py = origin
        qx, qy = pts[:, 0:1], pts[:, 1:2]
        d1 = (bx - ax) * (py - ay) - (by - ay) * (px - ax)
        d2 = (bx - ax) * (qy - ay) - (by - ay) * (qx - ax)
        d3 = (qx - px) * (ay - py) - (qy - py) * (ax - px)
        d4 = (qx - px) * (by - py) - (qy - py) * (bx - px)
        clear: BoolArray = ~((d1 * d2 < 0.0) & (d3 * d4 < 0.0)).any(axis=1)
        return clear


@dataclass(frozen=True, eq=False)
class Corners:
    """All corners of a world, as arrays over corners."""

    xy: FloatArray  # (V, 2)
    concave: BoolArray  # (V,)
    face: FloatArray  # (V, 2, 2): unit direction of each face from the vertex
    normal: FloatArray  # (V, 2, 2): unit normal of each face towards free space
    length: FloatArray  # (V, 2): how far each face runs as one wall from the vertex (capped at FACE_MAX)
    tip: FloatArray  # (V, 2, 2): where each face, followed from the vertex, ends
    outward: FloatArray  # (V, 2): unit bisector of the free arc

    def __len__(self) -> int:
        return len(self.xy)


@dataclass(frozen=True, eq=False)
class DeadEnd:
    """A dead end: end wall from a to b (corners on the wall's face), side walls along ``inward``."""

    a: FloatArray
    b: FloatArray
    inward: FloatArray  # unit normal of the end wall into the dead end
    side_a: FloatArray  # unit direction of the side wall at a (into the dead end's mouth)
    side_b: FloatArray
    width: float
    depth: float
    door: FloatArray | None  # the world door's centre line (x0, y0, x1, y1) when this end wall is a door
    door_shaped: bool  # within the rules for a door
    borderline: bool  # nearly so: a detection here is neither right nor wrong

    @property
    def centre(self) -> FloatArray:
        return 0.5 * (self.a + self.b)

    @property
    def bell_segment(self) -> FloatArray:
        """What "within 1.3 m of the door" is measured to: the door, else the end wall's face."""
        return self.door if self.door is not None else np.concatenate([self.a, self.b])


def find_corners(geom: Geometry) -> Corners:
    """Every vertex of the walls' union where the free space turns by about 90 degrees."""
    cand = _candidates(geom)
    theta: FloatArray = (np.arange(RING, dtype=np.float64) + 0.5) * (2.0 * math.pi / RING)
    ring = np.stack([np.cos(theta), np.sin(theta)], axis=1)
    occ = geom.occupied((cand[:, None, :] + PROBE * ring[None]).reshape(-1, 2)).reshape(len(cand), RING)
    flips = occ != np.roll(occ, -1, axis=1)  # flips[:, k]: occupancy changes between k and k+1
    free_deg = (~occ).sum(axis=1) * (360.0 / RING)
    concave = (free_deg >= CORNER_FREE[True][0]) & (free_deg <= CORNER_FREE[True][1])
    convex = (free_deg >= CORNER_FREE[False][0]) & (free_deg <= CORNER_FREE[False][1])
    keep = (flips.sum(axis=1) == 2) & (concave | convex)
    cand, occ, flips, concave = cand[keep], occ[keep], flips[keep], concave[keep]
    if len(cand) == 0:
        z = np.zeros((0, 2))
        zz = np.zeros((0, 2, 2))
        return Corners(z, np.zeros(0, bool), zz, zz, z, zz, z)
    k = np.argwhere(flips)[:, 1].reshape(-1, 2)  # the two flips of each vertex
    angle = _refine(geom, cand, occ, k, theta)
    face = np.stack([np.cos(angle), np.sin(angle)], axis=2)  # (V, 2, 2)
    free_dirs = np.where(~occ[..., None], ring[None], 0.0).sum(axis=1)
    outward = free_dirs / np.linalg.norm(free_dirs, axis=1, keepdims=True)
    normal = np.stack([-face[..., 1], face[..., 0]], axis=2)
    flip = np.einsum("vfj,vj->vf", normal, outward) < 0.0
    normal = np.where(flip[..., None], -normal, normal)
    length, tip = _follow_faces(geom, cand, face, normal)
    # The chord to where a face ends is a better direction than the ring's, a few degrees off
    # when the vertex has millimetre steps beside it.
    chord = tip - cand[:, None, :]
    norm = np.linalg.norm(chord, axis=2, keepdims=True)
    face = np.where(norm > 0.05, chord / np.maximum(norm, 1e-12), face)
    side = np.sign(normal[..., 0] * face[..., 1] - normal[..., 1] * face[..., 0])
    normal = np.stack([face[..., 1], -face[..., 0]], axis=2) * side[..., None]
    # One corner per place: of candidates within MERGE, the one whose faces were followed farthest.
    kept: list[int] = []
    for i in np.argsort(-length.sum(axis=1), kind="stable"):
        if all(np.hypot(*(cand[i] - cand[j])) >= MERGE for j in kept):
            kept.append(int(i))
    k = np.sort(np.array(kept, dtype=np.intp))
    return Corners(cand[k], concave[k], face[k], normal[k], length[k], tip[k], outward[k])


def _candidates(geom: Geometry) -> FloatArray:
    """Rectangle corners and crossings of edges of different rectangles, deduplicated to 1 mm."""
    pts = [geom.rects.reshape(-1, 2)]
    e = geom.edges
    owner = np.repeat(np.arange(len(geom.rects)), 4)
    p, r = e[:, None, 0:2], e[:, None, 2:4] - e[:, None, 0:2]
    q, s = e[None, :, 0:2], e[None, :, 2:4] - e[None, :, 0:2]
    denom = r[..., 0] * s[..., 1] - r[..., 1] * s[..., 0]
    qp = q - p
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (qp[..., 0] * s[..., 1] - qp[..., 1] * s[..., 0]) / denom
        u = (qp[..., 0] * r[..., 1] - qp[..., 1] * r[..., 0]) / denom
    hit = (np.abs(denom) > 1e-12) & (t >= 0) & (t <= 1) & (u >= 0) & (u <= 1)
    hit &= owner[:, None] != owner[None, :]
    i, j = np.nonzero(hit)
    pts.append(p[i, 0] + t[i, j, None] * r[i, 0])
    allp = np.concatenate(pts)
    _, first = np.unique(np.round(allp / 0.001).astype(np.int64), axis=0, return_index=True)
    return allp[np.sort(first)]


def _refine(
    geom: Geometry, xy: FloatArray, occ: BoolArray, k: npt.NDArray[np.intp], theta: FloatArray
) -> FloatArray:
    """The angle of each face: bisect between the two probes whose occupancy differs."""
    step = 2.0 * math.pi / RING
    lo = theta[k]  # (V, 2)
    hi = lo + step
    lo_occ = np.take_along_axis(occ, k, axis=1)
    for _ in range(BISECTIONS):
        mid = 0.5 * (lo + hi)
        probe = xy[:, None, :] + PROBE * np.stack([np.cos(mid), np.sin(mid)], axis=2)
        mid_occ = geom.occupied(probe.reshape(-1, 2)).reshape(mid.shape)
        same = mid_occ == lo_occ
        lo, hi = np.where(same, mid, lo), np.where(same, hi, mid)
    return 0.5 * (lo + hi)


def _follow_faces(
    geom: Geometry, xy: FloatArray, face: FloatArray, normal: FloatArray
) -> tuple[FloatArray, FloatArray]:
    """How far each face runs as one wall, and where it ends: followed along the boundary.

    Walls between jittered posts kink a little where they meet, so a face is
    followed rather than assumed straight: each step moves ``FACE_STEP`` on,
    finds the boundary again within ``FOLLOW`` across it (solid on one side,
    free on the other), and the face ends where there is none (a corner) or
    where it has turned by more than ``FOLLOW_TURN`` from where it started.
    """
    pos = np.repeat(xy[:, None, :], 2, axis=1)  # (V, 2, 2)
    d, n = face.copy(), normal.copy()
    start = face.copy()
    alive = np.ones(pos.shape[:2], dtype=bool)
    length = np.zeros(pos.shape[:2])
    side = np.sign(n[..., 0] * d[..., 1] - n[..., 1] * d[..., 0])  # which perpendicular n is
    for _ in range(round(FACE_MAX / FACE_STEP)):
        probe = pos + FACE_STEP * d
        lo, hi = np.full(alive.shape, -FOLLOW), np.full(alive.shape, FOLLOW)
        solid = _occupied_at(geom, probe + lo[..., None] * n)
        free = ~_occupied_at(geom, probe + hi[..., None] * n)
        for _ in range(BISECTIONS):
            mid = 0.5 * (lo + hi)
            m_solid = _occupied_at(geom, probe + mid[..., None] * n)
            lo, hi = np.where(m_solid, mid, lo), np.where(m_solid, hi, mid)
        nxt = probe + (0.5 * (lo + hi))[..., None] * n
        step = nxt - pos
        step /= np.linalg.norm(step, axis=2, keepdims=True)
        straight = np.einsum("vfj,vfj->vf", step, start) >= math.cos(math.radians(FOLLOW_TURN))
        alive &= solid & free & straight
        if not alive.any():
            break
        length += np.where(alive, FACE_STEP, 0.0)
        pos = np.where(alive[..., None], nxt, pos)
        d = np.where(alive[..., None], step, d)
        # the normal turns with the face, on the same side of it
        n = np.stack([d[..., 1], -d[..., 0]], axis=2) * side[..., None]
    return length, pos


def _occupied_at(geom: Geometry, points: FloatArray) -> BoolArray:
    return geom.occupied(points.reshape(-1, 2)).reshape(points.shape[:-1])


def find_dead_ends(geom: Geometry, corners: Corners, world: World) -> list[DeadEnd]:
    """Pairs of concave corners joined by one wall face, with side walls leaving alongside."""
    idx = np.flatnonzero(corners.concave)
    out: list[DeadEnd] = []
    doors = door_rows(world.doors)
    for i in idx:
        for fi in (0, 1):
            for j in idx[np.hypot(*(corners.xy[idx] - corners.tip[i, fi]).T) < TIP_MATCH]:
                if j <= i:
                    continue  # each pair once, and never a corner with itself
                back = [f for f in (0, 1) if np.hypot(*(corners.tip[j, f] - corners.xy[i])) < TIP_MATCH]
                if not back:
                    continue
                fj = back[0]
                side_i, side_j = corners.face[i, 1 - fi], corners.face[j, 1 - fj]
                inward = corners.normal[i, fi]
                if side_i @ side_j < PARALLEL or side_i @ inward < PARALLEL:
                    continue
                out.append(_dead_end(corners, int(i), int(j), fi=fi, fj=fj, inward=inward, doors=doors))
    return out


def _dead_end(
    corners: Corners, i: int, j: int, *, fi: int, fj: int, inward: FloatArray, doors: FloatArray
) -> DeadEnd:
    a, b = corners.xy[i], corners.xy[j]
    width = float(np.hypot(*(b - a)))
    depth = float(min(corners.length[i, 1 - fi], corners.length[j, 1 - fj]))
    door = None
    centre = 0.5 * (a + b)
    for row in doors:
        mid = 0.5 * (row[0:2] + row[2:4])
        if np.hypot(*(mid - centre)) <= 0.5 * row[4] + 0.05:
            door = row[:4].copy()
    shaped = DOOR_WIDTH[0] - SLACK <= width <= DOOR_WIDTH[1] + SLACK and depth >= DOOR_DEPTH - SLACK
    borderline = (
        not shaped and BORDERLINE_WIDTH[0] <= width <= BORDERLINE_WIDTH[1] and depth >= BORDERLINE_DEPTH
    )
    return DeadEnd(
        a=a.copy(),
        b=b.copy(),
        inward=inward.copy(),
        side_a=corners.face[i, 1 - fi].copy(),
        side_b=corners.face[j, 1 - fj].copy(),
        width=width,
        depth=depth,
        door=door,
        door_shaped=shaped,
        borderline=borderline,
    )


def segment_distance(points: FloatArray, seg: FloatArray) -> FloatArray:
    """Distance from each point (M, 2) to the segment (x0, y0, x1, y1)."""
    return point_segment_distance(points, seg[None, 0:2], seg[None, 2:4])[:, 0]
