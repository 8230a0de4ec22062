"""A uniform grid (bucket) index over axis-aligned boxes.

The ray caster and the footprint check ask "which walls are near this point?"
many times per simulated second. A uniform grid answers that in time that does
not grow with the world: a query touches only the cells it overlaps. Items are
stored in compressed rows (one sorted id array and a start offset per cell),
so a query is a handful of slices and one de-duplication over a bit mask.
"""

from __future__ import annotations

import math

import numpy as np

from pico.types import FloatArray
from sim.geometry import IntArray

# Grid cell (m) for maze worlds: about one maze cell, so that a query box of a
# few metres touches tens of cells holding a few walls each.
MAZE_CELL = 1.0
# Cell ranges whose near() result is kept: the laser's and the footprint
# check's boxes around PICO's last few positions.
NEAR_CACHE_ENTRIES = 64


class GridIndex:
    """Boxes (xmin, ymin, xmax, ymax) bucketed into square cells of side ``cell``."""

    def __init__(self, boxes: FloatArray, cell: float) -> None:
        if not cell > 0.0:
            raise ValueError(f"grid cell must be positive, got {cell}")
        boxes = np.asarray(boxes, dtype=np.float64).reshape(-1, 4)
        self.size = len(boxes)
        self.cell = float(cell)
        if self.size:
            self.x0, self.y0 = float(boxes[:, 0].min()), float(boxes[:, 1].min())
            span_x = float(boxes[:, 2].max()) - self.x0
            span_y = float(boxes[:, 3].max()) - self.y0
        else:
            self.x0 = self.y0 = span_x = span_y = 0.0
        self.nx = max(1, math.floor(span_x / cell) + 1)
        self.ny = max(1, math.floor(span_y / cell) + 1)

        ix0, iy0 = self._cell_of(boxes[:, 0], boxes[:, 1])
        ix1, iy1 = self._cell_of(boxes[:, 2], boxes[:, 3])
        wide, high = ix1 - ix0 + 1, iy1 - iy0 + 1
        per_item = wide * high
        # Expand every item into the cells of its box: item k covers cells
        # (ix0 + j % wide, iy0 + j // wide) for j < wide * high.
        item = np.repeat(np.arange(self.size), per_item)
        j = np.arange(int(per_item.sum())) - np.repeat(np.cumsum(per_item) - per_item, per_item)
        cx = ix0[item] + j % wide[item]
        cy = iy0[item] + j // wide[item]
        cell_id = cy * self.nx + cx
        order = np.argsort(cell_id, kind="stable")
        self._items: IntArray = item[order]
        counts = np.bincount(cell_id, minlength=self.nx * self.ny)
        self._start: IntArray = np.concatenate([[0], np.cumsum(counts)]).astype(np.intp)
        self._mask = np.zeros(self.size, dtype=np.bool_)

    def _cell_of(self, x: FloatArray, y: FloatArray) -> tuple[IntArray, IntArray]:
        ix = np.clip(np.floor((x - self.x0) / self.cell), 0, self.nx - 1).astype(np.intp)
        iy = np.clip(np.floor((y - self.y0) / self.cell), 0, self.ny - 1).astype(np.intp)
        return ix, iy

    def cell_range(self, xmin: float, ymin: float, xmax: float, ymax: float) -> tuple[int, int, int, int]:
        """The cells (ix0, iy0, ix1, iy1, inclusive) that the box overlaps: all a query depends on."""
        c = self.cell
        ix0 = min(max(math.floor((xmin - self.x0) / c), 0), self.nx - 1)
        ix1 = min(max(math.floor((xmax - self.x0) / c), 0), self.nx - 1)
        iy0 = min(max(math.floor((ymin - self.y0) / c), 0), self.ny - 1)
        iy1 = min(max(math.floor((ymax - self.y0) / c), 0), self.ny - 1)
        return ix0, iy0, ix1, iy1

    def query(self, xmin: float, ymin: float, xmax: float, ymax: float) -> IntArray:
        """Sorted ids of every item stored in a cell that the box overlaps.

        A superset of the items whose boxes overlap the query box: callers
        apply their exact test to the (few) ids returned.
        """
        return self.query_cells(self.cell_range(xmin, ymin, xmax, ymax))

    def query_cells(self, cells: tuple[int, int, int, int]) -> IntArray:
        """Sorted ids of every item stored in the cells of ``cell_range``."""
        if self.size == 0:
            return np.empty(0, dtype=np.intp)
        ix0, iy0, ix1, iy1 = cells
        start, items = self._start, self._items
        # One row of cells is a contiguous run of cell ids, hence one slice.
        parts = [
            items[start[iy * self.nx + ix0] : start[iy * self.nx + ix1 + 1]] for iy in range(iy0, iy1 + 1)
        ]
        hits = np.concatenate(parts) if len(parts) > 1 else parts[0]
        # An item spanning several cells appears once per cell: de-duplicate
        # through a bit mask, which also returns the ids sorted.
        mask = self._mask
        mask[hits] = True
        ids = np.flatnonzero(mask)
        mask[ids] = False
        return ids


class RectangleSet:
    """The world's wall and door rectangles (N, 4, 2), a grid over them, and which are present.

    The ray caster and the footprint check share one instance, so opening a
    door (``set_enabled(i, False)``) removes it from both at once;
    ``version`` counts such changes for users that cache what they gathered.
    """

    def __init__(self, rects: FloatArray, cell: float = MAZE_CELL) -> None:
        self.rects = np.asarray(rects, dtype=np.float64).reshape(-1, 4, 2)
        self.index = GridIndex(np.concatenate([self.rects.min(axis=1), self.rects.max(axis=1)], axis=1), cell)
        self.enabled = np.ones(len(self.rects), dtype=np.bool_)
        self.version = 0
        # near() by cell range: the laser asks for the same few metres around
        # PICO 30 times a second, and the cells it overlaps change only when
        # PICO crosses a cell border. Entries are (version, ids).
        self._near: dict[tuple[int, int, int, int], tuple[int, IntArray]] = {}

    def set_enabled(self, rect: int, enabled: bool) -> None:
        if bool(self.enabled[rect]) != enabled:
            self.enabled[rect] = enabled
            self.version += 1

    def __len__(self) -> int:
        return len(self.rects)

    def near(self, xmin: float, ymin: float, xmax: float, ymax: float) -> IntArray:
        """Ids of the present rectangles in the grid cells that the box overlaps (read-only)."""
        cells = self.index.cell_range(xmin, ymin, xmax, ymax)
        cached = self._near.get(cells)
        if cached is not None and cached[0] == self.version:
            return cached[1]
        ids = self.index.query_cells(cells)
        present = ids[self.enabled[ids]]
        present.flags.writeable = False
        if len(self._near) >= NEAR_CACHE_ENTRIES:
            self._near.clear()
        self._near[cells] = (self.version, present)
        return present
