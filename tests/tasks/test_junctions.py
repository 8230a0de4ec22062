"""Gaps along a leg, turn points, front stops and the next junction (pure functions)."""

from __future__ import annotations

import math

import pytest

from pico.skills.lanes import Opening
from pico.skills.wall_follow import LEFT, RIGHT
from pico.tasks.junctions import (
    Gap,
    JunctionParams,
    Leg,
    covers,
    front_stop,
    gap_for_turn,
    next_junction,
    pass_by,
    spaces_at,
    track,
    turn_point,
)

P = JunctionParams(
    lane_width=0.6,
    turn_wall_distance=0.55,
    dead_end_distance=0.45,
    front_open_distance=1.2,
    tolerance=0.1,
    forget_behind=1.5,
)


def nothing_seen(side: int, at: float) -> bool | None:
    return None


def test_progress_along_a_leg_follows_its_axis() -> None:
    leg = Leg(1.0, 2.0, math.pi / 2, 0.0)
    assert leg.s(1.0, 3.5) == pytest.approx(1.5)
    assert leg.s(3.0, 2.0) == pytest.approx(0.0, abs=1e-12)


def test_a_gap_seen_again_closer_takes_the_sharper_edges() -> None:
    gaps = track((), RIGHT, [Opening(1.4, 2.0)], s_scan=1.0, s_now=1.0, p=P)  # seen from afar: late near edge
    gaps = track(gaps, RIGHT, [Opening(0.6, 1.6)], s_scan=1.4, s_now=1.4, p=P)
    assert gaps == (Gap(RIGHT, 2.0, 3.0),)
    gaps = track(gaps, RIGHT, [Opening(-0.1, math.inf)], s_scan=2.1, s_now=2.1, p=P)  # far edge out of view
    assert gaps == (Gap(RIGHT, 2.0, 3.0),)


def test_openings_either_side_of_a_thin_wall_stay_two_gaps() -> None:
    gaps = track((), LEFT, [Opening(1.0, 2.3)], s_scan=0.5, s_now=0.5, p=P)
    gaps = track(gaps, LEFT, [Opening(1.78, 4.0)], s_scan=0.5, s_now=0.5, p=P)  # edges within noise
    assert [(g.near, g.far) for g in gaps] == [pytest.approx((1.5, 2.8)), pytest.approx((2.28, 4.5))]


def test_an_opening_behind_the_legs_start_is_the_junction_just_left() -> None:
    assert track((), RIGHT, [Opening(-0.45, 0.5)], s_scan=0.0, s_now=0.0, p=P) == ()
    assert track((), RIGHT, [Opening(0.5, 1.5)], s_scan=0.0, s_now=0.0, p=P) == (Gap(RIGHT, 0.5, 1.5),)


def test_gaps_far_behind_are_forgotten_and_sides_kept_apart() -> None:
    gaps = (Gap(RIGHT, 1.0, 2.0), Gap(LEFT, 1.0, 2.0))
    kept = track(gaps, RIGHT, [], s_scan=3.0, s_now=3.0, p=P)
    assert kept == gaps
    assert track(gaps, RIGHT, [], s_scan=3.6, s_now=3.6, p=P) == ()


def test_turn_points_measure_from_the_wall_that_will_be_on_the_right() -> None:
    narrow_right, narrow_left = Gap(RIGHT, 2.0, 2.9), Gap(LEFT, 2.0, 2.9)
    assert turn_point(narrow_right, P) == pytest.approx(2.45)  # the middle of a 0.9 m gap
    assert turn_point(narrow_left, P) == pytest.approx(2.45)
    wide_right, wide_left = Gap(RIGHT, 2.0, 3.5), Gap(LEFT, 2.0, 3.5)
    assert turn_point(wide_right, P) == pytest.approx(2.55)  # 0.55 past its near edge
    assert turn_point(wide_left, P) == pytest.approx(2.95)  # 0.55 before its far edge
    assert turn_point(Gap(LEFT, 2.0, math.inf), P) == pytest.approx(2.55)


def test_a_gap_covers_the_points_where_picos_lane_fits() -> None:
    g = Gap(RIGHT, 2.0, 3.0)
    assert covers(g, 2.5, P) and covers(g, 2.25, P) and covers(g, 2.75, P)
    assert not covers(g, 2.1, P) and not covers(g, 2.9, P)


def test_the_front_stop_is_the_cross_corridors_middle_or_before_a_dead_end() -> None:
    assert front_stop(5.0, (), P) == pytest.approx(4.55)
    cross = (Gap(LEFT, 4.1, 5.0),)  # a 0.9 m corridor crossing at the end
    assert front_stop(5.0, cross, P) == pytest.approx(4.55)
    wide = (Gap(RIGHT, 3.5, 5.02),)
    assert front_stop(5.0, wide, P) == pytest.approx(4.45)  # 0.55 from the end wall


def test_the_next_junction_is_the_nearest_turn_point_ahead_with_its_spaces() -> None:
    gaps = (Gap(RIGHT, 2.0, 3.0), Gap(LEFT, 2.05, 3.0), Gap(RIGHT, 5.0, 6.0))
    j = next_junction(gaps, s_now=1.0, s_front=8.0, look=nothing_seen, p=P)
    assert j.at == pytest.approx(2.5) and not j.front_stop
    assert (j.spaces.left, j.spaces.front, j.spaces.right) == (True, True, True)
    passed = pass_by(gaps, j.at, P)
    assert [g.passed for g in passed] == [True, True, False]
    j = next_junction(passed, s_now=2.6, s_front=8.0, look=nothing_seen, p=P)
    assert j.at == pytest.approx(5.5)


def test_without_gaps_the_next_junction_is_the_front_stop() -> None:
    j = next_junction((), s_now=0.0, s_front=3.0, look=nothing_seen, p=P)
    assert j.front_stop and j.at == pytest.approx(2.55)
    assert (j.spaces.left, j.spaces.front, j.spaces.right) == (False, False, False)


def test_a_side_the_scan_shows_open_is_open_without_a_gap() -> None:
    """An open area beside PICO since the leg began makes no gap, but it is a way to go."""
    open_left = lambda side, at: side == LEFT  # noqa: E731
    s = spaces_at(2.55, (), 3.0, open_left, P)
    assert (s.left, s.front, s.right) == (True, False, False)


def test_the_gap_a_turn_goes_into() -> None:
    gaps = (Gap(RIGHT, 2.0, 3.0), Gap(RIGHT, 3.05, 4.0), Gap(LEFT, 2.0, 3.0))
    assert gap_for_turn(gaps, RIGHT, 2.5, P) == Gap(RIGHT, 2.0, 3.0)
    assert gap_for_turn(gaps, LEFT, 3.6, P) is None
