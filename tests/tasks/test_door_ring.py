"""The explorer's ring at a door candidate: it faces the end wall first, rings once, waits, and
ends with the door open (a newer scan shows the way on) or with the wait run out."""

from __future__ import annotations

import math

import numpy as np

from pico.config import default_config
from pico.intent import HALT, ActuationFeedback, Drive, RingBell
from pico.skills.params import view_params
from pico.skills.view import CorridorView, corridor_view
from pico.tasks.door_ring import (
    PassRing,
    Ring,
    RingEvent,
    door_seen_open,
    in_ring_reach,
    pass_ring_step,
    ring_step,
)
from pico.tasks.params import explore_params
from pico.types import Odometry, Pose2D
from tests.perception.scenes import cleaned
from tests.synthetic import scan_from

CFG = default_config()
P = explore_params(CFG)
SIDES = [(-5.0, -0.5, 5.0, -0.5), (-5.0, 0.5, 5.0, 0.5)]
AT = Odometry(0.0, 0.0, 0.0, 0.0)


def view(walls: list[tuple[float, float, float, float]], stamp: float) -> CorridorView:
    return corridor_view(cleaned(scan_from(walls, Pose2D(), stamp=stamp)), 0.0, view_params(CFG))


SHUT = [*SIDES, (0.6, -0.5, 0.6, 0.5)]  # a dead end 0.6 m ahead: PICO stands clear of every wall


def test_a_ring_turns_to_the_end_wall_before_anything_else() -> None:
    r = Ring(facing=math.pi / 2, since=0.0)
    intent, event = ring_step(r, 0.1, view(SHUT, 0.1), AT, ActuationFeedback(), p=P, rings_here=lambda _: 1)
    assert isinstance(intent, Drive) and intent.twist.va > 0.0 and event is RingEvent.NONE
    assert r.phase == "facing"


def test_a_ring_rings_once_waits_and_goes_through_the_door_that_opens() -> None:
    rang: list[Ring] = []

    def rings_here(r: Ring) -> int:
        rang.append(r)
        return 7

    r = Ring(facing=0.0, since=0.0)
    shut = view(SHUT, 0.1)
    assert ring_step(r, 0.1, shut, AT, ActuationFeedback(), p=P, rings_here=rings_here) == (
        RingBell(7),
        RingEvent.NONE,
    )
    assert ring_step(r, 0.2, shut, AT, ActuationFeedback(), p=P, rings_here=rings_here)[0] == RingBell(7)
    assert len(rang) == 1  # asked for once, however long the base takes
    done = ActuationFeedback(completed_token=7)
    assert ring_step(r, 0.3, view(SHUT, 0.3), AT, done, p=P, rings_here=rings_here) == (HALT, RingEvent.NONE)
    # The scan from before the bell was done says nothing of the door: only a newer one does.
    assert ring_step(r, 0.35, view(SIDES, 0.3), AT, done, p=P, rings_here=rings_here)[1] is RingEvent.NONE
    assert ring_step(r, 0.4, view(SIDES, 0.4), AT, done, p=P, rings_here=rings_here) == (
        HALT,
        RingEvent.OPENED,
    )


def test_a_ring_gives_up_when_the_wait_runs_out_behind_a_wall() -> None:
    r = Ring(facing=0.0, since=0.0, phase="waiting")
    wait = CFG.tasks.door_wait
    done = ActuationFeedback()
    assert ring_step(r, 0.9 * wait, view(SHUT, 0.9 * wait), AT, done, p=P, rings_here=lambda _: 1)[1] is (
        RingEvent.NONE
    )
    assert ring_step(r, wait, view(SHUT, wait), AT, done, p=P, rings_here=lambda _: 1)[1] is RingEvent.GAVE_UP


# -- the ring on the pass ---------------------------------------------------------------------------------


def local_returns(walls: list[tuple[float, float, float, float]], pose: Pose2D) -> np.ndarray:
    c = cleaned(scan_from(walls, pose))
    return np.column_stack((c.x[c.valid], c.y[c.valid]))


def test_a_ring_on_the_pass_asks_once_until_the_base_has_rung_and_then_drives_on_without_waiting() -> None:
    r = PassRing(node=(0.3, 0.0), wall=(0.6, 0.0), facing=0.0, token=4, since=0.0)
    assert pass_ring_step(r, 0.05, ActuationFeedback()) == RingBell(4)
    assert pass_ring_step(r, 0.10, ActuationFeedback()) == RingBell(4)  # the base is still stopping
    assert pass_ring_step(r, 0.15, ActuationFeedback(completed_token=4)) is None  # rung: on at once
    assert r.asked and r.since == 0.15  # the watch for the door counts from the request


