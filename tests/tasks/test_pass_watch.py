"""The watch on the candidates rung on the pass: a door counts open only when seen through from the
dead end's side of its end wall's line."""

from __future__ import annotations

import math

import numpy as np

from pico.mapping.anchor import AxisSighting
from pico.mapping.localiser import ScanPoints
from pico.tasks.door_ring import PassRing
from pico.tasks.manager import Scene, Sight
from pico.tasks.pass_watch import PassWatch
from pico.types import Odometry, Pose2D
from tests.perception.scenes import cleaned
from tests.synthetic import scan_from
from tests.tasks.test_door_ring import SIDES, P

Wall = tuple[float, float, float, float]


def sight(walls: list[Wall], pose: Pose2D, stamp: float) -> Sight:
    c = cleaned(scan_from(walls, pose, stamp=stamp))
    points = ScanPoints(stamp, np.column_stack((c.x[c.valid], c.y[c.valid])), c.ranges[c.valid])

    def no_scene() -> Scene:
        raise AssertionError("the watch reads the returns only")

    return Sight(AxisSighting(None, 0.0, stamp), points, no_scene)


def rung(wall: tuple[float, float], facing: float) -> PassWatch:
    w = PassWatch(P)
    w.rung(PassRing(node=(wall[0] - 0.3, wall[1]), wall=wall, facing=facing, token=1, since=0.0, asked=True))
    return w


def test_a_door_seen_through_from_in_front_is_open() -> None:
    w = rung((2.0, 0.0), 0.0)  # the corridor's end at x = 2, rung facing +x; it opened
    at = Odometry(0.0, 0.0, 0.0, 0.0)
    assert w.seen_open(1.0, sight(SIDES, Pose2D(), 1.0), at) is w.unconfirmed[0]


def test_an_end_wall_seen_from_past_its_line_is_never_open() -> None:
    # The end wall's mapped face at (2, 0), the candidate's way out +x; PICO stands past that line and
    # beside it, where the beams towards its middle run on to a far wall (gen:26, 4.4 m off).
    w = rung((2.0, 0.0), 0.0)
    a = math.atan2(-1.5, -1.0)  # facing the wall's face
    past, pose = Odometry(3.0, 1.5, a, 0.0), Pose2D(3.0, 1.5, a)
    far = [(-5.0, -3.0, 5.0, -3.0)]
    for k in range(4):
        t = 1.0 + 0.05 * k
        assert w.seen_open(t, sight(far, pose, t), past) is None
    # From in front, the same view through it is the door open.
    ahead = Odometry(1.0, 0.0, 0.0, 0.0)
    assert w.seen_open(2.0, sight(SIDES, Pose2D(1.0, 0.0, 0.0), 2.0), ahead) is w.unconfirmed[0]


def test_a_candidate_is_overdue_once_its_watch_ran_out_without_a_verdict() -> None:
    """gen:3, 4, 41: the door rung on the pass opened out of the laser's view while PICO drove on,
    and was looked at only once no goal was left, 58-75 s later."""
    w = rung((2.0, 0.0), 0.0)
    watch = P.explore.door_watch
    assert w.overdue(watch) == []  # still watched
    assert w.overdue(watch + 0.1) == w.unconfirmed
    # Seen shut after the door's wait: no door, nothing to look back at.
    shut = [*SIDES, (2.0, -1.0, 2.0, 1.0)]
    t = P.door.wait + 0.1
    assert w.seen_open(t, sight(shut, Pose2D(), t), Odometry(0.0, 0.0, 0.0, t)) is None
    assert w.overdue(watch + 0.1) == []


def test_with_no_goal_left_a_dead_end_beside_a_ring_is_never_driven_back_to() -> None:
    """portugal-2019-qualifier (no door): a dead end taken beside a ring made 460 s before was looked
    back at with no goal left, a 90 s drive; such a guess is only watched."""
    w = rung((2.0, 0.0), 0.0)
    guess = PassRing(
        node=(0.0, 5.0), wall=(0.0, 5.3), facing=math.pi / 2, token=-1, since=0.0, asked=True, beside=True
    )
    w.rung(guess, beside=True)
    at = Odometry(0.0, 4.5, 0.0, 100.0)  # beside the guess, far from the candidate
    assert w.soonest(100.0, at) is w.unconfirmed[0]  # the candidate, though the guess is nearer
    assert w.soonest(100.0, at, among=[guess]) is guess  # asked for (beside_look), it is looked into
    w.unconfirmed.remove(w.unconfirmed[0])
    assert w.soonest(100.0, at) is None  # only the guess left: nothing to drive back to


def test_an_end_wall_seen_far_off_its_axis_is_not_told_shut() -> None:
    """Degraded gen:34: the door opened 5 s after a ring on the pass, and PICO, driving on round the
    dead end's corner, read its end wall's mapped middle 77 degrees off the axis: the beams ended on
    the side wall beside it, as near as a shut door, and the door was dropped for good."""
    w = rung((2.0, 0.0), 0.0)  # the end wall at x = 2, the dead end's way out +x; the door open
    t = P.door.wait + 0.1
    # A wall across the view 0.1 m short of the end wall: returns as near as the door's would be.
    graze = [(1.9, -3.0, 1.9, 3.0)]
    a = math.atan2(-2.0, 0.45)
    off_axis = Odometry(1.55, 2.0, a, t)  # 77 degrees off the axis, on the dead end's side
    assert w.seen_open(t, sight(graze, Pose2D(1.55, 2.0, a), t), off_axis) is None
    assert w.unconfirmed  # still watched: no verdict
    # Seen so from in front, it is shut.
    assert w.seen_open(t, sight(graze, Pose2D(), t), Odometry(0.0, 0.0, 0.0, t)) is None
    assert not w.unconfirmed
