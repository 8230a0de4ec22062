"""Turning at a junction: rotating on the move (making room to turn on the spot is ``clearing``'s).

The seed stopped, rotated 90 degrees on odometry and drove on (RotateBy does
that). Its second option, which a holonomic base makes easy, is rotating
while it drives on into the new corridor: the rotation is closed on
odometry the same way, and the translation points along the axis PICO turns
to, which in PICO's own frame is the direction of the angle still to rotate.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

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
    margin: float  # m every return must lie beyond that circle before PICO turns on the spot
    travel_margin: float  # m the outline is grown by for the speed cap of the travel on the move


def rotation_rate(remaining: float, p: TurnParams, max_rate: float) -> float:
    """Full rate until close, then proportional to what is left, never below the floor."""
    return math.copysign(min(max_rate, max(p.min_rate, p.gain * abs(remaining))), remaining)


def on_the_move(
    view: CorridorView,
    *,
    angle: float,
    remaining: float,
    travelled: float,
    p: TurnParams,
    d: DriveParams,
    off_walls: tuple[float, float] = (0.0, 0.0),
) -> Twist | None:
    """One tick of rotating by ``angle`` while driving ``p.travel`` along the new axis; None once done.

    ``remaining`` is the angle still to rotate, ``travelled`` the distance
    covered since the turn began. The speed spreads the travel over the
    rotation at full rate, and the swept outline caps it, grown by
    ``travel_margin`` rather than the leg's margin: the turn ends where
    PICO may stop and turn again (a dead end right past the corner).
    ``off_walls`` (robot frame, m/s) is added: the move off walls
    that the circle PICO sweeps comes too near, so that the turn closes on
    the walls where odometry and the wheels let its path drift.
    """
    if abs(remaining) <= p.tolerance:
        return None
    speed = 0.0
    if travelled < p.travel:
        speed = min(d.max_speed, p.travel * d.max_turn_rate / max(abs(angle), 1e-9))
    roomy = replace(d, safety_margin=max(d.safety_margin, p.travel_margin))
    vx, vy = capped(view, speed * math.cos(remaining), speed * math.sin(remaining), roomy)
    # Capped on its own: the grown outline of a PICO that is too near a wall
    # overlaps it, and that would stop the very move away from it.
    px, py = capped(view, *off_walls, d)
    vx, vy = vx + px, vy + py
    return Twist(vx, vy, rotation_rate(remaining, p, d.max_turn_rate))
