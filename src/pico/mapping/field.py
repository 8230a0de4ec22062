"""The distance field of the grid's walls: what scan matching looks beams up in.

``distance_field`` turns the grid's wall cells into the distance (m) from
every cell to the nearest wall cell and which cell that is, exact up to
``field_reach`` and capped beyond (a separable brute-force transform: per
row the nearest wall within the reach, then per column the best row;
4 x reach / resolution whole-array numpy operations, no scipy; ``transform.py``).
It also holds each wall cell's mean returns per beam quadrant and its normal,
and the coarse score per cell, exp(-d^2 / 2 sigma^2). Build it again when the
grid changed enough (docs/mapping.md: a stale field only loses constraints);
with a ``FieldMemo`` kept between builds, only the cells near a change are
computed again, to the same bits. Pure numpy: no IO, no clock.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import numpy as np

from pico.mapping.grid import QUADRANTS, BoolArray, IntArray, OccupancyGrid
from pico.mapping.grid_params import MatchingConfig
from pico.mapping.transform import IntArray32, TransformMemo, nearest_walls
from pico.types import FloatArray


@dataclass(frozen=True, slots=True, eq=False)
class DistanceField:
    """Per grid cell: the distance to the nearest wall cell, which one it is, and that wall's line."""

    resolution: float
    origin: tuple[float, float]
    reach: float
    distance: FloatArray  # (ny, nx) m between cell centres, capped at reach
    # (ny, nx) the flat index of the nearest wall cell within reach, -1 beyond; its row in the
    # wall arrays below is ``wall_row`` of it (``nearest_wall``). Kept as the cell, not the row:
    # one cell turning wall or free shifts every row after it, and the cells change only near it.
    nearest_cell: IntArray32
    wall_row: IntArray  # (ny * nx + 1,) a wall cell's row in the arrays below, -1 elsewhere and last
    faces: FloatArray  # (W, 4, 2) per wall cell, the mean return per beam quadrant (map frame)
    face_seen: BoolArray  # (W, 4) which quadrants have returns
    normals: FloatArray  # (W, 2) unit normal of the wall through each wall cell; 0 where it is no line
    lined: BoolArray  # (W,) whether the cell has a normal
    any_seen: BoolArray  # (W,) whether the cell has returns in any quadrant (not a loaded map's)
    # (W,) 8 x the cell's pairing code (``pairing_codes``), the row of ``matcher._pairing_table``
    # that says which face a beam ending by it pairs with.
    pairing: IntArray
    score: FloatArray  # (ny + 2 pad, nx + 2 pad): exp(-d^2 / 2 sigma^2), zero border
    pad: int
    known: BoolArray  # (ny, nx) cells the grid has seen
    version: int  # the grid's version it was built from
    # (ny, nx) on or next to a wall cell held back from the field (seen from one place so
    # far, ``OccupancyGrid.matchable``): a beam ending there is new ground, not a misfit, and
    # pairs with no wall (the older wall within reach would pull it, as a stale field did).
    # None when nothing is held back.
    held: BoolArray | None = None
    # A beam whose own quadrant of its wall cell is unseen pairs with the neighbouring quadrant on
    # the same side of the wall's normal (``_pairs``); False: of the beam's dominant direction.
    face_by_normal: bool = False
    # With face_by_normal, where the normal's side is unseen too, the dominant neighbour after all.
    face_fallback: bool = False

    def nearest_wall(self, flat: IntArray) -> IntArray:
        """The row of the nearest wall cell within reach of each cell (flat indices), -1 beyond."""
        rows: IntArray = self.wall_row.take(self.nearest_cell.reshape(-1).take(flat))  # -1 reads the last: -1
        return rows


@dataclass(slots=True)
class NormalsMemo:
    """The last field's wall cells, their mean returns and normals, by flat cell index: a wall
    cell's normal depends only on the wall cells and returns within ``normal_window`` of it, and
    one grid update touches a few hundred cells of thousands, so the next field fits again only
    the normals near a change (half a rebuild's cost, docs/mapping.md). Same bits as fitting all."""

    origin: tuple[float, float] = (math.nan, math.nan)
    wall: BoolArray = dataclasses.field(default_factory=lambda: np.zeros((0, 0), dtype=bool))
    points: FloatArray = dataclasses.field(default_factory=lambda: np.zeros((0, 2)))  # (ny * nx, 2)
    normals: FloatArray = dataclasses.field(default_factory=lambda: np.zeros((0, 2)))  # (ny * nx, 2)


