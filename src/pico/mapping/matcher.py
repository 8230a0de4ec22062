"""Scan-to-map matching: a correlative search on the grid, then point-to-line Gauss-Newton.

1. ``field.distance_field`` turns the grid's wall cells into the distance to
   the nearest wall cell, with each wall cell's mean returns and normal and
   the coarse score per cell (``field.py``).
2. ``match`` scores every heading and cell offset within the search window
   around the seed with a subset of the beams (the correlative step: a
   table lookup per beam and hypothesis, all in one gather), then refines
   the best hypothesis on every valid beam, point to line against the
   nearest wall's face as seen from the beam's side, with Cauchy weights so
   that wild readings and walls the map has not seen yet weigh little.
3. The result carries its own verdict: how many beam ends fell on mapped
   cells, which share of them lie on a wall, which share of the rays run
   through a wall, and how well the translation is pinned down (the
   information matrix's conditioning: a straight corridor leaves its own
   direction free). A match that fails any of the ``[matching]`` thresholds
   is returned with ``accepted=False`` and the reason, so the caller keeps
   its odometry instead of jumping.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass
from typing import TypeVar

import numpy as np
import numpy.typing as npt

from pico.mapping.field import DistanceField
from pico.mapping.grid import QUADRANTS, BoolArray, IntArray, quadrant, scan_points, within
from pico.mapping.grid_params import MatchingConfig
from pico.types import FloatArray, LaserScan, Pose2D, wrap_angle

_T = TypeVar("_T", bound=np.generic)
_EYE3 = np.eye(3)
STEEP = 0.5  # |cos| between a ray and a wall's normal above which the ray crosses the wall (30 degrees off the face)


@dataclass(frozen=True, slots=True)
class Match:
    """A corrected pose and how far to trust it."""

    pose: Pose2D
    accepted: bool
    reason: str  # why it was rejected; "" when accepted
    mapped_beams: int  # valid beams whose end falls on a mapped cell (seen, or near a wall)
    inlier_fraction: float  # of those, the share within inlier_distance of a wall
    crossing_fraction: float  # share of beams whose ray runs through a mapped wall
    conditioning: float  # smallest / largest eigenvalue of the translation information, 0..1
    information: FloatArray  # (3, 3) Gauss-Newton information of x, y, a (1/m^2, 1/rad^2: beams spread by robust_scale)
    strayed: bool = False  # the refinement ran out of the search window (more than a cell past it)
    turned: bool = False  # the refinement's heading ran out of the window (``heading_stray`` past it)


def match(
    field: DistanceField,
    scan: LaserScan,
    guess: Pose2D,
    cfg: MatchingConfig,
    heading_prior: tuple[float, float] | None = None,
    *,
    faceless_out: bool = False,
) -> Match:
    """Align ``scan`` (laser at ``guess``, map frame) to the field's walls.

    ``heading_prior`` is (heading, sigma) in rad, e.g. from the maze axes: the
    heading search is centred on it and the refinement is pulled towards it.
    """
    local, _ = scan_points(scan)
    return match_points(field, local, guess, cfg, heading_prior, faceless_out=faceless_out)


def match_points(
    field: DistanceField,
    local: FloatArray,
    guess: Pose2D,
    cfg: MatchingConfig,
    heading_prior: tuple[float, float] | None = None,
    *,
    faceless_out: bool = False,
) -> Match:
    """``match`` on a scan's return points, (N, 2) in the robot frame (a cleaned scan's, in the controller).

    ``faceless_out``: the beams ending by a wall cell no line fits through (a post's, a corner's)
    are left out of the verdict's fit, as on an exact grid (``pico.mapping.axes_prior``).
    """
    if len(local) == 0 or field.distance.size == 0:
        return _rejected(guess, "no valid beams" if len(local) == 0 else "empty map")
    seed = guess if heading_prior is None else Pose2D(guess.x, guess.y, heading_prior[0])
    coarse = _coarse(field, _off_held(field, local, seed), seed, cfg)
    pose, info = _refine(field, _evenly(local, cfg.refine_beams), coarse, cfg, heading_prior)
    moved = math.hypot(pose.x - guess.x, pose.y - guess.y)
    turned = abs(wrap_angle(pose.a - seed.a))
    return _verdict(field, local, pose, info, cfg, moved=moved, turned=turned, faceless_out=faceless_out)


def judged_at(field: DistanceField, local: FloatArray, pose: Pose2D, cfg: MatchingConfig) -> Match:
    """The verdict's figures of the scan (return points, robot frame) at ``pose`` as it is, with
    no search nor refinement: its conditioning is 0 (no information gathered)."""
    return _verdict(field, local, pose, np.zeros((3, 3)), cfg, moved=0.0, turned=0.0, faceless_out=False)


def _evenly(points: npt.NDArray[_T], count: int) -> npt.NDArray[_T]:
    """At most ``count`` of the points, evenly spread over the scan."""
    if len(points) <= count:
        return points
    picks = _picks(len(points), count)
    # Rows of a scan's points by take, a seventh of an index's time on (N, 2); a flat array
    # (the verdict's beam numbers) by index, which is the quicker there.
    picked: npt.NDArray[_T] = points.take(picks, axis=0) if points.ndim > 1 else points[picks]
    return picked


@functools.lru_cache(maxsize=256)
def _picks(n: int, count: int) -> IntArray:
    """The indices ``_evenly`` takes of ``n`` points (read-only): a scan's valid beams number a
    few hundred values over a run, and linspace costs more than the lookup it feeds."""
    picks = np.linspace(0, n - 1, count).astype(np.intp)
    picks.setflags(write=False)
    return picks


def _off_held(field: DistanceField, local: FloatArray, pose: Pose2D) -> FloatArray:
    """The beams that do not end on a held-back wall at ``pose``: the coarse score has no
    such walls, so those beams would shift the search onto an older wall within reach."""
    if field.held is None:
        return local
    c, s = math.cos(pose.a), math.sin(pose.a)
    ix = np.floor((pose.x + c * local[:, 0] - s * local[:, 1] - field.origin[0]) / field.resolution)
    iy = np.floor((pose.y + s * local[:, 0] + c * local[:, 1] - field.origin[1]) / field.resolution)
    ny, nx = field.held.shape
    inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
    on = np.zeros(len(local), dtype=np.bool_)
    on[inside] = field.held[iy[inside].astype(np.intp), ix[inside].astype(np.intp)]
    return local if on.all() else local[~on]


def _coarse(field: DistanceField, local: FloatArray, seed: Pose2D, cfg: MatchingConfig) -> Pose2D:
    """The best (heading, cell offset) in the window, ties going to the one nearest the seed."""
    pts = _evenly(local, cfg.coarse_beams)
    r, pad = field.resolution, field.pad
    m = min(round(cfg.search_xy / r), pad - 1)  # the field's border was sized for its own config's window
    n_ang = round(cfg.search_angle / cfg.angle_step)
    rows, cols = field.score.shape
    d_ang, offsets, dyx, near = _window(
        m,
        cols,
        r,
        n_ang=n_ang,
        angle_step=cfg.angle_step,
        search_xy=cfg.search_xy,
        search_angle=cfg.search_angle,
    )
    ang = seed.a + d_ang
    c, s = np.cos(ang)[:, None], np.sin(ang)[:, None]
    qx = seed.x + c * pts[:, 0] - s * pts[:, 1]  # (A, N)
    qy = seed.y + s * pts[:, 0] + c * pts[:, 1]
    ix = np.floor((qx - field.origin[0]) / r).astype(np.intp) + pad
    iy = np.floor((qy - field.origin[1]) / r).astype(np.intp) + pad
    off_grid = (ix < pad) | (ix >= cols - pad) | (iy < pad) | (iy >= rows - pad)
    # A beam end off the grid looks up the corner, whose whole window lies in the zero border.
    base = np.where(off_grid, m * cols + m, iy * cols + ix)
    # A take, not an index: the same gather in half the time on these (A, T, N) indices.
    totals = field.score.reshape(-1).take(base[:, None, :] + offsets[None, :, None]).sum(axis=2)  # (A, T)
    a_best, t_best = np.unravel_index(int(np.argmax(totals - 0.02 * len(pts) * near)), totals.shape)
    return Pose2D(
        seed.x + float(dyx[t_best, 1]), seed.y + float(dyx[t_best, 0]), wrap_angle(float(ang[a_best]))
    )


@functools.lru_cache(maxsize=16)
def _window(
    m: int, cols: int, r: float, *, n_ang: int, angle_step: float, search_xy: float, search_angle: float
) -> tuple[FloatArray, IntArray, FloatArray, FloatArray]:
    """The coarse search's hypotheses, which depend on the window and the score's width alone
    (made once, not per match; read-only): the heading offsets (A,), the cell offsets in the
    flat score (T,), their (dy, dx) in m (T, 2) and the nearness to the seed (A, T)."""
    d_ang: FloatArray = np.radians(angle_step) * np.arange(-n_ang, n_ang + 1)
    shift = np.arange(-m, m + 1)
    offsets: IntArray = (shift[:, None] * cols + shift[None, :]).reshape(-1)  # (T,): row-major (dy, dx)
    dyx: FloatArray = np.asarray(
        np.stack(np.meshgrid(shift, shift, indexing="ij"), axis=-1).reshape(-1, 2) * r, np.float64
    )
    # A flat score (a corridor's length) has many near-equal peaks: a penalty of 2% of the
    # beams at the window's edge (0.06% one cell from the seed) picks the one nearest the
    # seed instead of an arbitrary one; a true peak beats the seed by far more.
    span = max(search_xy, r) ** 2
    near: FloatArray = (dyx**2).sum(axis=1)[None, :] / span + (
        d_ang[:, None] / max(np.radians(search_angle), 1e-9)
    ) ** 2
    for a in (d_ang, offsets, dyx, near):
        a.setflags(write=False)
    return d_ang, offsets, dyx, near


def _sides(dx: FloatArray, dy: FloatArray) -> tuple[IntArray, IntArray]:
    """Per beam along (dx, dy): its quadrant, and the neighbouring quadrant that shares the
    sign of its dominant component (the same face, approached from a little further round)."""
    q = quadrant(dx, dy)
    side: IntArray = np.where(np.abs(dx) >= np.abs(dy), q ^ 1, q ^ 2)
    return q, side


def _kinds(dx: FloatArray, dy: FloatArray) -> IntArray:
    """``_sides`` in one number per beam, 0..7: twice its quadrant, plus 1 where its side is
    ``q ^ 1`` (x dominant), the column of ``_pairing_table`` it reads."""
    kind: IntArray = 2 * quadrant(dx, dy) + (np.abs(dx) >= np.abs(dy))
    return kind


def _kinds_of(q: IntArray, side: IntArray) -> IntArray:
    """``_kinds`` from ``_sides``' pair."""
    kind: IntArray = 2 * q + (side == (q ^ 1))
    return kind


