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
that PICO can stop before its grown outline touches any return, braking a
control period later; it turns only as far as its turned outline keeps that
margin. Pure numpy per waypoint and per return; no IO, no clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.skills.clearance import free_travel, free_travels, reacting_speed, stopping_speed
from pico.skills.repulsion import Force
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
    repulsion_scale: float  # m/s per unit of the seed's force
    half_length: float  # m, PICO's outline
    half_width: float
    safety_margin: float  # m the outline is grown by for the swept-outline cap
    safety_deceleration: float  # m/s^2 the cap assumes
    reaction_time: float  # s PICO moves on with a command before the next: one control period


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
) -> Twist | None:
    """The robot-frame command that carries PICO along ``path`` (map frame) from ``pose`` (x, y, heading
    in the map frame), safe against the returns (``scan_x``, ``scan_y``, robot frame) and pushed off
    them by ``push`` (the seed's field, robot frame); None once the goal is reached.

    ``face`` (a map-frame heading): turn towards it rather than the way PICO moves, as far as keeps
    that way within ``see_angle`` less the fade (``_seen``): the laser holds on something while PICO
    drives away from it (a door rung on the pass)."""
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
    vx, vy = _seen(vx, vy, p.see_angle)
    vx, vy = guarded(scan_x, scan_y, vx, vy, p)
    # Face the way to the carrot: the laser must see where PICO goes. It turns only as far as its
    # turned outline keeps the margin, and moves off a return inside the circle its corners sweep.
    want = math.atan2(dy, dx)
    if face is not None:
        slack = max(p.see_angle - _FADE - 0.05, 0.0)
        want += max(-slack, min(slack, wrap_angle(face - want)))
    rate = max(-p.max_turn_rate, min(p.max_turn_rate, p.turn_gain * wrap_angle(want - heading)))
    rate = turn_capped(scan_x, scan_y, rate, p)
    ex, ey = room_escape(scan_x, scan_y, p)
    vx, vy = vx + ex, vy + ey
    norm = math.hypot(vx, vy)
    if norm > p.max_speed:
        vx, vy = vx * p.max_speed / norm, vy * p.max_speed / norm
    return Twist(vx, vy, rate)


def room_escape(x: FloatArray, y: FloatArray, p: FollowParams) -> tuple[float, float]:
    """Which way to get room to turn: (vx, vy) in the robot frame, straight away from the nearest
    return while it is inside ``safety_margin`` of the circle PICO's corners sweep, at most 0.1 m/s."""
    if x.size == 0:
        return 0.0, 0.0
    sweep = math.hypot(p.half_length, p.half_width)
    d = np.hypot(x, y)
    k = int(np.argmin(d))
    room = float(d[k]) - sweep
    if room >= p.safety_margin or d[k] < 1e-6:
        return 0.0, 0.0
    speed = min(0.1, p.safety_margin - room)
    return -speed * float(x[k] / d[k]), -speed * float(y[k] / d[k])


_TURN_STEPS = 8  # angles sampled up to the stopping angle: 5 mm of corner travel apart


