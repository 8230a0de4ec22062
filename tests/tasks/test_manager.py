"""The state machine alone, on synthetic scans: start, turns, the Pledge counter, doors, the finish."""

from __future__ import annotations

import math
from dataclasses import replace

import pytest

from pico.intent import Drive, RotateBy
from pico.strategy import PledgeState
from pico.tasks.states import State
from pico.types import Pose2D
from sim.config import default_sim_run_config
from tests.synthetic import ascii_walls, in_cell
from tests.tasks.harness import Kinematic

# A corridor that turns left at its end (cell 3), then runs up two cells and out.
LEFT_CORNER = ascii_walls(
    """
         +  +
         |  |
         +  +
         |  |
+--+--+--+  +
|           |
+--+--+--+--+
"""
)

# A 1.2 m corridor closed ahead by a door 2.5 m away (the door is the last wall).
DOOR_DEAD_END = [
    (-0.5, -0.6, -0.5, 0.6),
    (-0.5, 0.6, 4.0, 0.6),
    (-0.5, -0.6, 4.0, -0.6),
    (2.5, -0.6, 2.5, 0.6),
]


def test_start_aligns_with_the_walls_first() -> None:
    run = Kinematic(LEFT_CORNER, in_cell(0, 2, 12.0))
    run.run(3.0, until=lambda r: r.state is not State.START)
    assert isinstance(run.intents[0][1], RotateBy)
    assert run.intents[0][1].angle == pytest.approx(-math.radians(12.0), abs=0.01)
    assert run.state is State.STRAIGHT_PREF
    assert abs(run.pose.a) < 0.03


def test_a_left_corner_in_the_preferred_direction() -> None:
    run = Kinematic(LEFT_CORNER, in_cell(0, 2, 0.0))
    run.run(10.0, until=lambda r: r.state is State.TURN_LEFT)
    assert run.visited() == [State.STRAIGHT_PREF, State.TURN_LEFT]
    # PICO stands in the middle of the corner cell to turn.
    assert (run.pose.x, run.pose.y) == pytest.approx((3.5, -2.5), abs=0.05)
    # The counter changes only once the rotation is complete.
    assert run.brain.tasks.memory == PledgeState(0)
    run.run(5.0, until=lambda r: r.state is not State.TURN_LEFT)
    assert run.state is State.STRAIGHT
    assert run.brain.tasks.memory == PledgeState(-1)
    assert run.pose.a == pytest.approx(math.pi / 2, abs=0.03)
    run.run(4.0)
    assert run.pose.y > -1.0  # on up the side corridor
    assert run.min_clearance() >= 0.2


def test_a_dead_end_rings_the_bell_and_goes_on_once_the_door_opens() -> None:
    def open_door_later(r: Kinematic) -> bool:
        if r.bells and r.t >= r.bells[0] + 1.0 and len(r.walls) == len(DOOR_DEAD_END):
            r.walls = r.walls[:-1]  # a door opens a while after the request, never on the next scan
        return r.pose.x > 3.0

    run = Kinematic(list(DOOR_DEAD_END), Pose2D())
    run.run(20.0, until=open_door_later)
    assert run.visited()[:3] == [State.STRAIGHT_PREF, State.DOOR, State.STRAIGHT_PREF]
    assert len(run.bells) == 1
    assert run.brain.tasks.door_opened
    stop = run.poses[int(run.bells[0] / run.dt) - 1]
    assert stop.x == pytest.approx(2.5 - 0.45, abs=0.05)  # stood dead_end_distance before the door
    assert run.brain.tasks.memory == PledgeState(0)  # going through a door is no turn


def test_an_end_open_on_the_first_scan_after_the_bell_was_no_dead_end() -> None:
    """The scan that made it a dead end misread the front (harsh: three wild readings in the front
    lane): no door opens that fast, so it is no door, and later dead ends are still rung."""

    def misread(r: Kinematic) -> None:
        r.walls = r.walls[:-1]

    run = Kinematic(list(DOOR_DEAD_END), Pose2D(), on_bell=misread)
    run.run(20.0, until=lambda r: r.pose.x > 3.0)
    assert run.visited()[:3] == [State.STRAIGHT_PREF, State.DOOR, State.STRAIGHT_PREF]
    assert len(run.bells) == 1
    assert not run.brain.tasks.door_opened