def _lines(
    field: DistanceField, x: FloatArray, y: FloatArray, q: IntArray, side: IntArray
) -> tuple[FloatArray, FloatArray, BoolArray]:
    """For beam ends (x, y) of beams in quadrants ``q`` (``_sides``): the nearest wall's mean
    return as seen from the beam's side, its normal, and whether there is one (in reach, a
    line, that side seen).

    The side: the mean of the beam's own quadrant, else of the neighbouring quadrant; never
    the opposite quadrant, which is the wall's other face. A cell with no returns at all (a
    loaded map file) gives its centre.
    """
    face, w, found = _pairs(field, x, y, _kinds_of(q, side))
    return field.faces.reshape(-1, 2).take(face, axis=0), field.normals.take(w, axis=0), found


@functools.lru_cache(maxsize=4)
def _pairing_table(face_by_normal: bool, face_fallback: bool) -> tuple[IntArray, BoolArray]:
    """Which face of its wall cell a beam pairs with, and whether it pairs, by the wall's
    ``DistanceField.pairing`` code plus the beam's kind (``_kinds``): (128 * 8,) each, read-only.

    The choice depends on nothing but the wall's seen quadrants, whether it is a line, its
    normal's dominant axis and the beam's quadrant and side, 1024 cases in all: ``_pairs``
    reads it in one gather per beam instead of some twenty array steps over the beams.
    """
    pick = np.zeros(128 * 8, dtype=np.intp)
    ok = np.zeros(128 * 8, dtype=np.bool_)
    for code in range(128):
        seen = [bool(code >> i & 1) for i in range(QUADRANTS)]
        lined, normal, x_major = bool(code & 16), bool(code & 32), bool(code & 64)
        for kind in range(8):
            q = kind >> 1
            side = q ^ 1 if kind & 1 else q ^ 2
            if face_by_normal:
                # The neighbour that sees the same face shares the sign of the beam's component along
                # the wall's normal, not along its own dominant direction: the two differ for a beam
                # grazing the wall (more than 45 degrees off the normal), whose dominant neighbour is
                # the other face, a wall's thickness behind (loc28: gen:70's map turned 0.15 degrees
                # by 37 such beams at 2.3 m). A cell with no normal (a post) keeps the beam's own choice.
                normal_side = (q ^ 1 if x_major else q ^ 2) if normal else side
                if face_fallback and not (seen[normal_side] or not seen[side]):
                    # Where that quadrant is unseen too (a thin wall first seen from its far side), the
                    # dominant neighbour after all, the other face a wall's thickness behind, rather
                    # than no pair: unseen gen:61 (degraded, tremaux) lost half its beams' pairs so at
                    # 14 s, its estimate still right, and was lost for 7 s.
                    normal_side = side
                side = normal_side
            own, near = seen[q], seen[side]
            pick[code * 8 + kind] = q if own or not near else side
            ok[code * 8 + kind] = lined and (own or near or not any(seen))
    pick.setflags(write=False)
    ok.setflags(write=False)
    return pick, ok


