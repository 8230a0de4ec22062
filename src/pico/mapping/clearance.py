"""How far every grid cell is from the nearest blocked cell: the free space's clearance.

A separable brute-force transform, as the matcher's field uses: per row the
nearest blocked cell within the reach, then per column the best row, so
4 x reach / resolution whole-array numpy operations and exact up to the reach
(capped beyond it). Distances run between cell centres; a wall's face lies
half a cell nearer, which ``face_clearance`` accounts for.
"""

from __future__ import annotations

import math

import numpy as np

from pico.mapping.grid import BoolArray
from pico.types import FloatArray


def cell_distance(blocked: BoolArray, resolution: float, reach: float) -> FloatArray:
    """Distance (m) from each cell's centre to the nearest blocked cell's centre, capped at ``reach``."""
    k = max(1, math.ceil(reach / resolution))
    ny, nx = blocked.shape
    base = np.where(blocked, np.int32(0), np.int32(2 * (k + 1) ** 2)).astype(np.int32)
    along = base.copy()
    for d in range(1, min(k, nx - 1) + 1):
        dd = np.int32(d * d)
        np.minimum(along[:, d:], base[:, :-d] + dd, out=along[:, d:])
        np.minimum(along[:, :-d], base[:, d:] + dd, out=along[:, :-d])
    best = along.copy()
    for d in range(1, min(k, ny - 1) + 1):
        dd = np.int32(d * d)
        np.minimum(best[d:], along[:-d] + dd, out=best[d:])
        np.minimum(best[:-d], along[d:] + dd, out=best[:-d])
    dist: FloatArray = np.minimum(np.sqrt(best.astype(np.float64)) * resolution, reach)
    return dist


def face_clearance(blocked: BoolArray, resolution: float, reach: float) -> FloatArray:
    """Distance (m) from each cell's centre to the nearest blocked cell's face (half a cell nearer)."""
    dist: FloatArray = np.maximum(cell_distance(blocked, resolution, reach) - 0.5 * resolution, 0.0)
    return dist
