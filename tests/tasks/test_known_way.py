"""Attempt 2's check of its way ahead against the live scan."""

from __future__ import annotations

import numpy as np
import pytest

from pico.skills.follow import progress
from pico.tasks.known_way import blocked_at, way_on_from
from pico.types import FloatArray, Odometry
from sim.config import default_sim_run_config

WAY = default_sim_run_config().strategy.way_out
LEG = np.array([[0.0, 0.0], [4.0, 0.0]])


def wall_across(x: float) -> tuple[FloatArray, FloatArray]:
    """Returns (robot frame, PICO at the origin facing +x) of a wall across the way at ``x``."""
    y = np.linspace(-0.6, 0.6, 49)
    return np.full_like(y, x), y


@pytest.mark.parametrize("at", [0.0, 0.5])
def test_the_block_is_where_the_way_first_comes_within_the_clearance_of_a_return(at: float) -> None:
    x, y = wall_across(1.0)
    hit = blocked_at(LEG, Odometry(at, 0.0, 0.0, 0.0), x, y, WAY)
    face = at + 1.0  # along the leg: samples are 5 cm apart
    assert hit is not None and face - WAY.block_clearance - 0.05 < hit <= face - WAY.block_clearance + 1e-9


def test_a_wall_beside_the_way_or_past_its_reach_does_not_block_it() -> None:
    beside_x, beside_y = np.linspace(0.0, 2.0, 41), np.full(41, WAY.block_clearance + 0.05)
    assert blocked_at(LEG, Odometry(0.0, 0.0, 0.0, 0.0), beside_x, beside_y, WAY) is None
    far_x, far_y = wall_across(WAY.block_distance + WAY.block_clearance + 0.1)
    assert blocked_at(LEG, Odometry(0.0, 0.0, 0.0, 0.0), far_x, far_y, WAY) is None


def test_ringing_short_of_the_leg_end_goes_on_from_where_pico_stands() -> None:
    """In reach of the door before the leg's end (a slanted approach): the way on starts at PICO's
    nearest point on the leg and the door lies as much farther along it as the leg had left."""
    leg = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]])
    rest = np.array([[2.0, 1.0], [2.0, 3.0]])  # the door 0.8 m along it
    way, door_at = way_on_from(leg, rest, 0.8, 1.0, 0.1)
    assert way[0] == pytest.approx([1.0, 0.0]) and way[-1] == pytest.approx([2.0, 3.0])
    assert door_at == pytest.approx(1.0 + 1.0 + 0.8)
    assert progress(way, 2.0, 1.8).along == pytest.approx(door_at)  # the door's point, reached by the new way
