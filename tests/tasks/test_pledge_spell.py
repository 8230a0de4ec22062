"""Pledge's spells in the explorer: the task manager's turns mind the map's walls behind the laser.

A spell starts wherever the explorer left PICO. Here it stands off-centre in a dead-end pocket, a
wall's corner behind it and out of the laser's sight; after the ring Pledge turns back on the move,
and its translation and sweep carried a back corner towards that corner (the micromouse dips of
spell33). The map's walls are stood in for by the walls themselves, sampled outside the view.
"""

from __future__ import annotations

import math
from typing import Any, cast

import numpy as np
import pytest

from pico.intent import ActuationFeedback, Drive, Intent, RotateBy
from pico.runtime.guard import limit_twist
from pico.skills.turn_sweep import SweepParams
from pico.tasks.manager import Sight, TaskManager
from pico.tasks.params import explore_params
from pico.tasks.pledge_spell import Around, PledgeSpells, guarded_turn, seeing
from pico.tasks.states import State
from pico.types import FloatArray, Odometry, Pose2D, Twist, wrap_angle
from sim.config import default_sim_run_config
from tests.perception.scenes import Wall
from tests.synthetic import scan_from
from tests.tasks.harness import Kinematic

# A dead end 1.05 m wide whose right wall steps in behind PICO: the corridor it opens into is
# 0.88 m wide, its right wall 0.28 m right of PICO's line and out of sight behind it.
POCKET: list[Wall] = [
    (0.49, -0.45, 0.49, 0.6),
    (-3.0, 0.6, 0.49, 0.6),
    (-0.476, -0.45, 0.49, -0.45),
    (-0.476, -0.45, -0.476, -0.277),
    (-0.476, -0.277, -3.0, -0.277),
    (-3.0, -0.277, -3.0, 0.6),
]
SIGHT = 2.0  # rad: the laser's half field of view (+-2 rad)
MAP_REACH = 1.0  # m: as the explorer's memory_reach


def walls_out_of_sight(walls: list[Wall], pose: Pose2D) -> tuple[FloatArray, FloatArray]:
    """The walls within the map's reach and outside the laser's view, every 2 cm (robot frame)."""
    pts = []
    for x0, y0, x1, y1 in walls:
        u = np.linspace(0.0, 1.0, max(2, int(math.hypot(x1 - x0, y1 - y0) / 0.02)))
        pts.append(np.stack([x0 + u * (x1 - x0), y0 + u * (y1 - y0)], 1))
    p = np.concatenate(pts)
    dx, dy = p[:, 0] - pose.x, p[:, 1] - pose.y
    c, s = math.cos(pose.a), math.sin(pose.a)
    x, y = c * dx + s * dy, -s * dx + c * dy
    keep = (np.hypot(x, y) <= MAP_REACH) & (np.abs(np.arctan2(y, x)) > SIGHT)
    return x[keep], y[keep]


class SpellRun(Kinematic):
    """The harness's closed loop with Pledge driving a spell: ``behind`` hands it the walls out of sight."""

    behind = True

    def step(self) -> None:
        if not hasattr(self, "spells"):
            self.spells = PledgeSpells(lambda: self.brain.tasks, explore_params(self.cfg).sweep)
        scan = scan_from(self.walls, self.pose, noise=0.005, stamp=self.t)
        sight = self.brain.perceive(scan)
        assert sight is not None
        odom = Odometry(self.pose.x, self.pose.y, wrap_angle(self.pose.a), self.t)
        v = sight.view
        moves = (v.x, v.y)
        if self.behind:
            bx, by = walls_out_of_sight(self.walls, self.pose)
            moves = (np.concatenate([v.x, bx]), np.concatenate([v.y, by]))
        intent = self.spells.tick(self.t, sight, odom, self.actuator.feedback, Around(moves, moves))
        self.intents.append((self.t, intent))
        cmd = self.actuator.command(intent, odom, self.t)
        limits = self.cfg.limits
        tw = limit_twist(cmd.twist.vx, cmd.twist.vy, cmd.twist.va, limits.max_speed, limits.max_turn_rate)
        self.pose = self.pose.compose(Pose2D(tw.vx * self.dt, tw.vy * self.dt, tw.va * self.dt))
        self.t += self.dt
        if not self.states or self.states[-1][1] is not self.state:
            self.states.append((self.t, self.state))
        self.poses.append(self.pose)


