"""The seed's scaling of forces and rotation rates to PICO's limits."""

from __future__ import annotations

import math

import pytest

from pico.actuation.scaling import scale_force, scale_rate, scaled_twist


def test_a_strong_force_drives_at_the_limit_in_its_own_direction() -> None:
    vx, vy = scale_force(3.0, 4.0, max_speed=0.5, saturation=1.0)
    assert math.hypot(vx, vy) == pytest.approx(0.5)
    assert vy / vx == pytest.approx(4.0 / 3.0)


def test_a_weak_force_drives_proportionally_slower() -> None:
    vx, vy = scale_force(0.3, 0.0, max_speed=0.5, saturation=0.6)
    assert (vx, vy) == pytest.approx((0.25, 0.0))


def test_no_force_or_a_broken_one_stands_still() -> None:
    assert scale_force(0.0, 0.0, max_speed=0.5, saturation=1.0) == (0.0, 0.0)
    assert scale_force(math.nan, 1.0, max_speed=0.5, saturation=1.0) == (0.0, 0.0)
    assert scale_force(math.inf, 1.0, max_speed=0.5, saturation=1.0) == (0.0, 0.0)


def test_the_rotation_rate_is_scaled_back_keeping_its_sign() -> None:
    assert scale_rate(3.0, 1.2) == 1.2
    assert scale_rate(-3.0, 1.2) == -1.2
    assert scale_rate(0.4, 1.2) == 0.4
    assert scale_rate(math.nan, 1.2) == 0.0
    assert scale_rate(-math.inf, 1.2) == -1.2


def test_scaled_twist() -> None:
    t = scaled_twist(1.0, 0.0, 2.0, max_speed=0.5, saturation=0.5, max_rate=1.2)
    assert (t.vx, t.vy, t.va) == pytest.approx((0.5, 0.0, 1.2))
