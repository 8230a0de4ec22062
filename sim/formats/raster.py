"""Boolean-grid tools shared by the grid formats: runs, rectangle covers and regions.

Everything here is vectorised over cells: a heightmap has 10^5-10^6 pixels and
a Python loop per pixel would take seconds.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

BoolArray = npt.NDArray[np.bool_]
IntArray = npt.NDArray[np.intp]


def row_runs(mask: BoolArray) -> tuple[IntArray, IntArray, IntArray]:
    """Every maximal run of True in each row: (row, first column, column after the last)."""
    rows, cols = mask.shape
    padded = np.zeros((rows, cols + 2), dtype=np.int8)
    padded[:, 1:-1] = mask
    step = np.diff(padded, axis=1)
    # np.nonzero walks row-major, so the k-th start and the k-th end are one run.
    run_rows, starts = np.nonzero(step == 1)
    _, ends = np.nonzero(step == -1)
    return run_rows.astype(np.intp), starts.astype(np.intp), ends.astype(np.intp)


def _stacked_runs(mask: BoolArray) -> tuple[IntArray, IntArray]:
    """Row runs with equal extent in consecutive rows merged into rectangles.

    Returns the rectangles as (K, 4) rows (row0, row1, col0, col1), ends
    exclusive, and for every cell of ``mask`` the index of its rectangle
    (-1 outside the mask).
    """
    run_rows, starts, ends = row_runs(mask)
    label = np.full(mask.shape, -1, dtype=np.intp)
    if run_rows.size == 0:
        return np.zeros((0, 4), dtype=np.intp), label
    order = np.lexsort((run_rows, ends, starts))
    r, s, e = run_rows[order], starts[order], ends[order]
    new = np.ones(r.size, dtype=bool)
    new[1:] = (s[1:] != s[:-1]) | (e[1:] != e[:-1]) | (r[1:] != r[:-1] + 1)
    group = np.cumsum(new) - 1
    first = np.flatnonzero(new)
    last = np.append(first[1:], r.size) - 1
    rects = np.stack([r[first], r[last] + 1, s[first], e[first]], axis=1)
    # Paint each run's cells with its rectangle's index.
    lengths = e - s
    run_of_cell = np.repeat(np.arange(r.size), lengths)
    offset = np.arange(run_of_cell.size) - np.repeat(np.cumsum(lengths) - lengths, lengths)
    cols = mask.shape[1]
    flat = r[run_of_cell] * cols + s[run_of_cell] + offset
    label.reshape(-1)[flat] = group[run_of_cell]
    return rects.astype(np.intp), label


def rectangle_cover(mask: BoolArray) -> IntArray:
    """Few axis-aligned rectangles whose union is exactly the True cells.

    Two greedy decompositions are built: row runs stacked vertically and
    column runs stacked horizontally. A horizontal wall is one rectangle in
    the first and many in the second, a vertical wall the other way round;
    each cell keeps the larger of its two rectangles, and the rectangles that
    some cell kept form the cover. Rectangles may overlap (where walls
    cross), which a wall list does not mind. Returns (K, 4) rows
    (row0, row1, col0, col1), ends exclusive.
    """
    by_rows, label_r = _stacked_runs(mask)
    by_cols_t, label_c_t = _stacked_runs(np.ascontiguousarray(mask.T))
    if by_rows.shape[0] == 0:
        return by_rows
    by_cols = by_cols_t[:, [2, 3, 0, 1]]
    label_c = label_c_t.T
    area_r = (by_rows[:, 1] - by_rows[:, 0]) * (by_rows[:, 3] - by_rows[:, 2])
    area_c = (by_cols[:, 1] - by_cols[:, 0]) * (by_cols[:, 3] - by_cols[:, 2])
    lr, lc = label_r[mask], label_c[mask]
    keep_rows = area_r[lr] >= area_c[lc]
    chosen_r = np.unique(lr[keep_rows])
    chosen_c = np.unique(lc[~keep_rows])
    return np.concatenate([by_rows[chosen_r], by_cols[chosen_c]]).astype(np.intp)


def regions(mask: BoolArray) -> tuple[IntArray, int]:
    """4-connected regions of True cells: a label per cell (-1 outside) and the count.

    Labels spread as the minimum over each edge between neighbouring cells,
    with pointer jumping, so the loop runs about log(diameter) times rather
    than once per cell of the widest region.
    """
    rows, cols = mask.shape
    cells = np.flatnonzero(mask)
    index = np.full(mask.size, -1, dtype=np.intp)
    index[cells] = np.arange(cells.size)
    flat = np.arange(mask.size).reshape(rows, cols)
    right = mask[:, :-1] & mask[:, 1:]
    down = mask[:-1, :] & mask[1:, :]
    a = index[np.concatenate([flat[:, :-1][right], flat[:-1, :][down]])]
    b = index[np.concatenate([flat[:, 1:][right], flat[1:, :][down]])]
    label = np.arange(cells.size)
    while True:
        low = np.minimum(label[a], label[b])
        new = label.copy()
        np.minimum.at(new, a, low)
        np.minimum.at(new, b, low)
        new = new[new]
        if np.array_equal(new, label):
            break
        label = new
    roots, compact = np.unique(label, return_inverse=True)
    out = np.full(mask.shape, -1, dtype=np.intp)
    out.reshape(-1)[cells] = compact
    return out, int(roots.size)
