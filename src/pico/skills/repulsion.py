"""The seed's artificial potential field: every beam pushes the robot away from its return.

Each beam i contributes a push of b / (N * g_i**2) pointing from the return
back to the robot, where g_i is the gap between the return and the robot's
edge along that beam: the range minus ``width_correction`` times the
footprint's extent in that direction (the seed's width correction a, here as
a factor on PICO's real outline, which is twice as wide as it is long).
Dividing by N makes the force independent of the laser's resolution.

As in the seed, only the front beams (|angle| <= front_half_angle) make the
forward force Fx and all the others the sideways force Fy. Beams whose gap
exceeds ``influence`` push nothing, so an open side does not let the far
wall shove the robot across a junction (the seed's field has no cut-off:
influence = inf).
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from pico.perception.scan import Beams, BoolArray
from pico.skills.beams import footprint_extent
from pico.types import FloatArray


@dataclass(frozen=True, slots=True)
class Force:
    """A planar force in the robot frame: forward and to the left (arbitrary units)."""

    fx: float = 0.0
    fy: float = 0.0


@dataclass(frozen=True, slots=True)
class RepulsionParams:
    gain: float  # the seed's b
    width_correction: float  # the seed's a, a factor on the footprint's extent
    front_half_angle: float  # rad; beams within this of straight ahead make Fx
    influence: float  # m; gaps beyond this push nothing
    min_gap: float  # m; floor of the gap, so a touching beam gives a large, finite push
    half_length: float  # m; PICO's footprint
    half_width: float  # m


def repulsion(far: FloatArray, beams: Beams, p: RepulsionParams) -> Force:
    """The repulsive force of one scan whose no-return beams read far (``CleanScan.ranges``)."""
    extent = footprint_extent(beams, p.half_length, p.half_width)
    gap = np.maximum(far - p.width_correction * extent, p.min_gap)
    push = np.where(gap < p.influence, p.gain / (beams.n * gap * gap), 0.0)
    front = _front(beams, p.front_half_angle)
    fx = -float(np.where(front, push * beams.cos, 0.0).sum())
    fy = -float(np.where(front, 0.0, push * beams.sin).sum())
    return Force(fx, fy)


@functools.lru_cache(maxsize=8)
def _front(beams: Beams, half_angle: float) -> BoolArray:
    """The beams that make the forward force: the same for every scan of one header (read-only)."""
    front = np.abs(beams.angles) <= half_angle
    front.flags.writeable = False
    return front
