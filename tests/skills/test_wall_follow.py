"""The wall-follower spring with its dead band."""

from __future__ import annotations

import math

import pytest

from pico.skills.wall_follow import LEFT, RIGHT, wall_spring


def spring(distance: float, side: int = RIGHT) -> float:
    return wall_spring(distance, side, near=0.4, far=0.6, push_gain=3.0, pull_gain=1.0)


@pytest.mark.parametrize("distance", [0.4, 0.45, 0.5, 0.6])
def test_no_force_inside_the_dead_band(distance: float) -> None:
    assert spring(distance) == 0.0
    assert spring(distance, LEFT) == 0.0


def test_too_close_pushes_away_from_the_wall() -> None:
    assert spring(0.3) == pytest.approx(0.3)  # right wall: push to the left (+y)
    assert spring(0.3, LEFT) == pytest.approx(-0.3)


def test_too_far_pulls_back_to_the_wall() -> None:
    assert spring(0.8) == pytest.approx(-0.2)  # right wall: pull to the right (-y)
    assert spring(0.8, LEFT) == pytest.approx(0.2)


def test_no_wall_in_sight_pulls_nothing() -> None:
    assert spring(math.inf) == 0.0
