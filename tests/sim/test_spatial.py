"""The grid index: a query returns every box in the cells it overlaps; ``near`` follows doors."""

from __future__ import annotations

import numpy as np
import pytest

from sim.spatial import GridIndex, RectangleSet


def _square(x: float, y: float, half: float = 0.05) -> list[list[float]]:
    return [[x - half, y - half], [x + half, y - half], [x + half, y + half], [x - half, y + half]]


def test_a_query_finds_every_box_in_the_cells_it_overlaps() -> None:
    rng = np.random.default_rng(4)
    lo = rng.uniform(0.0, 9.0, (200, 2))
    boxes = np.concatenate([lo, lo + rng.uniform(0.0, 1.5, (200, 2))], axis=1)
    index = GridIndex(boxes, cell=1.0)
    for _ in range(50):
        x0, y0 = rng.uniform(-1.0, 10.0, 2)
        x1, y1 = x0 + rng.uniform(0.0, 4.0), y0 + rng.uniform(0.0, 4.0)
        ids = index.query(x0, y0, x1, y1)
        overlapping = np.flatnonzero(
            (boxes[:, 0] <= x1) & (boxes[:, 2] >= x0) & (boxes[:, 1] <= y1) & (boxes[:, 3] >= y0)
        )
        assert set(overlapping.tolist()) <= set(ids.tolist())
        assert np.all(np.diff(ids) > 0)  # sorted, no repeats


def test_near_follows_a_door_opening_and_closing_and_is_read_only() -> None:
    rects = RectangleSet(np.array([_square(0.5, 0.5), _square(1.5, 0.5), _square(5.5, 5.5)]))
    assert rects.near(0.0, 0.0, 2.0, 1.0).tolist() == [0, 1]
    rects.set_enabled(1, False)  # the door opens: the same box no longer holds it
    assert rects.near(0.0, 0.0, 2.0, 1.0).tolist() == [0]
    rects.set_enabled(1, True)
    again = rects.near(0.1, 0.1, 1.9, 0.9)  # the same cells
    assert again.tolist() == [0, 1]
    with pytest.raises(ValueError):
        again[0] = 2
