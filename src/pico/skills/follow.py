"""Following a planned path with the holonomic base: translating and turning at once.

The planner's waypoints (map frame) are a polyline whose legs keep the
planner's clearance. Each tick PICO heads for a carrot ``lookahead`` along
the polyline past the point nearest to it, so a corner is cut by at most
what the lookahead allows and PICO never stops in a turn. The speed is the
limit where the way is straight; it falls only for the goal (the braking
curve) and for a sharp corner ahead (its corner speed plus the braking
curve to it). PICO turns to face the way it moves while it moves (the
laser sees +-114 degrees: it must look where it goes), at most at the
rotational limit, and it translates only within ``see_angle`` of its
heading: it turns before it moves towards what the laser cannot see.

The map may be off, so the live scan has the last word: the seed's
repulsive field adds its push, and the swept outline caps the speed so
that PICO can stop before its grown outline touches any return. Pure
numpy per waypoint and per return; no IO, no clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from pico.skills.clearance import free_travel, free_travels, stopping_speed
from pico.skills.repulsion import Force
from pico.skills.turn_sweep import outline_gap
from pico.types import FloatArray, Twist, wrap_angle


@dataclass(frozen=True, slots=True)
class FollowParams:
    max_speed: float  # m/s, the translational limit
    max_turn_rate: float  # rad/s, the rotational limit
    lookahead: float  # m along the path the carrot runs ahead of PICO's nearest point
    braking: float  # m/s^2 planned for the goal and for corners
    corner_speed: float  # m/s through a right-angle corner (straighter ones faster, up to max_speed)
    goal_tolerance: float  # m: the goal counts as reached this close
    turn_gain: float  # 1/s: rotation rate per rad of heading still to turn
    see_angle: float  # rad: PICO translates only this near its heading, where the laser sees
    blind_speed: float  # m/s it may translate farther off its heading, on a plan over mapped ground
    repulsion_scale: float  # m/s per unit of the seed's force
    half_length: float  # m, PICO's outline
    half_width: float
    safety_margin: float  # m the outline is grown by for the swept-outline cap
    safety_deceleration: float  # m/s^2 the cap assumes
    # ``turn_room``'s factor, ``outline_turn_factor``, or the lesser of the two (``turn_checked``)
    turn_check: Literal["circle", "outline", "both"] = "both"


@dataclass(frozen=True, slots=True)
class Progress:
    """Where PICO stands along the path."""

    along: float  # m from the path's start to PICO's nearest point on it
    off: float  # m from PICO to that point
    to_go: float  # m from that point to the goal


def progress(path: FloatArray, x: float, y: float) -> Progress:
    """PICO's nearest point on the polyline ``path`` (K, 2), K >= 1."""
    if len(path) == 1:
        d = math.hypot(path[0, 0] - x, path[0, 1] - y)
        return Progress(0.0, d, 0.0)
    a, b = path[:-1], path[1:]
    leg = b - a
    length = np.hypot(leg[:, 0], leg[:, 1])
    safe = np.maximum(length, 1e-12)
    t = np.clip(((x - a[:, 0]) * leg[:, 0] + (y - a[:, 1]) * leg[:, 1]) / (safe * safe), 0.0, 1.0)
    px, py = a[:, 0] + t * leg[:, 0], a[:, 1] + t * leg[:, 1]
    off = np.hypot(px - x, py - y)
    k = int(np.argmin(off))
    start = np.concatenate(([0.0], np.cumsum(length)))
    along = float(start[k] + t[k] * length[k])
    return Progress(along, float(off[k]), float(start[-1] - along))


def point_at(path: FloatArray, s: float) -> tuple[float, float]:
    """The point ``s`` m along the polyline (clamped to its ends).

    ``points_at`` gives the same bits for many points at once; this scalar form stays because the
    follower asks for one point a tick, and it costs 14 us against the array form's 36 us.
    """
    if len(path) == 1:
        return (float(path[0, 0]), float(path[0, 1]))
    leg = np.diff(path, axis=0)
    length = np.hypot(leg[:, 0], leg[:, 1])
    start = np.concatenate(([0.0], np.cumsum(length)))
    s = min(max(s, 0.0), float(start[-1]))
    k = min(int(np.searchsorted(start, s, side="right")) - 1, len(leg) - 1)
    t = 0.0 if length[k] == 0.0 else (s - start[k]) / length[k]
    return (float(path[k, 0] + t * leg[k, 0]), float(path[k, 1] + t * leg[k, 1]))


