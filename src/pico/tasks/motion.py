"""Driving along a leg: the skills combined into one velocity, as the seed's STRAIGHT states.

Forward, PICO cruises at the limit and brakes only for a point where it must
stop (a turn, a dead end), along the speed it can still stop from. Sideways,
in the preferred direction it keeps to the middle between the walls beside
it; following the wall, the seed's spring keeps it within a band of the
right-hand wall; either way a wall nearer than the band pushes it off, and
the seed's repulsive field adds its push. The torsional spring keeps it
parallel to the maze's axes. All of that is worked out in the aligned frame
and turned into the robot frame; then the swept outline caps the speed so
that PICO can stop before anything in its way, and the seed's scaling keeps
the command within the limits, direction kept.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from pico.actuation.scaling import scaled_twist
from pico.skills.alignment import torsion_rate
from pico.skills.clearance import free_travel, stopping_speed
from pico.skills.view import CorridorView
from pico.skills.wall_follow import LEFT, RIGHT, wall_spring
from pico.types import Twist


@dataclass(frozen=True, slots=True)
class DriveParams:
    max_speed: float  # m/s, the translational limit
    max_turn_rate: float  # rad/s, the rotational limit
    braking: float  # m/s^2 PICO plans to stop with
    approach_speed: float  # m/s added to the braking curve so a stop does not creep
    stop_tolerance: float  # m within which a stop point counts as reached
    max_lateral_speed: float  # m/s of sideways correction at most
    wall_near: float  # m; a wall beside PICO nearer than this pushes it off
    wall_far: float  # m; following, a right wall farther than this pulls PICO back
    wall_reach: float  # m; walls farther than this are not beside PICO
    push_gain: float  # 1/s
    pull_gain: float  # 1/s
    centring_gain: float  # 1/s
    repulsion_scale: float  # m/s per unit of the seed's force
    alignment_gain: float  # 1/s, the torsional spring
    half_length: float  # m, PICO's outline
    half_width: float
    safety_margin: float  # m the outline is grown by for the swept-outline speed cap
    safety_deceleration: float  # m/s^2 the cap assumes


def forward_speed(to_go: float | None, p: DriveParams) -> float:
    """Speed along the leg: cruise, or the braking curve to a stop point ``to_go`` m ahead (or behind)."""
    if to_go is None:
        return p.max_speed
    if abs(to_go) <= p.stop_tolerance:
        return 0.0
    v = min(p.max_speed, stopping_speed(abs(to_go), p.braking) + p.approach_speed)
    return math.copysign(v, to_go)


def lateral_speed(view: CorridorView, follow: bool, p: DriveParams) -> float:
    """Sideways speed (aligned frame, positive left) from the walls beside PICO."""
    right = view.right if view.right <= p.wall_reach else math.inf
    left = view.left if view.left <= p.wall_reach else math.inf
    v = _push(left, LEFT, p)
    if follow:
        v += wall_spring(
            right, RIGHT, near=p.wall_near, far=p.wall_far, push_gain=p.push_gain, pull_gain=p.pull_gain
        )
    else:
        v += _push(right, RIGHT, p)
        if math.isfinite(left) and math.isfinite(right):
            v += p.centring_gain * 0.5 * (left - right)
    v += p.repulsion_scale * view.repulsion.fy
    return max(-p.max_lateral_speed, min(p.max_lateral_speed, v))


def _push(distance: float, side: int, p: DriveParams) -> float:
    """The spring's push alone: a wall nearer than wall_near shoves PICO off, none pulls."""
    return wall_spring(distance, side, near=p.wall_near, far=math.inf, push_gain=p.push_gain, pull_gain=0.0)


def drive(view: CorridorView, follow: bool, to_go: float | None, p: DriveParams) -> Twist:
    """The command for one tick of driving along the leg."""
    vx = forward_speed(to_go, p) + p.repulsion_scale * view.repulsion.fx
    vy = lateral_speed(view, follow, p)
    c, s = math.cos(view.heading_error), math.sin(view.heading_error)
    rx, ry = c * vx + s * vy, c * vy - s * vx  # aligned -> robot frame
    rx, ry = capped(view, rx, ry, p)
    rate = torsion_rate(-view.heading_error, p.alignment_gain, p.max_turn_rate)
    return scaled_twist(rx, ry, rate, max_speed=p.max_speed, saturation=p.max_speed, max_rate=p.max_turn_rate)


def capped(view: CorridorView, vx: float, vy: float, p: DriveParams) -> tuple[float, float]:
    """(vx, vy) slowed, direction kept, so that PICO can stop before its grown outline touches anything."""
    speed = math.hypot(vx, vy)
    if speed == 0.0:
        return vx, vy
    travel = free_travel(
        view.x,
        view.y,
        vx,
        vy,
        half_length=p.half_length + p.safety_margin,
        half_width=p.half_width + p.safety_margin,
    )
    cap = stopping_speed(travel, p.safety_deceleration)
    if speed <= cap:
        return vx, vy
    k = cap / speed
    return vx * k, vy * k
