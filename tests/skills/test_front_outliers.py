"""The front lane under wild readings: a pair of them side by side is not a wall ahead."""

from __future__ import annotations

import dataclasses

import numpy as np

from pico.config import default_config
from pico.skills.params import view_params
from pico.skills.view import corridor_view
from tests.synthetic import ascii_walls, in_cell, scan_from

PARAMS = view_params(default_config())

# A 1 m corridor, open for 6 m ahead of PICO.
CORRIDOR = ascii_walls(
    """
+--+--+--+--+--+--+--+
|                    |
+--+--+--+--+--+--+--+
"""
)


def test_two_wild_readings_side_by_side_ahead_leave_the_front_open() -> None:
    scan = scan_from(CORRIDOR, in_cell(0, 0, 0.0), noise=0.005)
    ahead = int(np.argmin(np.abs(np.arange(scan.ranges.size) * scan.angle_increment + scan.angle_min)))
    clean = corridor_view(scan, 0.0, PARAMS).front
    ranges = scan.ranges.copy()
    ranges[ahead : ahead + 2] = 0.3  # two outliers next to each other survive the 3-beam median
    wild = corridor_view(dataclasses.replace(scan, ranges=ranges), 0.0, PARAMS).front
    assert clean > 5.0
    assert wild > 5.0


def test_a_wall_ahead_still_closes_the_front() -> None:
    walls = [*CORRIDOR, (1.5, 0.0, 1.5, -1.0)]
    assert (
        abs(corridor_view(scan_from(walls, in_cell(0, 0, 0.0), noise=0.005), 0.0, PARAMS).front - 1.0) < 0.03
    )
