"""The dominant wall direction and snapping to it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.perception.direction import dominant_direction, snap
from pico.perception.pipeline import perceive
from tests.perception.scenes import cast, dead_end, params, rotate


@pytest.mark.parametrize("tilt_deg", [-30.0, -3.0, 0.0, 3.0, 44.0])
def test_the_dominant_direction_is_the_maze_axes_modulo_90_degrees(tilt_deg: float) -> None:
    scan = cast(rotate(dead_end(1.0), math.radians(tilt_deg)), noise=0.01, rng=np.random.default_rng(0))
    dominant = perceive(scan, params()).dominant_direction
    assert dominant is not None
    off = (dominant - math.radians(tilt_deg) + math.pi / 4) % (math.pi / 2) - math.pi / 4
    assert abs(math.degrees(off)) < 0.5


def test_clutter_does_not_move_the_dominant_direction() -> None:
    walls = [0.0, 90.0, 180.0, 1.0, -1.0, 37.0, 61.0]
    lengths = [3.0, 2.0, 2.0, 1.0, 1.0, 0.8, 0.8]
    dominant = dominant_direction([math.radians(a) for a in walls], lengths, 8.0)
    assert dominant is not None and abs(math.degrees(dominant)) < 0.1


def test_no_segments_no_direction() -> None:
    assert dominant_direction([], [], 8.0) is None
    assert dominant_direction([0.3], [0.0], 8.0) is None


def test_snap_moves_angles_near_an_axis_onto_it() -> None:
    d = math.radians(3.0)
    assert snap(math.radians(95.0), d, 8.0) == pytest.approx(math.radians(93.0))
    assert snap(math.radians(-178.0), d, 8.0) == pytest.approx(math.radians(-177.0))
    assert snap(math.radians(30.0), d, 8.0) is None
    assert snap(0.1, None, 8.0) is None
