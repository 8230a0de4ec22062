"""The turn checked on PICO's outline turned the way it turns (``turn_check = "outline"``)."""

from __future__ import annotations

import dataclasses

import numpy as np

from pico.config import default_config
from pico.skills.follow import outline_turn_factor, turn_checked, turn_room
from pico.tasks.params import follow_params

P = dataclasses.replace(follow_params(default_config()), turn_check="outline")


def returns(*points: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    xy = np.array(points, dtype=np.float64)
    return xy[:, 0], xy[:, 1]


def test_a_turn_that_swings_a_corner_into_a_return_beside_it_stops_and_the_other_way_is_free() -> None:
    # uk2025-minos at 183 s: a wall's end beside the front-right corner (PICO 0.2 m long, 0.4 m wide).
    x, y = returns((0.19, -0.23))
    assert outline_turn_factor(x, y, P, rate=0.5) == 0.0  # counter-clockwise: the corner moves into it
    assert outline_turn_factor(x, y, P, rate=-0.5) == 1.0  # clockwise: away from it
    assert turn_room(x, y, P)[0] > 0.0  # the circle slows both ways and stops neither


def test_the_turn_slows_in_proportion_between_the_margin_and_the_floor() -> None:
    factors = [outline_turn_factor(*returns((0.10 + gap, -0.23)), P, rate=0.5) for gap in (0.1, 0.15, 0.2)]
    assert factors == sorted(factors) and factors[-1] == 1.0
    assert outline_turn_factor(*returns((0.5, 0.0)), P, rate=1.2) == 1.0  # a wall well ahead


def test_no_return_and_no_turn_leave_the_turn_alone() -> None:
    assert outline_turn_factor(np.zeros(0), np.zeros(0), P, rate=1.0) == 1.0
    assert outline_turn_factor(*returns((0.19, -0.23)), P, rate=0.0) == 1.0


def test_both_takes_the_lesser_the_outline_stop_beside_and_the_circle_slowing_ahead() -> None:
    both = dataclasses.replace(P, turn_check="both")
    circle = dataclasses.replace(P, turn_check="circle")
    beside = returns((0.19, -0.23))  # uk2025-minos: the circle slows the turn, the outline stops it
    assert turn_checked(*beside, circle, rate=0.5)[0] > 0.0
    assert turn_checked(*beside, both, rate=0.5)[0] == 0.0
    # Turning away from it the outline is free, and the circle's slowing still holds.
    assert turn_checked(*beside, both, rate=-0.5)[0] == turn_checked(*beside, circle, rate=-0.5)[0] < 1.0
    # A wall ahead, inside the corners' circle: "outline" lets the turn go, "both" keeps the circle's caution.
    ahead = returns((0.30, 0.0))
    assert turn_checked(*ahead, P, rate=1.0)[0] == 1.0
    assert turn_checked(*ahead, both, rate=1.0)[0] == turn_checked(*ahead, circle, rate=1.0)[0] < 1.0
