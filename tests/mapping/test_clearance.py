"""The grid's clearance transform against the distance to every blocked cell, and its kept result."""

from __future__ import annotations

import math

import numpy as np

from pico.mapping.clearance import cell_distance
from pico.mapping.grid import BoolArray
from pico.types import FloatArray


def _by_every_cell(blocked: BoolArray, resolution: float, reach: float) -> FloatArray:
    """The nearest blocked cell's centre found by looking at all of them, capped at the reach."""
    rows, cols = np.nonzero(blocked)
    out = np.full(blocked.shape, reach)
    for (r, c), _ in np.ndenumerate(blocked):
        if rows.size:
            d = math.sqrt(int(((rows - r) ** 2 + (cols - c) ** 2).min())) * resolution
            out[r, c] = min(d, reach)
    return out


def _cases(count: int) -> list[tuple[BoolArray, float, float]]:
    rng = np.random.default_rng(11)
    out = []
    for _ in range(count):
        ny, nx = (int(v) for v in rng.integers(1, 30, 2))
        blocked = rng.random((ny, nx)) < rng.uniform(0.0, 0.2)
        out.append((blocked, float(rng.choice([0.025, 0.05])), float(rng.uniform(0.02, 1.0))))
    return out


def test_the_transform_is_the_distance_to_the_nearest_blocked_cell() -> None:
    for blocked, res, reach in _cases(120):
        assert np.array_equal(cell_distance(blocked, res, reach), _by_every_cell(blocked, res, reach))


def test_another_reach_of_the_same_grid_is_what_it_would_be_afresh() -> None:
    for blocked, res, reach in _cases(60):
        cell_distance(blocked, res, reach)  # kept
        shorter = 0.6 * reach
        assert np.array_equal(cell_distance(blocked, res, shorter), _by_every_cell(blocked, res, shorter))
        longer = 1.5 * reach  # not made from a shorter one
        assert np.array_equal(cell_distance(blocked, res, longer), _by_every_cell(blocked, res, longer))
        other = blocked.copy()
        other.flat[0] = not other.flat[0]  # another grid of the same shape is not taken for it
        assert np.array_equal(cell_distance(other, res, shorter), _by_every_cell(other, res, shorter))


def test_the_result_is_the_callers_to_change() -> None:
    blocked = np.zeros((4, 5), dtype=bool)
    blocked[2, 3] = True
    for _ in range(2):  # made afresh, then the kept one
        got = cell_distance(blocked, 0.05, 0.3)
        assert got[0, 0] == math.sqrt(13) * 0.05
        got[:] = -1.0
