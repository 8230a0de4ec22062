"""The distance transform updated near the changed cells is the transform made afresh."""

from __future__ import annotations

import numpy as np

from pico.mapping.transform import TransformMemo, far_value, nearest_walls


def brute(wall: np.ndarray, k: int) -> np.ndarray:
    """The squared distance to the nearest wall within k along both axes, by definition; far_value(k)
    where there is none."""
    ny, nx = wall.shape
    out = np.full(wall.shape, far_value(k), dtype=np.int64)
    wy, wx = np.nonzero(wall)
    for y in range(ny):
        for x in range(nx):
            near = (np.abs(wy - y) <= k) & (np.abs(wx - x) <= k)
            if near.any():
                out[y, x] = min(out[y, x], int(((wy[near] - y) ** 2 + (wx[near] - x) ** 2).min()))
    return out


def test_the_transform_is_the_nearest_wall_within_reach() -> None:
    rng = np.random.default_rng(3)
    wall = rng.random((23, 31)) < 0.03
    squared, at = nearest_walls(wall, 4)
    want = brute(wall, 4)
    assert np.array_equal(squared, want)
    found = want < far_value(4)
    ay, ax = np.divmod(at[found], wall.shape[1])
    yy, xx = np.nonzero(found)
    assert wall[ay, ax].all() and np.array_equal((ay - yy) ** 2 + (ax - xx) ** 2, squared[found])


def test_random_edits_updated_near_the_changes_give_the_fresh_transform_to_the_bit() -> None:
    """Cells turned wall and free a few at a time, in clusters and strewn, at the grid's edges
    too: after each edit the memo's update equals the transform made afresh, the nearest
    cell's index too (ties broken alike); and once many at a time (the whole pass again)."""
    rng = np.random.default_rng(7)
    shape = (47, 57)
    wall = rng.random(shape) < 0.05
    memo = TransformMemo()
    nearest_walls(wall, 6, memo)
    for step in range(40):
        wall = wall.copy()
        if step == 20:  # a loaded map or a door cleared: too many changes for windows
            wall = rng.random(shape) < 0.05
        elif step % 3 == 0:  # a short wall appears or fades where the robot looks
            y, x = rng.integers(0, shape[0]), rng.integers(0, shape[1] - 5)
            wall[y, x : x + 5] = not wall[y, x]
        else:
            for _ in range(int(rng.integers(1, 4))):
                y, x = rng.integers(0, shape[0]), rng.integers(0, shape[1])
                wall[y, x] = ~wall[y, x]
        before = memo.squared.copy(), memo.at.copy()
        kept = nearest_walls(wall, 6, memo)
        fresh = nearest_walls(wall, 6)
        assert np.array_equal(kept[0], fresh[0]) and np.array_equal(kept[1], fresh[1]), step
        # The memo names every cell that moved (the distance field redoes only those).
        moved = np.flatnonzero((kept[0] != before[0]) | (kept[1] != before[1]))
        assert memo.redone is None or np.isin(moved, memo.redone).all(), step


def test_a_long_reach_gives_the_nearest_wall_too() -> None:
    """The config allows 2 m of reach at 1 cm cells (k = 200): at k = 104 the passes' 32-bit keys
    wrapped negative (a wall everywhere) and from k = 127 the "no wall" key overflowed."""
    for k in (104, 130):
        wall = np.zeros((3, k + 30), dtype=bool)
        wall[1, 0] = wall[0, k + 20] = True
        squared, at = nearest_walls(wall, k)
        assert squared.dtype == np.int32 and np.array_equal(squared, brute(wall, k)), k
        found = squared < far_value(k)
        assert wall.reshape(-1)[at[found]].all(), k