@dataclass(slots=True)
class FieldMemo:
    """What the caller keeps from one field to the next so the next is made only near the
    changes: the wall normals and the transform (each the same bits as made afresh).

    A field made with a memo shares its ``distance``, ``nearest_cell`` and ``score`` with it, and
    the next field made with the memo writes its changes into them: keep only the newest field
    made with one memo (the localiser holds one field, replaced as it is rebuilt)."""

    normals: NormalsMemo = dataclasses.field(default_factory=NormalsMemo)
    transform: TransformMemo = dataclasses.field(default_factory=TransformMemo)
    # The last field's arrays that depend only on the wall mask (and the settings in ``key``):
    # most grid updates move returns but turn no cell wall or free, and then they are the same.
    key: tuple[float, ...] = ()
    # The next field computes them again only on the cells the transform redid (``TransformMemo.redone``).
    distance: FloatArray = dataclasses.field(default_factory=lambda: np.zeros((0, 0)))
    nearest_cell: IntArray32 = dataclasses.field(default_factory=lambda: np.zeros((0, 0), dtype=np.int32))
    score: FloatArray = dataclasses.field(default_factory=lambda: np.zeros((0, 0)))


def distance_field(grid: OccupancyGrid, cfg: MatchingConfig, memo: FieldMemo | None = None) -> DistanceField:
    """The field of ``grid``'s walls; with ``memo`` (kept by the caller from one field to the next),
    the transform and the wall normals are made again only near cells that changed since, and
    the field made last with it is no longer to be read (``FieldMemo``)."""
    r = grid.resolution
    k = max(1, math.ceil(cfg.field_reach / r))
    wall = grid.matchable()
    ny, nx = wall.shape
    pad = 2 * math.ceil(cfg.search_xy / r) + 1  # the corner's window, +-search, stays in the border
    key = (r, cfg.field_reach, cfg.coarse_sigma, float(pad))
    best, best_at = nearest_walls(wall, k, None if memo is None else memo.transform)
    cells = np.flatnonzero(wall)
    wall_row = np.full(ny * nx + 1, -1, dtype=np.intp)
    wall_row[cells] = np.arange(cells.size)
    redone = None if memo is None or memo.key != key else memo.transform.redone
    if memo is not None and redone is not None and memo.distance.shape == best.shape:
        if redone.size == 0:  # no cell turned wall or free: the last field's arrays hold
            distance, nearest_cell, score = memo.distance, memo.nearest_cell, memo.score
        else:
            # Only where the transform was computed again (near the cells that changed, a few
            # thousand of tens of thousands): the same elementwise arithmetic on those alone, in
            # the last field's own arrays (that field is done with: see ``FieldMemo``). Copies of
            # them (1.3 MB) cost some 200 us a build in a run, a fifth of it.
            distance, score, nearest_cell = memo.distance, memo.score, memo.nearest_cell
            squared = best.reshape(-1)[redone]
            d = _distance(squared, r, cfg.field_reach)
            distance.reshape(-1)[redone] = d
            iy, ix = np.divmod(redone, nx)
            score[pad + iy, pad + ix] = _score(d, cfg.coarse_sigma)
            nearest_cell.reshape(-1)[redone] = np.where(squared <= k * k, best_at.reshape(-1)[redone], -1)
    else:
        distance = _distance(best, r, cfg.field_reach)
        score = np.zeros((ny + 2 * pad, nx + 2 * pad))
        score[pad : pad + ny, pad : pad + nx] = _score(distance, cfg.coarse_sigma)
        nearest_cell = np.where(best <= k * k, best_at, np.int32(-1))
    if memo is not None:
        memo.key, memo.distance, memo.nearest_cell, memo.score = key, distance, nearest_cell, score
    # Gathered once for the three below; by ``take``, a tenth of the time of an index on (W, 4) rows.
    scans = grid.hit_scans.reshape(-1, QUADRANTS).take(cells, axis=0)
    seen = scans > 0
    faces = grid.face_points(cells, scans)
    normals = _normals_kept(
        None if memo is None else memo.normals,
        grid.origin,
        wall,
        wall_row,
        cells=cells,
        points=grid.wall_points(cells, faces, scans),
        window=cfg.normal_window,
    )
    lined = (normals[:, 0] != 0.0) | (normals[:, 1] != 0.0)  # as np.any over the rows, in fewer calls
    return DistanceField(
        r,
        grid.origin,
        cfg.field_reach,
        distance,
        nearest_cell,
        wall_row,
        faces,
        seen,
        normals,
        lined,
        seen[:, 0] | seen[:, 1] | seen[:, 2] | seen[:, 3],
        pairing_codes(seen, normals, lined),
        score,
        pad,
        grid.known(),
        grid.version,
        _held(grid.held_back(), wall.shape),
        cfg.face_by_normal,
        cfg.face_fallback,
    )


