"""Turning at a junction: backing off a wall too close to turn, and rotating on the move.

The seed stopped, rotated 90 degrees on odometry and drove on (RotateBy does
that). Its second option, which a holonomic base makes easy, is rotating
while it drives on into the new corridor: the rotation is closed on
odometry the same way, and the translation points along the axis PICO turns
to, which in PICO's own frame is the direction of the angle still to rotate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.skills.view import CorridorView
from pico.tasks.motion import DriveParams, capped
from pico.types import Twist


@dataclass(frozen=True, slots=True)
class TurnParams:
    travel: float  # m driven along the new axis while rotating; 0: stop, rotate, go (the seed)
    gain: float  # 1/s: rotation rate per rad still to go
    tolerance: float  # rad: done this close
    min_rate: float  # rad/s: floor so a rotation ends instead of creeping
    sweep_radius: float  # m, half PICO's diagonal: the circle it sweeps turning on the spot
    margin: float  # m the nearest return must lie beyond that circle
    back_off_speed: float  # m/s
    back_off_time: float  # s the back-off may take before PICO turns anyway


def rotation_rate(remaining: float, p: TurnParams, max_rate: float) -> float:
    """Full rate until close, then proportional to what is left, never below the floor."""
    return math.copysign(min(max_rate, max(p.min_rate, p.gain * abs(remaining))), remaining)


def on_the_move(
    view: CorridorView, *, angle: float, remaining: float, travelled: float, p: TurnParams, d: DriveParams
) -> Twist | None:
    """One tick of rotating by ``angle`` while driving ``p.travel`` along the new axis; None once done.

    ``remaining`` is the angle still to rotate, ``travelled`` the distance
    covered since the turn began. The speed spreads the travel over the
    rotation at full rate, and the swept outline caps it.
    """
    if abs(remaining) <= p.tolerance:
        return None
    speed = 0.0
    if travelled < p.travel:
        speed = min(d.max_speed, p.travel * d.max_turn_rate / max(abs(angle), 1e-9))
    vx, vy = capped(view, speed * math.cos(remaining), speed * math.sin(remaining), d)
    return Twist(vx, vy, rotation_rate(remaining, p, d.max_turn_rate))


def back_off(view: CorridorView, p: TurnParams, d: DriveParams) -> Twist | None:
    """A slow move straight away from the nearest return while it is inside the circle a turn sweeps."""
    if view.nearest_range >= p.sweep_radius + p.margin or view.x.size == 0:
        return None
    i = int(np.argmin(np.hypot(view.x, view.y)))
    nx, ny = float(view.x[i]), float(view.y[i])
    r = math.hypot(nx, ny)
    vx, vy = capped(view, -nx / r * p.back_off_speed, -ny / r * p.back_off_speed, d)
    return Twist(vx, vy, 0.0)
