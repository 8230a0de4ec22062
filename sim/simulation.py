"""One attempt in a simulated world: robot, laser, doors and referee on one clock.

``Simulation`` owns the simulation time. ``step(dt)`` advances it by ``dt``
holding the last command; ``advance_to(t)`` advances it on the fixed physics
grid (``1 / physics_rate_hz``) up to ``t``, so a command sent between two
physics ticks takes effect at the next tick, as on a real base whose motor
controller samples its reference at a fixed rate. Sensor readings and door
requests act on the state at the current simulation time. Once the attempt
has ended (``finished``) the world is frozen: steps do nothing.

Randomness: the one generator given is split (``Generator.spawn``) into a
stream for the laser and one for the wheels, so changing the laser's noise
or scan rate does not change the robot's trajectory. Same world, config and
seed, same calls: the same trajectory, bit for bit.
"""

from __future__ import annotations

import numpy as np

from pico.maze import World, door_rows, wall_rectangles
from pico.types import LaserScan, Odometry, Pose2D, Twist
from sim.collision import FootprintClearance, Mover
from sim.config import SimConfig
from sim.doors import DoorRequest, Doors
from sim.lidar import Laser, RayCaster
from sim.referee import AttemptReport, Referee, Result
from sim.robot import Drive, OdometryModel
from sim.spatial import RectangleSet

# Steps this close (relative to a physics tick) to a requested time count as
# reaching it, so that float sums of ticks do not lose or add a tick.
TICK_SLACK = 1e-6


class Simulation:
    """A world, a robot in it at the start pose, and the rules, from ``start_time`` on."""

    def __init__(
        self,
        world: World,
        cfg: SimConfig,
        rng: np.random.Generator,
        *,
        start_time: float = 0.0,
        time_budget: float | None = None,
    ) -> None:
        self.world = world
        self.cfg = cfg
        laser_rng, wheel_rng = rng.spawn(2)
        walls = wall_rectangles(world.walls)
        self.rects = RectangleSet(np.concatenate([walls, wall_rectangles(door_rows(world.doors))]))
        self.laser = Laser(RayCaster(self.rects), cfg.laser, laser_rng)
        footprint = (cfg.robot.footprint_x, cfg.robot.footprint_y)
        self.clearance = FootprintClearance(self.rects, *footprint)
        self.mover = Mover(self.clearance, world.start)
        self.drive = Drive(cfg.robot)
        self.wheels = OdometryModel(cfg.odometry, wheel_rng)
        self.doors = Doors(world.doors, cfg.door, self.rects, first_rect=len(walls))
        budget = cfg.referee.time_budget if time_budget is None else time_budget
        self.referee = Referee(world, cfg.referee, footprint, start_time, budget)
        self.physics_dt = 1.0 / cfg.robot.physics_rate_hz
        self.time = start_time
        self._carry = 0.0  # Kahan compensation: 100 ticks of 0.01 s make exactly 1 s
        self._command = Twist()
        self._ground = Twist()  # the twist the robot truly moved with in the last step
        if self.mover.collided:
            self.referee.collided(self.time, self.clearance.contact_point(world.start), distance=0.0)

    # The controller's side: commands and the bell.
    def command(self, twist: Twist) -> None:
        """Set the velocity reference (robot frame) held from now on."""
        self._command = twist
        self.referee.command(twist)

    def request_door(self) -> DoorRequest:
        """Ring the bell now; the request is logged whether granted or not."""
        pose = self.true_pose
        corners = self.clearance.corners(pose)
        return self.doors.request(self.time, pose, corners, self._command, self._ground)

    # Sensors.
    def scan(self, timestamp: float | None = None) -> LaserScan:
        """A laser scan from the current true pose, stamped ``timestamp`` (default: now)."""
        return self.laser.scan(self.true_pose, self.time if timestamp is None else timestamp)

    def odometry(self, timestamp: float | None = None) -> Odometry:
        """The current odometry reading, stamped ``timestamp`` (default: now)."""
        return self.wheels.reading(self.time if timestamp is None else timestamp)

    # Time.
    def step(self, dt: float) -> None:
        """Advance ``dt`` seconds holding the last command (cut short at the end of the attempt)."""
        if self.finished or dt <= 0.0:
            return
        dt = min(dt, self.referee.deadline - self.time)  # a timeout ends exactly at the budget
        wheels = self.drive.step(self._command, dt)
        ground = self.wheels.ground_twist(wheels, self.time)
        motion = self.mover.move(ground, dt)
        self.wheels.advance(wheels, motion.duration)
        self._ground = ground
        self._advance_clock(motion.duration)
        if motion.collided:
            point = self.clearance.contact_point(self.mover.pose)
            self.referee.collided(self.time, point, distance=motion.distance)
            return
        self.doors.update(self.time)
        self.referee.update(
            self.time, dt=motion.duration, pose=self.mover.pose, ground=ground, distance=motion.distance
        )

    def _advance_clock(self, dt: float) -> None:
        """Add ``dt`` to the time as a compensated sum, so ticks do not drift."""
        y = dt - self._carry
        t = self.time + y
        self._carry = (t - self.time) - y
        self.time = t

    def advance_to(self, t: float) -> None:
        """Step on the physics grid while a whole tick fits before ``t``."""
        h = self.physics_dt
        while not self.finished and self.time + h <= t + TICK_SLACK * h:
            self.step(h)

    def abort(self) -> None:
        """End the attempt as an error (the controller failed or the run was stopped)."""
        self.referee.abort(self.time)

    # State.
    @property
    def true_pose(self) -> Pose2D:
        return self.mover.pose

    @property
    def finished(self) -> bool:
        return self.referee.finished

    @property
    def result(self) -> Result | None:
        return self.referee.result

    @property
    def door_log(self) -> list[DoorRequest]:
        return self.doors.log

    def report(
        self, *, strategy: str, seed: int, attempt: int, oracle_time_s: float | None, wall_time_s: float
    ) -> AttemptReport:
        """The report of the ended attempt (``abort()`` first to end a running one)."""
        ref = self.referee
        if ref.result is None:
            raise RuntimeError("the attempt is still running: call abort() before report()")
        return AttemptReport(
            world=self.world.name,
            strategy=strategy,
            seed=seed,
            attempt=attempt,
            result=ref.result,
            sim_time_s=ref.end_time - ref.start_time,
            oracle_time_s=oracle_time_s,
            path_length_m=ref.path_length,
            min_clearance_m=self.mover.reported_clearance,
            max_speed_mps=ref.max_speed,
            max_turn_rate_radps=ref.max_turn_rate,
            door_requests=len(self.doors.log),
            door_opened=self.doors.opened,
            wall_time_s=wall_time_s,
            violations=ref.violations,
            collision_point=ref.collision_point,
        )
