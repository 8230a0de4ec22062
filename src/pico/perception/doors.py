"""Door recognition: the 2017 design's five checks over four consecutive nodes.

A door sits at a dead end: an end wall of 0.5-1.5 m between two side walls
of at least 0.3 m (the rules). Seen from inside, that is four consecutive
connected nodes 1-2-3-4 with the end wall from 2 to 3. The checks, cheapest
first, as the design orders them:

1. lengths, with margins: 1-2 and 3-4 at least the side-wall minimum, 2-3
   within the end-wall range;
2. nodes 1 and 4 on the same side of the line through 2 and 3 (a dead end,
   not an S-curve), and PICO on that side too (it looks into the dead end);
3. nodes 2 and 3 are corners;
4. their angles are 90 degrees and inside corners (concave from PICO);
5. the door area: every part of PICO within the bell radius of the door.

Beyond the design, the beams between the nodes must lie on the three walls
(no gap, nothing in the dead end), which keeps false doors out even when a
node detector is fooled; check 5 decides ``robot_in_area`` rather than
whether the door exists.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.perception.nodes import Node, NodeType
from pico.perception.params import PerceptionConfig
from pico.perception.preprocess import ScanPoints

Line = tuple[float, float, float, float]
Point = tuple[float, float]


@dataclass(frozen=True, slots=True)
class Door:
    """A recognised door (a dead end's end wall), in the robot frame."""

    end_wall: Line  # node 2 -> node 3: the door
    side_walls: tuple[Line, Line]  # node 1 -> node 2 and node 3 -> node 4
    nodes: tuple[int, int, int, int]  # ids of nodes 1..4
    width: float  # length of the end wall, m
    depth: float  # the shorter side wall as seen, m
    score: float  # 0..1: how cleanly the walls and right angles fit
    robot_in_area: bool  # every part of PICO is within the bell radius of the door
    stand_point: tuple[float, float]  # a place in the door area to ring from, facing the door
    stand_heading: float  # the heading (rad, robot frame) that faces the door from there


def find_doors(nodes: tuple[Node, ...], points: ScanPoints, params: PerceptionConfig) -> tuple[Door, ...]:
    doors = []
    for i in range(len(nodes) - 3):
        door = _check(nodes[i : i + 4], points, params)
        if door is not None:
            doors.append(door)
    return tuple(doors)


def _check(quad: tuple[Node, ...], points: ScanPoints, params: PerceptionConfig) -> Door | None:
    n1, n2, n3, n4 = quad
    if not (n2.id in n1.connections and n3.id in n2.connections and n4.id in n3.connections):
        return None
    p1, p2, p3, p4 = ((n.location.x, n.location.y) for n in quad)
    # 1. lengths, with margins
    m = params.door_length_margin
    side_a, width, side_b = math.dist(p1, p2), math.dist(p2, p3), math.dist(p3, p4)
    if min(side_a, side_b) < params.door_side_min - m:
        return None
    if not params.door_end_min - m <= width <= params.door_end_max + m:
        return None
    # 2. nodes 1 and 4 (and PICO) on one side of the line through 2 and 3
    s1, s4, s0 = _side(p2, p3, p1), _side(p2, p3, p4), _side(p2, p3, (0.0, 0.0))
    if not (s1 * s4 > 0.0 and s1 * s0 > 0.0):
        return None
    # 3. nodes 2 and 3 are corners; 4. of 90 degrees, inside corners
    tolerance = math.radians(params.corner_angle_tolerance)
    errors = []
    for n in (n2, n3):
        if n.type is not NodeType.CORNER or n.angle is None or not n.concave:
            return None
        errors.append(abs(n.angle - 0.5 * math.pi))
    if max(errors) > tolerance:
        return None
    coverage = min(
        _coverage(points, n1, n2, params.door_line_tolerance),
        _coverage(points, n2, n3, params.door_line_tolerance),
        _coverage(points, n3, n4, params.door_line_tolerance),
    )
    if coverage < params.door_line_coverage:
        return None
    # 5. the door area
    in_area = _footprint_reach(p2, p3, params) <= params.door_bell_radius - params.door_area_margin
    stand, heading = _stand_point(p2, p3, s0, params)
    score = coverage * (1.0 - 0.5 * sum(errors) / max(tolerance, 1e-9))
    return Door(
        end_wall=(*p2, *p3),
        side_walls=((*p1, *p2), (*p3, *p4)),
        nodes=(n1.id, n2.id, n3.id, n4.id),
        width=width,
        depth=min(side_a, side_b),
        score=max(0.0, min(1.0, score)),
        robot_in_area=in_area,
        stand_point=stand,
        stand_heading=heading,
    )


def _side(a: Point, b: Point, p: Point) -> float:
    """The design's D: positive on one side of the line a->b, negative on the other."""
    return (p[0] - a[0]) * (b[1] - a[1]) - (p[1] - a[1]) * (b[0] - a[0])


def _coverage(points: ScanPoints, a: Node, b: Node, tolerance: float) -> float:
    """Fraction of the beams from node a to node b that return from the wall a-b."""
    lo, hi = sorted((a.lrf_index, b.lrf_index))
    if hi <= lo:
        return 0.0
    ax, ay, bx, by = a.location.x, a.location.y, b.location.x, b.location.y
    dx, dy = bx - ax, by - ay
    length = math.hypot(dx, dy)
    if length == 0.0:
        return 0.0
    x, y = points.x[lo : hi + 1], points.y[lo : hi + 1]
    off = np.abs((x - ax) * dy - (y - ay) * dx) / length
    return float(np.count_nonzero(points.valid[lo : hi + 1] & (off <= tolerance))) / (hi - lo + 1)


def _footprint_reach(a: Point, b: Point, params: PerceptionConfig) -> float:
    """The largest distance from any part of PICO to the door segment a-b.

    The footprint is convex and the distance to a segment is a convex
    function, so the farthest part is one of the footprint's corners.
    """
    hx, hy = params.footprint.half_length, params.footprint.half_width
    dx, dy = b[0] - a[0], b[1] - a[1]
    length2 = dx * dx + dy * dy
    reach = 0.0
    for cx, cy in ((hx, hy), (hx, -hy), (-hx, hy), (-hx, -hy)):
        t = ((cx - a[0]) * dx + (cy - a[1]) * dy) / length2 if length2 > 0.0 else 0.0
        t = min(1.0, max(0.0, t))
        reach = max(reach, math.hypot(cx - a[0] - t * dx, cy - a[1] - t * dy))
    return reach


def _stand_point(a: Point, b: Point, robot_side: float, params: PerceptionConfig) -> tuple[Point, float]:
    """On the door's centre normal, far enough in that PICO fits whatever its heading."""
    dx, dy = b[0] - a[0], b[1] - a[1]
    length = math.hypot(dx, dy)
    nx, ny = -dy / length, dx / length
    if _side(a, b, (a[0] + nx, a[1] + ny)) * robot_side < 0.0:
        nx, ny = -nx, -ny  # point into the dead end, towards PICO's side
    reach = params.door_bell_radius - params.door_area_margin - params.footprint.half_diagonal
    depth = max(0.0, min(params.door_stand_distance, reach))
    stand = (0.5 * (a[0] + b[0]) + depth * nx, 0.5 * (a[1] + b[1]) + depth * ny)
    return stand, math.atan2(-ny, -nx)
