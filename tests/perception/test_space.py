"""Space recognition: left, front and right beams with their own thresholds."""

from __future__ import annotations

import numpy as np
import pytest

from pico.perception.pipeline import perceive
from tests.perception.scenes import cast, corridor, dead_end, params, scan_of, t_junction


def test_in_a_corridor_only_the_front_is_free() -> None:
    space = perceive(cast(corridor()), params()).space
    assert (space.left, space.front, space.right) == (False, True, False)
    assert space.left_distance == pytest.approx(0.5, abs=0.01)
    assert space.right_distance == pytest.approx(0.5, abs=0.01)
    assert space.front_distance > 5.0


def test_at_a_side_opening_that_side_is_free() -> None:
    space = perceive(cast(t_junction(), pose=(3.5, 0.0, 0.0)), params()).space
    assert (space.left, space.front, space.right) == (True, False, True)
    assert space.front_distance == pytest.approx(0.5, abs=0.01)


def test_the_front_threshold_is_independent_of_the_sides() -> None:
    walls = dead_end(1.0)
    scan = cast(walls, pose=(0.85, 0.0, 0.0))  # the end wall 0.65 m ahead, side walls at 0.5 m
    assert perceive(scan, params(space_front_threshold=0.6)).space.front
    assert not perceive(scan, params(space_front_threshold=0.7)).space.front
    assert not perceive(scan, params(space_side_threshold=0.45, space_front_threshold=0.7)).space.front
    assert perceive(scan, params(space_side_threshold=0.45, space_front_threshold=0.7)).space.left


def test_a_few_close_readings_in_a_beam_are_enough_to_block_it() -> None:
    ranges = np.full(1000, 3.0)
    ranges[499:502] = 0.3  # straight ahead, three beams: a post 4 mm wide
    assert not perceive(scan_of(ranges), params()).space.front
    ranges[499:502] = 0.0  # no return: far
    assert perceive(scan_of(ranges), params()).space.front


def test_a_single_wild_reading_does_not_block_a_beam() -> None:
    ranges = np.full(1000, 3.0)
    ranges[500] = 0.3  # an outlier: both neighbours agree on 3 m
    assert perceive(scan_of(ranges), params()).space.front


def test_the_beam_width_decides_which_readings_count() -> None:
    ranges = np.full(1000, 3.0)
    ranges[517:520] = 0.3  # about 4 degrees left of straight ahead
    assert not perceive(scan_of(ranges), params(space_beam_width=10.0)).space.front
    assert perceive(scan_of(ranges), params(space_beam_width=5.0)).space.front
