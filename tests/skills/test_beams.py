"""Beam geometry and cleaning the ranges: no return as far, lone wild readings."""

from __future__ import annotations

import numpy as np
import pytest

from pico.skills.beams import beams_for, despeckle, footprint_extent


def test_despeckle_replaces_lone_readings_and_keeps_steps() -> None:
    r = np.array([1.0, 1.0, 5.0, 1.0, 1.0, 2.0, 2.0, 2.0, 0.3, 2.0, 10.0, 10.0, 1.0, 10.0, 10.0])
    np.testing.assert_array_equal(
        despeckle(r), [1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.0, 2.0, 2.0, 10.0, 10.0, 10.0, 10.0, 10.0]
    )
    step = np.array([1.0, 1.0, 1.0, 3.0, 3.0, 3.0])
    np.testing.assert_array_equal(despeckle(step), step)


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
