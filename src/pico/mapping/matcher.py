"""Scan-to-map matching: a correlative search on the grid, then Gauss-Newton on a distance field.

1. ``distance_field`` turns the grid's wall cells into the distance (m) from
   every cell to the nearest wall cell, exact up to ``field_reach`` and
   capped beyond (a separable brute-force transform: per row the nearest wall
   within the reach, then per column the best row; 4 x reach / resolution
   whole-array numpy operations, no scipy). It also holds the coarse score
   per cell, exp(-d^2 / 2 sigma^2). Build it again when the grid changed.
2. ``match`` scores every heading and cell offset within the search window
   around the seed with a subset of the beams (the correlative step: a
   table lookup per beam and hypothesis, all in one gather), then refines
   the best hypothesis on every valid beam by Gauss-Newton on the bilinear
   distance field with Cauchy weights, so that wild readings and walls the
   map has not seen yet weigh little.
3. The result carries its own verdict: how many beam ends fell on mapped
   cells, which share of them lie on a wall, and how well the translation
   is pinned down (the information matrix's conditioning: a straight
   corridor leaves its own direction free). A match that fails any of the
   ``[matching]`` thresholds is returned with ``accepted=False`` and the
   reason, so the caller keeps its odometry instead of jumping.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.mapping.grid import BoolArray, OccupancyGrid, scan_points
from pico.mapping.params import MatchingConfig
from pico.types import FloatArray, LaserScan, Pose2D, wrap_angle


@dataclass(frozen=True, slots=True, eq=False)
class DistanceField:
    """Distance to the nearest wall cell per grid cell, and what the grid has seen."""

    resolution: float
    origin: tuple[float, float]
    reach: float
    distance: FloatArray  # (ny, nx) m, capped at reach
    score: FloatArray  # (ny + 2 pad, nx + 2 pad): exp(-d^2 / 2 sigma^2), zero border
    pad: int
    known: BoolArray  # (ny, nx) cells the grid has seen
    version: int  # the grid's version it was built from


def distance_field(grid: OccupancyGrid, cfg: MatchingConfig) -> DistanceField:
    r = grid.resolution
    k = max(1, math.ceil(cfg.field_reach / r))
    wall = grid.occupied()
    ny, nx = wall.shape
    base = np.where(wall, 0.0, np.inf)
    along = base.copy()  # cells to the nearest wall in the same row, within k
    for d in range(1, min(k, nx - 1) + 1):
        np.minimum(along[:, d:], base[:, :-d] + d, out=along[:, d:])
        np.minimum(along[:, :-d], base[:, d:] + d, out=along[:, :-d])
    sq = along * along
    best = sq.copy()
    for d in range(1, min(k, ny - 1) + 1):
        np.minimum(best[d:], sq[:-d] + d * d, out=best[d:])
        np.minimum(best[:-d], sq[d:] + d * d, out=best[:-d])
    distance = np.minimum(np.sqrt(best) * r, cfg.field_reach)
    pad = math.ceil(cfg.search_xy / r) + 1
    score = np.zeros((ny + 2 * pad, nx + 2 * pad))
    score[pad : pad + ny, pad : pad + nx] = np.exp(-0.5 * (distance / cfg.coarse_sigma) ** 2)
    return DistanceField(r, grid.origin, cfg.field_reach, distance, score, pad, grid.known(), grid.version)


@dataclass(frozen=True, slots=True)
class Match:
    """A corrected pose and how far to trust it."""

    pose: Pose2D
    accepted: bool
    reason: str  # why it was rejected; "" when accepted
    mapped_beams: int  # valid beams whose end falls on a mapped cell (seen, or near a wall)
    inlier_fraction: float  # of those, the share within inlier_distance of a wall
    conditioning: float  # smallest / largest eigenvalue of the translation information, 0..1
    information: FloatArray  # (3, 3) Gauss-Newton information of x, y, a at the result


def match(
    field: DistanceField,
    scan: LaserScan,
    guess: Pose2D,
    cfg: MatchingConfig,
    heading_prior: tuple[float, float] | None = None,
) -> Match:
    """Align ``scan`` (laser at ``guess``, map frame) to the field's walls.

    ``heading_prior`` is (heading, sigma) in rad, e.g. from the maze axes: the
    heading search is centred on it and the refinement is pulled towards it.
    """
    local, _ = scan_points(scan)
    if len(local) == 0 or field.distance.size == 0:
        return _rejected(guess, "no valid beams" if len(local) == 0 else "empty map")
    seed = guess if heading_prior is None else Pose2D(guess.x, guess.y, heading_prior[0])
    coarse = _coarse(field, local, seed, cfg)
    pose, info = _refine(field, local, coarse, cfg, heading_prior)
    return _verdict(field, local, pose, info, cfg)


def _coarse(field: DistanceField, local: FloatArray, seed: Pose2D, cfg: MatchingConfig) -> Pose2D:
    """The best (heading, cell offset) in the window, ties going to the one nearest the seed."""
    pts = local[np.linspace(0, len(local) - 1, min(cfg.coarse_beams, len(local))).astype(np.intp)]
    r, pad = field.resolution, field.pad
    m = pad - 1
    n_ang = round(cfg.search_angle / cfg.angle_step)
    d_ang = np.radians(cfg.angle_step) * np.arange(-n_ang, n_ang + 1)
    ang = seed.a + d_ang
    c, s = np.cos(ang)[:, None], np.sin(ang)[:, None]
    qx = seed.x + c * pts[:, 0] - s * pts[:, 1]  # (A, N)
    qy = seed.y + s * pts[:, 0] + c * pts[:, 1]
    rows, cols = field.score.shape
    ix = np.clip(np.floor((qx - field.origin[0]) / r).astype(np.intp) + pad, m, cols - 1 - m)
    iy = np.clip(np.floor((qy - field.origin[1]) / r).astype(np.intp) + pad, m, rows - 1 - m)
    base = iy * cols + ix  # clipped into the zero border, which scores nothing
    shift = np.arange(-m, m + 1)
    offsets = (shift[:, None] * cols + shift[None, :]).reshape(-1)  # (T,): row-major (dy, dx)
    totals = field.score.reshape(-1)[base[:, None, :] + offsets[None, :, None]].sum(axis=2)  # (A, T)
    dyx = np.stack(np.meshgrid(shift, shift, indexing="ij"), axis=-1).reshape(-1, 2) * r
    # A flat score (a corridor's length) has many equal peaks: a penalty far below one
    # beam's worth picks the one nearest the seed instead of an arbitrary one.
    span = max(cfg.search_xy, r) ** 2
    near = (dyx**2).sum(axis=1)[None, :] / span + (d_ang[:, None] / max(np.radians(cfg.search_angle), 1e-9)) ** 2
    a_best, t_best = np.unravel_index(int(np.argmax(totals - 1e-3 * near)), totals.shape)
    return Pose2D(
        seed.x + float(dyx[t_best, 1]), seed.y + float(dyx[t_best, 0]), wrap_angle(float(ang[a_best]))
    )


def _sample(field: DistanceField, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, BoolArray]:
    """Bilinear distance and its gradient at points, and which points lie inside the field."""
    r = field.resolution
    u = (x - field.origin[0]) / r - 0.5  # cell centres sit at integer u, v
    v = (y - field.origin[1]) / r - 0.5
    ny, nx = field.distance.shape
    i0, j0 = np.floor(u).astype(np.intp), np.floor(v).astype(np.intp)
    inside = (i0 >= 0) & (i0 < nx - 1) & (j0 >= 0) & (j0 < ny - 1)
    if nx < 2 or ny < 2:
        zero = np.zeros_like(x)
        return zero, zero, zero, np.zeros(x.shape, dtype=np.bool_)
    i0, j0 = np.clip(i0, 0, nx - 2), np.clip(j0, 0, ny - 2)
    fu, fv = u - i0, v - j0
    f = field.distance
    d00, d10, d01, d11 = f[j0, i0], f[j0, i0 + 1], f[j0 + 1, i0], f[j0 + 1, i0 + 1]
    d = (1 - fv) * ((1 - fu) * d00 + fu * d10) + fv * ((1 - fu) * d01 + fu * d11)
    gx = ((1 - fv) * (d10 - d00) + fv * (d11 - d01)) / r
    gy = ((1 - fu) * (d01 - d00) + fu * (d11 - d10)) / r
    return d, gx, gy, inside


def _refine(
    field: DistanceField,
    local: FloatArray,
    start: Pose2D,
    cfg: MatchingConfig,
    heading_prior: tuple[float, float] | None,
) -> tuple[Pose2D, FloatArray]:
    """Gauss-Newton with Cauchy weights on every valid beam; returns the pose and its information."""
    x, y, a = start.x, start.y, start.a
    info = np.zeros((3, 3))
    scale2 = cfg.robust_scale**2
    for it in range(cfg.refine_iterations + 1):
        c, s = math.cos(a), math.sin(a)
        rx = c * local[:, 0] - s * local[:, 1]
        ry = s * local[:, 0] + c * local[:, 1]
        d, gx, gy, inside = _sample(field, x + rx, y + ry)
        use = inside & (d < field.reach)  # a capped distance has no gradient to follow
        d, gx, gy, rx, ry = d[use], gx[use], gy[use], rx[use], ry[use]
        w = 1.0 / (1.0 + d * d / scale2)
        jac = np.column_stack((gx, gy, -ry * gx + rx * gy))  # d(distance) / d(x, y, a)
        info = (jac * w[:, None]).T @ jac
        if it == cfg.refine_iterations or d.size < 3:
            break
        h = info.copy()
        g = jac.T @ (w * d)
        if heading_prior is not None:
            wp = 1.0 / heading_prior[1] ** 2
            h[2, 2] += wp
            g[2] += wp * wrap_angle(a - heading_prior[0])
        # Levenberg damping: a direction the scan does not pin (a corridor's length) stays where it is.
        h += np.eye(3) * (1e-6 * np.trace(h) + 1e-12)
        step = np.linalg.solve(h, -g)
        x, y, a = x + float(step[0]), y + float(step[1]), wrap_angle(a + float(step[2]))
        if abs(step[0]) + abs(step[1]) < 1e-4 and abs(step[2]) < 1e-5:
            break
    return Pose2D(x, y, a), info


def _verdict(
    field: DistanceField, local: FloatArray, pose: Pose2D, info: FloatArray, cfg: MatchingConfig
) -> Match:
    c, s = math.cos(pose.a), math.sin(pose.a)
    x = pose.x + c * local[:, 0] - s * local[:, 1]
    y = pose.y + s * local[:, 0] + c * local[:, 1]
    r = field.resolution
    ny, nx = field.distance.shape
    ix = np.floor((x - field.origin[0]) / r).astype(np.intp)
    iy = np.floor((y - field.origin[1]) / r).astype(np.intp)
    inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
    ix, iy = ix[inside], iy[inside]
    near = field.distance[iy, ix]
    mapped = field.known[iy, ix] | (near < field.reach)
    d, _, _, _ = _sample(field, x[inside], y[inside])
    fits = mapped & (np.minimum(d, near) < cfg.inlier_distance)
    n_mapped = int(mapped.sum())
    fraction = float(fits.sum()) / n_mapped if n_mapped else 0.0
    eig = np.linalg.eigvalsh(info[:2, :2])
    conditioning = float(eig[0] / eig[1]) if eig[1] > 0.0 else 0.0
    reason = ""
    if n_mapped < cfg.min_known_beams:
        reason = f"{n_mapped} beams on mapped cells (< {cfg.min_known_beams})"
    elif fraction < cfg.min_inlier_fraction:
        reason = f"{fraction:.2f} of the beams fit the map (< {cfg.min_inlier_fraction})"
    elif conditioning < cfg.min_conditioning:
        reason = f"translation poorly constrained (conditioning {conditioning:.3f} < {cfg.min_conditioning})"
    return Match(pose, not reason, reason, n_mapped, fraction, conditioning, info)


def _rejected(guess: Pose2D, reason: str) -> Match:
    return Match(guess, False, reason, 0, 0.0, 0.0, np.zeros((3, 3)))

