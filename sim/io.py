"""The simulator behind the robot IO boundary: the controller cannot tell it from PICO.

``SimRobotIO`` runs the simulation on the controller's own event loop, in
lockstep: physics, laser and odometry are fixed-rate tasks on the loop's
clock (virtual or real), and every command or bell is applied at the loop
time it is sent. Scans and odometry are stamped with loop time.
"""

from __future__ import annotations

import asyncio

from pico.robotio.base import RobotIO
from pico.runtime.rate import StageStats, run_at_rate
from pico.types import LaserScan, Odometry, Twist
from sim.referee import Result
from sim.simulation import Simulation


class SimRobotIO(RobotIO):
    """One simulated attempt as a robot."""

    def __init__(self, sim: Simulation) -> None:
        self.sim = sim
        self._offset = 0.0  # simulation time minus loop time
        self._scan: LaserScan | None = None
        self._odom: Odometry | None = None
        self._tasks: list[asyncio.Task[None]] = []
        self.stats: dict[str, StageStats] = {}

    def _sync(self) -> float:
        """Bring the simulation up to the loop's now; returns loop time."""
        now = asyncio.get_running_loop().time()
        self.sim.advance_to(now + self._offset)
        return now

    async def start(self) -> None:
        loop = asyncio.get_running_loop()
        self._offset = self.sim.time - loop.time()
        cfg = self.sim.cfg
        # No physics task: every publication and command first brings the
        # simulation up to now on its own fixed physics grid, and odometry
        # publishes often enough (50 Hz) that the referee is never late.
        streams = (
            ("sim.laser", cfg.laser.rate_hz, self._publish_scan),
            ("sim.odometry", cfg.odometry.rate_hz, self._publish_odometry),
        )
        for name, hz, step in streams:
            stats = StageStats(name, hz)
            self.stats[name] = stats
            self._tasks.append(loop.create_task(run_at_rate(step, stats), name=name))

    def _publish_scan(self, now: float) -> None:
        self._sync()
        if not self.sim.finished:
            self._scan = self.sim.scan(self._stamp())

    def _publish_odometry(self, now: float) -> None:
        self._sync()
        if not self.sim.finished:
            self._odom = self.sim.odometry(self._stamp())

    def _stamp(self) -> float:
        """The loop time of the physics step the reading was taken at: a 30 Hz scan falls between
        the 100 Hz steps, and stamped with the loop's now it would claim a pose up to 10 ms later
        than its own (0.7 degrees of heading at 1.2 rad/s, which localisation would take for drift)."""
        return self.sim.time - self._offset

    def read_laser(self) -> LaserScan | None:
        scan, self._scan = self._scan, None
        return scan

    def read_odometry(self) -> Odometry | None:
        odom, self._odom = self._odom, None
        return odom

    def send_base_reference(self, vx: float, vy: float, va: float) -> None:
        self._sync()
        self.sim.command(Twist(vx, vy, va))

    def send_open_door_request(self) -> None:
        self._sync()
        self.sim.request_door()

    def ok(self) -> bool:
        return not self.sim.finished

    def status(self) -> str:
        result = self.sim.result
        if result is None:
            return "the simulation is running"
        if result is Result.EXITED:
            return "the referee's verdict: exited, PICO is out of the maze"
        return f"the referee's verdict: {result.value}"

    def ended_on_purpose(self) -> bool:
        return self.sim.finished  # the referee ends every attempt, out or failed

    async def close(self) -> None:
        for task in self._tasks:
            task.cancel()
        await asyncio.gather(*self._tasks, return_exceptions=True)
        self._tasks.clear()
