"""A log-odds occupancy grid in the map frame, built from laser scans at given poses.

Cell ``[iy, ix]`` covers ``[ox + ix r, ox + (ix + 1) r) x [oy + iy r, oy + (iy + 1) r)``
for origin ``(ox, oy)`` and resolution ``r``: rows run along y, as in a ROS
``OccupancyGrid`` and a foxglove Grid. A log-odds of 0 is "never seen".

Memory follows the explored area, not the time run: the grid is a bounding
box on a lattice of ``chunk``-sized blocks and grows by whole blocks when a
scan reaches past it, never beyond ``max_side`` per axis (beam samples past
the cap are dropped).

A beam that carries no return (0, inf or NaN, or outside [range_min,
range_max]) updates nothing. Every simulator era reads a dropout as 0 or
NaN, the same values a miss reads, so a "miss" cannot be told from a
dropout inside a wall; clearing along it would erase that wall. The open
space beyond the exit therefore stays unknown, which costs nothing: the
matcher scores beam ends against walls, and a free cell far from any wall
tells it nothing.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from pico.mapping.params import OccupancyConfig
from pico.types import FloatArray, LaserScan, Pose2D

IntArray = npt.NDArray[np.intp]
BoolArray = npt.NDArray[np.bool_]


def scan_points(scan: LaserScan) -> tuple[FloatArray, FloatArray]:
    """The valid beams' end points in the robot frame, (N, 2), and their ranges (N,).

    A local filter until scan preprocessing is shared: valid means finite and
    within [range_min, range_max], as ``LaserScan.valid`` says.
    """
    valid = scan.valid()
    r = scan.ranges[valid].astype(np.float64)
    a = scan.angles[valid]
    return np.column_stack((r * np.cos(a), r * np.sin(a))), r


def logodds_of(probability: float) -> float:
    return math.log(probability / (1.0 - probability))


class OccupancyGrid:
    """Clamped log-odds per cell (float32), on a chunk-aligned, growing bounding box."""

    def __init__(self, cfg: OccupancyConfig) -> None:
        self.cfg = cfg
        self.resolution = cfg.resolution
        self.chunk_cells = max(1, round(cfg.chunk / cfg.resolution))
        self.max_cells = max(1, int(cfg.max_side / cfg.resolution) // self.chunk_cells) * self.chunk_cells
        # Lower-left cell in lattice units (cells from the map frame's origin).
        self.cell0 = (0, 0)
        self.logodds = np.zeros((0, 0), dtype=np.float32)
        self.version = 0  # bumped by every change, so a matcher can reuse its distance field until then

    # --- views --------------------------------------------------------------------------------------

    @property
    def origin(self) -> tuple[float, float]:
        """Map-frame position of the lower-left corner of cell [0, 0] (m)."""
        return (self.cell0[0] * self.resolution, self.cell0[1] * self.resolution)

    @property
    def shape(self) -> tuple[int, int]:
        ny, nx = self.logodds.shape
        return (ny, nx)

    @property
    def probabilities(self) -> FloatArray:
        """Occupancy probability per cell, NaN where never seen (the recorder's ``/map``)."""
        lo = self.logodds.astype(np.float64)
        p: FloatArray = 1.0 / (1.0 + np.exp(-lo))
        p[lo == 0.0] = np.nan
        return p

    def occupied(self) -> BoolArray:
        mask: BoolArray = self.logodds > logodds_of(self.cfg.occupied_probability)
        return mask

    def free(self) -> BoolArray:
        mask: BoolArray = self.logodds < logodds_of(self.cfg.free_probability)
        return mask

    def known(self) -> BoolArray:
        mask: BoolArray = self.logodds != 0.0
        return mask

    def cells(self, x: FloatArray, y: FloatArray) -> tuple[IntArray, IntArray]:
        """Grid indices (ix, iy) of map-frame points; may lie outside the grid."""
        ox, oy = self.origin
        ix = np.floor((x - ox) / self.resolution).astype(np.intp)
        iy = np.floor((y - oy) / self.resolution).astype(np.intp)
        return ix, iy

    # --- building -----------------------------------------------------------------------------------

    def replace(self, cell0: tuple[int, int], logodds: npt.NDArray[np.float32]) -> None:
        """Take over a whole grid (a loaded map file); cell0 is its lower-left cell in lattice units."""
        self.cell0 = cell0
        self.logodds = np.clip(logodds.astype(np.float32), self.cfg.logodds_min, self.cfg.logodds_max)
        self.version += 1

    def integrate(self, scan: LaserScan, pose: Pose2D) -> None:
        """Add one scan taken with the laser at ``pose`` (map frame)."""
        local, ranges = scan_points(scan)
        if ranges.size == 0:
            return
        c, s = math.cos(pose.a), math.sin(pose.a)
        ux, uy = local[:, 0] / ranges, local[:, 1] / ranges  # beam directions in the robot frame
        dx, dy = c * ux - s * uy, s * ux + c * uy
        ex, ey = pose.x + ranges * dx, pose.y + ranges * dy
        self._grow(
            min(pose.x, float(ex.min())),
            min(pose.y, float(ey.min())),
            max(pose.x, float(ex.max())),
            max(pose.y, float(ey.max())),
        )
        # Free samples one cell apart from the laser up to a cell short of the
        # return, so the cell the beam ends in (the wall's face) is not cleared.
        step = self.resolution
        counts = np.maximum(np.floor((ranges - step) / step), 0.0).astype(np.intp)
        total = int(counts.sum())
        beam = np.repeat(np.arange(ranges.size), counts)
        k = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
        t = k * step
        free = self._flat(pose.x + t * dx[beam], pose.y + t * dy[beam])
        hit = self._flat(ex, ey)
        flat = self.logodds.reshape(-1)
        # Buffered fancy indexing applies each update once per cell however many
        # beams share it: one scan is one observation of a cell, not forty.
        flat[free] += np.float32(self.cfg.miss_logodds)
        flat[hit] += np.float32(self.cfg.hit_logodds)
        touched = np.concatenate((free, hit))
        flat[touched] = np.clip(flat[touched], self.cfg.logodds_min, self.cfg.logodds_max)
        self.version += 1

    def _flat(self, x: FloatArray, y: FloatArray) -> IntArray:
        """Flat indices of the points that fall inside the grid (the others are dropped)."""
        ix, iy = self.cells(x, y)
        ny, nx = self.shape
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        flat: IntArray = iy[inside] * nx + ix[inside]
        return flat

    def _grow(self, xmin: float, ymin: float, xmax: float, ymax: float) -> None:
        """Extend the box by whole chunks to hold [xmin, xmax] x [ymin, ymax], within max_side."""
        r, cc = self.resolution, self.chunk_cells
        want_lo = (math.floor(xmin / r / cc) * cc, math.floor(ymin / r / cc) * cc)
        want_hi = (math.ceil((xmax / r + 1) / cc) * cc, math.ceil((ymax / r + 1) / cc) * cc)
        ny, nx = self.shape
        if nx == 0:
            have_lo, have_hi = want_lo, want_lo
        else:
            have_lo = self.cell0
            have_hi = (self.cell0[0] + nx, self.cell0[1] + ny)
        lo, hi = [0, 0], [0, 0]
        for axis in (0, 1):
            lo[axis] = min(have_lo[axis], want_lo[axis])
            hi[axis] = max(have_hi[axis], want_hi[axis])
            excess = hi[axis] - lo[axis] - self.max_cells
            if excess > 0:  # keep what exists; give up what overflows of the wanted growth, by whole chunks
                room_lo, room_hi = have_lo[axis] - lo[axis], hi[axis] - have_hi[axis]
                cut_lo = min(room_lo, math.ceil(excess / 2 / cc) * cc)
                cut_hi = min(room_hi, excess - cut_lo)
                cut_lo = excess - cut_hi  # whatever the high side could not give
                lo[axis] += cut_lo
                hi[axis] -= cut_hi
        if nx and (lo[0], lo[1]) == have_lo and (hi[0], hi[1]) == have_hi:
            return
        grown = np.zeros((hi[1] - lo[1], hi[0] - lo[0]), dtype=np.float32)
        if nx:
            x0, y0 = have_lo[0] - lo[0], have_lo[1] - lo[1]
            grown[y0 : y0 + ny, x0 : x0 + nx] = self.logodds
        self.cell0 = (lo[0], lo[1])
        self.logodds = grown