def _pairs(
    field: DistanceField, x: FloatArray, y: FloatArray, kind: IntArray
) -> tuple[IntArray, IntArray, BoolArray]:
    """``_lines`` as indices, for beams of ``_kinds``: each beam's face (its row in
    ``faces.reshape(-1, 2)``), its wall (the row in ``normals``, 0 where there is none) and
    whether it pairs; the refinement gathers the faces and normals of the beams that pair alone."""
    r = field.resolution
    ix = np.floor((x - field.origin[0]) / r).astype(np.intp)
    iy = np.floor((y - field.origin[1]) / r).astype(np.intp)
    return _paired(field, ix, iy, kind)


def _paired(
    field: DistanceField, ix: IntArray, iy: IntArray, kind: IntArray
) -> tuple[IntArray, IntArray, BoolArray]:
    """``_pairs`` of the beam ends in cells (ix, iy) of the field (off it too)."""
    ny, nx = field.distance.shape
    if within(ix, iy, nx, ny):
        # Nearly always so (the refinement's and the verdict's beams end on the map): two
        # reductions instead of four comparisons, two selections and a masked write.
        flat = iy * nx + ix
        w = field.nearest_wall(flat)
        if field.held is not None:
            w[field.held.reshape(-1).take(flat)] = -1  # new ground: no pair
    else:
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        w = np.full(ix.shape, -1, dtype=np.intp)
        flat = iy[inside] * nx + ix[inside]
        w[inside] = field.nearest_wall(flat)
        if field.held is not None:
            w[inside] = np.where(field.held.reshape(-1)[flat], -1, w[inside])  # new ground: no pair
    found = w >= 0
    w = np.maximum(w, 0)
    # The own quadrant, else the neighbour on the beam's side (``_pairing_table``), never the
    # opposite quadrant, the wall's other face; paired only with a line whose chosen or own
    # quadrant is seen (or a cell with no returns at all, a loaded map's).
    pick, ok = _pairing_table(field.face_by_normal, field.face_fallback)
    at = field.pairing.take(w) + kind
    found &= ok.take(at)
    face: IntArray = w * QUADRANTS + pick.take(at)
    return face, w, found