def points_at(path: FloatArray, s: FloatArray) -> FloatArray:
    """The points (N, 2) ``s`` (N,) m along the polyline (clamped to its ends), all at once."""
    if len(path) == 1:
        return np.repeat(path[:1], len(s), axis=0)
    leg = np.diff(path, axis=0)
    length = np.hypot(leg[:, 0], leg[:, 1])
    start = np.concatenate(([0.0], np.cumsum(length)))
    s = np.clip(s, 0.0, start[-1])
    k = np.minimum(np.searchsorted(start, s, side="right") - 1, len(leg) - 1)
    t = np.where(length[k] == 0.0, 0.0, (s - start[k]) / np.where(length[k] == 0.0, 1.0, length[k]))
    out: FloatArray = path[k] + t[:, None] * leg[k]
    return out


def path_speed(path: FloatArray, along: float, to_go: float, p: FollowParams) -> float:
    """The speed PICO may have here: the limit, less for the goal and for the corners ahead."""
    v = min(p.max_speed, stopping_speed(to_go, p.braking))
    if len(path) < 3:
        return v
    leg = np.diff(path, axis=0)
    length = np.hypot(leg[:, 0], leg[:, 1])
    corner_at = np.cumsum(length)[:-1]  # m along the path to each inner waypoint
    unit = leg / np.maximum(length, 1e-12)[:, None]
    cos_turn = np.clip((unit[:-1] * unit[1:]).sum(axis=1), -1.0, 1.0)
    turn = np.arccos(cos_turn)  # rad the direction changes at each inner waypoint
    # A right angle at corner_speed, straight on at the limit, a reversal at a crawl.
    allowed = np.clip(
        p.max_speed - (p.max_speed - p.corner_speed) * turn / (0.5 * math.pi), 0.05, p.max_speed
    )
    ahead = corner_at - along
    reach = ahead > -p.lookahead  # corners behind PICO's carrot no longer bind
    if reach.any():
        room = np.maximum(ahead[reach], 0.0)
        v = min(v, float(np.min(np.sqrt(allowed[reach] ** 2 + 2.0 * p.braking * room))))
    return v


def follow(
    path: FloatArray,
    pose: tuple[float, float, float],
    scan_x: FloatArray,
    scan_y: FloatArray,
    *,
    push: Force,
    p: FollowParams,
    face: float | None = None,
    turn_points: tuple[FloatArray, FloatArray] | None = None,
    mapped: bool = False,
) -> Twist | None:
    """The robot-frame command that carries PICO along ``path`` (map frame) from ``pose`` (x, y, heading
    in the map frame), safe against the returns (``scan_x``, ``scan_y``, robot frame) and pushed off
    them by ``push`` (the seed's field, robot frame); None once the goal is reached.

    ``face`` (a map-frame heading): turn towards it rather than the way PICO moves, as far as keeps
    that way within ``see_angle`` less the fade (``_seen``): the laser holds on something while PICO
    drives away from it (a door rung on the pass).

    ``turn_points`` (robot frame): the returns the turning room keeps clear of, when they differ
    from those the translation's caps keep clear of (a wall's end behind PICO counted nearer for
    the turn alone); None: the same returns.

    ``mapped``: ``path`` is a plan over cells the map holds free, and the returns include the map's
    walls behind the laser's view, so out of sight PICO may still translate at ``blind_speed`` while
    it turns to face the way (``_seen``): turning first cost a tenth of the explorer's speed."""
    x, y, heading = pose
    where = progress(path, x, y)
    gx, gy = float(path[-1, 0]), float(path[-1, 1])
    if math.hypot(gx - x, gy - y) <= p.goal_tolerance:
        return None
    cx, cy = point_at(path, where.along + p.lookahead)
    dx, dy = cx - x, cy - y
    dist = math.hypot(dx, dy)
    if dist < 1e-9:
        return None
    speed = path_speed(path, where.along, where.to_go + where.off, p)
    speed = min(speed, stopping_speed(math.hypot(gx - x, gy - y), p.braking))
    # Map frame -> robot frame, then the field's push from the live scan.
    c, s = math.cos(heading), math.sin(heading)
    mx, my = speed * dx / dist, speed * dy / dist
    vx = c * mx + s * my + p.repulsion_scale * push.fx
    vy = -s * mx + c * my + p.repulsion_scale * push.fy
    vx, vy = _seen(vx, vy, p.see_angle, p.blind_speed if mapped else 0.0)
    vx, vy = guarded(scan_x, scan_y, vx, vy, p)
    # Face the way to the carrot: the laser must see where PICO goes. Its corners sweep a circle
    # as it turns, so it turns only as far as that circle is clear of the returns.
    want = math.atan2(dy, dx)
    if face is not None:
        slack = max(p.see_angle - _FADE - 0.05, 0.0)
        want += max(-slack, min(slack, wrap_angle(face - want)))
    rate = max(-p.max_turn_rate, min(p.max_turn_rate, p.turn_gain * wrap_angle(want - heading)))
    room_points = (scan_x, scan_y) if turn_points is None else turn_points
    factor, ex, ey = turn_checked(*room_points, p, rate)
    rate *= factor
    vx, vy = vx + ex, vy + ey
    norm = math.hypot(vx, vy)
    if norm > p.max_speed:
        vx, vy = vx * p.max_speed / norm, vy * p.max_speed / norm
    return Twist(vx, vy, rate)


