"""Value types shared by every layer: sensor messages, poses and commands.

They mirror the EMC framework's ``emc::LaserData`` and ``emc::OdometryData`` so
that a backend for the real robot and the simulator hand over the same thing.
All are frozen: a message is a fact about one instant and is never edited.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

FloatArray = npt.NDArray[np.float64]
Float32Array = npt.NDArray[np.float32]


def wrap_angle(a: float) -> float:
    """Wrap an angle to (-pi, pi], the convention of the EMC odometry."""
    w = math.fmod(a + math.pi, 2.0 * math.pi)
    if w <= 0.0:
        w += 2.0 * math.pi
    return w - math.pi


@dataclass(frozen=True, slots=True, eq=False)
class LaserScan:
    """One sweep of the laser range finder, in the robot frame (x forward, y left).

    Beam ``i`` points at ``angle_min + i * angle_increment``; index 0 is the
    rightmost beam. Readings outside [range_min, range_max) or not finite mean
    "no return" (the 2017 simulator reported a miss as ~0, later ones as +inf).
    The controller reads a scan only through ``pico.perception.scan.clean_scan``.
    """

    range_min: float
    range_max: float
    angle_min: float
    angle_max: float
    angle_increment: float
    ranges: Float32Array
    timestamp: float

    def __post_init__(self) -> None:
        # A scan is shared between stages running on one loop: make the array
        # read-only so that no stage can change what another one sees.
        arr = self.ranges
        if not (isinstance(arr, np.ndarray) and arr.dtype == np.float32 and not arr.flags.writeable):
            arr = np.array(arr, dtype=np.float32)
            arr.flags.writeable = False
        object.__setattr__(self, "ranges", arr)

    @property
    def angles(self) -> FloatArray:
        """The angle of every beam (rad), computed from the header."""
        return self.angle_min + self.angle_increment * np.arange(self.ranges.size, dtype=np.float64)

    def valid(self) -> npt.NDArray[np.bool_]:
        """Mask of beams that carry a return: finite and in [range_min, range_max).

        A reading of exactly range_max cannot be told from a miss read as far.
        """
        return returns_mask(self.ranges.astype(np.float64), self.range_min, self.range_max)


def returns_mask(ranges: FloatArray, range_min: float, range_max: float) -> npt.NDArray[np.bool_]:
    """The one meaning of "a return": a finite reading in [range_min, range_max)."""
    with np.errstate(invalid="ignore"):
        return np.isfinite(ranges) & (ranges >= range_min) & (ranges < range_max)


@dataclass(frozen=True, slots=True)
class Odometry:
    """Absolute pose from the wheel encoders: metres, metres, radians in (-pi, pi]."""

    x: float
    y: float
    a: float
    timestamp: float


@dataclass(frozen=True, slots=True)
class Pose2D:
    """A pose in a plane: position (m) and heading (rad, counter-clockwise from +x)."""

    x: float = 0.0
    y: float = 0.0
    a: float = 0.0

    def compose(self, other: Pose2D) -> Pose2D:
        """This pose followed by ``other`` expressed in this pose's frame."""
        c, s = math.cos(self.a), math.sin(self.a)
        return Pose2D(
            self.x + c * other.x - s * other.y,
            self.y + s * other.x + c * other.y,
            wrap_angle(self.a + other.a),
        )

    def inverse(self) -> Pose2D:
        c, s = math.cos(self.a), math.sin(self.a)
        return Pose2D(-c * self.x - s * self.y, s * self.x - c * self.y, wrap_angle(-self.a))

    def to_local(self, x: float, y: float) -> tuple[float, float]:
        """A world point in this pose's frame."""
        c, s = math.cos(self.a), math.sin(self.a)
        dx, dy = x - self.x, y - self.y
        return c * dx + s * dy, -s * dx + c * dy


@dataclass(frozen=True, slots=True)
class Twist:
    """A velocity in the robot frame: m/s forward, m/s left, rad/s counter-clockwise."""

    vx: float = 0.0
    vy: float = 0.0
    va: float = 0.0

    @property
    def speed(self) -> float:
        return math.hypot(self.vx, self.vy)

    def is_zero(self) -> bool:
        return self.vx == 0.0 and self.vy == 0.0 and self.va == 0.0


ZERO_TWIST = Twist()
