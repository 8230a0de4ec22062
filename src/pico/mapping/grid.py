"""A log-odds occupancy grid in the map frame, built from laser scans at given poses.

Cell ``[iy, ix]`` covers ``[ox + ix r, ox + (ix + 1) r) x [oy + iy r, oy + (iy + 1) r)``
for origin ``(ox, oy)`` and resolution ``r``: rows run along y, as in a ROS
``OccupancyGrid`` and a foxglove Grid. A log-odds of 0 is "never seen".

Memory follows the explored area, not the time run: the grid is a bounding
box on a lattice of ``chunk``-sized blocks and grows by whole blocks when a
scan reaches past it, never beyond ``max_side`` per axis (beam samples past
the cap are dropped).

Each cell also keeps the mean position of the returns that fell in it, per
quadrant of the beam's direction, so the matcher sees a wall's face to a
millimetre rather than to a cell (docs/mapping.md).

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

from pico.mapping.grid_params import OccupancyConfig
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


QUADRANTS = 4


def quadrant(dx: FloatArray, dy: FloatArray) -> IntArray:
    """Which quadrant a beam's map-frame direction points into: 2 (dx > 0) + (dy > 0)."""
    q: IntArray = 2 * (dx > 0).astype(np.intp) + (dy > 0).astype(np.intp)
    return q


def within(ix: IntArray, iy: IntArray, nx: int, ny: int) -> bool:
    """Whether there are cells and every (ix, iy) (``np.intp``) lies in [0, nx) x [0, ny): two
    reductions instead of four, a negative index read as unsigned being above any grid's size."""
    return bool(ix.size) and int(ix.view(np.uintp).max()) < nx and int(iy.view(np.uintp).max()) < ny


