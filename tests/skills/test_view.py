"""The corridor view: openings, the free lane ahead, walls beside PICO, the finish test."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.config import default_config
from pico.skills.lanes import Opening
from pico.skills.params import view_params
from pico.skills.view import CorridorView, corridor_view
from pico.skills.wall_follow import LEFT, RIGHT
from pico.types import LaserScan, Pose2D
from tests.synthetic import ascii_walls, in_cell, scan_from

PARAMS = view_params(default_config())

# A 1 m corridor along row 0 with a side corridor off cell 3 on the right
# (down), a dead end at the far end, and a left exit at cell 6 near the end.
MAZE = ascii_walls(
    """
+--+--+--+--+--+--+--+--+
|                 |     |
+--+--+--+  +--+--+  +--+
         |  |        |
         +  +        +
"""
)


def view_at(x: float, heading_deg: float = 0.0, dy: float = 0.0, noise: float = 0.01) -> CorridorView:
    pose = in_cell(0, 0, heading_deg, dx=x - 0.5, dy=dy)
    return corridor_view(scan_from(MAZE, pose, noise=noise), math.radians(heading_deg), PARAMS)


def test_a_corridor_shows_its_walls_and_the_way_ahead() -> None:
    v = view_at(0.8)
    assert v.right == pytest.approx(0.5, abs=0.02)
    assert v.left == pytest.approx(0.5, abs=0.02)
    assert v.front == pytest.approx(6.0 - 0.8, abs=0.03)  # the wall at x = 6 closes the lane
    assert v.nearest_gap == pytest.approx(0.3, abs=0.02)


def test_an_opening_ahead_on_the_right_has_both_edges_to_a_few_cm() -> None:
    v = view_at(2.85)  # the side corridor spans x in [3, 4], its corner 0.15 m ahead
    assert v.left_openings == ()
    assert len(v.right_openings) == 1
    (o,) = v.right_openings
    assert o.near == pytest.approx(3.0 - 2.85, abs=0.03)
    assert o.far == pytest.approx(4.0 - 2.85, abs=0.03)


def test_an_opening_is_seen_before_pico_reaches_its_corner() -> None:
    """The side corridor's far part hides behind its corner until PICO is ~0.2 m from it,
    0.7 m before it turns there (0.5 m past the corner); from then on its edges are right."""
    positions = (2.8, 2.95, 3.1, 3.3)
    seen = [view_at(x).right_openings for x in positions]
    assert all(len(s) == 1 for s in seen)
    for s, x in zip(seen, positions, strict=True):
        assert s[0].near + x == pytest.approx(3.0, abs=0.03)
        assert s[0].far + x == pytest.approx(4.0, abs=0.03)
    assert view_at(2.2).right_openings == ()  # from 0.8 m the corridor is in the corner's shadow


def test_the_corridor_pico_stands_in_is_not_an_opening() -> None:
    """Beside the gap the lane is open, but its start is behind PICO: no new opening."""
    v = view_at(3.6)
    assert v.right_openings == ()
    assert v.lane_open(RIGHT, 0.0) is True
    assert v.lane_open(LEFT, 0.0) is False


def test_a_dead_end_closes_the_front_lane() -> None:
    v = view_at(5.4)
    assert v.front == pytest.approx(0.6, abs=0.03)
    assert v.right_openings == () and v.left_openings == ()


def test_an_opening_at_the_end_of_the_corridor_is_bounded_by_the_end_wall() -> None:
    walls = ascii_walls(
        """
+--+--+--+--+
|           |
+--+--+--+  +
"""
    )
    v = corridor_view(scan_from(walls, in_cell(0, 0, 0.0, dx=2.35), noise=0.01), 0.0, PARAMS)
    (o,) = v.right_openings
    assert o.near == pytest.approx(0.15, abs=0.03)
    assert o.far == pytest.approx(v.front, abs=0.03)  # the far edge is the end wall
    assert v.front == pytest.approx(1.15, abs=0.03)


def test_the_view_is_taken_in_the_maze_frame_when_pico_is_turned() -> None:
    straight = view_at(2.9)
    turned = view_at(2.9, heading_deg=4.0)
    assert turned.heading_error == pytest.approx(math.radians(4.0))
    assert turned.right_openings[0].near == pytest.approx(straight.right_openings[0].near, abs=0.04)
    assert turned.right == pytest.approx(straight.right, abs=0.03)


def test_a_single_dropout_opens_no_lane() -> None:
    scan = scan_from(MAZE, in_cell(0, 0, 0.0, dx=0.3), noise=0.0)
    r = np.array(scan.ranges)
    beam = int((-math.pi / 2 - scan.angle_min) / scan.angle_increment)
    r[beam] = 0.0  # a dropout reads like a miss
    holed = LaserScan(
        scan.range_min, scan.range_max, scan.angle_min, scan.angle_max, scan.angle_increment, r, 0.0
    )
    v = corridor_view(holed, 0.0, PARAMS)
    assert v.right_openings == () and v.lane_open(RIGHT, 0.0) is False


def test_open_space_all_around_is_the_finish() -> None:
    inside = view_at(0.8)
    outside = corridor_view(scan_from([(-0.5, -5.0, -0.5, 5.0)], Pose2D()), 0.0, PARAMS)  # a wall behind only
    assert inside.open_fraction < 0.2
    assert outside.open_fraction > 0.8  # the wall behind fills the beams past ~100 degrees


def test_lane_queries_outside_the_columns_are_unknown() -> None:
    v = view_at(0.8)
    assert v.lane_open(RIGHT, -5.0) is None
    assert v.lane_open(RIGHT, 50.0) is None
    assert isinstance(v.openings(RIGHT), tuple) and v.beside(LEFT) == v.left


def test_opening_width() -> None:
    assert Opening(1.0, 2.5).width == 1.5


def with_readings(scan: LaserScan, changes: dict[int, float]) -> LaserScan:
    r = np.array(scan.ranges)
    for i, v in changes.items():
        r[i] = v
    return LaserScan(
        scan.range_min, scan.range_max, scan.angle_min, scan.angle_max, scan.angle_increment, r, 0.0
    )


def test_a_lone_outlier_blocks_nothing() -> None:
    """A wild reading 0.4 m ahead in the front lane, and one deep in the side gap."""
    scan = scan_from(MAZE, in_cell(0, 0, 0.0, dx=2.35), noise=0.01)
    ahead = round((0.0 - scan.angle_min) / scan.angle_increment)
    into_gap = round((-1.2 - scan.angle_min) / scan.angle_increment)
    v = corridor_view(with_readings(scan, {ahead: 0.4, into_gap: 0.6}), 0.0, PARAMS)
    clean = corridor_view(scan, 0.0, PARAMS)
    assert v.front == pytest.approx(clean.front, abs=0.02)
    assert v.right_openings == pytest.approx(clean.right_openings) and len(v.right_openings) == 1
    assert v.nearest_gap == pytest.approx(clean.nearest_gap, abs=0.02)