@pytest.mark.parametrize("hold", [0.0, 0.3])
def test_with_a_hold_one_open_scan_at_a_shut_end_is_no_door(hold: float) -> None:
    """Harsh gen:11: a side wall grazing the front lane's edge hid the real front but on one scan
    in twenty; with ``door_open_hold`` that scan is no door opened, without it it was."""
    cfg = default_sim_run_config()
    cfg = replace(cfg, tasks=replace(cfg.tasks, door_open_hold=hold))
    flicker: list[float] = []

    def glimpse(r: Kinematic) -> bool:
        if r.bells and not flicker and r.t >= r.bells[0] + 1.0:
            flicker.append(r.t)
            r.walls = r.walls[:-1]  # the end wall gone for one scan ...
        elif flicker and len(r.walls) < len(DOOR_DEAD_END):
            r.walls = list(DOOR_DEAD_END)  # ... and back
        return r.state is not State.DOOR and bool(r.bells)

    run = Kinematic(list(DOOR_DEAD_END), Pose2D(), cfg=cfg)
    run.run(30.0, until=glimpse)
    assert run.brain.tasks.door_opened is (hold == 0.0)


def test_a_dead_end_that_stays_shut_is_a_wall_after_the_wait() -> None:
    run = Kinematic(list(DOOR_DEAD_END), Pose2D())
    run.run(30.0, until=lambda r: r.state is State.STRAIGHT)
    assert run.visited() == [State.STRAIGHT_PREF, State.DOOR, State.TURN_180, State.STRAIGHT]
    (bell,) = run.bells
    door_left = next(t for t, s in run.states if s is State.TURN_180)
    assert door_left - bell == pytest.approx(
        run.cfg.tasks.door_wait, abs=2.5 * run.dt
    )  # ring and notice: a tick each
    assert run.brain.tasks.memory == PledgeState(-2)  # 180 degrees to the left
    assert abs(wrap(run.pose.a - math.pi)) < 0.03


def quarter_turned(
    walls: list[tuple[float, float, float, float]], x: float, y: float
) -> list[tuple[float, float, float, float]]:
    """``walls`` turned a quarter counter-clockwise about (x, y)."""
    return [(x + y - y0, y + x0 - x, x + y - y1, y + x1 - x) for x0, y0, x1, y1 in walls]


def test_driving_along_the_other_axis_than_the_leg_s_begins_a_new_leg() -> None:
    """A leg begun at a slant (a spell's START aligns on the move) can have the drive align PICO to
    the axis square to it: its distance along the leg then stands still, the gaps it tracks along the
    leg go wrong and the turn point with them, and it drove at the wall ahead (micromouse uk1990f,
    0.061 m). Here the world
    and PICO are turned a quarter just after the leg began: the same scans, the heading a quarter
    off the leg's axis."""
    run = Kinematic(LEFT_CORNER, in_cell(0, 2, 0.0))
    run.run(1.0, until=lambda r: r.state is State.STRAIGHT_PREF)
    run.walls = quarter_turned(run.walls, run.pose.x, run.pose.y)
    x, y = run.pose.x, run.pose.y
    middle = in_cell(3, 2, 0.0)  # of the corner cell, turned with the walls
    corner = quarter_turned([(middle.x, middle.y, middle.x, middle.y)], x, y)[0][:2]
    run.pose = Pose2D(x, y, run.pose.a + 0.5 * math.pi)
    start = len(run.poses)
    run.run(10.0, until=lambda r: r.state is State.TURN_LEFT)
    assert run.state is State.TURN_LEFT
    assert (run.pose.x, run.pose.y) == pytest.approx(corner, abs=0.05)  # the corner cell's middle
    run.poses = run.poses[start:]
    assert run.min_clearance() >= 0.2


def test_the_bell_is_not_rung_twice_at_the_same_dead_end() -> None:
    run = Kinematic(list(DOOR_DEAD_END), Pose2D())
    run.run(60.0, until=lambda r: r.brain.tasks.turns >= 3)
    assert len(run.bells) == 2  # this dead end, then the one behind the start; never the first again


def test_out_in_the_open_pico_runs_out_and_is_done() -> None:
    walls = [(-0.5, -0.6, -0.5, 0.6), (-0.5, 0.6, 0.5, 0.6), (-0.5, -0.6, 0.5, -0.6)]  # a stub behind
    run = Kinematic(walls, Pose2D(0.2, 0.0, 0.0))
    run.run(20.0, until=lambda r: r.brain.outcome is not None)
    assert State.FINISH in run.visited()
    assert run.brain.tasks.outcome_done
    assert run.pose.x > 3.0  # ran out forward, away from the stub


