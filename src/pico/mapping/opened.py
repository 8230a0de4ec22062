"""The cells of a door the localiser saw opened, and which beams look through them.

A door mapped shut and then opened fails every match twice over: first its
rays run through mapped walls (the localiser clears those cells, a miss a
scan: ``OccupancyGrid.pass_through``), then, once the cells no longer read as
walls, the beams through the gap end on the ground behind the door, which
the map has not seen, often within the field's reach of a mapped wall, where
they count as misfits. Standing in a door 0.4 m from it, 30-40% of the
beams pass it: every match stayed poor, so the grid took no scan and the door
never read free (docs/mapping.md, "An opened door"). The beams through a door
being cleared are new ground, like beams past the map's edge: the match is
judged without them, and the grid takes the whole scan as after any good
match, which clears the door and maps what lies behind it.

Pure: no IO, no clock.
"""

from __future__ import annotations

import math

import numpy as np

from pico.mapping.grid import BoolArray, OccupancyGrid
from pico.types import FloatArray, Pose2D


class OpenedCells:
    """Map-frame centres of the cells cleared as an opened door, kept until the grid reads them free."""

    def __init__(self, whole_door: bool) -> None:
        self.x: FloatArray = np.zeros(0)
        self.y: FloatArray = np.zeros(0)
        # The beams through any cell of the door's span count as looking through it, not only
        # those through the cells cleared (``_span``).
        self.whole_door = whole_door

    def __len__(self) -> int:
        return int(self.x.size)

    def add(self, x: FloatArray, y: FloatArray) -> None:
        x, y = np.concatenate((self.x, x)), np.concatenate((self.y, y))
        _, first = np.unique(np.column_stack((np.round(x, 4), np.round(y, 4))), axis=0, return_index=True)
        self.x, self.y = x[first], y[first]

    def beams_through(self, grid: OccupancyGrid, local: FloatArray, pose: Pose2D) -> BoolArray:
        """Which of a scan's beams (robot-frame ends, at ``pose``) run through a kept cell that is no
        longer a wall; cells that read free are dropped (the door is open on the map)."""
        through = np.zeros(len(local), dtype=np.bool_)
        if not len(self):
            return through
        ix, iy = grid.cells(self.x, self.y)
        ny, nx = grid.shape
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        free, wall = np.zeros_like(inside), np.ones_like(inside)
        free[inside] = grid.free()[iy[inside], ix[inside]]
        wall[inside] = grid.occupied()[iy[inside], ix[inside]]
        keep = inside & ~free
        self.x, self.y = self.x[keep], self.y[keep]
        opening = keep & ~wall  # still walls: their rays cross them and the match clears them
        if not opening.any() or not len(local):
            return through
        gap = np.zeros(grid.shape, dtype=np.bool_)
        gap[iy[opening], ix[opening]] = True
        if self.whole_door:
            gap |= _span(grid, self.x, self.y)
        # The rays sampled a cell apart, as the grid's free samples, up to a cell short of the end.
        r = grid.resolution
        reach = np.hypot(local[:, 0], local[:, 1])
        counts = np.maximum(np.floor((reach - r) / r), 0.0).astype(np.intp)
        beam = np.repeat(np.arange(len(local)), counts)
        k = np.arange(int(counts.sum())) - np.repeat(np.cumsum(counts) - counts, counts)
        c, s = math.cos(pose.a), math.sin(pose.a)
        ux, uy = local[:, 0] / reach, local[:, 1] / reach
        dx, dy = np.repeat(c * ux - s * uy, counts), np.repeat(s * ux + c * uy, counts)
        sx, sy = grid.cells(pose.x + k * r * dx, pose.y + k * r * dy)
        ok = (sx >= 0) & (sx < nx) & (sy >= 0) & (sy < ny)
        hit = np.zeros_like(ok)
        hit[ok] = gap[sy[ok], sx[ok]]
        through[beam[hit]] = True
        return through


def _span(grid: OccupancyGrid, x: FloatArray, y: FloatArray) -> BoolArray:
    """The cells of the straight strip the kept cells (centres ``x``, ``y``) lie on, from end to
    end: a door is one straight piece, so a cell between two of its cleared cells is the door too,
    even one no ray with a return crossed (those through it ran out of range, ``opened_walls`` saw
    none). A beam through such a cell sees the ground behind the door as much as one through a
    cleared cell: on degraded gen:33 the rays past the gap's edge ended on the exit corridor's
    walls, whose cells held the faces seen from the far side, 5 cm off, and at 1.5 m those few
    beams turned the heading 2 degrees (docs/mapping.md, "doorhead25"). Cells that do not lie on
    one strip as thin as a door (more than ``_THICK`` cells across) give no span: nothing to fill."""
    span = np.zeros(grid.shape, dtype=np.bool_)
    if x.size < 2:
        return span
    r = grid.resolution
    cx, cy = x - x.mean(), y - y.mean()
    _, vectors = np.linalg.eigh(np.cov(np.vstack((cx, cy))))
    ux, uy = vectors[0, 1], vectors[1, 1]  # the principal axis: the door's length
    along, across = cx * ux + cy * uy, cy * ux - cx * uy
    if np.ptp(across) > _THICK * r:
        return span
    # The strip sampled at half a cell along and across, as wide as the kept cells' own spread.
    t = np.arange(along.min(), along.max() + 0.25 * r, 0.5 * r)
    w = np.arange(across.min(), across.max() + 0.25 * r, 0.5 * r)
    tt, ww = np.meshgrid(t, w)
    ix, iy = grid.cells(x.mean() + tt * ux - ww * uy, y.mean() + tt * uy + ww * ux)
    ny, nx = grid.shape
    ok = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
    span[iy[ok], ix[ok]] = True
    return span


_THICK = 3  # cells: a door's cleared cells lie within 1-2 columns (5 cm thick); more is no strip