@pytest.mark.parametrize("off_centre", [0.0, 0.05, 0.1])
def test_the_turn_back_minds_the_walls_behind_the_laser(off_centre: float) -> None:
    run = SpellRun(POCKET, Pose2D(0.0, -off_centre, -0.11), cfg=default_sim_run_config())
    run.run(10.0, until=lambda r: r.state is State.STRAIGHT and any(s is State.TURN_180 for _, s in r.states))
    assert [s for _, s in run.states][:4] == [State.START, State.STRAIGHT_PREF, State.DOOR, State.TURN_180]
    assert run.state is State.STRAIGHT  # turned back, and on down the corridor
    assert run.min_clearance() >= 0.11


def test_without_the_walls_behind_the_same_turn_passes_under_the_rules_clearance() -> None:
    """The case above is one: the laser alone lets the turn sweep a corner within 0.1 m."""
    run = SpellRun(POCKET, Pose2D(0.0, -0.05, -0.11), cfg=default_sim_run_config())
    run.behind = False
    run.run(10.0, until=lambda r: r.state is State.STRAIGHT and any(s is State.TURN_180 for _, s in r.states))
    assert run.min_clearance() < 0.1


def params() -> SweepParams:
    return explore_params(default_sim_run_config()).sweep


# 0.30 m from PICO's centre, 15 degrees on from its back-left corner (-0.1, 0.2): 0.10 m from the
# outline now, 0.076 m once a counter-clockwise turn has swung the corner to it.
BY_THE_CORNER = (
    np.array([0.30 * math.cos(math.radians(131.6))]),
    np.array([0.30 * math.sin(math.radians(131.6))]),
)


def test_a_turn_that_swings_a_corner_onto_a_return_is_held_and_moves_off_it() -> None:
    t = guarded_turn(Twist(0.1, 0.0, 1.2), BY_THE_CORNER, params())
    assert t.va == 0.0
    assert t.vx > 0.1 and t.vy < 0.0  # away from the return, along the outline's normal


def test_a_turn_that_swings_the_corner_away_is_pledge_s_own() -> None:
    twist = Twist(0.0, 0.0, -1.2)
    assert guarded_turn(twist, BY_THE_CORNER, params()) == twist


def test_the_end_of_a_turn_facing_a_wall_is_not_held() -> None:
    """A wall 0.25 m straight ahead lies inside the circle the corners sweep, yet the last of a turn
    (here 0.1 rad/s) keeps the outline 0.15 m off it: a spell stood 250 s so (degraded gen:48)."""
    wall = (np.full(41, 0.25), np.linspace(-1.0, 1.0, 41))
    assert guarded_turn(Twist(0.0, 0.0, 0.1), wall, params()).va == 0.1
    assert guarded_turn(Twist(0.0, 0.0, 1.2), wall, params()).va == 0.6  # a fast one slows to half


def test_with_room_to_turn_the_twist_is_pledge_s_own() -> None:
    twist = Twist(0.2, -0.1, 1.2)
    assert guarded_turn(twist, (np.array([0.0, -0.6]), np.array([0.6, 0.0])), params()) == twist


def test_the_spell_s_view_has_the_returns_given_and_the_scan_s_perception() -> None:
    walls: list[Wall] = [(1.0, -2.0, 1.0, 2.0)]
    run = Kinematic(walls, Pose2D(0.0, 0.0, 0.0))
    sight = run.brain.perceive(scan_from(walls, run.pose, stamp=0.0))
    assert sight is not None
    x, y = np.array([-0.3]), np.array([0.1])
    seen = seeing(sight, (x, y))
    assert seen.view.x.tolist() == [-0.3] and seen.view.y.tolist() == [0.1]
    assert seen.view.front == sight.view.front and seen.view.left == sight.view.left
    assert seen.axes is sight.axes and seen.voids is sight.voids


