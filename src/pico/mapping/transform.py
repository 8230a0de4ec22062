"""The distance field's transform: per cell, the nearest wall cell within ``k`` cells along both
axes, as a squared distance in cells and that cell's flat index; made afresh, or updated
only around the cells whose wall state changed since the last one (the same bits either way).

The transform is separable and brute force: per row the nearest wall within ``k`` (the
candidates at d = 1, -1, 2, -2, ... taken only when strictly nearer, so ties go to the first),
then per column the best row the same way. A cell's result depends only on the walls within
``k`` of it, in that fixed order, so recomputing it inside any window that holds those cells
gives what the whole grid gives. One grid update (5 Hz) turns a few cells wall or free, near
the robot and at the far walls it sees; the update recomputes only the cells within ``k`` of
such a cell, in one stack of windows, instead of the whole grid (docs/mapping.md).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.mapping.grid import BoolArray, IntArray

IntArray32 = npt.NDArray[np.int32]
REDO_SHARE = 2  # windows over half the grid's cells cost more than one pass over all of it


@dataclass(slots=True)
class TransformMemo:
    """The last transform and the wall mask it was made of, for the next update."""

    wall: BoolArray = dataclasses.field(default_factory=lambda: np.zeros((0, 0), dtype=bool))
    squared: IntArray32 = dataclasses.field(default_factory=lambda: np.zeros((0, 0), dtype=np.int32))
    at: IntArray32 = dataclasses.field(default_factory=lambda: np.zeros((0, 0), dtype=np.int32))
    k: int = -1
    # The flat indices of the cells the last call computed again (repeats where windows
    # overlap; none when no cell changed), None when it made the whole transform: the cells
    # outside hold what they held, so a caller need redo only these (the distance field).
    redone: IntArray | None = None


def far_value(k: int) -> np.int32:
    """The squared distance of "no wall within reach": more than any candidate's."""
    return np.int32(2 * (k + 1) ** 2)


def nearest_walls(
    wall: BoolArray, k: int, memo: TransformMemo | None = None
) -> tuple[IntArray32, IntArray32]:
    """Per cell, the squared distance (cells) to the nearest wall cell within ``k`` along both axes
    (``far_value(k)`` or more where none) and its flat index; with ``memo`` of a grid of the same
    shape, only the tiles near a changed cell are computed again. The returned arrays are the
    memo's: read them, do not write them."""
    redone: IntArray | None = None
    if memo is None or memo.wall.shape != wall.shape or memo.k != k:
        squared, at = _transform(wall, np.arange(wall.size, dtype=np.int32).reshape(wall.shape), k)
    else:
        squared, at = memo.squared, memo.at
        changed = wall != memo.wall
        redone = _update(wall, changed, k, squared, at) if changed.any() else np.zeros(0, dtype=np.intp)
    if memo is not None:
        memo.wall, memo.squared, memo.at, memo.k, memo.redone = wall, squared, at, k, redone
    return squared, at


def _transform(wall: BoolArray, flat: IntArray32, k: int) -> tuple[IntArray32, IntArray32]:
    """The transform of the grid ``wall`` (``flat``: its cells' flat indices)."""
    ny, nx = wall.shape[-2:]
    base = _keys(wall, k)
    along = base.copy()
    for d in range(1, min(k, nx - 1) + 1):
        west, east = _candidates(d, k, 0)
        np.minimum(along[..., d:], base[..., :-d] + west, out=along[..., d:])
        np.minimum(along[..., :-d], base[..., d:] + east, out=along[..., :-d])
    best = along.copy()
    for d in range(1, min(k, ny - 1) + 1):
        south, north = _candidates(d, k, 1)
        np.minimum(best[..., d:, :], along[..., :-d, :] + south, out=best[..., d:, :])
        np.minimum(best[..., :-d, :], along[..., d:, :] + north, out=best[..., :-d, :])
    return _decoded(best, flat, k, nx)


def _core_transform(wall: BoolArray, flat: IntArray32, k: int, width: int) -> tuple[IntArray32, IntArray32]:
    """``_transform`` of a stack of (4k + 1)-square windows, on their central (2k + 1) squares
    alone (``flat``: those squares' cells' flat indices in a grid ``width`` wide): each core cell takes the same
    candidates in the same order as in ``_transform`` (all within the window), while the row
    pass runs on the core's columns only and the column pass on the core only, a third of
    the cells of both passes over whole windows."""
    core = slice(k, 3 * k + 1)
    base = _keys(wall, k)
    along = base[..., :, core].copy()  # all rows, the core's columns
    for d in range(1, k + 1):
        west, east = _candidates(d, k, 0)
        np.minimum(along, base[..., :, k - d : 3 * k + 1 - d] + west, out=along)
        np.minimum(along, base[..., :, k + d : 3 * k + 1 + d] + east, out=along)
    best = along[..., core, :].copy()
    for d in range(1, k + 1):
        south, north = _candidates(d, k, 1)
        np.minimum(best, along[..., k - d : 3 * k + 1 - d, :] + south, out=best)
        np.minimum(best, along[..., k + d : 3 * k + 1 + d, :] + north, out=best)
    return _decoded(best, flat, k, width)


