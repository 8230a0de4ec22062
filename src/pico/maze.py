"""The world model every format loads into: walls, doors, a start pose and a finish.

Walls and doors are thick segments (a centre line and a thickness), which is
what a maze is made of and what every format describes exactly: a micromouse
wall, a pico TOML wall, and a run of heightmap pixels (a rectangle is a thick
segment along its long side). Each thick segment is an oriented rectangle, so
the ray caster and the collision check work on rectangles' edges only.

World frame: metres, x and y as in the EMC simulator (x "up" in a heightmap
image, y to the left), headings counter-clockwise from +x.

It lives in the controller package, not in ``sim/``, because the recorder,
the renders and the world metadata describe a maze on the robot too: the
simulator builds on this model, and the robot path never imports ``sim``.
"""

from __future__ import annotations

import enum
import math
from dataclasses import dataclass, field

import numpy as np

from pico.types import FloatArray, Pose2D


class FinishKind(enum.Enum):
    OUTSIDE_BBOX = "outside_bbox"  # whole robot outside the walls' bounding box
    LINE = "line"  # whole robot past a finish line


@dataclass(frozen=True, slots=True)
class Finish:
    """Where an attempt ends successfully.

    For ``LINE``, the line runs from ``a`` to ``b`` and the robot has finished
    when every corner of its footprint lies on the left of a->b (positive
    cross product) and projects onto the segment. For ``OUTSIDE_BBOX`` the
    box is the walls' bounding box, grown by ``margin`` metres.
    """

    kind: FinishKind
    a: tuple[float, float] = (0.0, 0.0)
    b: tuple[float, float] = (0.0, 0.0)
    margin: float = 0.0


@dataclass(frozen=True, slots=True)
class Door:
    """A door: a thick segment that blocks motion and laser while closed."""

    x0: float
    y0: float
    x1: float
    y1: float
    thickness: float

    @property
    def length(self) -> float:
        return math.hypot(self.x1 - self.x0, self.y1 - self.y0)

    @property
    def centre(self) -> tuple[float, float]:
        return (0.5 * (self.x0 + self.x1), 0.5 * (self.y0 + self.y1))


@dataclass(frozen=True, eq=False)
class World:
    """An immutable maze.

    ``walls`` is an (N, 5) float64 array of rows (x0, y0, x1, y1, thickness),
    read-only. ``source`` names the file it came from, for messages.
    """

    name: str
    walls: FloatArray
    doors: tuple[Door, ...]
    start: Pose2D
    finish: Finish
    source: str = ""
    meta: dict[str, str] = field(default_factory=dict)

    def __post_init__(self) -> None:
        w = np.array(self.walls, dtype=np.float64).reshape(-1, 5)
        w.flags.writeable = False
        object.__setattr__(self, "walls", w)

    def bbox(self) -> tuple[float, float, float, float]:
        """(xmin, ymin, xmax, ymax) of every wall and door rectangle."""
        rects = wall_rectangles(self.walls)
        if self.doors:
            rects = np.concatenate([rects, wall_rectangles(door_rows(self.doors))])
        if rects.size == 0:
            return (0.0, 0.0, 0.0, 0.0)
        xs, ys = rects[:, :, 0], rects[:, :, 1]
        return (float(xs.min()), float(ys.min()), float(xs.max()), float(ys.max()))


def door_rows(doors: tuple[Door, ...]) -> FloatArray:
    """Doors in the same (N, 5) row layout as walls."""
    return np.array([[d.x0, d.y0, d.x1, d.y1, d.thickness] for d in doors], dtype=np.float64).reshape(-1, 5)


def wall_rectangles(rows: FloatArray) -> FloatArray:
    """Corners of each thick segment, (N, 4, 2), counter-clockwise.

    The rectangle spans the centre line and half the thickness on either side;
    it does not extend past the end points (formats that want square-ended
    walls that overlap at corners extend the segment themselves).
    """
    rows = np.asarray(rows, dtype=np.float64).reshape(-1, 5)
    p0, p1, t = rows[:, 0:2], rows[:, 2:4], rows[:, 4:5]
    d = p1 - p0
    length = np.linalg.norm(d, axis=1, keepdims=True)
    # A zero-length wall is a square post of side t: give it any direction.
    u = np.where(length > 0, d / np.where(length > 0, length, 1.0), np.array([[1.0, 0.0]]))
    ext = np.where(length > 0, 0.0, 0.5 * t)  # grow a post along u too
    n = np.stack([-u[:, 1], u[:, 0]], axis=1) * (0.5 * t)
    a, b = p0 - u * ext, p1 + u * ext
    return np.stack([a - n, b - n, b + n, a + n], axis=1)


def rectangle_edges(rects: FloatArray) -> FloatArray:
    """The four edges of each rectangle as (4N, 4) rows (x0, y0, x1, y1)."""
    rects = np.asarray(rects, dtype=np.float64).reshape(-1, 4, 2)
    nxt = np.roll(rects, -1, axis=1)
    return np.concatenate([rects, nxt], axis=2).reshape(-1, 4)
