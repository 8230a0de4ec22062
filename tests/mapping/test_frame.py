"""The map -> odom correction and the odometry history it is fed from."""

from __future__ import annotations

import math

import pytest

from pico.mapping.frame import MapFromOdom
from pico.mapping.history import EXTRAPOLATE, OdometryHistory
from pico.types import Odometry


def test_turning_about_a_point_keeps_it_and_composes_with_any_odometry() -> None:
    c = MapFromOdom(0.5, -0.2, 0.1).turned_about(2.0, 1.0, 0.3)
    before = MapFromOdom(0.5, -0.2, 0.1)
    # The point the map was turned about stays where it was.
    odom_at_point = Odometry(*_inverse(before, 2.0, 1.0), 0.0, 0.0)
    p = c.apply(odom_at_point)
    assert math.isclose(p.x, 2.0) and math.isclose(p.y, 1.0)
    assert math.isclose(p.a, 0.4)
    # Any other point turns by the same angle about it.
    q0, q1 = before.apply(Odometry(1.0, 1.0, 0.0, 0.0)), c.apply(Odometry(1.0, 1.0, 0.0, 0.0))
    assert math.isclose(math.atan2(q1.y - 1.0, q1.x - 2.0) - math.atan2(q0.y - 1.0, q0.x - 2.0), 0.3)


def _inverse(c: MapFromOdom, x: float, y: float) -> tuple[float, float]:
    dx, dy = x - c.x, y - c.y
    return math.cos(c.a) * dx + math.sin(c.a) * dy, -math.sin(c.a) * dx + math.cos(c.a) * dy


def test_the_pose_at_a_scan_time_is_interpolated_across_the_seam() -> None:
    h = OdometryHistory(8)
    h.add(Odometry(0.0, 0.0, 3.1, 1.0))
    h.add(Odometry(1.0, 2.0, -3.1, 2.0))
    p = h.pose_at(1.5)
    assert p is not None
    assert math.isclose(p.x, 0.5) and math.isclose(p.y, 1.0)
    assert math.isclose(abs(p.a), math.pi, abs_tol=1e-9)  # half way through the seam, not through 0


def test_a_scan_older_than_the_history_has_no_pose_and_a_newer_one_is_extrapolated_a_little() -> None:
    h = OdometryHistory(2)
    for k in range(4):
        h.add(Odometry(float(k), 0.0, 0.0, float(k)))
    assert h.pose_at(1.5) is None  # only t = 2 and 3 are kept
    ahead = h.pose_at(3.01)
    assert ahead is not None and ahead.x == pytest.approx(3.01)  # 1 m/s from the newest two
    far = h.pose_at(9.0)
    assert far is not None and far.x == pytest.approx(3.0 + EXTRAPOLATE)  # no further than that