def test_a_ring_on_the_pass_goes_on_when_the_base_never_stands_still() -> None:
    r = PassRing(node=(0.3, 0.0), wall=(0.6, 0.0), facing=0.0, token=4, since=0.0)
    assert pass_ring_step(r, 1.0, ActuationFeedback()) == RingBell(4)
    assert pass_ring_step(r, 2.5, ActuationFeedback()) is None


def test_ring_reach_wants_every_corner_of_pico_near_the_end_wall() -> None:
    dp = P.drive
    wall = (1.0, 0.0)
    reach = P.explore.ring_reach
    near = Odometry(1.0 - reach + dp.half_length + 0.05, 0.0, 0.0, 0.0)  # the back corners just inside
    assert in_ring_reach(near, wall, reach, dp.half_length, dp.half_width)
    assert not in_ring_reach(
        Odometry(near.x - 0.1, 0.0, 0.0, 0.0), wall, reach, dp.half_length, dp.half_width
    )
    # Turned across the way, the same centre puts a corner out of reach.
    assert not in_ring_reach(
        Odometry(near.x, 0.0, math.pi / 2, 0.0), wall, reach, dp.half_length, dp.half_width
    )


def test_the_door_rung_on_the_pass_is_seen_open_shut_or_not_at_all() -> None:
    end = (2.0, -0.5, 2.0, 0.5)
    shut = local_returns([*SIDES, end], Pose2D())
    opened = local_returns(SIDES, Pose2D())
    assert door_seen_open(shut, AT, (2.0, 0.0)) is False
    assert door_seen_open(opened, AT, (2.0, 0.0)) is True
    # Driving away from it, turned to hold it at the edge of the laser's field: still told.
    away = Odometry(0.0, 0.0, math.pi - 1.85, 0.0)
    assert door_seen_open(local_returns(SIDES, Pose2D(0.0, 0.0, away.a)), away, (2.0, 0.0)) is True
    # Behind PICO the laser says nothing of it.
    back = Odometry(0.0, 0.0, math.pi, 0.0)
    assert door_seen_open(local_returns(SIDES, Pose2D(0.0, 0.0, math.pi)), back, (2.0, 0.0)) is None
    # A nearer wall between hides it (PICO drove on round a corner): no verdict, open or shut.
    hidden = local_returns([*SIDES, (1.0, -0.5, 1.0, 0.5)], Pose2D())
    assert door_seen_open(hidden, AT, (2.0, 0.0)) is None
    assert (
        door_seen_open(local_returns([*SIDES, (1.0, -0.5, 1.0, 0.5), end], Pose2D()), AT, (2.0, 0.0)) is None
    )


def beams_of(walls: list[tuple[float, float, float, float]], pose: Pose2D) -> tuple[np.ndarray, np.ndarray]:
    """Every beam's angle and whether it saw nothing, as ``ScanPoints`` keeps them."""
    c = cleaned(scan_from(walls, pose))
    return c.angles, ~c.valid & (c.ranges >= c.range_max)


def test_an_open_door_seen_past_its_jamb_is_open_when_most_of_the_window_sees_through() -> None:
    """Degraded gen:34: the mapped end wall lay 0.28 m off the door's centre, the window's edge looked
    past the door's jamb at the wall behind it (25 of 137 beams short), and the open door was read
    shut. With every beam counted, the share that runs on or sees nothing tells it open."""
    wall = (2.0, 0.35)  # 0.15 m short of the corridor's side wall beyond the open door's line
    opened = local_returns(SIDES, Pose2D())
    assert door_seen_open(opened, AT, wall) is False  # the returns alone: the jamb's beams say shut
    assert door_seen_open(opened, AT, wall, beams_of(SIDES, Pose2D())) is True
    end = (2.0, -0.5, 2.0, 0.5)
    shut = local_returns([*SIDES, end], Pose2D())
    assert door_seen_open(shut, AT, wall, beams_of([*SIDES, end], Pose2D())) is False
    # A nearer wall hides it: the beams that end short of it do not count through
    hiding = [*SIDES, (1.0, -0.5, 1.0, 0.5)]
    assert door_seen_open(local_returns(hiding, Pose2D()), AT, wall, beams_of(hiding, Pose2D())) is None