def test_a_room_bigger_than_the_open_range_is_not_the_outside() -> None:
    # 14 m square: from the middle every wall is beyond open_range, yet in the laser's range.
    room = [(-7.0, -7.0, 7.0, -7.0), (7.0, -7.0, 7.0, 7.0), (7.0, 7.0, -7.0, 7.0), (-7.0, 7.0, -7.0, -7.0)]
    run = Kinematic(room, Pose2D(-2.0, 0.0, 0.0))
    run.run(30.0, until=lambda r: State.FINISH in r.visited() and r.state is not State.FINISH)
    seen = run.visited()
    assert seen[seen.index(State.FINISH) + 1] is State.START  # ran out, saw walls all around, started again
    assert run.brain.outcome is None
    run.run(60.0)
    assert run.visited().count(State.FINISH) == 1  # the watch now wants an empty view: not fooled twice
    assert run.brain.outcome is None
    assert run.min_clearance() >= 0.15


def test_when_the_watchdog_calls_pico_turns_a_little_and_carries_on() -> None:
    run = Kinematic(list(DOOR_DEAD_END), Pose2D())
    run.run(20.0, until=lambda r: r.bells != [])
    run.brain.on_standstill(run.t)
    before = run.pose.a
    run.run(1.5)
    nudges = [
        i for _, i in run.intents if isinstance(i, RotateBy) and abs(i.angle) == run.cfg.tasks.nudge_angle
    ]
    assert nudges, "no nudge"
    assert abs(wrap(run.pose.a - before)) > 0.1  # it moved enough to count as moving
    assert run.state is State.DOOR  # and is still waiting for the door


def test_a_robot_that_does_not_move_is_handed_to_the_strategy() -> None:
    """Told to drive but going nowhere (a potential-field trap, or wheels spinning): the
    stall verdict makes this place a junction with the way ahead closed."""
    run = Kinematic(ascii_walls(LONG), in_cell(0, 0, 0.0))
    run.run(1.0)
    run.stuck = True
    run.run(run.cfg.skills.stall_window + 1.0, until=lambda r: r.state is not State.STRAIGHT_PREF)
    assert run.state is State.TURN_180  # nowhere else to go from a corridor with the front closed


LONG = """
+--+--+--+--+--+--+--+--+
|
+--+--+--+--+--+--+--+--+
"""


def wrap(a: float) -> float:
    return math.remainder(a, 2.0 * math.pi)


@pytest.mark.parametrize("travel", [0.0, 0.6])
def test_a_turn_on_the_spot_or_on_the_move(travel: float) -> None:
    """turn_travel 0 is the seed's stop, rotate (RotateBy), go; above 0 PICO drives on along
    the new axis while it rotates, and the counter still changes only once it has."""
    cfg = default_sim_run_config()
    cfg = replace(cfg, tasks=replace(cfg.tasks, turn_travel=travel))
    run = Kinematic(LEFT_CORNER, in_cell(0, 2, 0.0), cfg=cfg)
    run.run(10.0, until=lambda r: r.state is State.TURN_LEFT)
    corner = run.pose
    run.run(5.0, until=lambda r: r.state is not State.TURN_LEFT)
    turning = [i for t, i in run.intents if t >= run.states[1][0] - run.dt]
    if travel == 0.0:
        assert any(isinstance(i, RotateBy) for i in turning)
    else:
        assert not any(isinstance(i, RotateBy) for i in turning)
        assert any(isinstance(i, Drive) and i.twist.va > 0.5 and i.twist.speed > 0.3 for i in turning)
    moved = math.dist((corner.x, corner.y), (run.pose.x, run.pose.y))
    assert moved == pytest.approx(travel, abs=0.08)
    assert run.pose.x == pytest.approx(3.5, abs=0.05)  # straight up the new corridor's middle
    assert run.brain.tasks.memory == PledgeState(-1)
    assert run.min_clearance() >= 0.2


def test_starting_too_close_to_a_wall_does_not_back_up_blind() -> None:
    """The dead-end stop is 0.45 m before the wall: 0.2 m behind PICO, past max_reverse, so
    PICO takes the stop where it stands (and rings: the end may be the door)."""
    walls = [
        (0.25, -0.6, 0.25, 0.6),
        (-3.0, -0.6, 0.25, -0.6),
        (-3.0, 0.6, 0.25, 0.6),
        (-3.0, -0.6, -3.0, 0.6),
    ]
    run = Kinematic(walls, Pose2D(0.0, 0.0, 0.0))
    run.run(3.0, until=lambda r: r.state not in (State.START, State.STRAIGHT_PREF))
    assert run.state is State.DOOR
    assert abs(run.pose.x) < 0.03


def test_stuck_short_of_a_turn_point_pico_turns_where_it_is() -> None:
    run = Kinematic(LEFT_CORNER, in_cell(0, 2, 0.0))
    run.run(10.0, until=lambda r: r.brain.tasks.plan is not None)  # the left turn is planned
    run.stuck = True
    run.run(run.cfg.skills.stall_window + 1.0, until=lambda r: r.state is not State.STRAIGHT_PREF)
    assert run.state is State.TURN_LEFT
