"""Beams with no return as a pin along a corridor: through an opening they must not cross a mapped wall.

A partial match (a corridor) leaves PICO's position along the corridor to
odometry; at an exit's mouth the walls' ends are beside PICO, and the beams
that fit (on the side walls) say nothing of where those ends are. The beams
that see nothing do: at the true pose they leave through the mouth, while at
an estimate behind it the first of them run into the mapped end of a side
wall. ``along_shift`` moves the estimate along the corridor's free direction
by the least shift that leaves fewer than ``min_beams`` of them crossing
(docs/mapping.md, "along25"). Only runs of ``run`` no-return beams count: a
dropout (2% of the beams on the degraded profile, one at a time) facing a
wall is not an opening. Pure: no IO, no clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.mapping.field import DistanceField
from pico.mapping.grid import BoolArray
from pico.mapping.matcher import wall_lines, wall_sides
from pico.types import FloatArray, Pose2D

_NONE = np.zeros((0, 3))
_CORE = 0.3  # cells: half-width of the square about a post's cell centre that a ray must pass through
_DEPTH = 0.005  # m: how far behind a wall's face a ray must run to cross it (the face's own noise)
_SAMPLE = 0.25  # cells between samples along a ray: the sliver a shift of a few cm opens behind a wall's end is 1-2 cm deep


@dataclass(frozen=True, slots=True)
class OpenBeamParams:
    run: int  # beams: no-return beams in a row that make an opening
    reach: float  # m: how far along each such beam the map is checked
    edge: int  # beams: how many at each end of a run are checked (the opening's sides)
    max_shift: float  # m: the largest shift along the corridor tried
    step: float  # m: the shifts tried, this far apart
    min_beams: int  # beams: this many crossings move the estimate, by the least shift that leaves fewer
    min_alignment: float  # cos: the free direction within this of PICO's heading (driving along it)
    rate: float  # m: the most one match moves the estimate


def open_directions(far: BoolArray, angles: FloatArray, p: OpenBeamParams) -> FloatArray:
    """The no-return beams (``far``, per beam of a scan at ``angles``) in runs of at least ``p.run``,
    ``p.edge`` at each end of a run, as robot-frame points ``p.reach`` out, and which end: (N, 3),
    the third column 0 at a run's first beams (clockwise side), 1 at its last."""
    n = far.size
    if n < p.run or not far.any():
        return _NONE
    ones = np.ones(p.run, dtype=np.int64)
    starts = np.convolve(far.astype(np.int64), ones, mode="valid") == p.run  # a full run begins here
    in_run = np.convolve(starts.astype(np.int64), ones, mode="full")[:n] > 0
    if not in_run.any():
        return _NONE
    # Only a run's edges say where the opening's sides are: its middle crosses nothing for any
    # shift along the corridor. The beams within ``edge`` of a run's first or last beam.
    padded = np.concatenate(([False], in_run, [False]))
    change = np.flatnonzero(padded[1:] != padded[:-1])  # run starts and (exclusive) ends, in turn
    first, last = change[0::2], change[1::2] - 1
    i = np.arange(n)
    run_of = np.maximum(first.searchsorted(i, side="right") - 1, 0)  # the run each beam would belong to
    start = i - first[run_of] < p.edge
    end = (last[run_of] - i < p.edge) & ~start
    keep = in_run & (start | end)
    a = angles[keep]
    rays = np.column_stack((p.reach * np.cos(a), p.reach * np.sin(a), end[keep].astype(np.float64)))
    return rays


