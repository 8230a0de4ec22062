"""The holonomic path follower: at the limit where straight, turning while it moves, safe on the live scan."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pico.config import default_config
from pico.skills.follow import facing_away, follow, path_speed, point_at, points_at, progress, turn_checked
from pico.skills.repulsion import Force
from pico.tasks.params import follow_params

P = follow_params(default_config())
NONE = np.zeros(0)
CALM = Force()


def test_a_straight_path_is_driven_at_the_limit_facing_along_it() -> None:
    path = np.array([[0.0, 0.0], [5.0, 0.0]])
    t = follow(path, (0.0, 0.0, 0.0), NONE, NONE, push=CALM, p=P)
    assert t is not None
    assert math.hypot(t.vx, t.vy) == P.max_speed
    assert abs(t.va) < 1e-9


def test_it_turns_and_translates_at_once_towards_a_path_to_its_side() -> None:
    path = np.array([[0.0, 0.0], [5.0, 5.0]])  # the way goes off 45 degrees left; PICO faces +x
    t = follow(path, (0.0, 0.0, 0.0), NONE, NONE, push=CALM, p=P)
    assert t is not None
    assert math.hypot(t.vx, t.vy) == P.max_speed and t.vy > 0.3
    assert t.va == P.max_turn_rate


def test_it_does_not_move_towards_what_the_laser_cannot_see() -> None:
    path = np.array([[0.0, 0.0], [-5.0, 0.0]])  # straight behind PICO
    t = follow(path, (0.0, 0.0, 0.0), NONE, NONE, push=CALM, p=P)
    assert t is not None
    assert math.hypot(t.vx, t.vy) == 0.0 and abs(t.va) == P.max_turn_rate


def test_a_wall_across_the_way_stops_it_even_where_the_map_said_free() -> None:
    path = np.array([[0.0, 0.0], [5.0, 0.0]])
    wall_y = np.linspace(-1.0, 1.0, 41)
    far = follow(path, (0.0, 0.0, 0.0), np.full(41, 2.0), wall_y, push=CALM, p=P)
    near = follow(path, (0.0, 0.0, 0.0), np.full(41, 0.1 + P.safety_margin + 0.005), wall_y, push=CALM, p=P)
    assert far is not None and near is not None
    assert far.vx == P.max_speed
    assert near.vx < 0.15


def test_it_slows_for_a_right_angle_ahead_and_for_the_goal_only() -> None:
    path = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 3.0]])
    assert path_speed(path, 0.0, 6.0, P) == P.max_speed  # the corner is 3 m away
    assert path_speed(path, 3.0, 3.0, P) == P.corner_speed
    assert P.corner_speed < path_speed(path, 2.98, 3.02, P) < P.max_speed
    assert path_speed(path, 5.99, 0.01, P) <= 0.2


def test_the_goal_reached_ends_the_follow() -> None:
    path = np.array([[0.0, 0.0], [1.0, 0.0]])
    assert follow(path, (1.0 - 0.5 * P.goal_tolerance, 0.0, 0.0), NONE, NONE, push=CALM, p=P) is None
    assert progress(path, 0.5, 0.2).along == 0.5


def test_a_wall_end_inside_the_grown_outline_s_corner_is_slid_past_not_stood_at() -> None:
    """gen:3 and gen:29 stood for good: a wall's end just inside the grown outline's front corner
    blocks every motion towards it, straight on included, while the turning room's circle sees no
    need to back off. PICO slides past it instead, away from it, still gaining along the path."""
    path = np.array([[0.0, 0.0], [5.0, 0.0]])
    wall_y = np.linspace(0.3, 1.0, 24)  # a wall across the left side, its end at (0.21, 0.3)
    wall_x = np.full(wall_y.size, 0.21)
    assert P.half_length + P.safety_margin > 0.21 and P.half_width + P.safety_margin > 0.3
    assert math.hypot(0.21, 0.3) > math.hypot(P.half_length, P.half_width) + P.safety_margin
    t = follow(path, (0.0, 0.0, 0.0), wall_x, wall_y, push=CALM, p=P)
    assert t is not None
    assert t.vx > 0.1 and t.vy < 0.0


def test_points_at_gives_the_scalar_form_s_points_clamped_and_at_zero_length_legs() -> None:
    # zero-length legs inside and at the end
    path = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 0.0], [2.0, 1.5], [2.0, 1.5]])
    s = np.array([-1.0, 0.0, 0.7, 2.0, 2.6, 3.5, 9.0])
    got = points_at(path, s)
    assert [tuple(map(float, p)) for p in got] == [point_at(path, float(v)) for v in s]
    assert tuple(got[0]) == (0.0, 0.0) and tuple(got[-1]) == (2.0, 1.5)


def test_told_to_face_a_point_behind_it_turns_only_as_far_as_keeps_the_way_in_sight() -> None:
    """Driving away from a door it rang at, PICO turns towards it, but no farther than keeps the way it
    moves within sight: it holds there and drives on at the limit."""
    path = np.array([[0.0, 0.0], [5.0, 0.0]])
    behind = math.pi - 0.01  # the door, a little to the left of straight behind
    turning = follow(path, (0.0, 0.0, 0.0), NONE, NONE, push=CALM, p=P, face=behind)
    assert turning is not None and turning.va == P.max_turn_rate
    held_at = P.see_angle - 0.35  # the fade's 0.3 rad and 0.05 rad to spare
    held = follow(path, (0.0, 0.0, held_at), NONE, NONE, push=CALM, p=P, face=behind)
    assert held is not None and abs(held.va) < 1e-9
    assert math.hypot(held.vx, held.vy) == P.max_speed


def test_the_turning_room_keeps_clear_of_its_own_points_when_given_them() -> None:
    # clear30: a wall's end behind PICO counted nearer for the turn alone (memory_ends "turning").
    # The same way off 45 degrees left: with the end where the map's mean return puts it PICO
    # turns at the limit; with the end where it may lie, inside the circle its corners sweep, it
    # does not turn, and it still translates as the caps on the first points allow.
    path = np.array([[0.0, 0.0], [5.0, 5.0]])
    mean_x, mean_y = np.array([-0.42]), np.array([-0.2])  # 0.46 m off: room to turn
    near_x, near_y = np.array([-0.2]), np.array([-0.17])  # 0.26 m off: the sweep's 0.22 m + 0.04
    free = follow(path, (0.0, 0.0, 0.0), mean_x, mean_y, push=CALM, p=P)
    held = follow(path, (0.0, 0.0, 0.0), mean_x, mean_y, push=CALM, p=P, turn_points=(near_x, near_y))
    assert free is not None and held is not None
    assert free.va == P.max_turn_rate
    assert held.va == 0.0
    assert math.hypot(held.vx, held.vy) > 0.3
    assert default_config().strategy.explore.memory_ends == "turning"  # since stop 30 (docs/bench.md, def30b)


def test_along_a_mapped_plan_behind_it_it_translates_at_the_blind_speed_while_it_turns() -> None:
    """A plan over mapped free ground that leads straight back: PICO turns at the limit and backs
    along it at ``blind_speed`` at once; a way it cannot vouch for (``mapped`` false) it turns first."""
    blind = dataclasses.replace(P, blind_speed=0.3)
    path = np.array([[0.0, 0.0], [-5.0, 0.0]])
    first = follow(path, (0.0, 0.0, 0.0), NONE, NONE, push=CALM, p=blind)
    backing = follow(path, (0.0, 0.0, 0.0), NONE, NONE, push=CALM, p=blind, mapped=True)
    assert first is not None and backing is not None
    assert math.hypot(first.vx, first.vy) == 0.0
    assert abs(backing.va) == P.max_turn_rate
    assert backing.vx == -0.3 and abs(backing.vy) < 1e-9


def test_backing_along_a_mapped_plan_stops_for_a_wall_the_map_holds_behind_it() -> None:
    # The map's wall at the grown outline's back edge (walls_behind hands it over as a return): the
    # swept-outline cap holds the blind translation as it would a seen one, and PICO moves no nearer.
    blind = dataclasses.replace(P, blind_speed=0.3)
    path = np.array([[0.0, 0.0], [-5.0, 0.0]])
    wall_x, wall_y = np.full(9, -P.half_length - P.safety_margin), np.linspace(-0.4, 0.4, 9)
    t = follow(path, (0.0, 0.0, 0.0), wall_x, wall_y, push=CALM, p=blind, mapped=True)
    assert t is not None
    assert t.vx >= 0.0


def test_facing_away_is_a_carrot_past_the_see_angle() -> None:
    p = P
    path = np.array([[0.0, 0.0], [3.0, 0.0]])
    assert not facing_away(path, (0.0, 0.0, 0.0), p)
    assert not facing_away(path, (0.0, 0.0, p.see_angle - 0.1), p)
    assert facing_away(path, (0.0, 0.0, p.see_angle + 0.1), p)
    assert facing_away(path, (0.0, 0.0, math.pi), p)


def test_the_move_off_a_return_too_near_to_turn_stops_short_of_another() -> None:
    """The turning room moves PICO straight away from the nearest return inside its margin; with a
    wall the grown outline touches that way, the move is held (clean gen:13: PICO, standing on the
    map's cells of a door it had opened, slid away from them into the jamb: 0.004 m)."""
    behind_it = (np.array([-0.3]), np.array([0.0]))  # 0.076 m of room for the corners' circle
    _, ex, ey = turn_checked(*behind_it, P, 1.0)
    assert ex > 0.03 and abs(ey) < 1e-9  # away from it, forwards
    # A wall's end ahead-left, just inside the grown outline's front corner, farther than the one behind.
    ahead_y = np.linspace(0.24, 0.30, 7)
    x = np.concatenate((behind_it[0], np.full(7, P.half_length + P.safety_margin - 0.002)))
    y = np.concatenate((behind_it[1], ahead_y))
    assert np.hypot(x[1:], y[1:]).min() > 0.3
    _, ex, ey = turn_checked(x, y, P, 1.0)
    assert math.hypot(ex, ey) < 0.01
