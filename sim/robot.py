"""PICO's holonomic base: exact kinematics, acceleration limits and the odometry model.

The EMC simulator applied a velocity command at once and integrated it
exactly; so does ``integrate`` (the closed-form arc of a constant body-frame
twist). ``Drive`` adds the optional acceleration limits of cfg.sim.robot.

``OdometryModel`` is the EMC 2020 "uncertain odometry" model: three omni wheels
at 0, 120 and 240 degrees, ``wheel_distance`` from the centre, each with a
speed factor 1 + U(-spread, spread) drawn anew every ``resample_period``
seconds. The encoders see the wheels turn as commanded, so odometry
integrates the commanded twist, while the ground moves the robot with each
wheel's speed scaled by its factor. Optional extra drift is a random walk in
the odometry pose: after travelling D metres (turning R radians) its
accumulated standard deviation is drift_per_metre * sqrt(D / 1 m) metres
(drift_per_radian * sqrt(R / 1 rad) radians). The "exact" model has neither.

The odometry frame is the start pose: odometry reads (0, 0, 0) at the start,
as a real robot's encoders do at power-up; the world frame stays hidden
from the controller.
"""

from __future__ import annotations

import math

import numpy as np

from pico.types import FloatArray, Odometry, Pose2D, Twist, wrap_angle
from sim.config import OdometryConfig, RobotConfig

# Below this |omega * dt| (rad) the arc is integrated by its Taylor series: the
# closed form divides by omega, and at 1e-6 the series' next term is ~1e-19.
SMALL_TURN = 1e-6
WHEEL_ANGLES = (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)


def integrate(pose: Pose2D, twist: Twist, dt: float) -> Pose2D:
    """The pose after holding a body-frame ``twist`` for ``dt`` seconds, exactly.

    A constant twist traces a circular arc (a line when it does not turn):
    in the start frame the displacement is [[sin wt, cos wt - 1],
    [1 - cos wt, sin wt]] / w times the body velocity (the SE(2) exponential).
    """
    turn = twist.va * dt
    if abs(turn) < SMALL_TURN:
        along = dt * (1.0 - turn * turn / 6.0)  # sin(turn)/w
        across = dt * turn * 0.5  # (1 - cos(turn))/w
    else:
        along = math.sin(turn) / twist.va
        across = (1.0 - math.cos(turn)) / twist.va
    dx = along * twist.vx - across * twist.vy
    dy = across * twist.vx + along * twist.vy
    c, s = math.cos(pose.a), math.sin(pose.a)
    return Pose2D(pose.x + c * dx - s * dy, pose.y + s * dx + c * dy, wrap_angle(pose.a + turn))


def _ramp(distance: float, limit: float, dt: float) -> tuple[float, float]:
    """Cover ``distance`` at ``limit`` per second (0 = at once) during ``dt``: (mean, end) fractions.

    The fraction of the way covered, averaged over the step and at its end,
    for a ramp that stops when it arrives.
    """
    if limit <= 0.0:
        return 1.0, 1.0
    if distance <= limit * dt:
        return 1.0 - 0.5 * (distance / limit) / dt, 1.0
    end = limit * dt / distance
    return 0.5 * end, end


class Drive:
    """The velocity the wheels are driven at: the command, after acceleration limits.

    With no limits (the EMC simulator) a command takes effect at once. With
    limits the twist ramps towards the command, the translation as a vector
    (its change limited in norm) and the rotation on its own; ``step``
    returns the mean twist over the step, which the caller holds for the
    whole step (exact without limits, second order with them).
    """

    def __init__(self, cfg: RobotConfig) -> None:
        self.cfg = cfg
        self.twist = Twist()

    def step(self, command: Twist, dt: float) -> Twist:
        old = self.twist
        dvx, dvy, dva = command.vx - old.vx, command.vy - old.vy, command.va - old.va
        mean_t, end_t = _ramp(math.hypot(dvx, dvy), self.cfg.acceleration_limit, dt)
        mean_r, end_r = _ramp(abs(dva), self.cfg.angular_acceleration_limit, dt)
        self.twist = Twist(old.vx + end_t * dvx, old.vy + end_t * dvy, old.va + end_r * dva)
        return Twist(old.vx + mean_t * dvx, old.vy + mean_t * dvy, old.va + mean_r * dva)


def wheel_matrix(wheel_distance: float) -> FloatArray:
    """Wheel speeds (m/s) of the three omni wheels for a twist (vx, vy, va): a 3x3 matrix.

    Each wheel rolls perpendicular to its spoke at angle theta: its speed is
    the body velocity of its contact point projected on (-sin, cos)(theta).
    """
    return np.array([[-math.sin(t), math.cos(t), wheel_distance] for t in WHEEL_ANGLES])


def ground_matrix(wheel_distance: float, factors: FloatArray) -> FloatArray:
    """The 3x3 matrix from the commanded twist to the twist the ground gives, for wheel factors.

    Twist -> nominal wheel speeds -> each scaled by its factor -> back to a twist.
    """
    j = wheel_matrix(wheel_distance)
    return np.asarray(np.linalg.solve(j, factors[:, None] * j), dtype=np.float64)


class OdometryModel:
    """Odometry pose and the ground truth twist, under the configured wheel model."""

    def __init__(self, cfg: OdometryConfig, rng: np.random.Generator) -> None:
        self.cfg = cfg
        self.rng = rng
        self.pose = Pose2D()
        self.noisy = cfg.model == "uncertain"
        self._ground: tuple[float, ...] = (1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0)
        self._next_resample: float | None = None  # the first draw is at the first step
        self.factors = np.ones(3)

    def ground_twist(self, wheels: Twist, t: float) -> Twist:
        """The twist the robot really moves with at time ``t`` when its wheels are driven at ``wheels``."""
        if not self.noisy:
            return wheels
        if self._next_resample is None:
            self._next_resample = t
        while t >= self._next_resample:
            self._resample(self._next_resample)
        m = self._ground
        return Twist(
            m[0] * wheels.vx + m[1] * wheels.vy + m[2] * wheels.va,
            m[3] * wheels.vx + m[4] * wheels.vy + m[5] * wheels.va,
            m[6] * wheels.vx + m[7] * wheels.vy + m[8] * wheels.va,
        )

    def _resample(self, due: float) -> None:
        spread = self.cfg.wheel_factor_spread
        self.factors = 1.0 + self.rng.uniform(-spread, spread, 3)
        ground = ground_matrix(self.cfg.wheel_distance, self.factors)
        self._ground = tuple(float(v) for v in ground.ravel())
        self._next_resample = due + self.cfg.resample_period

    def advance(self, wheels: Twist, dt: float) -> None:
        """Integrate the encoders' view of ``dt`` seconds at ``wheels``, plus any extra drift."""
        pose = integrate(self.pose, wheels, dt)
        cfg = self.cfg
        if self.noisy and cfg.drift_per_metre > 0.0:
            sigma = cfg.drift_per_metre * math.sqrt(wheels.speed * dt)
            dx, dy = self.rng.normal(0.0, sigma, 2)
            pose = Pose2D(pose.x + float(dx), pose.y + float(dy), pose.a)
        if self.noisy and cfg.drift_per_radian > 0.0:
            sigma = cfg.drift_per_radian * math.sqrt(abs(wheels.va) * dt)
            pose = Pose2D(pose.x, pose.y, wrap_angle(pose.a + float(self.rng.normal(0.0, sigma))))
        self.pose = pose

    def reading(self, timestamp: float) -> Odometry:
        p = self.pose
        return Odometry(p.x, p.y, p.a, timestamp)
