"""Sealed pockets: the unseen cells that can no longer hold a way out.

The exit is an opening in the maze's outer boundary, so a way out of an
unseen region runs through unseen cells to the outside. A region of unseen
cells ringed all round by seen ones (walls, and free cells PICO already
knows) holds no exit of its own: a frontier into it can only show a dead
end. The corners a dead end's walls shadow from the laser are such pockets,
and so is a branch whose outer walls PICO has seen from the corridors round
it. The regions still open are the unseen cells joined, through unseen
cells, to the grid's edge (past it nothing was ever seen) or to a cell
outside the walls' bounding box (the outside, or a part of the maze not yet
seen). The join is 4-connected, so a wall drawn as a diagonal staircase of
cells still seals; a wall with a hole in it does not, which only keeps a
frontier that sealing would drop.

Pure numpy: the unseen cells' row runs are the nodes, the column overlaps
between runs the links, and the components are found by hooking each link's
larger root under its smaller one, then pointing every run at its root's root until none change
(a few rounds on a maze's grid).
"""

from __future__ import annotations

import numpy as np

from pico.mapping.grid import BoolArray, IntArray

Box = tuple[int, int, int, int]  # (first row, last row + 1, first column, last column + 1) of cells


def open_unseen(unseen: BoolArray, inside: Box) -> BoolArray:
    """The ``unseen`` cells joined through unseen cells (4-connected) to the grid's edge or to a
    cell outside ``inside``."""
    ny, nx = unseen.shape
    if unseen.size == 0 or not unseen.any():
        return np.zeros_like(unseen)
    run, parent = _run_components(unseen)
    r0, r1, c0, c1 = inside
    out = np.ones_like(unseen)
    out[max(r0, 1) : min(r1, ny - 1), max(c0, 1) : min(c1, nx - 1)] = False  # the edge stays out
    seeds = unseen & out
    reached = np.zeros(parent.size, dtype=np.bool_)
    reached[parent[run[seeds.ravel()]]] = True
    flat = unseen.ravel()
    result = np.zeros(unseen.size, dtype=np.bool_)
    result[flat] = reached[parent[run[flat]]]
    return result.reshape(unseen.shape)


def _run_components(mask: BoolArray) -> tuple[IntArray, IntArray]:
    """(each cell's row run, each run's component root): runs index ``parent``; off-mask cells'
    run numbers are meaningless."""
    ny, nx = mask.shape
    starts = mask.copy()
    starts[:, 1:] &= ~mask[:, :-1]
    run = np.cumsum(starts.ravel()) - 1
    parent = np.arange(int(starts.sum()), dtype=np.int64)
    if ny < 2:
        return run, parent
    linked = mask[:-1] & mask[1:]
    first = linked.copy()
    first[:, 1:] &= ~linked[:, :-1]  # one link per overlap of two runs: where it begins
    cells = np.flatnonzero(first.ravel())
    a, b = run[cells], run[cells + nx]
    while True:
        pa, pb = parent[a], parent[b]
        lo, hi = np.minimum(pa, pb), np.maximum(pa, pb)
        apart = lo != hi
        if not apart.any():
            return run, parent
        np.minimum.at(parent, hi[apart], lo[apart])  # each root hooked under its smallest neighbour
        while True:
            up = parent[parent]
            if np.array_equal(up, parent):
                break
            parent = up
