"""The task manager's small parts: odometry memory, turning motions, the finish watch."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.config import default_config
from pico.skills.params import view_params
from pico.skills.view import corridor_view
from pico.tasks.clearing import Outline, clearing_move
from pico.tasks.finish import ExitWatch, RunOut, is_out
from pico.tasks.odometry import OdometryTrack
from pico.tasks.params import manager_params
from pico.tasks.turning import on_the_move, rotation_rate
from pico.types import Odometry, Pose2D, wrap_angle
from tests.perception.scenes import cleaned
from tests.synthetic import scan_from

CFG = default_config()
MP = manager_params(CFG)
VIEW = view_params(CFG)


def test_the_heading_unwraps_across_the_seam() -> None:
    track = OdometryTrack(window=3.0)
    a = 3.0
    for i in range(40):
        track.add(Odometry(0.0, 0.0, wrap_angle(a), 0.02 * i))
        a += 0.05  # turning left through +pi
    assert track.heading - 3.0 == pytest.approx(39 * 0.05)


def test_old_or_repeated_samples_are_ignored() -> None:
    track = OdometryTrack(window=3.0)
    track.add(Odometry(1.0, 0.0, 0.0, 1.0))
    track.add(Odometry(5.0, 0.0, 1.0, 1.0))
    track.add(Odometry(5.0, 0.0, 1.0, 0.5))
    assert track.position_at(1.0) == (1.0, 0.0) and track.heading == 0.0


def test_a_past_position_is_interpolated() -> None:
    track = OdometryTrack(window=3.0)
    for i in range(10):
        track.add(Odometry(0.01 * i, 0.0, 0.0, 0.02 * i))
    assert track.position_at(0.05)[0] == pytest.approx(0.025)
    assert track.position_at(9.0)[0] == pytest.approx(0.09)  # newer than all: the newest
    assert track.position_at(-1.0)[0] == pytest.approx(0.0)  # older than all: the oldest


def test_the_window_holds_a_whole_window() -> None:
    track = OdometryTrack(window=1.0)
    for i in range(200):
        track.add(Odometry(0.0, 0.0, 0.0, 0.02 * i))
    t, _, _, _ = track.window()
    assert t[-1] - t[0] >= 1.0 and t[-1] - t[1] < 1.0
    track.restart_window()
    assert track.window()[0].size == 0


def test_the_rotation_slows_only_at_the_end() -> None:
    p = MP.turn
    assert rotation_rate(1.0, p, 1.2) == 1.2
    assert rotation_rate(-1.0, p, 1.2) == -1.2
    assert rotation_rate(0.05, p, 1.2) == pytest.approx(p.gain * 0.05)
    assert rotation_rate(0.001, p, 1.2) == p.min_rate


CORRIDOR = [(-5.0, -0.5, 5.0, -0.5), (-5.0, 0.5, 5.0, 0.5)]


def test_on_the_move_drives_along_the_axis_it_turns_to() -> None:
    view = corridor_view(cleaned(scan_from(CORRIDOR, Pose2D())), 0.0, VIEW)
    twist = on_the_move(view, angle=math.pi, remaining=math.pi, travelled=0.0, p=MP.turn, d=MP.drive)
    assert twist is not None
    assert twist.va == pytest.approx(CFG.limits.max_turn_rate)
    assert twist.vx < 0.0 and abs(twist.vy) < 1e-9  # turning back: first straight back
    assert on_the_move(view, angle=math.pi, remaining=0.01, travelled=0.3, p=MP.turn, d=MP.drive) is None
    done_driving = on_the_move(view, angle=math.pi, remaining=1.0, travelled=1.0, p=MP.turn, d=MP.drive)
    assert done_driving is not None and done_driving.speed == 0.0


SWEEP = Outline(0.0, 0.0, MP.turn.sweep_radius)


def test_backing_off_a_wall_too_close_to_turn() -> None:
    near = corridor_view(cleaned(scan_from([(-5.0, -0.26, 5.0, -0.26)], Pose2D())), 0.0, VIEW)
    away = clearing_move(near, SWEEP, MP.turn.margin, MP.clear, MP.drive)
    assert away is not None and away.vy > 0.0 and abs(away.vx) < 0.02
    clear = corridor_view(cleaned(scan_from(CORRIDOR, Pose2D())), 0.0, VIEW)
    assert clearing_move(clear, SWEEP, MP.turn.margin, MP.clear, MP.drive) is None


def test_between_two_walls_both_too_near_the_move_centres_then_stops() -> None:
    """A 0.6 m corridor is too narrow for the margin on both sides: PICO goes to its middle, not to a wall."""
    off = corridor_view(
        cleaned(scan_from([(-5.0, -0.22, 5.0, -0.22), (-5.0, 0.38, 5.0, 0.38)], Pose2D())), 0.0, VIEW
    )
    away = clearing_move(off, SWEEP, MP.turn.margin, MP.clear, MP.drive)
    assert away is not None and away.vy > 0.0
    middle = corridor_view(
        cleaned(scan_from([(-5.0, -0.3, 5.0, -0.3), (-5.0, 0.3, 5.0, 0.3)], Pose2D())), 0.0, VIEW
    )
    assert clearing_move(middle, SWEEP, MP.turn.margin, MP.clear, MP.drive) is None


def test_the_exit_watch_needs_open_space_for_a_while() -> None:
    watch = ExitWatch(MP.finish)
    outside = corridor_view(cleaned(scan_from([(-0.5, -5.0, -0.5, 5.0)], Pose2D())), 0.0, VIEW)
    inside = corridor_view(cleaned(scan_from(CORRIDOR, Pose2D())), 0.0, VIEW)
    assert not watch.update(0.0, outside)
    assert not watch.update(MP.finish.hold - 0.1, outside)
    assert watch.update(MP.finish.hold, outside)
    assert not watch.update(MP.finish.hold + 0.1, inside)  # back inside: start again
    assert not watch.update(MP.finish.hold + 0.2, outside)


def test_a_strict_exit_watch_wants_the_view_empty_as_far_as_the_laser_reaches() -> None:
    far_room = [
        (-0.5, -5.0, -0.5, 5.0),
        (6.0, -6.0, 6.0, 6.0),
        (-0.5, 6.0, 6.0, 6.0),
        (-0.5, -6.0, 6.0, -6.0),
    ]
    in_room = corridor_view(cleaned(scan_from(far_room, Pose2D())), 0.0, VIEW)
    outside = corridor_view(cleaned(scan_from([(-0.5, -5.0, -0.5, 5.0)], Pose2D())), 0.0, VIEW)
    assert in_room.open_fraction >= MP.finish.open_fraction  # open for metres: the first test is fooled
    assert not is_out(in_room, MP.finish) and is_out(outside, MP.finish)
    watch = ExitWatch(MP.finish)
    watch.strict = True
    assert not watch.update(0.0, in_room) and not watch.update(MP.finish.hold, in_room)
    assert not watch.update(0.0, outside) and watch.update(MP.finish.hold, outside)


def test_the_run_out_goes_the_open_way_until_done() -> None:
    wall_ahead = [(1.0, -3.0, 1.0, 3.0), (-0.5, -5.0, -0.5, 5.0), (-0.5, -0.5, 0.8, -0.5)]
    view = corridor_view(cleaned(scan_from(wall_ahead, Pose2D())), 0.0, VIEW)
    odom = Odometry(0.0, 0.0, 0.0, 0.0)
    run = RunOut.begin(view, odom, MP.finish, MP.drive)
    assert run.heading > 0.5  # left: ahead is a wall, right a wall stub
    twist = run.step(view, odom, MP.finish, MP.drive)
    assert twist is not None and twist.vy > 0.0
    assert run.step(view, Odometry(0.0, MP.finish.run_out, 0.0, 9.0), MP.finish, MP.drive) is None
    assert np.isclose(run.travelled, MP.finish.run_out)


def test_a_turn_on_the_move_keeps_its_move_off_a_wall_its_grown_outline_overlaps() -> None:
    """Turning right towards a wall 0.1 m from the outline: the travel stops, the move off the wall does not."""
    near = corridor_view(cleaned(scan_from([(-5.0, -0.3, 5.0, -0.3)], Pose2D())), 0.0, VIEW)
    half = -0.5 * math.pi
    twist = on_the_move(
        near, angle=half, remaining=half, travelled=0.0, p=MP.turn, d=MP.drive, off_walls=(0.0, 0.1)
    )
    assert twist is not None
    assert twist.vy == pytest.approx(0.1, abs=0.01)


def test_a_strict_exit_watch_is_not_out_while_the_map_holds_pico_in_a_room() -> None:
    """A room wider than the laser reaches reads out to the scan alone (micromouse ``empty``: the run
    ended in its middle); once strict, the map's word that PICO stands inside its walls holds it."""
    outside = corridor_view(cleaned(scan_from([(-0.5, -5.0, -0.5, 5.0)], Pose2D())), 0.0, VIEW)
    watch = ExitWatch(MP.finish)
    assert watch.update(0.0, outside, lambda: True) is False
    assert watch.update(MP.finish.hold, outside, lambda: True)  # not strict: the map is not asked
    watch = ExitWatch(MP.finish)
    watch.strict = True
    assert not watch.update(0.0, outside, lambda: True) and not watch.update(
        MP.finish.hold, outside, lambda: True
    )
    assert not watch.update(0.0, outside, lambda: False) and watch.update(
        MP.finish.hold, outside, lambda: False
    )