_SEEN_BITS = np.array([1, 2, 4, 8], dtype=np.intp)


def pairing_codes(seen: BoolArray, normals: FloatArray, lined: BoolArray) -> IntArray:
    """Per wall cell, 8 x all a beam's pairing depends on (``matcher._pairing_table``): its seen
    quadrants (bits 0-3), whether it is a line (bit 4), whether its normal is nonzero (bit 5)
    and whether the normal's x component is the larger (bit 6). The normal's tests are the
    pairing's own, |nx| + |ny| > 0 and |nx| >= |ny|."""
    ax, ay = np.abs(normals[:, 0]), np.abs(normals[:, 1])
    code = seen @ _SEEN_BITS + 16 * lined + 32 * (ax + ay > 0.0) + 64 * (ax >= ay)
    out: IntArray = 8 * code
    return out


def _held(cells: IntArray, shape: tuple[int, int]) -> BoolArray | None:
    """The held-back wall cells and their eight neighbours (a return's noise puts it a cell
    off), as a mask; made from those cells alone. None when there are none."""
    if cells.size == 0:
        return None
    ny, nx = shape
    iy, ix = np.divmod(cells, nx)
    mask = np.zeros(shape, dtype=np.bool_)
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            mask[np.clip(iy + dy, 0, ny - 1), np.clip(ix + dx, 0, nx - 1)] = True
    return mask


def _distance(squared: IntArray32, resolution: float, reach: float) -> FloatArray:
    """Metres from squared cell distances, capped at ``reach``."""
    out: FloatArray = np.minimum(np.sqrt(squared.astype(np.float64)) * resolution, reach)
    return out


def _score(distance: FloatArray, sigma: float) -> FloatArray:
    """The coarse search's score of a distance: exp(-d^2 / 2 sigma^2)."""
    out: FloatArray = np.exp(-0.5 * (distance / sigma) ** 2)
    return out


def _normals_kept(
    memo: NormalsMemo | None,
    origin: tuple[float, float],
    wall: BoolArray,
    ordinal: IntArray,
    *,
    cells: IntArray,
    points: FloatArray,
    window: int,
) -> FloatArray:
    """``_normals`` of every wall cell, fitting again (with a memo of the same grid frame) only the
    wall cells within ``window`` of a cell whose wall state or mean return changed."""
    ny, nx = wall.shape
    if memo is None:
        return _normals(wall, ordinal, points, window)
    if memo.origin != origin or memo.wall.shape != wall.shape:
        normals = _normals(wall, ordinal, points, window)
        memo.points, memo.normals = np.zeros((ny * nx, 2)), np.zeros((ny * nx, 2))
    else:
        # A wall cell that was one before has its old mean return in the memo; one that was not
        # differs in its wall state already: so only the wall cells' returns need comparing.
        before = memo.points.take(cells, axis=0)  # rows by take: a tenth of an index's time
        moved = cells[(before[:, 0] != points[:, 0]) | (before[:, 1] != points[:, 1])]
        changed = wall != memo.wall
        changed.reshape(-1)[moved] = True
        near = np.flatnonzero(_grown(changed, window) & wall)
        normals = memo.normals.take(cells, axis=0)
        if near.size:
            normals[ordinal[near]] = _normals(wall, ordinal, points, window, near)
    # Written in place: a cell's entry is read only while it stays a wall cell, and one that
    # turns wall again differs in its wall state, so what a former wall cell left is never read.
    # A column at a time: an index assigning whole (W, 2) rows costs twice as much.
    for column in (0, 1):
        memo.points[:, column][cells] = points[:, column]
        memo.normals[:, column][cells] = normals[:, column]
    memo.origin, memo.wall = origin, wall
    return normals


