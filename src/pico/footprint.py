"""PICO's footprint as the controller knows it: one ``[robot]`` table for every layer.

Perception (the door area, nodes on the robot), the skills (repulsion, lanes)
and the task manager (the swept outline, turning on the spot) all read this
one; ``sim.robot`` is the simulated robot's, which a test may make differ.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pico.config_loader import bounded


@dataclass(frozen=True, slots=True, kw_only=True)
class Footprint:
    length: float = bounded(0.01, 2.0)  # m along x, centred on the laser
    width: float = bounded(0.01, 2.0)  # m along y

    @property
    def half_length(self) -> float:
        return 0.5 * self.length

    @property
    def half_width(self) -> float:
        return 0.5 * self.width

    @property
    def half_diagonal(self) -> float:
        """The radius PICO sweeps turning on the spot about the laser."""
        return math.hypot(self.half_length, self.half_width)


@dataclass(frozen=True, slots=True, kw_only=True)
class RobotConfig(Footprint):
    """The ``[robot]`` table: the footprint every layer shares, and the devices ``./pico`` drives.

    A device is a path (``/dev/hokuyo``, a udev name) or a pyserial URL
    (``socket://127.0.0.1:P``); ``--laser`` and ``--base`` override them.
    """

    laser: str
    base: str
    answer_timeout: float = bounded(0.1, 60.0)  # s for each device to answer before any motion
