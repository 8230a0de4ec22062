"""The explorer's ring at a door candidate: it faces the end wall first, rings once, waits, and
ends with the door open (a newer scan shows the way on) or with the wait run out."""

from __future__ import annotations

import math

from pico.config import default_config
from pico.intent import HALT, ActuationFeedback, Drive, RingBell
from pico.skills.params import view_params
from pico.skills.view import CorridorView, corridor_view
from pico.tasks.door_ring import Ring, RingEvent, ring_step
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