def _refine(
    field: DistanceField,
    local: FloatArray,
    start: Pose2D,
    cfg: MatchingConfig,
    heading_prior: tuple[float, float] | None,
) -> tuple[Pose2D, FloatArray]:
    """Point-to-line Gauss-Newton with Cauchy weights on every valid beam; the pose and its information.

    Each beam end is paired with the nearest wall cell's mean return and the
    wall's normal there, afresh every step, so the result is not bound to
    the 5 cm cells.
    """
    x, y, a = start.x, start.y, start.a
    info = np.zeros((3, 3))
    scale2 = cfg.robust_scale**2
    # The information in the prior's units: each beam's residual counted as spread by
    # robust_scale (a conservative sigma: beams share the map's own errors). Without the
    # 1 / scale2 a prior of 2 degrees weighed as much as 500 beams, and the matched heading
    # followed odometry's drift instead of the walls (docs/mapping.md).
    prior_weight = 0.0 if heading_prior is None else 1.0 / heading_prior[1] ** 2
    # The beams as two rows (x, y), turned and moved as one array: a step per row pair of
    # arrays instead of one per coordinate, the same arithmetic element by element.
    lx, ly = np.ascontiguousarray(local.T)
    corner = np.array([[field.origin[0]], [field.origin[1]]])
    faces = field.faces.reshape(-1, 2)
    kind = np.zeros(0, dtype=np.intp)
    for it in range(cfg.refine_iterations + 1):
        c, s = math.cos(a), math.sin(a)
        # Rows c lx - s ly and s lx - (-c) ly: the latter is s lx + c ly to the bit.
        turned = np.array([[c], [s]]) * lx - np.array([[s], [-c]]) * ly
        ends = turned + np.array([[x], [y]])  # the beam ends: paired, then their offsets from the faces
        if it == 0:
            # A beam's quadrant and side, taken once: the refinement turns it by a degree or two at most.
            kind = _kinds(turned[0], turned[1])
        cells = np.floor((ends - corner) / field.resolution).astype(np.intp)
        face, wall, found = _paired(field, cells[0], cells[1], kind)
        # The beams that pair by index (one nonzero for the gathers, not one a mask), and only
        # their faces and normals gathered: the same values as all gathered, then masked.
        keep = found.nonzero()[0]
        face, wall = face.take(keep), wall.take(keep)
        (rx, ry), ends = turned.take(keep, axis=1), ends.take(keep, axis=1)
        m = faces.take(face, axis=0)
        n = field.normals.take(wall, axis=0)
        nx_, ny_ = n[:, 0], n[:, 1]
        along = n.T * (ends - m.T)  # nx (ex - mx), ny (ey - my)
        d = along[0] + along[1]
        w = 1.0 / (1.0 + d * d / scale2)
        jac = np.empty((d.size, 3))  # d(residual) / d(x, y, a), a row a beam
        # -ry nx + rx ny, written rx ny - ry nx: a negated product added is one subtracted, to the bit.
        jac[:, 0], jac[:, 1], jac[:, 2] = nx_, ny_, rx * ny_ - ry * nx_
        info = (jac * (w / scale2)[:, None]).T @ jac
        if it == cfg.refine_iterations or d.size < 3:
            break
        h = info.copy()
        g = jac.T @ (w * d) / scale2
        if heading_prior is not None:
            h[2, 2] += prior_weight
            g[2] += prior_weight * wrap_angle(a - heading_prior[0])
        # Levenberg damping at 0.1% of the information: a direction the scan does not pin
        # (a corridor's length, 1e-5 of it) stays where it is; the others slow by under 5%.
        # The trace added up as np.trace does, first to last, without its call.
        h += _EYE3 * (1e-3 * (float(h[0, 0]) + float(h[1, 1]) + float(h[2, 2])) + 1e-12)
        dx, dy, da = np.linalg.solve(h, -g).tolist()
        x, y, a = x + dx, y + dy, wrap_angle(a + da)
        if abs(dx) + abs(dy) < 1e-4 and abs(da) < 1e-5:
            break
    return Pose2D(x, y, a), info


