"""The abstract robot interface, shaped after the EMC framework's ``emc::IO``.

Every backend (the simulator, the serial drivers, a test double) implements
this class; the runtime picks one at start-up from the command line. Reads are
non-blocking and return a message only when it is new since the last call, as
``readLaserData``/``readOdometryData`` do, so a fast polling stage never sees
the same scan twice.
"""

from __future__ import annotations

import abc

from pico.types import LaserScan, Odometry


class RobotIO(abc.ABC):
    """One robot, real or simulated."""

    @abc.abstractmethod
    def read_laser(self) -> LaserScan | None:
        """The newest scan if one arrived since the last call, else None."""

    @abc.abstractmethod
    def read_odometry(self) -> Odometry | None:
        """The newest odometry if it arrived since the last call, else None."""

    @abc.abstractmethod
    def send_base_reference(self, vx: float, vy: float, va: float) -> None:
        """Command a velocity in the robot frame: m/s forward, m/s left, rad/s."""

    @abc.abstractmethod
    def send_open_door_request(self) -> None:
        """Ring the bell: ask the door to open (valid only when standing still near it)."""

    @abc.abstractmethod
    def ok(self) -> bool:
        """False once the backend can no longer be used (link lost, simulation over)."""

    def status(self) -> str:
        """Why the backend is not ok(), for the log and the run result."""
        return "the robot backend reported not ok"

    def ended_on_purpose(self) -> bool:
        """True when not ok() because the other side ended the run by design, not a lost link.

        The simulator's referee ends every attempt with a verdict; a real robot's
        link only ever ends by being lost.
        """
        return False

    async def start(self) -> None:  # noqa: B027 - optional hook, empty by design
        """Open connections; called once on the running loop before the stages start."""

    async def close(self) -> None:  # noqa: B027 - optional hook, empty by design
        """Release the backend; called once after the base has been stopped."""
