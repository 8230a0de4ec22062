"""A one-cell-wide skeleton of a free-space mask, and what each skeleton cell is.

Zhang and Suen's parallel thinning, vectorised over the whole mask: each pass
peels the cells that are removable in one direction (north-east, then
south-west), so the skeleton stays centred and 8-connected. A corridor of w
cells needs about w/2 passes.

Whether a cell goes depends only on its 3 x 3 block, so each pass packs the
block into 9 bits per cell (``_pack``: three cells per row, then three rows)
and looks the verdict up in a 512-entry table per direction (``REMOVABLE``),
built once from the rule's own tests; the neighbour counts and crossings of
``neighbourhood`` are looked up the same way. That is nine array operations
a pass where evaluating the tests on the whole array took some sixty, and
only over the mask's bounding box (cells outside it are empty and stay so):
thinning the 78 maps of a gen:7 run took 4.4 ms each, now 1.2 ms
(docs/strategy.md, "Cost").
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

from pico.mapping.grid import BoolArray

U8 = npt.NDArray[np.uint8]
I8 = npt.NDArray[np.int8]
U16 = npt.NDArray[np.uint16]

# The eight neighbours in ring order (N, NE, E, SE, S, SW, W, NW) as (row, column) offsets.
RING = ((-1, 0), (-1, 1), (0, 1), (1, 1), (1, 0), (1, -1), (0, -1), (-1, -1))
# Where each cell of the 3 x 3 block sits in a packed code, in ring order, then the centre:
# bits 0-2 the row above (west to east), 3-5 the cell's own row, 6-8 the row below.
RING_BITS = (1, 2, 5, 8, 7, 6, 3, 0)
CENTRE_BIT = 4


def transitions(p: list[U8]) -> I8:
    """Empty-to-set steps around the ring: 1 on a line, 2 along it, 3 or more where lines meet."""
    total = np.zeros(p[0].shape, dtype=np.int8)
    for a, b in zip(p, p[1:] + p[:1], strict=True):
        total += ((a == 0) & (b == 1)).astype(np.int8)
    return total


def _tables() -> tuple[npt.NDArray[np.bool_], I8, I8]:
    """Per packed 3 x 3 block: whether its centre goes in pass 0 and in pass 1 (2, 512), and the
    centre's neighbour count and crossings (512,)."""
    code = np.arange(512)
    ring = [((code >> b) & 1).astype(np.uint8) for b in RING_BITS]
    count = sum((q.astype(np.int8) for q in ring), np.zeros(512, dtype=np.int8))
    crossings = transitions(ring)
    n, _, e, _, s, _, w, _ = ring
    # Pass 0 keeps the last cell of a north-east border, pass 1 of a south-west one.
    sides = (((n & e & s) == 0) & ((e & s & w) == 0), ((n & e & w) == 0) & ((n & s & w) == 0))
    centre = ((code >> CENTRE_BIT) & 1) == 1
    removable = np.stack([centre & (count >= 2) & (count <= 6) & (crossings == 1) & side for side in sides])
    for table in (removable, count, crossings):
        table.flags.writeable = False
    return removable, count, crossings


REMOVABLE, COUNT, CROSSINGS = _tables()


def _pack(padded: U16, out: U16, row: U16, spare: U16) -> None:
    """Each inner cell's 3 x 3 block of ``padded`` (0/1, one cell of border) as 9 bits, into ``out``;
    ``row`` ((ny + 2, nx)) and ``spare`` ((ny, nx)) are scratch."""
    np.left_shift(padded[:, 2:], 2, out=row)
    row |= padded[:, :-2]
    row |= padded[:, 1:-1] << 1
    np.left_shift(row[1:-1], 3, out=out)
    out |= row[:-2]
    np.left_shift(row[2:], 6, out=spare)
    out |= spare


def thin(mask: BoolArray) -> BoolArray:
    """The skeleton of ``mask``: every 8-connected part of it thinned to one-cell-wide lines."""
    out: BoolArray = np.zeros(mask.shape, dtype=bool)
    rows, cols = np.flatnonzero(mask.any(axis=1)), np.flatnonzero(mask.any(axis=0))
    if rows.size == 0:
        return out
    box = (slice(rows[0], rows[-1] + 1), slice(cols[0], cols[-1] + 1))
    img = np.pad(mask[box], 1).astype(np.uint16)
    inner = img[1:-1, 1:-1]
    code, spare = np.empty(inner.shape, dtype=np.uint16), np.empty(inner.shape, dtype=np.uint16)
    row = np.empty((img.shape[0], inner.shape[1]), dtype=np.uint16)
    changed = True
    while changed:
        changed = False
        for step in (0, 1):
            _pack(img, code, row, spare)
            remove = np.take(REMOVABLE[step], code)
            if remove.any():
                inner[remove] = 0
                changed = True
    out[box] = inner != 0
    return out


def neighbourhood(skeleton: BoolArray) -> tuple[I8, I8]:
    """Per cell: how many of its eight neighbours are skeleton cells, and the ring's transitions."""
    ny, nx = skeleton.shape
    code, spare = np.empty((ny, nx), dtype=np.uint16), np.empty((ny, nx), dtype=np.uint16)
    _pack(np.pad(skeleton, 1).astype(np.uint16), code, np.empty((ny + 2, nx), dtype=np.uint16), spare)
    count: I8 = np.take(COUNT, code)
    crossings: I8 = np.take(CROSSINGS, code)
    return count, crossings
