"""The robot IO boundary: the only layer that touches the world (robot or simulator)."""

from pico.robotio.base import RobotIO

__all__ = ["RobotIO"]
