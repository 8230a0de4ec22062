"""Door recognition: the five checks on dead ends, S-curves and corridors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.perception.doors import Door
from pico.perception.nodes import NodeCause
from pico.perception.pipeline import Percept, perceive
from tests.perception.scenes import (
    Wall,
    cast,
    cleaned,
    corridor,
    dead_end,
    params,
    rotate,
    s_curve,
    scan_of,
    t_junction,
)

METHODS = ("segments", "beams")
Pose = tuple[float, float, float]


def percept(
    walls: list[Wall], pose: Pose = (0.0, 0.0, 0.0), method: str = "segments", seed: int = 0
) -> Percept:
    scan = cast(walls, pose, noise=0.01, rng=np.random.default_rng(seed))
    return perceive(scan, params(node_method=method))


def reach(door: Door, corners: list[tuple[float, float]]) -> float:
    """Largest distance from any of ``corners`` to the door segment."""
    x0, y0, x1, y1 = door.end_wall
    d = np.array([x1 - x0, y1 - y0])
    out = 0.0
    for c in corners:
        rel = np.array(c) - (x0, y0)
        t = min(1.0, max(0.0, float(rel @ d) / float(d @ d)))
        out = max(out, float(np.hypot(*(rel - t * d))))
    return out


@pytest.mark.parametrize("method", METHODS)
def test_a_one_metre_dead_end_is_a_door_seen_from_outside_its_area(method: str) -> None:
    for seed in range(5):
        (door,) = percept(dead_end(1.0), method=method, seed=seed).doors
        x0, y0, x1, y1 = door.end_wall
        assert (x0, y0, x1, y1) == pytest.approx((1.5, -0.5, 1.5, 0.5), abs=0.03)
        assert door.width == pytest.approx(1.0, abs=0.04)
        assert door.depth == pytest.approx(1.0, abs=0.04)
        assert not door.robot_in_area  # PICO's back is 1.6 m from the door
        assert 0.8 < door.score <= 1.0


def test_inside_the_door_area_the_robot_may_ring() -> None:
    (door,) = percept(dead_end(1.0), pose=(0.6, 0.0, 0.0)).doors
    assert door.robot_in_area
    assert door.end_wall[0] == pytest.approx(0.9, abs=0.02)


def test_the_suggested_standing_point_is_in_the_door_area_facing_the_door() -> None:
    (door,) = percept(dead_end(1.0)).doors
    sx, sy = door.stand_point
    assert sx == pytest.approx(1.0, abs=0.03) and sy == pytest.approx(0.0, abs=0.03)  # 0.5 m in front
    assert door.stand_heading == pytest.approx(0.0, abs=0.05)
    # Whatever PICO's heading there, its whole footprint is within the bell radius.
    for a in np.linspace(0.0, math.pi, 7):
        c, s = math.cos(a), math.sin(a)
        corners = [
            (sx + c * x - s * y, sy + s * x + c * y)
            for x, y in ((0.1, 0.2), (0.1, -0.2), (-0.1, 0.2), (-0.1, -0.2))
        ]
        assert reach(door, corners) <= 1.3 - 0.1


@pytest.mark.parametrize("method", METHODS)
def test_a_two_metre_dead_end_is_too_wide_to_be_a_door(method: str) -> None:
    result = percept(dead_end(2.0), method=method)
    assert len([n for n in result.nodes if n.cause is NodeCause.RIGHT_ANGLE]) == 6  # seen, yet no door
    assert result.doors == ()


def test_end_walls_and_side_walls_outside_the_rules_are_no_door() -> None:
    assert percept(dead_end(0.4)).doors == ()  # narrower than 0.5 m
    assert percept(dead_end(1.7)).doors == ()  # wider than 1.5 m
    assert percept(dead_end(1.0, depth=0.2)).doors == ()  # side walls shorter than 0.3 m
    assert len(percept(dead_end(0.6)).doors) == 1
    assert len(percept(dead_end(1.45)).doors) == 1
    assert len(percept(dead_end(1.0, depth=0.35), pose=(0.3, 0.0, 0.0)).doors) == 1


@pytest.mark.parametrize("method", METHODS)
def test_an_s_curve_is_no_door(method: str) -> None:
    result = percept(s_curve(), pose=(0.0, 1.0, 0.0), method=method)
    corners = [n for n in result.nodes if n.cause is NodeCause.RIGHT_ANGLE]
    assert len(corners) == 2  # the middle wall's two corners are found: the checks reject it
    assert result.doors == ()


def test_corridors_and_junctions_are_no_doors() -> None:
    for walls in (corridor(), t_junction()):
        for seed in range(3):
            assert percept(walls, seed=seed).doors == ()


@pytest.mark.parametrize("method", METHODS)
def test_a_door_three_degrees_off_axis_is_found(method: str) -> None:
    (door,) = percept(rotate(dead_end(1.0), math.radians(3.0)), method=method).doors
    assert door.width == pytest.approx(1.0, abs=0.04)
    x0, y0, x1, y1 = door.end_wall
    assert math.degrees(math.atan2(x0 - x1, y1 - y0)) == pytest.approx(3.0, abs=1.5)


def test_a_door_survives_dropouts_and_outliers() -> None:
    rng = np.random.default_rng(7)
    for _ in range(5):
        ranges = np.array(cast(dead_end(1.0), noise=0.01, rng=rng).ranges)
        ranges[rng.random(ranges.size) < 0.02] = 0.0
        wild = rng.random(ranges.size) < 0.01
        ranges[wild] = rng.uniform(0.01, 10.0, int(wild.sum()))
        assert len(perceive(scan_of(ranges), params()).doors) == 1


def test_something_inside_the_dead_end_is_no_door() -> None:
    box = [(1.0, -0.1, 1.0, 0.1), (1.0, 0.1, 1.2, 0.1), (1.2, 0.1, 1.2, -0.1), (1.2, -0.1, 1.0, -0.1)]
    assert percept(dead_end(1.0) + box).doors == ()


def test_nodes_one_and_four_on_opposite_sides_of_the_end_wall_are_no_door() -> None:
    """Check 2 alone: four well-formed nodes whose outer two leave the end wall to opposite sides."""
    from pico.perception.doors import find_doors
    from pico.perception.nodes import Location, Node, NodeType
    from pico.perception.preprocess import preprocess

    def node(i: int, x: float, y: float, corner: bool) -> Node:
        links = tuple(j for j in (i - 1, i + 1) if 0 <= j <= 3)
        kind = NodeType.CORNER
        cause = NodeCause.RIGHT_ANGLE if corner else NodeCause.SPIKE
        return Node(i, kind, Location.at(x, y), links, 0, cause, math.pi / 2 if corner else None, corner)

    points = preprocess(cleaned(scan_of(np.zeros(1000))), params(door_line_coverage=0.0))
    p = params(door_line_coverage=0.0)
    u_shape = (
        node(0, 0.5, -0.5, False),
        node(1, 1.5, -0.5, True),
        node(2, 1.5, 0.5, True),
        node(3, 0.5, 0.5, False),
    )
    assert len(find_doors(u_shape, points, p)) == 1
    z_shape = (
        node(0, 0.5, -0.5, False),
        node(1, 1.5, -0.5, True),
        node(2, 1.5, 0.5, True),
        node(3, 2.5, 0.5, False),
    )
    assert find_doors(z_shape, points, p) == ()