def _verdict(
    field: DistanceField,
    local: FloatArray,
    pose: Pose2D,
    info: FloatArray,
    cfg: MatchingConfig,
    *,
    moved: float,
    turned: float,
    faceless_out: bool,
) -> Match:
    """The match's figures: beams on mapped cells counted over the whole scan (two lookups a
    beam), the fit judged on the refinement's evenly picked beams (the wall lookup is the
    matcher's dearest step: 500 beams judge a share to +-2%, as 1000 do to +-1.5%)."""
    c, s = math.cos(pose.a), math.sin(pose.a)
    # The beam ends as two rows (x, y), one array step per row pair: (x + c lx) - s ly and
    # (y + s lx) - (-c) ly, the latter (y + s lx) + c ly to the bit.
    lx, ly = local[:, 0], local[:, 1]
    beam_ends = np.array([[pose.x], [pose.y]]) + np.array([[c], [s]]) * lx - np.array([[s], [-c]]) * ly
    r = field.resolution
    ny, nx = field.distance.shape
    cells = np.floor((beam_ends - np.array([[field.origin[0]], [field.origin[1]]])) / r).astype(np.intp)
    ix, iy = cells
    if within(ix, iy, nx, ny):
        # Nearly always so: the lookups by index, without the masks.
        cell = iy * nx + ix
        mapped = field.known.reshape(-1).take(cell) | (field.distance.reshape(-1).take(cell) < field.reach)
        if field.held is not None:
            mapped &= ~field.held.reshape(-1).take(cell)  # walls seen from one place: new ground
    else:
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        mapped = np.zeros(len(local), dtype=np.bool_)
        cell = iy[inside] * nx + ix[inside]
        mapped[inside] = field.known.reshape(-1)[cell] | (field.distance.reshape(-1)[cell] < field.reach)
        if field.held is not None:
            mapped[inside] &= ~field.held.reshape(-1)[cell]  # walls seen from one place: new ground
    n_mapped = int(mapped.sum())
    judged = _evenly(mapped.nonzero()[0], cfg.refine_beams)
    xj, yj = beam_ends.take(judged, axis=1)
    # Their cells are the ones just found: paired without binning them again.
    ij, jj = cells.take(judged, axis=1)
    face, wall, found = _paired(field, ij, jj, _kinds(xj - pose.x, yj - pose.y))
    m = field.faces.reshape(-1, 2).take(face, axis=0)
    fits = found & (np.hypot(xj - m[:, 0], yj - m[:, 1]) < cfg.inlier_distance)
    counted = judged.size
    if cfg.unseen_face_out != "off" and judged.size:
        # A beam ending by a wall whose faces towards it have no returns yet (a wall seen so far
        # only from its other side) meets new ground, not a misfit: the refinement has no pair
        # for it either. Counted as a misfit, the first view of such a corridor was poor match
        # after match, the grid took none of it, and PICO drove on odometry (degraded gen:46:
        # through a door into a corridor mapped from the corridors beside it, 3 -> 6 cm).
        # Only a beam within inlier_distance of the wall's line through its seen face (a wall's
        # thickness off, in front of the face it has not seen): a beam farther off is a misfit
        # still, as a wrong pose puts beams anywhere behind or before a wall.
        ends = iy[judged] * nx + ix[judged]
        unseen = ~found & (field.nearest_wall(ends) >= 0) & field.lined.take(wall) & field.any_seen.take(wall)
        seen_face = field.faces[wall, np.argmax(field.face_seen[wall], axis=1)]
        n = field.normals.take(wall, axis=0)
        across = np.abs(n[:, 0] * (xj - seen_face[:, 0]) + n[:, 1] * (yj - seen_face[:, 1]))
        unseen &= across < cfg.inlier_distance
        n_unseen = int(unseen.sum())
        if n_unseen:
            # "ground": they count towards no verdict (too few beams left on mapped cells: new
            # ground), but as misfits in the share; "share": out of the share too, where at a
            # wrong pose they hid misfits enough to accept it (degraded gen:21: 2.3 deg, 7 cm).
            # ("tracking" is the localiser's: "share" while matches fit, "ground" after a poor one;
            # here, as the stricter.)
            if cfg.unseen_face_out == "share":
                counted -= n_unseen
            n_mapped -= round(n_unseen * n_mapped / judged.size)  # the judged are an even pick of the mapped
    if faceless_out:
        # A beam ending by a wall cell through which no line fits (a post's, a corner's) has no
        # face to be judged by: left out of the share, as a beam past the map is (the refinement
        # leaves it out too). Seen close in a micromouse dead end they were an eighth of the scan,
        # every match there failed at the true pose and, the grid taking no poor scan, PICO drove
        # on unmapped and lost (docs/mapping.md). A beam ending in the open, or by a face, counts.
        ends = iy[judged] * nx + ix[judged]
        near = field.nearest_wall(ends)
        faceless = (near >= 0) & ~field.lined[np.maximum(near, 0)]
        faceless &= field.distance.reshape(-1)[ends] < cfg.inlier_distance
        counted -= int(faceless.sum())
    fraction = float(fits.sum()) / counted if counted else 0.0
    eig = np.linalg.eigvalsh(info[:2, :2])
    conditioning = float(eig[0] / eig[1]) if eig[1] > 0.0 else 0.0
    crossing = _crossing_fraction(field, local, pose, cfg)
    reason = ""
    if n_mapped < cfg.min_known_beams:
        reason = f"{n_mapped} beams on mapped cells (< {cfg.min_known_beams})"
    elif fraction < cfg.min_inlier_fraction:
        reason = f"{fraction:.2f} of the beams fit the map (< {cfg.min_inlier_fraction})"
    elif crossing > cfg.max_crossing_fraction:
        reason = f"{crossing:.2f} of the beams pass through mapped walls (> {cfg.max_crossing_fraction})"
    elif conditioning < cfg.min_conditioning:
        reason = f"translation poorly constrained (conditioning {conditioning:.3f} < {cfg.min_conditioning})"
    # The coarse step lands within a cell of the peak; a refinement that ends farther than a
    # cell past the window has slid along a corridor into another fit (on gen:5, 1.3 m away,
    # every other test passed): that pose is not this scan's.
    strayed = moved > cfg.search_xy + field.resolution
    if strayed and not reason:
        reason = f"the refinement left the search window ({moved:.2f} m from the seed)"
    # The same for the heading, whose coarse window the refinement may leave too: where the walls
    # leave a direction free (a corridor, one wall in view), a slide along it can turn the fit
    # with it (head27: gen:11's exit, 34 cm along and 4.7 degrees round, every other test passed
    # but the conditioning, and a corridor's heading is taken whole).
    turned_away = math.degrees(turned) > cfg.search_angle + cfg.heading_stray
    if turned_away and not reason:
        reason = (
            f"the refinement turned out of the search window ({math.degrees(turned):.1f} deg from the seed)"
        )
    return Match(
        pose, not reason, reason, n_mapped, fraction, crossing, conditioning, info, strayed, turned_away
    )


