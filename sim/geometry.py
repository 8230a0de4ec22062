"""Vectorised plane geometry for the simulator: footprints, segments, oriented boxes.

Rectangles arrive as (N, 4, 2) arrays of corners in counter-clockwise order,
as ``pico.maze.wall_rectangles`` makes them; ``Boxes`` adds the centre, axes
and half-extents that the distance kernels need. Functions are pure and
vectorised over all the boxes near the robot at once.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.types import FloatArray, Pose2D

IntArray = npt.NDArray[np.intp]
BoolArray = npt.NDArray[np.bool_]


def footprint_corners(pose: Pose2D, length_x: float, width_y: float) -> FloatArray:
    """The four corners (4, 2) of a rectangle centred on ``pose``, counter-clockwise."""
    c, s = math.cos(pose.a), math.sin(pose.a)
    ax, ay = 0.5 * length_x * c, 0.5 * length_x * s  # half the footprint along its x axis
    bx, by = -0.5 * width_y * s, 0.5 * width_y * c  # and along its y axis
    x, y = pose.x, pose.y
    return np.array(
        [
            [x - ax - bx, y - ay - by],
            [x + ax - bx, y + ay - by],
            [x + ax + bx, y + ay + by],
            [x - ax + bx, y - ay + by],
        ]
    )


def point_segment_distance(points: FloatArray, a: FloatArray, b: FloatArray) -> FloatArray:
    """Distance from each point (M, 2) to each segment a->b (K, 2): an (M, K) array."""
    d = b - a  # (K, 2)
    len2 = np.einsum("ij,ij->i", d, d)
    rel = points[:, None, :] - a[None, :, :]  # (M, K, 2)
    # A zero-length segment is its point: project with u = 0.
    u = np.einsum("mkj,kj->mk", rel, d) / np.where(len2 > 0.0, len2, 1.0)
    np.clip(u, 0.0, 1.0, out=u)
    off = rel - u[:, :, None] * d[None, :, :]
    result: FloatArray = np.sqrt(np.einsum("mkj,mkj->mk", off, off))
    return result


@dataclass(frozen=True, slots=True)
class Boxes:
    """Oriented rectangles: centre (K, 2), unit axis of the first edge (K, 2),
    half-extents along that axis and its normal (K, 2), corners (K, 4, 2)."""

    centre: FloatArray
    axis: FloatArray
    half: FloatArray
    corners: FloatArray

    @classmethod
    def from_corners(cls, rects: FloatArray) -> Boxes:
        rects = np.asarray(rects, dtype=np.float64).reshape(-1, 4, 2)
        first, second = rects[:, 1] - rects[:, 0], rects[:, 2] - rects[:, 1]
        length = np.linalg.norm(first, axis=1)
        axis = np.where(
            length[:, None] > 0.0, first / np.where(length > 0.0, length, 1.0)[:, None], [1.0, 0.0]
        )
        half = 0.5 * np.stack([length, np.linalg.norm(second, axis=1)], axis=1)
        return cls(rects.mean(axis=1), axis, half, rects)

    def __len__(self) -> int:
        return len(self.centre)

    def take(self, ids: IntArray) -> Boxes:
        return Boxes(self.centre[ids], self.axis[ids], self.half[ids], self.corners[ids])


def footprint_distance(pose: Pose2D, hx: float, hy: float, boxes: Boxes) -> float:
    """Distance from the footprint box (half-extents hx, hy at ``pose``) to the nearest of ``boxes``.

    The exact Euclidean distance when apart, 0 when a corner of either lies
    on or inside the other. For two convex polygons apart, the closest pair
    of points always includes a vertex of one of them, so it suffices to
    measure every corner against the other box, in that box's own frame.
    The one overlap this misses is a cross (neither holds a corner of the
    other), which continuous motion can only reach through a touch; use
    ``boxes_overlap`` for a pose that did not arrive by motion.
    """
    wall_corner, own_corner, _ = _corner_distances(pose, hx, hy, boxes)
    return math.sqrt(min(float(wall_corner.min()), float(own_corner.min())))


def closest_point(pose: Pose2D, hx: float, hy: float, boxes: Boxes) -> tuple[float, float]:
    """The midpoint of the closest pair of points between the footprint and ``boxes``.

    At a contact (distance ~0) this is where the robot touches.
    """
    wall_corner, own_corner, corners = _corner_distances(pose, hx, hy, boxes)
    c, s = math.cos(pose.a), math.sin(pose.a)
    if wall_corner.min() <= own_corner.min():
        i, j = np.unravel_index(int(np.argmin(wall_corner)), wall_corner.shape)
        vertex = boxes.corners[i, j]
        point = _clamp_into(vertex, np.array([pose.x, pose.y]), np.array([c, s]), hx, hy)
    else:
        k, m = np.unravel_index(int(np.argmin(own_corner)), own_corner.shape)
        vertex = corners[m]
        point = _clamp_into(vertex, boxes.centre[k], boxes.axis[k], *boxes.half[k])
    mid = 0.5 * (vertex + point)
    return float(mid[0]), float(mid[1])


def _corner_distances(
    pose: Pose2D, hx: float, hy: float, boxes: Boxes
) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Squared distances (K, 4) of the boxes' corners to the footprint and of the
    footprint's corners to each box, and the footprint's corners (4, 2)."""
    c, s = math.cos(pose.a), math.sin(pose.a)
    # Wall corners in the footprint's frame: the excess over the half-extents.
    dx = boxes.corners[:, :, 0] - pose.x
    dy = boxes.corners[:, :, 1] - pose.y
    ex = np.maximum(np.abs(c * dx + s * dy) - hx, 0.0)
    ey = np.maximum(np.abs(c * dy - s * dx) - hy, 0.0)
    # Footprint corners in each wall's frame.
    corners = footprint_corners(pose, 2.0 * hx, 2.0 * hy)
    rx = corners[None, :, 0] - boxes.centre[:, 0:1]
    ry = corners[None, :, 1] - boxes.centre[:, 1:2]
    ux, uy = boxes.axis[:, 0:1], boxes.axis[:, 1:2]
    eu = np.maximum(np.abs(ux * rx + uy * ry) - boxes.half[:, 0:1], 0.0)
    ev = np.maximum(np.abs(ux * ry - uy * rx) - boxes.half[:, 1:2], 0.0)
    return ex * ex + ey * ey, eu * eu + ev * ev, corners


