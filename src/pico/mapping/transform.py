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
    """The transform of ``wall`` over its last two axes (a grid, or a stack of windows)."""
    ny, nx = wall.shape[-2:]
    base = np.where(wall, np.int32(0), far_value(k)).astype(np.int32)
    along, along_at = base.copy(), flat.copy()
    for d in range(1, min(k, nx - 1) + 1):
        dd = np.int32(d * d)
        _relax(along[..., d:], along_at[..., d:], base[..., :-d] + dd, flat[..., :-d])
        _relax(along[..., :-d], along_at[..., :-d], base[..., d:] + dd, flat[..., d:])
    best, best_at = along.copy(), along_at.copy()
    for d in range(1, min(k, ny - 1) + 1):
        dd = np.int32(d * d)
        _relax(best[..., d:, :], best_at[..., d:, :], along[..., :-d, :] + dd, along_at[..., :-d, :])
        _relax(best[..., :-d, :], best_at[..., :-d, :], along[..., d:, :] + dd, along_at[..., d:, :])
    return best, best_at


def _core_transform(wall: BoolArray, flat: IntArray32, k: int) -> tuple[IntArray32, IntArray32]:
    """``_transform`` of a stack of (4k + 1)-square windows, on their central (2k + 1) squares
    alone: each core cell takes the same candidates in the same order as in ``_transform``
    (all within the window), while the row pass runs on the core's columns only and the
    column pass on the core only, a third of the cells of both passes over whole windows."""
    core = slice(k, 3 * k + 1)
    base = np.where(wall, np.int32(0), far_value(k)).astype(np.int32)
    along, along_at = base[..., :, core].copy(), flat[..., :, core].copy()  # all rows, the core's columns
    for d in range(1, k + 1):
        dd = np.int32(d * d)
        left, right = slice(k - d, 3 * k + 1 - d), slice(k + d, 3 * k + 1 + d)
        _relax(along, along_at, base[..., :, left] + dd, flat[..., :, left])
        _relax(along, along_at, base[..., :, right] + dd, flat[..., :, right])
    best, best_at = along[..., core, :].copy(), along_at[..., core, :].copy()
    for d in range(1, k + 1):
        dd = np.int32(d * d)
        below, above = slice(k - d, 3 * k + 1 - d), slice(k + d, 3 * k + 1 + d)
        _relax(best, best_at, along[..., below, :] + dd, along_at[..., below, :])
        _relax(best, best_at, along[..., above, :] + dd, along_at[..., above, :])
    return best, best_at


def _relax(dist: IntArray32, at: IntArray32, cand: IntArray32, cand_at: IntArray32) -> None:
    """Where ``cand`` is nearer, take it and the cell it points at (in place, on views)."""
    better = cand < dist
    np.copyto(dist, cand, where=better)
    np.copyto(at, cand_at, where=better)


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
    off = np.arange(-2 * k, 2 * k + 1)
    wy = ys[:, None, None] + off[None, :, None]
    wx = xs[:, None, None] + off[None, None, :]
    inside = (wy >= 0) & (wy < ny) & (wx >= 0) & (wx < nx)
    cy, cx = (
        np.minimum(np.maximum(wy, 0), ny - 1),
        np.minimum(np.maximum(wx, 0), nx - 1),
    )  # np.clip's, cheaper
    # The cells within k of the changed one, each from the walls within k of it, all in the window.
    best, best_at = _core_transform(wall[cy, cx] & inside, (cy * nx + cx).astype(np.int32), k)
    core = slice(k, 3 * k + 1)
    shape = (ys.size, side, side)
    keep = np.broadcast_to(inside, shape)[:, core, core]
    oy = np.broadcast_to(wy, shape)[:, core, core][keep]
    ox = np.broadcast_to(wx, shape)[:, core, core][keep]
    squared[oy, ox] = best[keep]
    at[oy, ox] = best_at[keep]
    written: IntArray = oy * nx + ox
    return written