def turn_capped(x: FloatArray, y: FloatArray, rate: float, p: FollowParams) -> float:
    """``rate`` (rad/s) capped so that PICO can stop turning before a return comes within
    ``safety_margin`` of its outline, the rectangle itself turned (the turning room's circle does
    not know which way PICO turns). With a return already inside the margin, only a turn that brings
    the nearest nearer is stopped; one turned away from is free. The corners decelerate at
    ``safety_deceleration``, a control period after the command.

    The circle's proportional slow-down let PICO turn on into a wall beside its front corner until
    the margin was half gone (apec2011, gen:34 degraded: 0.103-0.109 m seen, at 0.3-0.9 rad/s)."""
    if x.size == 0 or rate == 0.0:
        return rate
    sweep = math.hypot(p.half_length, p.half_width)
    # Turning keeps the outline inside the circle its corners sweep: farther returns never bind. A
    # return inside the outline is noise (the laser sits inside it; the degraded profile's outliers)
    # and would make ``now`` 0, so that no turn ever brought anything nearer.
    near = np.hypot(x, y) < sweep + p.safety_margin
    x, y = x[near], y[near]
    gap_now = _gap(x, y, p)
    outside = gap_now > 0.0
    if not outside.any():
        return rate
    x, y, now = x[outside], y[outside], float(gap_now[outside].min())
    alpha = p.safety_deceleration / sweep  # rad/s^2: the corners' deceleration
    # rad PICO turns at the limit, for a control period and then braking
    stop = p.max_turn_rate * p.reaction_time + p.max_turn_rate**2 / (2.0 * alpha)
    phi = math.copysign(1.0, rate) * stop * np.arange(1, _TURN_STEPS + 1) / _TURN_STEPS
    c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
    # The returns as seen from PICO turned by phi: rotated by -phi.
    nearest = _gap(c * x + s * y, -s * x + c * y, p).min(axis=1)
    # Inside the margin a turn may go on while the nearest return gets no nearer (by each return's
    # own gap, the face beyond the corner, a hair nearer, blocked a turn away from the wall). Beside
    # a wall the middle of PICO's side comes d (1 - cos phi) nearer whichever way it turns (second
    # order: 1.9 mm at the stopping angle); that much is spared, a corner's approach is not.
    spare = (sweep + p.safety_margin) * (1.0 - np.cos(phi))
    binds = (nearest < p.safety_margin) & (nearest < now - spare)
    if not binds.any():
        return rate
    free = float(abs(phi[int(np.argmax(binds))])) - stop / _TURN_STEPS  # the last angle still clear
    return math.copysign(min(abs(rate), reacting_speed(free, alpha, p.reaction_time)), rate)


def _gap(x: FloatArray, y: FloatArray, p: FollowParams) -> FloatArray:
    """Distance (m) from PICO's outline to each return (0 inside it), any shape of arrays."""
    gap: FloatArray = np.hypot(
        np.maximum(np.abs(x) - p.half_length, 0.0), np.maximum(np.abs(y) - p.half_width, 0.0)
    )
    return gap


_FADE = 0.3  # rad before ``see_angle`` over which translation fades out


def _seen(vx: float, vy: float, see_angle: float) -> tuple[float, float]:
    """(vx, vy) faded out over the last 0.3 rad before ``see_angle`` from the heading: behind PICO
    the laser sees nothing, so the swept outline could not stop it there; it turns first."""
    off = abs(math.atan2(vy, vx))
    k = min(max((see_angle - off) / _FADE, 0.0), 1.0)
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
    ad = p.safety_deceleration * p.reaction_time  # reacting_speed for all directions at once
    speeds = np.minimum(speed, np.sqrt(ad * ad + 2.0 * p.safety_deceleration * np.maximum(travel, 0.0)) - ad)
    headway = speeds * np.cos(angles - want)
    k = int(np.argmax(headway))
    if headway[k] <= math.hypot(cx, cy):
        return cx, cy
    return float(speeds[k] * math.cos(angles[k])), float(speeds[k] * math.sin(angles[k]))


def _capped(x: FloatArray, y: FloatArray, vx: float, vy: float, p: FollowParams) -> tuple[float, float]:
    """(vx, vy) slowed, direction kept, so that PICO can stop before its grown outline touches a return,
    braking only a control period later: with the stop alone the next tick came 1.3 cm late at
    0.26 m/s, and PICO passed a wall's end at 0.108 m (gen:11)."""
    speed = math.hypot(vx, vy)
    if speed == 0.0:
        return vx, vy
    travel = free_travel(
        x, y, vx, vy, half_length=p.half_length + p.safety_margin, half_width=p.half_width + p.safety_margin
    )
    cap = reacting_speed(travel, p.safety_deceleration, p.reaction_time)
    if speed <= cap:
        return vx, vy
    return vx * cap / speed, vy * cap / speed