def crossings(field: DistanceField, rays: FloatArray, poses: FloatArray) -> BoolArray:
    """Per pose (M, 3: x, y, a), which of the ``rays`` (robot-frame end points, N x 2 or more
    columns) run through a mapped wall, sampled ``_SAMPLE`` of a cell apart: (M, N).

    A sample in a wall cell crosses it only if it lies behind the wall's face (its mean return
    as the ray's side sees it, ``wall_lines``) by more than ``_DEPTH``, on the other side from
    the laser: a wall cell holds up to a cell of free space in front of the face and past the
    wall's end, and a ray grazing that rim is no conflict (the test scene: 16 of 60 rays
    through the mouth "crossed" at the truth by cells alone). A cell with no line (a post) is
    crossed through its middle only.
    """
    r = field.resolution
    reach = np.hypot(rays[:, 0], rays[:, 1])
    k = np.arange(1, int(reach.max() / (_SAMPLE * r)) + 1) * (_SAMPLE * r)  # m along each ray
    frac = np.minimum(k[None, :] / reach[:, None], 1.0)  # (N, K): past the ray's end, its end again
    c, s = np.cos(poses[:, 2]), np.sin(poses[:, 2])
    lx = rays[:, 0, None] * frac  # (N, K) robot frame
    ly = rays[:, 1, None] * frac
    x = poses[:, 0, None, None] + c[:, None, None] * lx - s[:, None, None] * ly  # (M, N, K)
    y = poses[:, 1, None, None] + s[:, None, None] * lx + c[:, None, None] * ly
    ny, nx = field.distance.shape
    fx, fy = (x - field.origin[0]) / r, (y - field.origin[1]) / r
    ix, iy = np.floor(fx).astype(np.intp), np.floor(fy).astype(np.intp)
    inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
    wall = np.zeros(ix.shape, dtype=np.bool_)
    wall[inside] = field.distance[iy[inside], ix[inside]] == 0.0
    at = np.nonzero(wall)  # the few samples in wall cells: only they are judged by the face
    if at[0].size:
        m, j = at[0], at[1]
        px, py = x[at], y[at]
        dx = c[m] * rays[j, 0] - s[m] * rays[j, 1]  # the ray's direction, map frame
        dy = s[m] * rays[j, 0] + c[m] * rays[j, 1]
        face, normal, lined = wall_lines(field, px, py, *wall_sides(dx, dy))
        behind = normal[:, 0] * (px - face[:, 0]) + normal[:, 1] * (py - face[:, 1])
        laser = normal[:, 0] * (poses[m, 0] - face[:, 0]) + normal[:, 1] * (poses[m, 1] - face[:, 1])
        deep = (behind * np.sign(laser) < -_DEPTH) & lined
        middle = (np.abs(fx[at] - ix[at] - 0.5) < _CORE) & (np.abs(fy[at] - iy[at] - 0.5) < _CORE) & ~lined
        wall[at] = deep | middle
    return np.asarray(wall.any(axis=2), np.bool_)


def along_shift(
    field: DistanceField, rays: FloatArray, pose: Pose2D, direction: tuple[float, float], p: OpenBeamParams
) -> float:
    """The least shift (m) along ``direction`` (a unit vector, map frame) after which fewer than
    ``p.min_beams`` of the ``rays`` (``open_directions``) cross a mapped wall at one edge of the
    opening or the other; 0 if there are fewer already, or if no shift within ``p.max_shift``
    clears them."""
    if len(rays) == 0:
        return 0.0
    n = math.floor(p.max_shift / p.step + 1e-9)
    shifts = np.arange(-n, n + 1) * p.step
    poses = np.column_stack(
        (pose.x + shifts * direction[0], pose.y + shifts * direction[1], np.full(shifts.size, pose.a))
    )
    crossed = crossings(field, rays, poses)
    # Both sides of the opening: an estimate behind the truth runs the rays at both edges into
    # the side walls' ends, one off to the side (the map's across error) only those at one edge,
    # and a shift along clears those too (gen:13 pushed 7 cm ahead, 3.6 cm off across).
    first = rays[:, 2] == 0.0
    count = np.minimum(crossed[:, first].sum(axis=1), crossed[:, ~first].sum(axis=1))
    if count[n] < p.min_beams:
        return 0.0
    # The least shift that leaves fewer than min_beams crossings: a ray or two grazing a wall's
    # end is the grid's rounding, and every opening is cleared by driving on into it, so the
    # fewest crossings would always be as far forward as the window lets (measured: gen:28
    # pushed 10 cm past the truth).
    fit = np.flatnonzero(count < p.min_beams)
    if fit.size == 0:
        return 0.0
    return float(shifts[fit[np.argmin(np.abs(shifts[fit]))]])
