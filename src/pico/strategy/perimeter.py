"""Where on the outer boundary the exit may still be: the stretches of it not seen walled, and how far.

The exit is an opening in the maze's outer boundary. The walls' bounding box
stands for that boundary (docs/strategy.md, "open40"): each cell along its
four edges is *walled* when a wall cell lies within ``band`` cells inward of
it, and *open* otherwise: either the wall there was never seen, or it is not
there. Runs of open cells shorter than ``gap`` are dropped: a cell or two
missing along a wall seen edge-on is the grid's sparseness, not an opening
PICO could pass. ``straight_distance`` gives, for points in the map frame, the
straight-line distance to the nearest open cell: a frontier by a stretch of
boundary already seen walled leads to the exit only the long way round.

``reach_field`` measures that distance through the map instead, as a wave from
the open cells over coarse cells that hold no wall cell: unseen cells are
passable (a way may run there), mapped walls are not. A frontier behind a
wall seen whole from the boundary's open stretch is as far as the way round
it (the freespace assumption of planning in the unknown).

The band allows for walls only roughly axis aligned: an 8 m outer wall
turned by 3 degrees leaves the box's edge by 0.4 m at its far end. Pure
numpy: no IO, no clock.
"""

from __future__ import annotations

import numpy as np

from pico.mapping.grid import BoolArray
from pico.strategy.pockets import Box
from pico.types import FloatArray


def open_edges(wall: BoolArray, box: Box, band: int, gap: int) -> FloatArray:
    """The open cells along the edges of ``box`` (cells: rows, then columns, ends exclusive) of the
    ``wall`` mask, as (K, 2) (row, column) positions on the edge lines (fractional: an edge runs
    along the cells' outer sides)."""
    r0, r1, c0, c1 = box
    if r1 - r0 < 1 or c1 - c0 < 1:
        return np.zeros((0, 2))
    inner = wall[r0:r1, c0:c1]
    depth_r, depth_c = min(band, r1 - r0), min(band, c1 - c0)
    cols = np.arange(c0, c1) + 0.5
    rows = np.arange(r0, r1) + 0.5
    pieces = []
    for walled, fixed, along, by_row in (
        (inner[:depth_r].any(axis=0), r0, cols, True),  # the low-y edge
        (inner[-depth_r:].any(axis=0), r1, cols, True),  # the high-y edge
        (inner[:, :depth_c].any(axis=1), c0, rows, False),  # the low-x edge
        (inner[:, -depth_c:].any(axis=1), c1, rows, False),  # the high-x edge
    ):
        keep = long_runs(np.logical_not(np.asarray(walled, dtype=np.bool_)), gap)
        at = along[keep]
        line = np.full(at.size, float(fixed))
        pieces.append(np.column_stack((line, at) if by_row else (at, line)))
    return np.vstack(pieces)


def long_runs(mask: BoolArray, length: int) -> BoolArray:
    """``mask`` with its runs of True shorter than ``length`` cleared."""
    if length <= 1 or not mask.any():
        return mask.copy()
    padded = np.concatenate(([False], mask, [False]))
    change = np.flatnonzero(padded[1:] != padded[:-1])
    starts, ends = change[::2], change[1::2]
    out = np.zeros_like(mask)
    for s, e in zip(starts[ends - starts >= length], ends[ends - starts >= length], strict=True):
        out[s:e] = True
    return out


def straight_distance(points: FloatArray, edges: FloatArray) -> FloatArray:
    """For each (x, y) of ``points``, the distance to the nearest of ``edges`` (same frame); inf
    when there is none."""
    if len(edges) == 0:
        return np.full(len(points), np.inf)
    if len(points) == 0:
        return np.zeros(0)
    d = np.hypot(points[:, None, 0] - edges[None, :, 0], points[:, None, 1] - edges[None, :, 1])
    return np.asarray(d.min(axis=1), dtype=np.float64)


def reach_field(wall: BoolArray, box: Box, edges: FloatArray, coarse: int) -> FloatArray:
    """The steps (in coarse cells of ``coarse`` x ``coarse`` grid cells) from each coarse
    cell of ``box`` to the nearest cell holding one of ``edges`` ((row, column) grid positions, as
    ``open_edges`` gives), never through a coarse cell that holds a wall cell; inf where no way
    leads. Coarse cell (i, j) covers grid rows r0 + i * coarse onwards and columns c0 + j * coarse.
    The wave grows 8-connected on odd steps and 4-connected on even ones: a step a cell straight on,
    three steps for two cells diagonally (within 6% of the straight line's length; 8-connected
    alone counted a diagonal as short as a side)."""
    r0, r1, c0, c1 = box
    rows, cols = -(-(r1 - r0) // coarse), -(-(c1 - c0) // coarse)
    padded = np.zeros((rows * coarse, cols * coarse), dtype=np.bool_)
    padded[: r1 - r0, : c1 - c0] = wall[r0:r1, c0:c1]
    blocked = padded.reshape(rows, coarse, cols, coarse).any(axis=(1, 3))
    steps = np.full((rows, cols), np.inf)
    if rows == 0 or cols == 0 or len(edges) == 0:
        return steps
    i = np.clip(((edges[:, 0] - r0) // coarse).astype(np.intp), 0, rows - 1)
    j = np.clip(((edges[:, 1] - c0) // coarse).astype(np.intp), 0, cols - 1)
    front = np.zeros((rows, cols), dtype=np.bool_)
    front[i, j] = True
    front &= ~blocked
    reached = front.copy()
    steps[front] = 0.0
    step = 0
    while front.any():
        step += 1
        grown = _dilated(front, diagonal=step % 2 == 1) & ~blocked & ~reached
        steps[grown] = step
        reached |= grown
        front = grown
    return steps


def _dilated(mask: BoolArray, *, diagonal: bool) -> BoolArray:
    """``mask`` grown by one cell in the 8 directions (``diagonal``) or the 4 (nothing enters from
    past the edges)."""
    tall = mask.copy()
    tall[1:] |= mask[:-1]
    tall[:-1] |= mask[1:]
    source = tall if diagonal else mask
    out = tall.copy()
    out[:, 1:] |= source[:, :-1]
    out[:, :-1] |= source[:, 1:]
    return out
