"""Wall faces put on their wall's line (``occupancy.line_window``; 0 is off).

A maze wall is straight between its posts, but each wall cell's face is its own
mean return, written at the pose estimate of the scans that hit it: a new
stretch of a wall carries the estimate's error of the moment, the next match
pins to it, and the map drifts as a random walk over the writes on new ground
(docs/mapping.md, "How new walls enter the map"). Here each face is moved
across its wall onto the line fitted through the faces of that wall's cells
within ``line_window`` cells along it, each weighed by its age (grid writes
since the cell was first hit, up to ``line_age``, to the fourth power): the older,
well-seen stretch sets the line, and a new stretch collinear with it lands on
it instead of where the estimate put it. A face moves by the share of the way
its cell is short of ``line_age`` (a new cell all the way, an old one not at
all: an old face is the better where the wall bends at a post). Along the wall
nothing moves.

Pure numpy over the field's wall cells younger than ``line_age`` (the others
keep their faces): one gather of ``3 (2 window + 1)`` neighbours per such
cell, no loop over cells.
"""

from __future__ import annotations

import math

import numpy as np

from pico.mapping.grid import IntArray
from pico.types import FloatArray

# The two quadrants (``grid.quadrant``) a face is seen from, per [wall runs along y, side]: a
# wall along y (normal along x) is seen from dx < 0 (quadrants 0, 1) or dx > 0 (2, 3); a wall
# along x from dy < 0 (0, 2) or dy > 0 (1, 3).
_SIDE_QUADRANTS = np.array([[[0, 2], [1, 3]], [[0, 1], [2, 3]]], dtype=np.intp)
_SAME_WALL = math.cos(math.radians(15.0))  # neighbours whose normals differ by more belong to another wall
_GATE = 0.03  # m: a neighbour's face further across than this from the cell's is another wall's (a door in its frame); a new stretch written 2-3 cm off still joins


def line_faces(
    faces: FloatArray,
    counts: FloatArray,
    normals: FloatArray,
    *,
    cells: IntArray,
    ordinal: IntArray,
    shape: tuple[int, int],
    age: FloatArray,
    window: int,
    full_age: float,
) -> FloatArray:
    """The wall cells' faces (W, 4, 2) moved across onto their local wall line.

    ``counts`` (W, 4): scans per quadrant's mean return (0: not seen); ``normals`` (W, 2), zero
    where the cell is no line (those keep their faces); ``ordinal`` maps a flat cell index to its
    row (-1: not a wall cell); ``age`` (W,): grid writes since each cell was first hit. A face
    keeps its place when fewer than ``window + 1`` cells of its wall and side are in reach.
    """
    out = faces.copy()
    w_cells = cells.size
    if w_cells == 0 or window <= 0:
        return out
    ny, nx = shape
    lined = np.any(normals != 0.0, axis=1)
    along_y = np.abs(normals[:, 0]) >= np.abs(normals[:, 1])
    # Each side's face: the hit-weighted mean of its two quadrants, (W, 2 sides, 2).
    quads = _SIDE_QUADRANTS[along_y.astype(np.intp)]  # (W, 2, 2)
    rows = np.arange(w_cells)[:, None, None]
    n_side = counts[rows, quads]  # (W, 2, 2)
    total = n_side.sum(axis=2)
    point = (faces[rows, quads] * n_side[..., None]).sum(axis=2) / np.maximum(total, 1.0)[..., None]
    seen = total > 0
    # Only the cells younger than full_age move (an old one keeps its face): theirs alone are fitted.
    t = np.flatnonzero(lined & (age < full_age))
    if t.size == 0:
        return out
    # Neighbours: 2 window + 1 cells along the wall, one cell either side across it (a wall off
    # the axes by a post's jitter leaves its row of cells).
    steps = np.arange(-window, window + 1)
    along = np.tile(steps, 3)
    across = np.repeat(np.array([-1, 0, 1]), steps.size)
    iy, ix = np.divmod(cells[t], nx)
    runs_y = along_y[t, None]
    ny_ = iy[:, None] + np.where(runs_y, along[None, :], across[None, :])
    nx_ = ix[:, None] + np.where(runs_y, across[None, :], along[None, :])
    inside = (ny_ >= 0) & (ny_ < ny) & (nx_ >= 0) & (nx_ < nx)
    nb = ordinal[np.clip(ny_, 0, ny - 1) * nx + np.clip(nx_, 0, nx - 1)]  # (T, K)
    valid = inside & (nb >= 0)
    nb = np.maximum(nb, 0)
    same = np.abs((normals[nb] * normals[t, None, :]).sum(axis=2)) > _SAME_WALL
    valid &= lined[nb] & (along_y[nb] == runs_y) & same
    # Steep, so a new stretch cannot tilt the old line (squared, a 2 cm step did: the test).
    weight = (np.minimum(age[nb], full_age) + 1.0) ** 4  # (T, K)
    # Across the line only, and the less the older the cell: a wall is straight between its
    # posts but bends a little at each (a generated maze's posts jitter by 2 cm), where a
    # mapped cell's own face is better than the line's; the new stretch is what drifts.
    young = 1.0 - age[t] / full_age
    for s in (0, 1):
        p = point[nb, s]  # (T, K, 2)
        own = point[t, s]
        off = ((p - own[:, None, :]) * normals[t, None, :]).sum(axis=2)
        use = valid & seen[nb, s] & (np.abs(off) < _GATE) & seen[t, s, None]
        fit = use.sum(axis=1) >= window + 1
        if not fit.any():
            continue
        w, p, own = (weight * use)[fit], p[fit], own[fit]
        centre = (p * w[..., None]).sum(axis=1) / w.sum(axis=1)[:, None]
        q = p - centre[:, None, :]
        cxx = (w * q[..., 0] ** 2).sum(axis=1)
        cyy = (w * q[..., 1] ** 2).sum(axis=1)
        cxy = (w * q[..., 0] * q[..., 1]).sum(axis=1)
        direction = 0.5 * np.arctan2(2.0 * cxy, cxx - cyy)  # the weighted principal axis: the wall's line
        nu = np.column_stack((-np.sin(direction), np.cos(direction)))
        which = t[fit]
        shift = -nu * (young[fit] * ((own - centre) * nu).sum(axis=1))[:, None]  # (F, 2)
        for k in (0, 1):
            qk = quads[which, s, k]
            moved = counts[which, qk] > 0
            out[which[moved], qk[moved]] += shift[moved]
    return out