class Turning:
    """A task manager that only turns on the spot at full rate, and keeps the view it was handed."""

    state = State.START
    acting = True  # its START's alignment is under way: nothing to decide about it

    def __init__(self) -> None:
        self.seen: list[FloatArray] = []

    def tick(self, now: float, sight: Sight, odom: Odometry, feedback: ActuationFeedback) -> Intent:
        self.seen.append(sight.view.x)
        return Drive(Twist(0.0, 0.0, 1.2))


def test_a_spell_hands_pledge_the_walls_behind_and_guards_its_turn() -> None:
    walls: list[Wall] = [(1.0, -2.0, 1.0, 2.0)]
    run = Kinematic(walls, Pose2D(0.0, 0.0, 0.0))
    sight = run.brain.perceive(scan_from(walls, run.pose, stamp=0.0))
    assert sight is not None
    pledge = Turning()
    spells = PledgeSpells(lambda: cast(TaskManager[Any], pledge), params())
    odom = Odometry(0.0, 0.0, 0.0, 0.0)
    clear = (sight.view.x, sight.view.y)
    assert spells.tick(0.0, sight, odom, ActuationFeedback(), Around(clear, clear)) == Drive(
        Twist(0.0, 0.0, 1.2)
    )
    bx, by = BY_THE_CORNER
    behind = (np.append(sight.view.x, bx), np.append(sight.view.y, by))
    intent = spells.tick(0.05, sight, odom, ActuationFeedback(), Around(behind, behind))
    assert isinstance(intent, Drive) and intent.twist.va == 0.0 and intent.twist.vx > 0.0
    assert pledge.seen[-1][-1] == bx[0]  # the wall behind is in the view Pledge was handed


# A corridor 1.2 m wide and, behind PICO's back-right corner and out of the laser's sight, the end
# of a wall: turned 0.3 rad off the corridor, PICO's alignment on the spot swings the corner onto it.
STUB_BEHIND: list[Wall] = [(-3.0, -0.6, 3.0, -0.6), (-3.0, 0.6, 3.0, 0.6), (-0.14, -0.265, -0.14, -0.6)]


def test_a_spell_aligns_on_the_move_where_its_alignment_on_the_spot_would_near_a_wall() -> None:
    """A spell's START rotation on the spot is closed on odometry, the one turn its guard cannot
    slow: after a push ended beside a wall it swept a corner to 0.057 m of it (micromouse
    chubu2017). Where that turn would near a return, the leg begins along the walls' axis at once."""
    cfg = default_sim_run_config()
    alone = Kinematic(STUB_BEHIND, Pose2D(0.0, 0.0, 0.3), cfg=cfg)
    alone.run(2.0)
    assert any(isinstance(i, RotateBy) for _, i in alone.intents)
    assert alone.min_clearance() < 0.1  # Pledge on its own, as ever
    spell = SpellRun(STUB_BEHIND, Pose2D(0.0, 0.0, 0.3), cfg=cfg)
    spell.run(2.0)
    assert not any(isinstance(i, RotateBy) for _, i in spell.intents)
    assert spell.state is State.STRAIGHT_PREF and abs(spell.pose.a) < 0.05  # turned onto the axis driving
    assert spell.min_clearance() >= 0.11


def test_a_spell_aligns_on_the_spot_where_that_is_clear() -> None:
    spell = SpellRun([(-3.0, -0.6, 3.0, -0.6), (-3.0, 0.6, 3.0, 0.6)], Pose2D(0.0, 0.0, 0.3))
    spell.run(1.0)
    assert any(isinstance(i, RotateBy) for _, i in spell.intents)
