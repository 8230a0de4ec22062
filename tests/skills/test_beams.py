"""Beam geometry: per header, and PICO's outline along each beam."""

from __future__ import annotations

import numpy as np
import pytest

from pico.perception.scan import beams_for
from pico.skills.beams import footprint_extent


def test_beam_geometry_is_shared_per_header() -> None:
    a, b = beams_for(-2.0, 4.0 / 999, 1000), beams_for(-2.0, 4.0 / 999, 1000)
    assert a is b and a.n == 1000
    assert a.angles[0] == -2.0 and a.angles[-1] == pytest.approx(2.0)
    assert not a.cos.flags.writeable


def test_the_footprint_extent_is_the_outline_along_each_beam() -> None:
    beams = beams_for(-np.pi / 2, np.pi / 4, 5)  # -90, -45, 0, 45, 90 degrees
    np.testing.assert_allclose(
        footprint_extent(beams, 0.1, 0.2), [0.2, 0.1 * np.sqrt(2), 0.1, 0.1 * np.sqrt(2), 0.2]
    )