def segment_clear(
    walls: BoolArray,
    resolution: float,
    origin: tuple[float, float],
    a: tuple[float, float],
    b: tuple[float, float],
) -> bool:
    """No wall cell of ``walls`` (rows along y from ``origin``, cells of ``resolution``) on the segment
    from ``a`` to ``b``, sampled at half a cell; the part off the grid counts clear."""
    n = max(2, math.ceil(math.dist(a, b) / (0.5 * resolution)) + 1)
    t = np.linspace(0.0, 1.0, n)
    col = np.floor((a[0] + t * (b[0] - a[0]) - origin[0]) / resolution).astype(np.intp)
    row = np.floor((a[1] + t * (b[1] - a[1]) - origin[1]) / resolution).astype(np.intp)
    ny, nx = walls.shape
    ok = (row >= 0) & (row < ny) & (col >= 0) & (col < nx)
    return not bool(walls[row[ok], col[ok]].any())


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
        # Where in its cell the returns fell, on average (m from the cell's lower-left
        # corner), and over how many scans: the wall's face to better than a cell.
        # Kept per quadrant of the beam's direction (``quadrant``): the two faces
        # of a 5 cm wall often share a cell but are never hit from the same quadrant.
        self.hit_offset = np.zeros((0, 0, QUADRANTS, 2), dtype=np.float16)
        self.hit_scans = np.zeros((0, 0, QUADRANTS), dtype=np.uint16)
        # Where the laser stood when a cell was first hit (map frame, NaN: never hit), and
        # whether it has been hit since from ``wall_baseline`` away: only such walls are
        # matched against (``matchable``), so a view is not pinned to walls written at the
        # very estimate it is correcting (docs/mapping.md, "New walls held back").
        self.first_seen = np.full((0, 0, 2), np.nan, dtype=np.float32)
        self.confirmed = np.zeros((0, 0), dtype=np.bool_)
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

    def matchable(self) -> BoolArray:
        """The wall cells a scan is matched against: with ``wall_baseline`` > 0 only those hit
        from two laser positions that far apart (or loaded from a map file)."""
        wall = self.occupied()
        if self.cfg.wall_baseline > 0.0:
            wall &= self.confirmed
        return wall

    def held_back(self) -> IntArray:
        """Flat indices of the cells with a wall's evidence that ``matchable`` leaves out: walls
        seen from one place so far, and cells hit but not yet walls (one return: a beam ending
        there would pair with an older wall within the field's reach, a stale field's pull)."""
        if self.cfg.wall_baseline <= 0.0:
            return np.zeros(0, dtype=np.intp)
        cells: IntArray = np.flatnonzero((self.logodds > 0.0) & ~self.matchable())
        return cells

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
        """Take over a whole grid (a loaded map file); cell0 is its lower-left cell in lattice units.

        A map file keeps no sub-cell hit positions: walls sit at their cells' centres.
        """
        self.cell0 = cell0
        self.logodds = np.clip(logodds.astype(np.float32), self.cfg.logodds_min, self.cfg.logodds_max)
        self.hit_offset = np.full((*logodds.shape, QUADRANTS, 2), 0.5 * self.resolution, dtype=np.float16)
        self.hit_scans = np.zeros((*logodds.shape, QUADRANTS), dtype=np.uint16)
        # A loaded map's walls were mapped in an earlier attempt: matched against from the start.
        self.first_seen = np.full((*logodds.shape, 2), np.nan, dtype=np.float32)
        self.confirmed = np.ones(logodds.shape, dtype=np.bool_)
        self.version += 1

    def face_points(self, cells: IntArray, scans: npt.NDArray[np.uint16] | None = None) -> FloatArray:
        """Map-frame mean return per quadrant of the given cells (flat indices), (W, 4, 2);
        the cell's centre for a quadrant without returns. ``scans``: their ``hit_scans`` rows,
        (W, 4), if the caller has them already."""
        r = self.resolution
        ox, oy = self.origin
        nx = self.shape[1]
        # Rows gathered by ``take``, a tenth of the time of an index on these (W, 4[, 2]) rows.
        seen = (self.hit_scans.reshape(-1, QUADRANTS).take(cells, axis=0) if scans is None else scans) > 0
        offset = self.hit_offset.reshape(-1, QUADRANTS, 2).take(cells, axis=0).astype(np.float64)
        # The mask stacked for both components: a select broadcast over the last axis costs twice as much.
        pts = np.where(np.stack((seen, seen), axis=-1), offset, 0.5 * r)
        row = cells // nx
        # The column as the remainder of the row's: the same integers for these non-negative
        # indices, where numpy's floored modulo costs six times a division.
        pts[..., 0] += (ox + r * (cells - row * nx))[:, None]
        pts[..., 1] += (oy + r * row)[:, None]
        return pts

    def wall_points(
        self, cells: IntArray, faces: FloatArray | None = None, scans: npt.NDArray[np.uint16] | None = None
    ) -> FloatArray:
        """Map-frame mean return over all quadrants of the given cells, (W, 2); the centre where none.
        ``faces``, ``scans``: their ``face_points`` and ``hit_scans`` rows if the caller has them already."""
        if scans is None:
            scans = self.hit_scans.reshape(-1, QUADRANTS).take(cells, axis=0)
        w = np.ascontiguousarray(scans.T, dtype=np.float64)  # (4, W): quadrant, cell
        pts = self.face_points(cells, scans) if faces is None else faces
        # Scan counts (at most hit_memory): their float sum is exact in any order, so added row
        # by row, the same as a sum over the rows' short axis in a third of its time.
        total = w[0] + w[1] + w[2] + w[3]
        # Component, quadrant, cell (2, 4, W): the weighted sum over the quadrants one after
        # the other (as over the middle axis of (W, 4, 2)), on whole rows of cells at a time.
        weighted = np.ascontiguousarray(pts.transpose(2, 1, 0)) * w[None, :, :]
        mean = weighted.sum(axis=1) / np.maximum(total, 1.0)[None, :]
        # Selected as (2, W), component by component, then laid out (W, 2): a select
        # broadcasting the mask over the rows' two components costs four times as much.
        out: FloatArray = np.ascontiguousarray(np.where(total > 0, mean, pts[:, 0, :].T).T)
        return out

    def integrate(self, scan: LaserScan, pose: Pose2D) -> None:
        """Add one scan taken with the laser at ``pose`` (map frame)."""
        local, ranges = scan_points(scan)
        self.integrate_points(local, ranges, pose)

    def integrate_points(self, local: FloatArray, ranges: FloatArray, pose: Pose2D) -> None:
        """``integrate`` on a scan's return points, (N, 2) in the robot frame, and their ranges (N,)."""
        near = ranges <= self.cfg.map_range
        if not near.all():  # nearly always all are: no copy of the rows
            local, ranges = local[near], ranges[near]
        if ranges.size == 0:
            return
        c, s = math.cos(pose.a), math.sin(pose.a)
        ux, uy = local[:, 0] / ranges, local[:, 1] / ranges  # beam directions in the robot frame
        dx, dy = c * ux - s * uy, s * ux + c * uy
        ex, ey = pose.x + ranges * dx, pose.y + ranges * dy
        bx, by = self._supported(ex, ey)
        self._grow(
            min(pose.x, float(bx.min(initial=pose.x))),
            min(pose.y, float(by.min(initial=pose.y))),
            max(pose.x, float(bx.max(initial=pose.x))),
            max(pose.y, float(by.max(initial=pose.y))),
        )
        # Free samples one cell apart from the laser up to a cell short of the
        # return, so the cell the beam ends in (the wall's face) is not cleared.
        step = self.resolution
        counts = np.maximum(np.floor((ranges - step) / step), 0.0).astype(np.intp)
        total = int(counts.sum())
        k = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
        t = k * step
        # Each beam's direction repeated over its samples (a copy per run, not a gather per sample).
        along_x: FloatArray = np.repeat(dx, counts)
        along_y: FloatArray = np.repeat(dy, counts)
        hit, inside = self._flat(ex, ey)
        # pose + t (dx, dy), made in the directions' own buffers (a sum and a product, the same
        # whichever way round): two arrays of some 20 000 samples fewer to allocate.
        sx = np.multiply(t, along_x, out=along_x)
        sx += pose.x
        sy = np.multiply(t, along_y, out=along_y)
        sy += pose.y
        kept: BoolArray | None = None
        if hit.size == ex.size:
            free = self._flat_between(sx, sy, pose)
        else:
            free, kept = self._flat(sx, sy)
        if self.cfg.walls_stop_beams:
            beam = np.repeat(np.arange(ranges.size), counts)
            free = self._short_of_walls(free, beam if kept is None else beam[kept])
        self._add_hit_positions(hit, ex[inside], ey[inside], quadrant(dx[inside], dy[inside]))
        if self.cfg.wall_baseline > 0.0:
            self._confirm(hit, pose)
        flat = self.logodds.reshape(-1)
        # One scan is one observation of a cell, not forty: each cell its samples fall
        # in once (a mask of the grid, where the samples are some 20 per cell).
        once = np.zeros(flat.size, dtype=np.bool_)
        once[free] = True
        free = np.flatnonzero(once)
        flat[free] += np.float32(self.cfg.miss_logodds)
        flat[hit] += np.float32(self.cfg.hit_logodds)
        touched = np.concatenate((free, hit))
        flat[touched] = np.clip(flat[touched], self.cfg.logodds_min, self.cfg.logodds_max)
        self.version += 1

    def _short_of_walls(self, free: IntArray, beam: IntArray) -> IntArray:
        """The free samples ``free`` (flat cells; ``beam``: each one's beam, in order, its steps rising)
        up to each beam's first cell the map already holds a wall, that cell included.

        A laser does not see through a wall: a return past one the map holds is a wild reading
        (or the wall is gone). Clearing along it put free ground behind walls and outside the
        maze, three misses a cell (mid profile, 2% wild: gen:65's door end rejected as having
        ground behind it, 100+ frontiers outside). The wall's own cell still takes the miss, so
        a wall that has really gone (an opened door) fades in a few scans and then clears."""
        if free.size == 0:
            return free
        wall = self.logodds.reshape(-1).take(free) > np.float32(logodds_of(self.cfg.occupied_probability))
        at = wall.nonzero()[0]
        if at.size == 0:
            return free
        # Samples come beam by beam, steps rising: a beam's first wall sample is its first entry,
        # and what it drops runs from there to its last sample. A few beams of a scan meet a
        # wall so: the samples kept are the runs between, not a mask over all of them.
        walled = beam.take(at)
        first = np.concatenate(([True], walled[1:] != walled[:-1]))
        cut, resume = at[first], np.searchsorted(beam, walled[first], side="right")
        runs, start = [], 0
        for last, nxt in zip(cut.tolist(), resume.tolist(), strict=True):
            runs.append(free[start : last + 1])
            start = nxt
        runs.append(free[start:])
        short: IntArray = np.concatenate(runs)
        return short

    def pass_through(self, x: FloatArray, y: FloatArray) -> None:
        """One miss for each cell holding one of the map-frame points (once per cell): beams
        seen to run through them, e.g. an opened door's cells, which no return of that scan
        hit and ``integrate_points`` would not be asked to clear (the scan's pose is in doubt)."""
        flat, _ = self._flat(x, y)
        if flat.size == 0:
            return
        cells = self.logodds.reshape(-1)
        cells[flat] = np.clip(
            cells[flat] + np.float32(self.cfg.miss_logodds), self.cfg.logodds_min, self.cfg.logodds_max
        )
        self.version += 1

    def forget(self, x: FloatArray, y: FloatArray) -> None:
        """The cells holding the map-frame points back to unseen (log-odds 0): neither wall nor free."""
        flat, _ = self._flat(x, y)
        if flat.size == 0:
            return
        self.logodds.reshape(-1)[flat] = 0.0
        self.version += 1

    def _supported(self, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
        """The returns the grid may grow for: those inside it, and those outside it in a
        ``grow_block``-sized block that holds at least ``grow_support`` of this scan's returns.

        A wall seen past the grid puts a run of returns 2 cm apart (at 5 m) there; the
        1-3% of wild readings are strewn along the beams, rarely two in one block, and
        would otherwise grow the grid to the laser's range all round the maze.
        """
        ix, iy = self.cells(x, y)
        ny, nx = self.shape
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        if inside.all():
            return x, y
        b = self.cfg.grow_block
        block = (np.floor(x[~inside] / b).astype(np.int64) << 32) + np.floor(y[~inside] / b).astype(np.int64)
        _, which, counts = np.unique(block, return_inverse=True, return_counts=True)
        keep = inside.copy()
        keep[~inside] = counts[which] >= self.cfg.grow_support
        return x[keep], y[keep]

    def _flat(self, x: FloatArray, y: FloatArray) -> tuple[IntArray, BoolArray]:
        """Flat indices of the points that fall inside the grid (the others are dropped), and which."""
        ix, iy = self.cells(x, y)
        ny, nx = self.shape
        if within(ix, iy, nx, ny):
            # Nearly always so (the grid grows to hold the returns): two reductions instead
            # of four comparisons and two selections over some 50 000 beam samples.
            return iy * nx + ix, np.ones(ix.shape, dtype=np.bool_)
        inside = (ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)
        flat: IntArray = iy[inside] * nx + ix[inside]
        return flat, inside

    def _flat_between(self, x: FloatArray, y: FloatArray, pose: Pose2D) -> IntArray:
        """``_flat`` of free samples on the segments from the laser to returns that are all in the
        grid, when the laser's cell is too; else as ``_flat``.

        A sample is pose + t d with 0 <= t < range, and rounding is monotonic: pose.x + t dx,
        less the origin, over the resolution, lies between the laser's and the return's values,
        so every sample is in the grid and its cell coordinate is >= 0, where truncation is the
        floor. That spares the floor and the four range reductions over some 20 000 samples.
        """
        ox, oy = self.origin
        r = self.resolution
        ny, nx = self.shape
        if not (0 <= math.floor((pose.x - ox) / r) < nx and 0 <= math.floor((pose.y - oy) / r) < ny):
            return self._flat(x, y)[0]
        # The quotient made in the difference's buffer: one temporary of the samples fewer.
        fx = np.subtract(x, ox)
        fx /= r
        fy = np.subtract(y, oy)
        fy /= r
        flat: IntArray = fy.astype(np.intp) * nx + fx.astype(np.intp)
        return flat

    def _add_hit_positions(self, hit: IntArray, x: FloatArray, y: FloatArray, quad: IntArray) -> None:
        """Blend this scan's mean return per cell and quadrant into the running mean (capped memory)."""
        if hit.size == 0:
            return
        keys: IntArray
        keys, which = np.unique(hit * QUADRANTS + quad, return_inverse=True)
        n = np.bincount(which).astype(np.float64)
        nx = self.shape[1]
        ox, oy = self.origin
        r = self.resolution
        mx = np.bincount(which, weights=x - ox - r * (hit % nx)) / n
        my = np.bincount(which, weights=y - oy - r * (hit // nx)) / n
        offset = self.hit_offset.reshape(-1, 2)
        scans = self.hit_scans.reshape(-1)
        seen = scans[keys].astype(np.float64)
        gain = 1.0 / (seen + 1.0)
        old = offset.take(keys, axis=0).astype(np.float64)  # rows by take: a tenth of an index's time
        offset[keys, 0] = old[:, 0] + gain * (mx - old[:, 0])
        offset[keys, 1] = old[:, 1] + gain * (my - old[:, 1])
        scans[keys] = np.minimum(seen + 1.0, self.cfg.hit_memory).astype(np.uint16)

    def _confirm(self, hit: IntArray, pose: Pose2D) -> None:
        """Note where the laser stands for cells hit the first time; confirm the cells hit
        before from at least ``wall_baseline`` away (per hit cell, nothing over the grid)."""
        cells = np.unique(hit)
        first = self.first_seen.reshape(-1, 2)
        new = np.isnan(first[cells, 0])
        first[cells[new]] = (pose.x, pose.y)
        old = cells[~new]
        apart = np.hypot(first[old, 0] - pose.x, first[old, 1] - pose.y) >= self.cfg.wall_baseline
        self.confirmed.reshape(-1)[old[apart]] = True

    def _grow(self, xmin: float, ymin: float, xmax: float, ymax: float) -> None:
        """Extend the box by whole chunks to hold [xmin, xmax] x [ymin, ymax], within max_side."""
        r, cc = self.resolution, self.chunk_cells
        want_lo = (math.floor(xmin / r / cc) * cc, math.floor(ymin / r / cc) * cc)
        # One past the cell that holds the maximum, rounded up to whole chunks.
        want_hi = (
            math.ceil((math.floor(xmax / r) + 1) / cc) * cc,
            math.ceil((math.floor(ymax / r) + 1) / cc) * cc,
        )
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
        shape = (hi[1] - lo[1], hi[0] - lo[0])
        logodds = np.zeros(shape, dtype=np.float32)
        offset = np.zeros((*shape, QUADRANTS, 2), dtype=np.float16)
        scans = np.zeros((*shape, QUADRANTS), dtype=np.uint16)
        first = np.full((*shape, 2), np.nan, dtype=np.float32)
        confirmed = np.zeros(shape, dtype=np.bool_)
        if nx:
            x0, y0 = have_lo[0] - lo[0], have_lo[1] - lo[1]
            logodds[y0 : y0 + ny, x0 : x0 + nx] = self.logodds
            offset[y0 : y0 + ny, x0 : x0 + nx] = self.hit_offset
            scans[y0 : y0 + ny, x0 : x0 + nx] = self.hit_scans
            first[y0 : y0 + ny, x0 : x0 + nx] = self.first_seen
            confirmed[y0 : y0 + ny, x0 : x0 + nx] = self.confirmed
        self.cell0 = (lo[0], lo[1])
        self.logodds, self.hit_offset, self.hit_scans = logodds, offset, scans
        self.first_seen, self.confirmed = first, confirmed
