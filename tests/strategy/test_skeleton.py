"""The table-driven thinning against Zhang and Suen's rule written out cell by cell."""

from __future__ import annotations

import numpy as np

from pico.mapping.grid import BoolArray
from pico.strategy.skeleton import RING, neighbourhood, thin


def _ring(img: list[list[int]], r: int, c: int) -> list[int]:
    return [img[r + dr][c + dc] for dr, dc in RING]


def _crossings(p: list[int]) -> int:
    return sum(1 for a, b in zip(p, p[1:] + p[:1], strict=True) if a == 0 and b == 1)


def _thin_by_cell(mask: BoolArray) -> BoolArray:
    """The rule as written: each pass decides every cell on the image before the pass."""
    ny, nx = mask.shape
    img = [[0] * (nx + 2)] + [[0, *map(int, row), 0] for row in mask] + [[0] * (nx + 2)]
    changed = True
    while changed:
        changed = False
        for step in (0, 1):
            gone = []
            for r in range(1, ny + 1):
                for c in range(1, nx + 1):
                    p = _ring(img, r, c)
                    n, e, s, w = p[0], p[2], p[4], p[6]
                    side = (
                        (n * e * s == 0 and e * s * w == 0)
                        if step == 0
                        else (n * e * w == 0 and n * s * w == 0)
                    )
                    if img[r][c] and 2 <= sum(p) <= 6 and _crossings(p) == 1 and side:
                        gone.append((r, c))
            for r, c in gone:
                img[r][c] = 0
            changed |= bool(gone)
    return np.array([row[1:-1] for row in img[1:-1]], dtype=bool).reshape(ny, nx)


def _masks(count: int) -> list[BoolArray]:
    rng = np.random.default_rng(7)
    out = []
    for k in range(count):
        ny, nx = (int(v) for v in rng.integers(1, 24, 2))
        noise = rng.random((ny, nx)) < rng.uniform(0.3, 0.95)
        if k % 2:  # blobs and corridors rather than salt: grow the noise's solid parts
            p = np.pad(noise, 1)
            noise = np.all([p[1 + dy : 1 + dy + ny, 1 + dx : 1 + dx + nx] for dy, dx in RING], axis=0)
            noise |= rng.random((ny, nx)) < 0.03
        out.append(noise)
    return out


def test_thinning_matches_the_rule_cell_by_cell() -> None:
    for mask in _masks(150):
        assert np.array_equal(thin(mask), _thin_by_cell(mask)), mask.astype(int)


def test_neighbourhood_counts_and_crossings_match_the_ring() -> None:
    for mask in _masks(40):
        count, crossings = neighbourhood(mask)
        ny, nx = mask.shape
        img = [[0] * (nx + 2)] + [[0, *map(int, row), 0] for row in mask] + [[0] * (nx + 2)]
        want = [[_ring(img, r, c) for c in range(1, nx + 1)] for r in range(1, ny + 1)]
        assert count.tolist() == [[sum(p) for p in row] for row in want]
        assert crossings.tolist() == [[_crossings(p) for p in row] for row in want]
