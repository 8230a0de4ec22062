"""``strategy.explore.watch_standing``: after a ring on the pass whose way on turns PICO's back on the
end wall, PICO stands facing it until the door would be open; a look's turn is checked among the
returns as the follower's is."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pico.config import Config, default_config
from pico.intent import ActuationFeedback, Drive, RingBell
from pico.mapping.grid import OccupancyGrid
from pico.strategy.pledge import Pledge
from pico.tasks.door_ring import PassRing
from pico.tasks.explore import Explorer, turns_from
from pico.tasks.explore_mode import Mode
from pico.tasks.manager import TaskManager
from pico.tasks.params import explore_params, manager_params
from pico.types import Odometry, Pose2D
from tests.synthetic import scan_from
from tests.tasks.harness import Kinematic

CFG = default_config()
SEE = CFG.strategy.follow.see_angle
AT = Odometry(0.0, 0.0, 0.0, 10.0)
WALL = (0.9, 0.0)  # the candidate's end wall, straight ahead of PICO in its dead end


def standing(on: bool) -> Config:
    x = dataclasses.replace(CFG.strategy.explore, watch_standing=on)
    return dataclasses.replace(CFG, strategy=dataclasses.replace(CFG.strategy, explore=x))


def explorer(cfg: Config) -> Explorer:
    grid = OccupancyGrid(cfg.occupancy)
    return Explorer(
        explore_params(cfg), lambda: grid, lambda: False, lambda: TaskManager(Pledge(), manager_params(cfg))
    )


def way(angle: float, length: float = 3.0) -> np.ndarray:
    """A straight way on from PICO's place at ``angle`` (map frame)."""
    s = np.linspace(0.0, length, 31)
    return np.stack([s * math.cos(angle), s * math.sin(angle)], axis=1)


def rung(e: Explorer, since: float = 10.0) -> PassRing:
    r = PassRing(node=(0.0, 0.0), wall=WALL, facing=0.0, token=1, since=since, asked=True)
    e.rung_on_pass.rung(r)
    return r


def test_a_way_on_turns_from_the_wall_when_it_leads_farther_off_its_bearing_than_pico_translates() -> None:
    assert turns_from(way(math.pi), AT, WALL, SEE)  # back out of the dead end
    assert turns_from(way(SEE + 0.1), AT, WALL, SEE)
    assert not turns_from(way(SEE - 0.1), AT, WALL, SEE)  # on past the dead end's mouth: faced as it goes
    assert not turns_from(way(0.0), AT, WALL, SEE)
    # the way's direction is read a metre on, past a first corner's cut: a dog-leg out of the dead end
    dogleg = np.array([[0.0, 0.0], [0.2, 0.3], [-1.5, 0.3]])
    assert turns_from(dogleg, AT, WALL, SEE)
    assert not turns_from(np.zeros((1, 2)), AT, WALL, SEE)  # no way on: nothing to turn from


def test_a_ring_whose_way_on_turns_back_stands_to_watch_until_the_door_would_be_open() -> None:
    e = explorer(standing(True))
    r = rung(e)
    e._stand_to_watch(10.0, AT, r, way(math.pi))
    assert e.mode is Mode.LOOK and e.rung_on_pass.look is r
    assert e.rung_on_pass.look_until == r.since + e.p.door.wait + 0.5
    for on_past in (way(0.5 * math.pi), way(0.0)):  # the wall stays in view: on, the watch looks
        e = explorer(standing(True))
        e._stand_to_watch(10.0, AT, rung(e), on_past)
        assert e.mode is Mode.FOLLOW and e.rung_on_pass.look is None
    found = explorer(standing(True))
    found.door_found = True
    found._stand_to_watch(10.0, AT, rung(found), way(math.pi))
    assert found.mode is Mode.FOLLOW  # the door is found: no candidate is watched


def test_only_the_key_marks_a_ring_just_made_to_be_stood_by() -> None:
    for on in (True, False):
        e = explorer(standing(on))
        e._goal_wall, e.goal_at = WALL, (0.0, 0.0)
        assert isinstance(e._start_pass(10.0, AT), RingBell)
        assert e._pass is not None
        assert e._ring_on_pass(10.2, AT, ActuationFeedback(completed_token=e._pass.token)) is None
        assert (e._just_rung is not None) is on
        e._rebuild(10.2, AT, np.zeros((0, 4)))
        assert e._just_rung is None  # one rebuild decides: the next ones drive on


def test_a_look_turns_slower_with_a_corner_near_a_return() -> None:
    """The look turned in place with no check: beside a wall a corner may swing into it."""
    e = explorer(standing(True))
    r = rung(e, since=0.0)
    e.rung_on_pass.look, e.rung_on_pass.look_until = r, 100.0
    facing_away = Odometry(0.0, 0.0, 0.5 * math.pi, 1.0)  # the wall 90 degrees to the right: a full-rate turn
    near = [(-1.0, -0.3, 1.0, -0.3), (-1.0, 0.3, 1.0, 0.3)]  # walls 0.1 m from PICO's sides
    far = [(-3.0, -1.5, 3.0, -1.5), (-3.0, 1.5, 3.0, 1.5)]
    rates = []
    for walls in (far, near):
        pose = Pose2D(0.0, 0.0, facing_away.a)
        sight = Kinematic(walls, pose).brain.perceive(scan_from(walls, pose, stamp=1.0))
        assert sight is not None
        intent = e._looking(1.0, sight, facing_away)
        assert isinstance(intent, Drive)
        rates.append(abs(intent.twist.va))
    assert rates[0] == e.p.drive.max_turn_rate
    assert rates[1] < 0.5 * rates[0]
