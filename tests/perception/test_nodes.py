"""Nodes and walls: corners, ends, ids right to left, connections, both detectors."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.perception.nodes import Node, NodeCause, NodeType
from pico.perception.pipeline import perceive
from tests.perception.scenes import Wall, cast, dead_end, params, rotate, scan_of, t_junction

METHODS = ("segments", "beams")


def nodes_of(
    walls: list[Wall],
    method: str = "segments",
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
    seed: int = 0,
) -> tuple[Node, ...]:
    scan = cast(walls, pose, noise=0.01, rng=np.random.default_rng(seed))
    return perceive(scan, params(node_method=method)).nodes


def near(nodes: tuple[Node, ...], x: float, y: float, tol: float = 0.05) -> list[Node]:
    return [n for n in nodes if math.hypot(n.location.x - x, n.location.y - y) < tol]


@pytest.mark.parametrize("method", METHODS)
def test_a_t_junction_has_spike_corners_at_the_wall_ends(method: str) -> None:
    nodes = nodes_of(t_junction(), method)
    for y in (-0.5, 0.5):
        (corner,) = near(nodes, 3.0, y)
        assert corner.type is NodeType.CORNER and corner.cause is NodeCause.SPIKE
    # The crossing corridor's far wall is seen between them, cut off by the corners.
    far = [n for n in nodes if abs(n.location.x - 4.0) < 0.05]
    assert len(far) == 2 and all(n.cause is NodeCause.OCCLUDED and n.type is NodeType.END for n in far)
    assert not [n for n in nodes if n.cause is NodeCause.RIGHT_ANGLE]


@pytest.mark.parametrize("method", METHODS)
def test_a_dead_end_has_its_six_right_angle_corners(method: str) -> None:
    nodes = nodes_of(dead_end(1.0), method)
    expected = {
        (0.5, -2.0): True,
        (0.5, -0.5): False,
        (1.5, -0.5): True,
        (1.5, 0.5): True,
        (0.5, 0.5): False,
        (0.5, 2.0): True,
    }
    for (x, y), concave in expected.items():
        (corner,) = near(nodes, x, y)
        assert corner.cause is NodeCause.RIGHT_ANGLE and corner.concave is concave
        # The per-beam test measures the angle over 15 cm of noisy points only.
        assert corner.angle == pytest.approx(
            math.pi / 2, abs=math.radians(5.0 if method == "segments" else 10.0)
        )
    assert len([n for n in nodes if n.cause is NodeCause.RIGHT_ANGLE]) == 6


def test_ids_run_right_to_left_and_locations_agree() -> None:
    nodes = nodes_of(dead_end(1.0))
    assert [n.id for n in nodes] == list(range(len(nodes)))
    assert [n.lrf_index for n in nodes] == sorted(n.lrf_index for n in nodes)
    phis = [n.location.phi for n in nodes]
    assert phis == sorted(phis)  # index 0 is the rightmost beam
    for n in nodes:
        loc = n.location
        assert loc.x == pytest.approx(loc.r * math.cos(loc.phi)) and loc.y == pytest.approx(
            loc.r * math.sin(loc.phi)
        )
        assert abs(loc.phi - (-2.0 + n.lrf_index * 4.0 / 999)) < 0.05


def test_walls_connect_consecutive_nodes_of_one_surface_only() -> None:
    result = perceive(cast(t_junction()), params())
    nodes = result.nodes
    # Right corridor wall, far wall, left corridor wall: three walls, no link across a jump.
    assert result.walls == ((0, 1), (2, 3), (4, 5))
    assert nodes[1].connections == (0,) and nodes[2].connections == (3,)
    for a, b in result.walls:
        assert b in nodes[a].connections and a in nodes[b].connections


def test_corners_three_degrees_off_axis_are_found_where_they_are() -> None:
    tilt = math.radians(3.0)
    nodes = nodes_of(rotate(dead_end(1.0), tilt))
    c, s = math.cos(tilt), math.sin(tilt)
    for x, y in ((1.5, -0.5), (1.5, 0.5)):
        (corner,) = near(nodes, c * x - s * y, s * x + c * y, tol=0.03)
        assert corner.cause is NodeCause.RIGHT_ANGLE and corner.concave


def test_nodes_closer_than_the_overlap_radius_are_one() -> None:
    # A 12 cm thick wall end seen obliquely: a right-angle corner, then 12 cm on, the wall's end.
    walls = [(1.0, -2.0, 1.0, 0.3), (1.0, 0.3, 1.12, 0.3), (1.12, 0.3, 1.12, -2.0), (-1.0, 1.5, 4.0, 1.5)]
    pose = (0.3, 0.6, 0.0)
    corner, end = (1.0 - 0.3, 0.3 - 0.6), (1.12 - 0.3, 0.3 - 0.6)
    both = perceive(cast(walls, pose), params(node_overlap_radius=0.0)).nodes
    assert [n.cause for n in near(both, *corner)] == [NodeCause.RIGHT_ANGLE]
    assert [n.cause for n in near(both, *end)] == [NodeCause.SPIKE]
    merged = perceive(cast(walls, pose), params(node_overlap_radius=0.15)).nodes
    assert [n.cause for n in near(merged, *corner)] == [NodeCause.RIGHT_ANGLE]  # the measured corner wins
    assert near(merged, *end, tol=0.04) == []
    assert len(merged) == len(both) - 1


def test_no_node_is_ever_on_the_robot() -> None:
    ranges = np.full(1000, 1.0)
    ranges[480:520] = 0.05  # something touching the laser, inside PICO's footprint
    for method in METHODS:
        nodes = perceive(scan_of(ranges), params(node_method=method)).nodes
        assert nodes
        assert all(not (abs(n.location.x) <= 0.1 and abs(n.location.y) <= 0.2) for n in nodes)
