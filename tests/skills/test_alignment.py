"""The seed's angle correction and the torsional spring."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.perception.scan import Beams
from pico.skills.alignment import nearest_right_wall_error, torsion_rate
from pico.types import FloatArray, LaserScan, Pose2D
from tests.perception.scenes import cleaned
from tests.synthetic import scan_from


def returns_of(scan: LaserScan) -> tuple[FloatArray, Beams]:
    c = cleaned(scan)
    return np.where(c.valid, c.ranges, np.inf), c.beams


@pytest.mark.parametrize("turned_deg", [-20.0, -5.0, 0.0, 3.0, 15.0])
def test_the_nearest_right_return_says_how_far_pico_is_turned(turned_deg: float) -> None:
    scan = scan_from([(-5.0, -0.5, 5.0, -0.5)], Pose2D(0.0, 0.0, math.radians(turned_deg)))
    correction = nearest_right_wall_error(*returns_of(scan))
    assert correction is not None
    # Turned counter-clockwise by d, PICO must turn back by -d (within a beam).
    assert correction == pytest.approx(-math.radians(turned_deg), abs=4.0 / 999)


def test_no_right_wall_no_correction() -> None:
    scan = scan_from([(-5.0, 0.5, 5.0, 0.5)], Pose2D())  # a wall on the left only
    assert nearest_right_wall_error(*returns_of(scan)) is None
    empty = LaserScan(0.01, 10.0, -2.0, 2.0, 4.0 / 999, np.zeros(1000, dtype=np.float32), 0.0)
    assert nearest_right_wall_error(*returns_of(empty)) is None


def test_the_spring_turns_the_right_way_within_the_limit() -> None:
    assert torsion_rate(0.1, 3.0, 1.2) == pytest.approx(0.3)
    assert torsion_rate(-0.1, 3.0, 1.2) == pytest.approx(-0.3)
    assert torsion_rate(2.0, 3.0, 1.2) == 1.2
    assert torsion_rate(-2.0, 3.0, 1.2) == -1.2