def _crossing_fraction(field: DistanceField, local: FloatArray, pose: Pose2D, cfg: MatchingConfig) -> float:
    """The share of (a subset of) beams whose ray runs through a mapped wall before its end.

    A beam ending in front of a wall is a new obstacle or a wild reading; one
    ending behind it says the map (or the pose) is wrong.
    """
    pts = _evenly(local, cfg.coarse_beams)
    beam, _ = _crossings(field, pts, pose, cfg)
    crossed = np.zeros(len(pts), dtype=np.bool_)
    crossed[beam] = True
    # The count over the beams, as np.mean of the mask gives it (a float sum of ones, divided)
    # without its dispatch.
    return np.count_nonzero(crossed) / len(pts) if len(pts) else 0.0


def opened_walls(
    field: DistanceField, local: FloatArray, pose: Pose2D, cfg: MatchingConfig
) -> tuple[FloatArray, FloatArray, IntArray]:
    """Map-frame centres of the wall cells that the rays of a scan (at ``pose``) run through,
    and how many rays crossed each, when the beams that cross no wall fit the map (at least
    ``min_inlier_fraction`` of those that end by a wall's line, and at least ``min_known_beams``
    of them): then the pose is right and those walls are gone (an opened door). Empty otherwise."""
    beam, flat = _crossings(field, local, pose, cfg)
    through = np.zeros(len(local), dtype=np.bool_)
    through[beam] = True
    c, s = math.cos(pose.a), math.sin(pose.a)
    rest = _evenly(local[~through], cfg.refine_beams)
    x = pose.x + c * rest[:, 0] - s * rest[:, 1]
    y = pose.y + s * rest[:, 0] + c * rest[:, 1]
    m, _, found = _lines(field, x, y, *_sides(x - pose.x, y - pose.y))
    # Judged on the beams that end by a mapped wall's line (the door's posts are corners: no line).
    fits = np.hypot(x - m[:, 0], y - m[:, 1])[found] < cfg.inlier_distance
    if flat.size == 0 or fits.size < cfg.min_known_beams or fits.mean() < cfg.min_inlier_fraction:
        return np.zeros(0), np.zeros(0), np.zeros(0, dtype=np.intp)
    # A ray crosses a cell at one or two of its samples: the distinct (cell, beam) pairs count the rays.
    pairs = np.unique(flat * len(local) + beam)
    flat, rays = np.unique(pairs // len(local), return_counts=True)
    nx = field.distance.shape[1]
    r = field.resolution
    return field.origin[0] + r * (flat % nx + 0.5), field.origin[1] + r * (flat // nx + 0.5), rays


def _crossings(
    field: DistanceField, pts: FloatArray, pose: Pose2D, cfg: MatchingConfig
) -> tuple[IntArray, IntArray]:
    """Which beam and which wall cell (flat index in the field) each crossing of a mapped wall is.

    Sampled one cell apart up to inlier_distance plus a cell short of the end,
    so the end's own wall does not count; only a wall met at more than 30
    degrees from its face counts as crossed (a ray grazing a wall's face runs
    through the cells that hold it).
    """
    r = field.resolution
    reach = np.hypot(pts[:, 0], pts[:, 1])
    counts = np.maximum(np.floor((reach - cfg.inlier_distance - r) / r), 0.0).astype(np.intp)
    beam = np.repeat(np.arange(len(pts)), counts)
    k = np.arange(int(counts.sum())) - np.repeat(
        np.cumsum(counts) - counts, counts
    )  # samples 0, 1, .. a cell apart
    c, s = math.cos(pose.a), math.sin(pose.a)
    ux, uy = pts[:, 0] / reach, pts[:, 1] / reach
    dx, dy = np.repeat(c * ux - s * uy, counts), np.repeat(s * ux + c * uy, counts)
    ny, nx = field.distance.shape
    # In cell units from the grid's corner: a sample k cells along the beam is k (dx, dy) from the laser.
    ix = np.floor((pose.x - field.origin[0]) / r + k * dx).astype(np.intp)
    iy = np.floor((pose.y - field.origin[1]) / r + k * dy).astype(np.intp)
    if within(ix, iy, nx, ny):
        flat = iy * nx + ix  # nearly always (the rays run inside the map): no masks
        on_wall = field.distance.reshape(-1).take(flat) == 0.0
        at = np.flatnonzero(on_wall)
    else:
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        flat = iy[inside] * nx + ix[inside]
        on_wall = field.distance.reshape(-1)[flat] == 0.0
        at = np.flatnonzero(inside)[on_wall]  # the samples in wall cells: the only ones whose normal matters
    walls = flat[on_wall]
    normal = field.normals.take(field.nearest_wall(walls), axis=0)
    steep = np.abs(normal[:, 0] * dx[at] + normal[:, 1] * dy[at]) > STEEP
    crossed_beam: IntArray = beam[at[steep]]
    crossed_cell: IntArray = walls[steep]
    return crossed_beam, crossed_cell


# The refinement's pairing, for the open beams' crossings (``open_beams.py``).
wall_sides = _sides
wall_lines = _lines


def _rejected(guess: Pose2D, reason: str) -> Match:
    return Match(guess, False, reason, 0, 0.0, 0.0, 0.0, np.zeros((3, 3)))