# How the passes pick, as one integer minimum per candidate. Each pass takes a candidate only
# when strictly nearer, trying the offsets in the order 0, -1, +1, -2, +2, ..., k: of the
# nearest, the first. A candidate's key is its squared distance, then the rank of its row
# offset in that order (set by the column pass), then of its column offset (the row pass),
# as bit fields: the least key is the pass's pick, ties going to the lower rank as to the
# first tried. The row's pick carries its column rank into the column pass, where it never
# decides (one candidate per row offset). The key names the cell: no index rides along.


def _rank_bits(k: int) -> int:
    """The bits of a rank's field: ranks run 0..2k."""
    return (2 * k).bit_length()


def _key_type(k: int) -> type[np.signedinteger]:
    """The keys' integer type: 32 bits while the largest key a pass makes (no wall, plus the
    farthest offset, plus both rank fields) fits, as at any reach of a few dozen cells; else 64.
    At k = 104 (1.04 m at 1 cm cells, within the config's bounds) a 32-bit key wrapped negative
    and the field read walls everywhere; from k = 127 the "no wall" key did not fit at all."""
    bits = _rank_bits(k)
    largest = (int(far_value(k)) + k * k + 1) << 2 * bits
    return np.int32 if largest <= np.iinfo(np.int32).max else np.int64


def _keys(wall: BoolArray, k: int) -> IntArray32:
    """Each cell as its own candidate: a wall at distance 0, else "no wall" (``far_value``), rank 0."""
    kind = _key_type(k)
    far = kind(int(far_value(k)) << 2 * _rank_bits(k))
    keys: IntArray32 = np.where(wall, kind(0), far).astype(kind)
    return keys


def _candidates(d: int, k: int, field: int) -> tuple[np.signedinteger, np.signedinteger]:
    """What the offsets -d and +d add to a key: d^2 to the distance and their ranks (2d - 1,
    2d) to the rank field of the pass (0: the column offset's, 1: the row offset's)."""
    bits, kind = _rank_bits(k), _key_type(k)
    dist = d * d << 2 * bits
    return kind(dist + ((2 * d - 1) << field * bits)), kind(dist + (2 * d << field * bits))


def _decoded(keys: IntArray32, flat: IntArray32, k: int, width: int) -> tuple[IntArray32, IntArray32]:
    """The squared distance and the nearest cell's flat index (``flat``: the cells', in a grid
    ``width`` wide) of each cell's least key."""
    bits = _rank_bits(k)
    mask = keys.dtype.type((1 << bits) - 1)
    offset = _rank_offsets(k)
    at = flat + offset.take(keys & mask)
    at += offset.take((keys >> bits) & mask) * np.int32(width)
    # Squared distances fit 32 bits at any reach (at most far_value); 64-bit keys are cast back.
    squared: IntArray32 = (keys >> 2 * bits).astype(np.int32, copy=False)
    return squared, at


def _rank_offsets(k: int) -> IntArray32:
    """The offset of each rank in the order 0, -1, +1, -2, +2, ..."""
    rank = np.arange(2 * k + 1)
    return np.asarray(np.where(rank % 2 == 1, -(rank + 1) // 2, rank // 2), dtype=np.int32)


def _update(
    wall: BoolArray, changed: BoolArray, k: int, squared: IntArray32, at: IntArray32
) -> IntArray | None:
    """Recompute, in place, the cells within ``k`` of a changed cell: per changed cell a window
    of ``4k + 1`` cells (its reach and theirs), all windows in one stack; cells past the grid's
    edge are no walls, as none are there in a full pass. Many changes at once: all afresh.
    The flat indices of the cells written, None for all."""
    ny, nx = wall.shape
    # Row-major, as np.nonzero gives them; its 2-D form costs 100 us on this grid, this 8.
    ys, xs = np.divmod(np.flatnonzero(changed), nx)
    side = 4 * k + 1
    if ys.size * side * side * REDO_SHARE > wall.size:
        squared[...], at[...] = _transform(wall, np.arange(wall.size, dtype=np.int32).reshape(wall.shape), k)
        return None
    # Each window read off the grid bordered by 2k cells of no wall (cells past the grid's edge
    # are none in a full pass either): a view's windows gathered at once, no clipping nor mask.
    border = 2 * k
    bordered = np.zeros((ny + 2 * border, nx + 2 * border), dtype=np.bool_)
    bordered[border : border + ny, border : border + nx] = wall
    windows = np.lib.stride_tricks.sliding_window_view(bordered, (side, side))[ys, xs]
    # The cells within k of the changed one, each from the walls within k of it, all in the window.
    off = np.arange(-k, k + 1)
    cy = ys[:, None, None] + off[None, :, None]
    cx = xs[:, None, None] + off[None, None, :]
    inside = (cy >= 0) & (cy < ny) & (cx >= 0) & (cx < nx)
    cells = cy * nx + cx  # (changed, 2k + 1, 2k + 1); past the edge, dropped below
    best, best_at = _core_transform(windows, cells.astype(np.int32), k, nx)
    written: IntArray = cells[inside]
    squared.reshape(-1)[written] = best[inside]
    at.reshape(-1)[written] = best_at[inside]
    return written
