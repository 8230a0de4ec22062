"""A spell's rotation among returns: PICO's outline turned on over the horizon keeps the margin."""

from __future__ import annotations

import math

import numpy as np

from pico.skills.turn_sweep import SweepParams, outline_gap, rotation_room, turn_clear

P = SweepParams(half_length=0.1, half_width=0.2, margin=0.12, horizon=0.3, slack=0.01, escape_speed=0.1)


def point(r: float, degrees: float) -> tuple[np.ndarray, np.ndarray]:
    a = math.radians(degrees)
    return np.array([r * math.cos(a)]), np.array([r * math.sin(a)])


def test_the_outline_gap_is_zero_inside_and_the_distance_outside() -> None:
    gaps = outline_gap(np.array([0.0, 0.3, 0.2]), np.array([0.1, 0.0, 0.3]), 0.1, 0.2)
    assert np.allclose(gaps, [0.0, 0.2, math.hypot(0.1, 0.1)])


def test_nothing_near_and_no_turn_are_never_slowed() -> None:
    assert rotation_room(np.zeros(0), np.zeros(0), 1.2, P) == (1.0, 0.0, 0.0)
    x, y = point(0.3, 131.6)
    assert rotation_room(x, y, 0.0, P) == (1.0, 0.0, 0.0)


def test_a_corner_swung_onto_a_return_is_held_and_pico_moves_off_it() -> None:
    x, y = point(0.30, 131.6)  # 15 degrees on from the back-left corner, 0.10 m from the outline
    share, vx, vy = rotation_room(x, y, 1.2, P)
    assert share == 0.0
    assert vx > 0.0 and vy < 0.0 and math.hypot(vx, vy) <= P.escape_speed + 1e-12
    assert rotation_room(x, y, -1.2, P) == (1.0, 0.0, 0.0)  # the other way swings the corner off it


def test_a_turn_nearing_the_margin_is_slowed_to_the_share_that_keeps_it() -> None:
    wall = (np.full(41, 0.25), np.linspace(-1.0, 1.0, 41))  # 0.15 m ahead of PICO's front
    assert rotation_room(*wall, 1.2, P)[0] == 0.5
    assert rotation_room(*wall, 0.1, P)[0] == 1.0


def test_a_turn_that_takes_the_outline_off_a_near_return_is_never_slowed() -> None:
    """0.082 m from the outline by its front-right corner, inside the margin: turning left swings the
    corner off it, turning right onto it."""
    x, y = point(0.30, -70.0)
    assert rotation_room(x, y, 1.2, P) == (1.0, 0.0, 0.0)
    assert rotation_room(x, y, -1.2, P)[0] == 0.0


def test_a_whole_turn_is_clear_only_if_every_outline_along_it_keeps_the_margin() -> None:
    x, y = point(0.30, 131.6)  # 15 degrees on from the back-left corner
    assert not turn_clear(x, y, 0.3, P)  # counter-clockwise: the corner passes over it
    assert turn_clear(x, y, -0.3, P)
    assert turn_clear(np.zeros(0), np.zeros(0), 0.3, P)
    far = point(1.0, 131.6)
    assert turn_clear(*far, 0.3, P)
