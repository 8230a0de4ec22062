"""Mazes drawn in ASCII for the controller's tests, cast with perception's exact ray caster.

A maze is drawn the way micromouse files are, one cell every three
characters::

    +--+--+
    |     |
    +  +--+

``+`` posts, ``--`` a wall on a cell's top or bottom edge, ``|`` one on its
left or right edge. The world frame has x to the right and y up; cell
(col, row) spans [col, col + 1] x [-(row + 1), -row] times the pitch, row 0
being the top line of cells.
"""

from __future__ import annotations

import math

from pico.types import LaserScan, Pose2D
from tests.perception.scenes import Wall, cast


def ascii_walls(drawing: str, pitch: float = 1.0) -> list[Wall]:
    """Wall segments (x0, y0, x1, y1) of a maze drawn in ASCII."""
    walls: list[Wall] = []
    for r, line in enumerate(drawing.strip("\n").splitlines()):
        y = -(r // 2) * pitch
        if r % 2 == 0:  # posts and horizontal walls
            for c in range(len(line) // 3 + 1):
                if line[3 * c + 1 : 3 * c + 3] == "--":
                    walls.append((c * pitch, y, (c + 1) * pitch, y))
        else:  # cells and vertical walls
            for i in range(0, len(line), 3):
                if line[i] == "|":
                    x = (i // 3) * pitch
                    walls.append((x, y, x, y - pitch))
    return walls


def in_cell(
    col: int, row: int, heading_deg: float, *, pitch: float = 1.0, dx: float = 0.0, dy: float = 0.0
) -> Pose2D:
    """A pose at a cell's centre plus a world-frame offset, heading in degrees."""
    return Pose2D((col + 0.5) * pitch + dx, -(row + 0.5) * pitch + dy, math.radians(heading_deg))


def scan_from(walls: list[Wall], pose: Pose2D, noise: float = 0.0, stamp: float = 0.0) -> LaserScan:
    """PICO's scan of ``walls`` from ``pose`` (a miss reads 0, as in 2017), stamped ``stamp``."""
    s = cast(walls, (pose.x, pose.y, pose.a), noise=noise)
    return LaserScan(s.range_min, s.range_max, s.angle_min, s.angle_max, s.angle_increment, s.ranges, stamp)