def _clamp_into(p: FloatArray, centre: FloatArray, axis: FloatArray, hu: float, hv: float) -> FloatArray:
    """The point of the box (centre, axis, half-extents) nearest to ``p``."""
    ux, uy = float(axis[0]), float(axis[1])
    rx, ry = float(p[0] - centre[0]), float(p[1] - centre[1])
    lu = min(max(ux * rx + uy * ry, -hu), hu)
    lv = min(max(ux * ry - uy * rx, -hv), hv)
    return np.array([centre[0] + ux * lu - uy * lv, centre[1] + uy * lu + ux * lv])


def boxes_overlap(pose: Pose2D, hx: float, hy: float, boxes: Boxes) -> BoolArray:
    """Which of ``boxes`` touch or overlap the footprint box: the separating-axis test.

    Two boxes are apart if and only if the gap between their projections on
    one of the four edge normals is positive.
    """
    c, s = math.cos(pose.a), math.sin(pose.a)
    dx, dy = boxes.centre[:, 0] - pose.x, boxes.centre[:, 1] - pose.y
    ux, uy = boxes.axis[:, 0], boxes.axis[:, 1]
    hu, hv = boxes.half[:, 0], boxes.half[:, 1]
    cos_rel = np.abs(c * ux + s * uy)  # |footprint x . wall u| = |footprint y . wall v|
    sin_rel = np.abs(c * uy - s * ux)  # |footprint x . wall v| = |footprint y . wall u|
    gaps = (
        np.abs(c * dx + s * dy) - hx - hu * cos_rel - hv * sin_rel,  # footprint x axis
        np.abs(c * dy - s * dx) - hy - hu * sin_rel - hv * cos_rel,  # footprint y axis
        np.abs(ux * dx + uy * dy) - hu - hx * cos_rel - hy * sin_rel,  # wall u axis
        np.abs(ux * dy - uy * dx) - hv - hx * sin_rel - hy * cos_rel,  # wall v axis
    )
    result: BoolArray = np.maximum.reduce(gaps) <= 0.0
    return result
