"""The swept outline: free travel along a direction, the most open way, stopping speed."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.skills.clearance import free_travel, free_travels, freest_direction, stopping_speed

HL, HW = 0.1, 0.2


def pts(*xy: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    a = np.array(xy, dtype=np.float64).reshape(-1, 2)
    return a[:, 0], a[:, 1]


def test_a_return_ahead_is_reached_by_the_nose() -> None:
    x, y = pts((1.0, 0.0), (1.0, 0.15))
    assert free_travel(x, y, 1.0, 0.0, half_length=HL, half_width=HW) == pytest.approx(0.9)


def test_the_wide_outline_hits_what_a_point_robot_would_miss() -> None:
    x, y = pts((1.0, 0.19))  # beside the centre line, inside PICO's 0.4 m width
    assert free_travel(x, y, 1.0, 0.0, half_length=HL, half_width=HW) == pytest.approx(0.9)
    x, y = pts((1.0, 0.21))
    assert free_travel(x, y, 1.0, 0.0, half_length=HL, half_width=HW) == math.inf


def test_sideways_the_outline_is_half_its_width_from_the_centre() -> None:
    x, y = pts((0.0, -1.0))
    assert free_travel(x, y, 0.0, -1.0, half_length=HL, half_width=HW) == pytest.approx(0.8)


def test_diagonal_travel() -> None:
    x, y = pts((1.0, 1.0))
    d = free_travel(x, y, 1.0, 1.0, half_length=HL, half_width=HW)
    # the corner (0.1, 0.2) of PICO meets the point when t/sqrt(2) = 0.9 (x first reaches |dx| <= 0.1 ... )
    t = d / math.sqrt(2.0)
    assert abs(1.0 - t) <= HL + 1e-9 and abs(1.0 - t) <= HW + 1e-9
    assert t == pytest.approx(0.9)


def test_a_return_inside_the_outline_blocks_only_moving_towards_it() -> None:
    x, y = pts((0.05, 0.0))
    assert free_travel(x, y, 1.0, 0.0, half_length=HL, half_width=HW) == 0.0
    assert free_travel(x, y, -1.0, 0.0, half_length=HL, half_width=HW) == math.inf


def test_no_returns_no_limit() -> None:
    x, y = pts()
    assert free_travel(x, y, 1.0, 0.0, half_length=HL, half_width=HW) == math.inf
    assert free_travel(*pts((1.0, 0.0)), 0.0, 0.0, half_length=HL, half_width=HW) == math.inf


def test_many_directions_at_once_agree_with_one_at_a_time() -> None:
    rng = np.random.default_rng(3)
    x, y = rng.uniform(-2, 2, 200), rng.uniform(-2, 2, 200)
    far = np.hypot(x, y) > 0.3
    x, y = x[far], y[far]
    angles = np.linspace(-math.pi, math.pi, 17)
    many = free_travels(x, y, angles, half_length=HL, half_width=HW)
    one = [free_travel(x, y, math.cos(a), math.sin(a), half_length=HL, half_width=HW) for a in angles]
    np.testing.assert_array_equal(many, one)  # the same arithmetic, so the same bits


def test_the_most_open_way_and_straight_ahead_on_a_tie() -> None:
    angles = np.radians(np.arange(-90.0, 91.0, 15.0))
    wall_ahead = [(0.5, 0.1 * i) for i in range(-3, 4)]
    wall_right = [(0.1 * i, -0.45) for i in range(-10, 30)]
    x, y = pts(*wall_ahead, *wall_right)
    best = freest_direction(x, y, angles, half_length=HL, half_width=HW, enough=2.0)
    assert best > 0.0
    assert free_travel(x, y, math.cos(best), math.sin(best), half_length=HL, half_width=HW) >= 2.0
    x, y = pts((0.0, -0.6), (0.0, 0.6))  # walls either side, open ahead
    assert freest_direction(x, y, angles, half_length=HL, half_width=HW, enough=2.0) == 0.0


def test_stopping_speed() -> None:
    assert stopping_speed(0.25, 2.0) == pytest.approx(1.0)
    assert stopping_speed(0.0, 2.0) == 0.0
    assert stopping_speed(-1.0, 2.0) == 0.0
