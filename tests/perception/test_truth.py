"""The perception benchmark's ground truth, on a world small enough to know by heart."""

from __future__ import annotations

import numpy as np
import pytest

from benchmarks.perception_truth import Geometry, find_corners, find_dead_ends
from pico.maze import Door, Finish, FinishKind, World
from pico.types import Pose2D

T = 0.05  # wall thickness


def u_shape(width: float, depth: float, door: bool) -> World:
    """A dead end opening towards -x: end wall (or a door) at x = depth, side walls along x.

    The side walls run on past the end wall's outer face, so the corners are closed.
    """
    h = 0.5 * width + 0.5 * T  # side walls' centre lines
    walls = [
        (-0.5 * T, -h, depth + T, -h, T),
        (-0.5 * T, h, depth + T, h, T),
    ]
    doors: tuple[Door, ...] = ()
    end = (depth + 0.5 * T, -h, depth + 0.5 * T, h, T)
    if door:
        doors = (Door(*end),)
    else:
        walls.append(end)
    return World("u", np.array(walls), doors, Pose2D(), Finish(FinishKind.OUTSIDE_BBOX))


@pytest.mark.parametrize("door", [False, True])
def test_a_dead_end_has_two_inside_corners_and_is_found(door: bool) -> None:
    world = u_shape(1.0, 0.8, door)
    geom = Geometry.of(world)
    corners = find_corners(geom)
    inside = corners.xy[corners.concave]
    assert sorted(map(tuple, np.round(inside, 3))) == [(0.8, -0.5), (0.8, 0.5)]
    # The wall ends: each of the two walls' open ends has two outer corners.
    assert int((~corners.concave).sum()) == 6  # 4 at the mouth, 2 behind the end wall
    (dead_end,) = find_dead_ends(geom, corners, world)
    assert dead_end.width == pytest.approx(1.0, abs=0.01)
    assert dead_end.depth == pytest.approx(0.8, abs=0.03)
    assert dead_end.inward @ np.array([-1.0, 0.0]) > 0.99
    assert dead_end.door_shaped and not dead_end.borderline
    assert (dead_end.door is not None) is door


def test_dead_ends_outside_the_rules_are_borderline_or_neither() -> None:
    def shape(width: float, depth: float) -> tuple[bool, bool]:
        world = u_shape(width, depth, False)
        geom = Geometry.of(world)
        (d,) = find_dead_ends(geom, find_corners(geom), world)
        return d.door_shaped, d.borderline

    assert shape(1.55, 0.8) == (False, True)  # a little too wide
    assert shape(1.0, 0.25) == (False, True)  # side walls a little short
    assert shape(2.0, 0.8) == (False, False)
    assert shape(1.45, 0.35) == (True, False)


def test_visibility_is_blocked_by_walls() -> None:
    geom = Geometry.of(u_shape(1.0, 0.8, False))
    origin = np.array([0.4, 0.0])
    targets = np.array([[0.4, 0.45], [0.4, 0.6], [1.2, 0.0], [-1.0, 0.0]])
    assert geom.visible(origin, targets, 5.0).tolist() == [True, False, False, True]