def facing_away(path: FloatArray, pose: tuple[float, float, float], p: FollowParams) -> bool:
    """Whether the carrot ``follow`` heads for lies farther off PICO's heading than it translates
    (``see_angle``): PICO must turn before it moves along ``path``, so standing still says nothing
    of the way itself."""
    x, y, heading = pose
    cx, cy = point_at(path, progress(path, x, y).along + p.lookahead)
    if math.hypot(cx - x, cy - y) < 1e-9:
        return False
    return abs(wrap_angle(math.atan2(cy - y, cx - x) - heading)) > p.see_angle


def turn_checked(x: FloatArray, y: FloatArray, p: FollowParams, rate: float) -> tuple[float, float, float]:
    """The share of ``rate`` PICO may turn at among the returns (robot frame), by ``p.turn_check``,
    and ``turn_room``'s move (vx, vy) off the nearest return inside the margin, slowed as the
    translation's cap slows a move (``_capped``): straight away from the nearest return may be
    straight into another, and the map's cells of a door PICO stood in, behind it, moved it into the
    door's jamb (clean gen:13 with boundary "reach": 0.004 m)."""
    factor, ex, ey = turn_room(x, y, p)
    ex, ey = _capped(x, y, ex, ey, p)
    if p.turn_check == "outline":
        factor = outline_turn_factor(x, y, p, rate)
    elif p.turn_check == "both":  # the circle's caution, and the outline's stop at the rules' bar
        factor = min(factor, outline_turn_factor(x, y, p, rate, _STOP_EASE))
    return factor, ex, ey


def turn_room(x: FloatArray, y: FloatArray, p: FollowParams) -> tuple[float, float, float]:
    """How freely PICO may turn, and which way to get room: (factor, vx, vy) in the robot frame.

    The factor is 1 while the circle PICO's corners sweep keeps ``safety_margin`` from every return,
    0 when it comes within half that margin, at most the rules' 0.1 m less a centimetre (0.06 m at
    the explorer's 0.12; between: in proportion). Inside the
    margin (vx, vy) moves PICO straight away from the nearest return, at most 0.1 m/s.
    """
    if x.size == 0:
        return 1.0, 0.0, 0.0
    sweep = math.hypot(p.half_length, p.half_width)
    d = np.hypot(x, y)
    k = int(np.argmin(d))
    room = float(d[k]) - sweep
    floor = min(0.09, 0.5 * p.safety_margin)
    factor = min(max((room - floor) / max(p.safety_margin - floor, 1e-3), 0.0), 1.0)
    if room >= p.safety_margin or d[k] < 1e-6:
        return factor, 0.0, 0.0
    speed = min(0.1, p.safety_margin - room)
    return factor, -speed * float(x[k] / d[k]), -speed * float(y[k] / d[k])


_TURN_LOOK = 0.1  # rad the outline is turned ahead: more than a tick's turn at 1.2 rad/s (0.06 rad at 20 Hz)
_TURN_FLOOR = 0.11  # m: the turned outline is stopped this near a return, the rules' 0.1 m and a centimetre
_TURN_EASE = 0.05  # m over which the turn slows to that stop: at 1.2 rad/s a corner swings 1.3 cm a tick
# m of that slowing with "both", where the circle slows the turn and the outline only stops it: with
# the outline's 0.05 m a fifth of uk1990q's ticks had their turn slowed, PICO passing walls 0.11-0.16 m
# off, and the micromouse sample's sum rose 22% (docs/strategy.md, turn37)
_STOP_EASE = 0.01


