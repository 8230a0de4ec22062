"""``strategy.explore.watch_standing``: after a ring on the pass whose way on takes the end wall out
of the laser's view before the door would open, PICO stands facing it until then; a look's turn is
checked among the returns as the follower's is."""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from pico.config import Config, default_config
from pico.intent import ActuationFeedback, Drive, RingBell
from pico.mapping.grid import OccupancyGrid
from pico.strategy.pledge import Pledge
from pico.tasks.door_ring import PassRing
from pico.tasks.explore import Explorer
from pico.tasks.explore_mode import Mode
from pico.tasks.manager import TaskManager
from pico.tasks.params import explore_params, manager_params
from pico.tasks.pass_watch import in_sight, watch_holds
from pico.types import Odometry, Pose2D
from tests.synthetic import scan_from
from tests.tasks.harness import Kinematic

CFG = default_config()
# A dead end along +x, 1 m wide, its end wall at x = 1; a side opening at x -1.5 .. -0.5 on its +y side
DEAD_END = [(-3.0, -0.5, 1.0, -0.5), (-0.5, 0.5, 1.0, 0.5), (1.0, -0.5, 1.0, 0.5), (-3.0, 0.5, -1.5, 0.5)]
AT = Odometry(0.4, 0.0, 0.0, 10.0)
WALL = (0.97, 0.0)  # the end wall's mapped face


def standing(on: bool) -> Config:
    x = dataclasses.replace(CFG.strategy.explore, watch_standing=on)
    return dataclasses.replace(CFG, strategy=dataclasses.replace(CFG.strategy, explore=x))


def mapped(walls: list[tuple[float, float, float, float]]) -> OccupancyGrid:
    """A grid whose cells on ``walls`` are walls and the rest free (6 x 6 m round the origin)."""
    grid = OccupancyGrid(CFG.occupancy)
    r, o = grid.resolution, CFG.occupancy
    lo = np.full((120, 120), o.logodds_min, dtype=np.float32)
    for x0, y0, x1, y1 in walls:
        for t in np.linspace(0.0, 1.0, 200):
            col, row = int((x0 + t * (x1 - x0) + 3.0) / r), int((y0 + t * (y1 - y0) + 3.0) / r)
            lo[min(row, 119), min(col, 119)] = o.logodds_max
    grid.replace((-60, -60), lo)
    return grid


def explorer(cfg: Config, walls: list[tuple[float, float, float, float]] = DEAD_END) -> Explorer:
    grid = mapped(walls)
    return Explorer(
        explore_params(cfg), lambda: grid, lambda: False, lambda: TaskManager(Pledge(), manager_params(cfg))
    )


def way(*points: tuple[float, float]) -> np.ndarray:
    """A way on from PICO's place (0.4, 0) through ``points``, every 0.1 m."""
    corners = np.array([(AT.x, AT.y), *points])
    legs = [np.linspace(p, q, max(2, int(math.dist(p, q) / 0.1) + 1)) for p, q in itertools.pairwise(corners)]
    return np.vstack(legs)


def rung(e: Explorer, since: float = 10.0) -> PassRing:
    r = PassRing(node=(AT.x, AT.y), wall=WALL, facing=0.0, token=1, since=since, asked=True)
    e.rung_on_pass.rung(r)
    return r


AWAY = way((-0.6, 0.35))  # back out along the dead end, 19 degrees off straight away from the wall
OUT_OF_THE_SIDE = way((-1.0, 0.0), (-1.0, 2.0))  # back out of the dead end and round its corner


def test_the_watch_holds_while_the_end_wall_stays_in_view_from_in_front_and_not_round_a_corner() -> None:
    grid, ring = mapped(DEAD_END), PassRing(node=(AT.x, AT.y), wall=WALL, facing=0.0, token=1, since=10.0)
    assert watch_holds(AWAY, grid, ring, (1.0,))  # out along the dead end, half turned to the wall
    assert watch_holds(OUT_OF_THE_SIDE, grid, ring, (1.0,))  # not yet round the corner
    assert not watch_holds(OUT_OF_THE_SIDE, grid, ring, (2.2,))  # round it: the dead end's side wall between
    assert watch_holds(way((-3.0, 0.0)), grid, ring, (2.2,))  # straight away: at the field's edge, in view
    assert not watch_holds(way((0.9, 0.0), (0.9, 0.8)), mapped([]), ring, (1.0,))  # past the wall's line
    walls = grid.occupied()
    assert in_sight(walls, grid, (0.0, 0.0), WALL) and not in_sight(walls, grid, (-1.0, 0.8), WALL)


def test_a_ring_whose_way_on_takes_the_wall_out_of_view_stands_to_watch_until_the_door_would_be_open() -> (
    None
):
    e = explorer(standing(True))
    r = rung(e)
    e._stand_to_watch(10.0, AT, r, OUT_OF_THE_SIDE)
    assert e.mode is Mode.LOOK and e.rung_on_pass.look is r
    assert e.rung_on_pass.look_until == r.since + e.p.door.wait + 0.5
    e = explorer(standing(True))
    e._stand_to_watch(10.0, AT, rung(e), AWAY)  # the wall stays in view: on, the watch looks
    assert e.mode is Mode.FOLLOW and e.rung_on_pass.look is None
    found = explorer(standing(True))
    found.door_found = True
    found._stand_to_watch(10.0, AT, rung(found), OUT_OF_THE_SIDE)
    assert found.mode is Mode.FOLLOW  # the door is found: no candidate is watched


def test_only_the_key_marks_a_ring_just_made_to_be_stood_by() -> None:
    for on in (True, False):
        e = explorer(standing(on))
        e._goal_wall, e.goal_at = WALL, (AT.x, AT.y)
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
    facing_away = Odometry(
        AT.x, 0.0, 0.5 * math.pi, 1.0
    )  # the wall 90 degrees to the right: a full-rate turn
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


def test_the_stand_is_on_by_default() -> None:
    assert CFG.strategy.explore.watch_standing  # since stop 38 (docs/strategy.md, "stand38")