def _grown(mask: BoolArray, k: int) -> BoolArray:
    """``mask`` grown by ``k`` cells in every direction (a (2k+1) square), rows then columns."""
    rows = mask.copy()
    for d in range(1, k + 1):
        rows[d:, :] |= mask[:-d, :]
        rows[:-d, :] |= mask[d:, :]
    out = rows.copy()
    for d in range(1, k + 1):
        out[:, d:] |= rows[:, :-d]
        out[:, :-d] |= rows[:, d:]
    return out


def _normals(
    wall: BoolArray, ordinal: IntArray, points: FloatArray, window: int, targets: IntArray | None = None
) -> FloatArray:
    """Each wall cell's normal: the least-spread direction of the mean returns of the wall cells around it.

    ``ordinal`` maps a flat cell index to its row in ``points`` (the wall cells' mean returns).
    ``targets`` (flat indices of wall cells): only theirs, in that order; by default every wall cell's.
    """
    ny, nx = wall.shape
    if targets is None:
        iy, ix = np.divmod(np.flatnonzero(wall), nx)  # np.nonzero's, row-major, in a tenth of the time
    else:
        iy, ix = np.divmod(targets, nx)
    normals = np.zeros((iy.size, 2))
    if iy.size == 0:
        return normals
    dy, dx = _square(window)
    # A row per square's cell, a column per target (K, T): the sums over the square below run
    # down the columns, whole rows at a time, and the arithmetic per element is what it was.
    if iy.min() >= window and iy.max() < ny - window and ix.min() >= window and ix.max() < nx - window:
        # Nearly always so (the grid grows by whole chunks round the walls): the squares' flat
        # indices in one addition, without the masks and clips (the same cells, in the same order).
        flat = (dy * nx + dx)[:, None] + (iy * nx + ix)[None, :]
        use = wall.reshape(-1)[flat]
    else:
        ny_, nx_ = dy[:, None] + iy[None, :], dx[:, None] + ix[None, :]
        inside = (ny_ >= 0) & (ny_ < ny) & (nx_ >= 0) & (nx_ < nx)
        flat = np.clip(ny_, 0, ny - 1) * nx + np.clip(nx_, 0, nx - 1)
        use = inside & wall.reshape(-1)[flat]
    rows = np.maximum(ordinal[flat], 0)
    px, py = points[:, 0][rows], points[:, 1][rows]  # (K, T)
    n = use.sum(axis=0)
    weight = use.astype(np.float64)  # cast once: each product below cast the mask anew
    # Added in the square's order, one cell after the other (as a sum over a middle axis is).
    qx = px - ((px * weight).sum(axis=0) / n)[None, :]
    qy = py - ((py * weight).sum(axis=0) / n)[None, :]
    qx *= weight
    qy *= weight
    # Each target's square contiguous, so that these sums are numpy's pairwise ones over it.
    qx, qy = np.ascontiguousarray(qx.T), np.ascontiguousarray(qy.T)
    cxx, cyy, cxy = (qx**2).sum(1), (qy**2).sum(1), (qx * qy).sum(1)
    along = 0.5 * np.arctan2(2.0 * cxy, cxx - cyy)  # the principal axis: the wall's direction
    # Fewer than three returns, or a blob as wide as long (a corner, clutter), is no line.
    spread = np.sqrt((cxx - cyy) ** 2 + 4.0 * cxy**2)
    line = (n >= 3) & (spread > 0.5 * (cxx + cyy))
    normals[line, 0] = -np.sin(along[line])
    normals[line, 1] = np.cos(along[line])
    return normals


@functools.lru_cache(maxsize=4)
def _square(window: int) -> tuple[IntArray, IntArray]:
    """The (dy, dx) cell offsets of a (2 window + 1) square, row-major (made once; read-only)."""
    off = np.arange(-window, window + 1)
    dy, dx = np.repeat(off, off.size), np.tile(off, off.size)
    dy.setflags(write=False)
    dx.setflags(write=False)
    return dy, dx
