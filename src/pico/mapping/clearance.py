"""How far every grid cell is from the nearest blocked cell: the free space's clearance.

A separable transform, exact up to the reach and capped beyond it: per row
the nearest blocked cell (the last one to the west and the first to the
east, from running maxima and minima of their columns: a dozen whole-array
operations), then per column the best row within the reach, by brute force
(2 x reach / resolution operations). Distances run between cell centres; a
wall's face lies half a cell nearer, which ``face_clearance`` accounts for.

The explorer asks for the same grid's clearance twice in a row (the graph's
reach, then the planner's shorter one), so the last result is kept: capped
at a shorter reach it is the shorter reach's result to the bit, because
below either cap both are the exact distance.
"""

from __future__ import annotations

import math

import numpy as np

from pico.mapping.grid import BoolArray
from pico.types import FloatArray


class _Last:
    """The last transform: the blocked mask it was made from, its resolution, reach and result."""

    blocked: bytes = b""
    shape: tuple[int, ...] = ()
    resolution: float = math.nan
    reach: float = -math.inf
    dist: FloatArray = np.zeros((0, 0))


def cell_distance(blocked: BoolArray, resolution: float, reach: float) -> FloatArray:
    """Distance (m) from each cell's centre to the nearest blocked cell's centre, capped at ``reach``."""
    key = blocked.tobytes()
    if (
        reach <= _Last.reach
        and resolution == _Last.resolution
        and blocked.shape == _Last.shape
        and key == _Last.blocked
    ):
        capped: FloatArray = np.minimum(_Last.dist, reach)
        return capped
    dist = _transform(blocked, resolution, reach)
    _Last.blocked, _Last.shape, _Last.resolution, _Last.reach = key, blocked.shape, resolution, reach
    _Last.dist = dist
    dist.flags.writeable = False
    return dist.copy()


def _transform(blocked: BoolArray, resolution: float, reach: float) -> FloatArray:
    k = max(1, math.ceil(reach / resolution))
    ny, nx = blocked.shape
    far = np.int32(2 * (k + 1) ** 2)
    # Per row: squared columns to the nearest blocked cell, ``far`` beyond k.
    column = np.arange(nx, dtype=np.int32)
    none = np.int32(nx + k + 1)  # farther than k from every column
    west = np.maximum.accumulate(np.where(blocked, column, -none), axis=1)
    east = np.minimum.accumulate(np.where(blocked, column, 2 * none)[:, ::-1], axis=1)[:, ::-1]
    gap = np.minimum(column - west, east - column)
    along = np.where(gap <= k, gap * gap, far).astype(np.int32)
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