def outline_turn_factor(
    x: FloatArray, y: FloatArray, p: FollowParams, rate: float, ease: float = _TURN_EASE
) -> float:
    """How fast PICO may turn at ``rate`` among the returns (robot frame): 1 unless its outline, turned
    ``_TURN_LOOK`` that way, comes nearer the nearest return than it is now; then 0 at ``_TURN_FLOOR``
    from it, in proportion up to ``ease`` more.

    ``turn_room``'s circle is the corners' whole sweep, whichever way PICO turns: it slows a turn
    away from a wall as much as one into it, so it stops a turn only at 0.06 m, and a corner
    turning into a wall's end beside it can pass under the rules' 0.1 m (uk2025-minos: 0.098 m,
    the circle's room 0.074-0.089 m). The outline turned the way PICO turns tells the two apart."""
    if x.size == 0 or rate == 0.0:
        return 1.0
    now = float(outline_gap(x, y, p.half_length, p.half_width).min())
    c, s = math.cos(math.copysign(_TURN_LOOK, rate)), math.sin(math.copysign(_TURN_LOOK, rate))
    after = float(
        outline_gap(c * x + s * y, -s * x + c * y, p.half_length, p.half_width).min()
    )  # turned frame
    if after >= now:
        return 1.0
    return min(max((after - _TURN_FLOOR) / ease, 0.0), 1.0)


_FADE = 0.3  # rad before ``see_angle`` over which translation fades out


def _seen(vx: float, vy: float, see_angle: float, blind: float) -> tuple[float, float]:
    """(vx, vy) faded out over the last 0.3 rad before ``see_angle`` from the heading, down to the
    ``blind`` speed: behind PICO the laser sees nothing, so only the map's walls could stop the swept
    outline there; with none to trust (blind 0) it turns first."""
    off = abs(math.atan2(vy, vx))
    k = min(max((see_angle - off) / _FADE, 0.0), 1.0)
    speed = math.hypot(vx, vy)
    if speed > 1e-9:
        k = max(k, min(speed, blind) / speed)
    return vx * k, vy * k


_SLIDE_OFFSETS = np.radians(np.arange(-90.0, 91.0, 15.0))  # directions tried beside a blocked one


def guarded(x: FloatArray, y: FloatArray, vx: float, vy: float, p: FollowParams) -> tuple[float, float]:
    """(vx, vy) capped by the swept outline, or, when that leaves less than half of it, the motion within
    90 degrees of it (and within sight) that makes the most headway along it. A return inside the grown
    outline's corner blocks any motion towards it, and the circle the turning room keeps is no help
    there: at a wall's end, or beside a wall the map put a little farther, PICO stood for good."""
    cx, cy = _capped(x, y, vx, vy, p)
    speed = math.hypot(vx, vy)
    if speed < 1e-6 or math.hypot(cx, cy) >= 0.5 * speed:
        return cx, cy
    want = math.atan2(vy, vx)
    angles = want + _SLIDE_OFFSETS
    angles = angles[np.abs(np.arctan2(np.sin(angles), np.cos(angles))) <= p.see_angle - 0.3]
    if angles.size == 0:
        return cx, cy
    travel = free_travels(
        x, y, angles, half_length=p.half_length + p.safety_margin, half_width=p.half_width + p.safety_margin
    )
    speeds = np.minimum(speed, np.sqrt(2.0 * p.safety_deceleration * np.maximum(travel, 0.0)))
    headway = speeds * np.cos(angles - want)
    k = int(np.argmax(headway))
    if headway[k] <= math.hypot(cx, cy):
        return cx, cy
    return float(speeds[k] * math.cos(angles[k])), float(speeds[k] * math.sin(angles[k]))


def _capped(x: FloatArray, y: FloatArray, vx: float, vy: float, p: FollowParams) -> tuple[float, float]:
    """(vx, vy) slowed, direction kept, so that PICO can stop before its grown outline touches a return."""
    speed = math.hypot(vx, vy)
    if speed == 0.0:
        return vx, vy
    travel = free_travel(
        x, y, vx, vy, half_length=p.half_length + p.safety_margin, half_width=p.half_width + p.safety_margin
    )
    cap = stopping_speed(travel, p.safety_deceleration)
    if speed <= cap:
        return vx, vy
    return vx * cap / speed, vy * cap / speed
