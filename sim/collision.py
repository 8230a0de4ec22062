"""The footprint against the walls: clearance, contact, and motion that cannot tunnel.

PICO's footprint is a rectangle centred on the laser. Its clearance is the
distance to the nearest present wall or closed door rectangle; 0 means they
touch or overlap, which is a collision.

``Mover`` moves the footprint along the arc of a constant twist by
conservative advancement: no point of the footprint moves faster than
``speed + |omega| * radius``, so after a clearance of d was measured the robot
can travel that far without touching anything. Far from walls a step needs
no check at all; near a wall a step is cut into pieces no longer than the
last clearance, so no step size lets the robot jump through a wall. The same
bound keeps the smallest clearance exact at the cost of few checks: a check
is needed only once the bound falls below the smallest clearance seen.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.types import FloatArray, Pose2D, Twist
from sim.geometry import Boxes, IntArray, boxes_overlap, closest_point, footprint_corners, footprint_distance
from sim.robot import integrate
from sim.spatial import RectangleSet

# The reported smallest clearance is exact up to this distance (m) and capped
# at it beyond: it matters near walls, and in open space a larger value says
# nothing more.
CLEARANCE_HORIZON = 1.0
# Walls gathered around a point stay the candidates until the robot has moved
# this far (m) from it, which saves a grid query on most checks.
CANDIDATE_SLACK = 0.5
# Conservative advancement never takes a piece shorter than this (m) of
# travel: it bounds the work when grazing a wall, and an overlap this shallow
# (a tenth of a millimetre) is the precision of a detected contact.
CONTACT_RESOLUTION = 1e-4


class FootprintClearance:
    """Clearance of a rectangular footprint (length_x by width_y, centred on the pose)."""

    def __init__(self, rects: RectangleSet, length_x: float, width_y: float) -> None:
        self.rects = rects
        self.boxes = Boxes.from_corners(rects.rects)
        self.hx, self.hy = 0.5 * length_x, 0.5 * width_y
        self.radius = math.hypot(self.hx, self.hy)
        self._centre = (math.inf, math.inf)
        self._version = -1
        self._near = Boxes.from_corners(np.empty((0, 4, 2)))

    def corners(self, pose: Pose2D) -> FloatArray:
        return footprint_corners(pose, 2.0 * self.hx, 2.0 * self.hy)

    def _candidates(self, pose: Pose2D) -> tuple[Boxes, float]:
        """The present boxes near ``pose``, and a distance that every other box lies beyond."""
        cx, cy = self._centre
        moved = math.hypot(pose.x - cx, pose.y - cy)
        if moved > CANDIDATE_SLACK or self._version != self.rects.version:
            reach = self.radius + CLEARANCE_HORIZON + CANDIDATE_SLACK
            x, y = pose.x, pose.y
            ids: IntArray = self.rects.near(x - reach, y - reach, x + reach, y + reach)
            self._near = self.boxes.take(ids)
            self._centre, self._version, moved = (x, y), self.rects.version, 0.0
        # A box not gathered lies outside the gathering square, at least
        # ``reach`` from its centre; the footprint is within radius + moved.
        return self._near, CLEARANCE_HORIZON + CANDIDATE_SLACK - moved

    def __call__(self, pose: Pose2D) -> float:
        """The clearance, exact when below the horizon; beyond it, a lower bound of at least the horizon."""
        near, beyond = self._candidates(pose)
        if len(near) == 0:
            return beyond
        return min(footprint_distance(pose, self.hx, self.hy, near), beyond)

    def overlaps(self, pose: Pose2D) -> bool:
        """Whether the footprint touches or overlaps a box, however it got there."""
        near, _ = self._candidates(pose)
        return len(near) > 0 and bool(boxes_overlap(pose, self.hx, self.hy, near).any())

    def contact_point(self, pose: Pose2D) -> tuple[float, float] | None:
        """Where the footprint is closest to a wall (at a contact: where it touches)."""
        near, _ = self._candidates(pose)
        return closest_point(pose, self.hx, self.hy, near) if len(near) else None


@dataclass(frozen=True, slots=True)
class Motion:
    """The outcome of one ``Mover.move``."""

    duration: float  # seconds actually moved: the step, or less when it ended at a contact
    distance: float  # length of the path of the footprint's centre (m)
    collided: bool


class Mover:
    """The footprint's true pose, moved without tunnelling, with its smallest clearance."""

    def __init__(self, clearance: FootprintClearance, pose: Pose2D) -> None:
        self.clearance = clearance
        self.pose = pose
        self._checked = 0.0 if clearance.overlaps(pose) else clearance(pose)
        self._travel = 0.0  # bound on any footprint point's travel since the last check
        self.min_clearance = self._checked
        self.collided = self._checked <= 0.0

    @property
    def reported_clearance(self) -> float:
        """The smallest clearance so far, capped at the horizon."""
        return min(self.min_clearance, CLEARANCE_HORIZON)

    def move(self, twist: Twist, dt: float) -> Motion:
        """Hold ``twist`` for ``dt`` seconds; stop at the first contact."""
        if self.collided:
            return Motion(0.0, 0.0, collided=True)
        rate = twist.speed + abs(twist.va) * self.clearance.radius
        elapsed = 0.0
        while elapsed < dt:
            remaining = dt - elapsed
            bound = self._checked - self._travel
            if rate * remaining < bound:
                piece = remaining  # the rest of the step cannot reach any wall
            else:
                piece = min(remaining, max(bound, CONTACT_RESOLUTION) / rate)
            self.pose = integrate(self.pose, twist, piece)
            elapsed = dt if piece == remaining else elapsed + piece
            self._travel += rate * piece
            # Below the smallest clearance seen (never below 0 without a check),
            # the bound no longer shows that nothing changed: measure.
            if self._checked - self._travel <= min(self.min_clearance, CLEARANCE_HORIZON):
                self._checked, self._travel = self.clearance(self.pose), 0.0
                self.min_clearance = min(self.min_clearance, self._checked)
                if self._checked <= 0.0:
                    self.collided = True
                    break
        return Motion(elapsed, twist.speed * elapsed, self.collided)
