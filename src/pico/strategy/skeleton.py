"""A one-cell-wide skeleton of a free-space mask, and what each skeleton cell is.

Zhang and Suen's parallel thinning, vectorised over the whole mask: each pass
peels the cells that are removable in one direction (north-east, then
south-west), so the skeleton stays centred and 8-connected. A pass costs a few
dozen whole-array operations; a corridor of w cells needs about w/2 passes.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pico.mapping.grid import BoolArray

U8 = npt.NDArray[np.uint8]
I8 = npt.NDArray[np.int8]

# The eight neighbours in ring order (N, NE, E, SE, S, SW, W, NW) as (row, column) offsets.
RING = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))


def _ring(padded: U8) -> list[U8]:
    ny, nx = padded.shape[0] - 2, padded.shape[1] - 2
    return [padded[1 + dy : 1 + dy + ny, 1 + dx : 1 + dx + nx] for dy, dx in RING]


def thin(mask: BoolArray) -> BoolArray:
    """The skeleton of ``mask``: every 8-connected part of it thinned to one-cell-wide lines."""
    img = np.pad(mask, 1).astype(np.uint8)
    inner = img[1:-1, 1:-1]
    while True:
        changed = False
        for step in (0, 1):
            p = _ring(img)
            count = sum(q.astype(np.int8) for q in p)
            n, _, e, _, s, _, w, _ = p
            # Step 0 keeps the last cell of a north-east border, step 1 of a south-west one.
            first = ((n & e & s) == 0) & ((e & s & w) == 0)
            side = first if step == 0 else ((n & e & w) == 0) & ((n & s & w) == 0)
            remove = (inner == 1) & (count >= 2) & (count <= 6) & (transitions(p) == 1) & side
            if remove.any():
                inner[remove] = 0
                changed = True
        if not changed:
            out: BoolArray = inner.astype(bool)
            return out


def transitions(p: list[U8]) -> I8:
    """Empty-to-set steps around the ring: 1 on a line, 2 along it, 3 or more where lines meet."""
    total = np.zeros(p[0].shape, dtype=np.int8)
    for a, b in zip(p, p[1:] + p[:1], strict=True):
        total += ((a == 0) & (b == 1)).astype(np.int8)
    return total


def neighbourhood(skeleton: BoolArray) -> tuple[I8, I8]:
    """Per cell: how many of its eight neighbours are skeleton cells, and the ring's transitions."""
    p = _ring(np.pad(skeleton, 1).astype(np.uint8))
    count: I8 = sum((q.astype(np.int8) for q in p), np.zeros(skeleton.shape, dtype=np.int8))
    return count, transitions(p)
