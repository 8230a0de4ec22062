"""How far PICO can move before it touches something: its outline swept along a direction.

PICO is a rectangle centred on the laser. Translating it by t along a unit
direction u, a return p is inside it when |p_x - t u_x| <= half_length and
|p_y - t u_y| <= half_width: two intervals of t whose overlap is when p is
hit. The free travel is the smallest such t over all returns, one
vectorised pass. Returns already inside the (grown) outline block only a
motion towards them, so PICO can always back away.
"""

from __future__ import annotations

import math

import numpy as np

from pico.types import FloatArray


def free_travel(
    x: FloatArray, y: FloatArray, ux: float, uy: float, *, half_length: float, half_width: float
) -> float:
    """Distance (m) the outline [-hl, hl] x [-hw, hw] can move along (ux, uy) before touching a return."""
    norm = math.hypot(ux, uy)
    if norm == 0.0 or x.size == 0:
        return math.inf
    ux, uy = ux / norm, uy / norm
    lo_x, hi_x = _slab(x, ux, half_length)
    lo_y, hi_y = _slab(y, uy, half_width)
    lo, hi = np.maximum(lo_x, lo_y), np.minimum(hi_x, hi_y)
    inside = (lo <= 0.0) & (hi >= 0.0)
    towards = x * ux + y * uy > 0.0
    hit = np.where(inside, np.where(towards, 0.0, np.inf), np.where((lo <= hi) & (lo > 0.0), lo, np.inf))
    return float(np.min(hit))


def _slab(p: FloatArray, u: float, half: float) -> tuple[FloatArray, FloatArray]:
    """The interval of t for which |p - t u| <= half (empty: lo > hi)."""
    if abs(u) < 1e-12:
        inside = np.abs(p) <= half
        return np.where(inside, -np.inf, np.inf), np.where(inside, np.inf, -np.inf)
    a, b = (p - half) / u, (p + half) / u
    return np.minimum(a, b), np.maximum(a, b)


def stopping_speed(distance: float, deceleration: float) -> float:
    """The highest speed from which PICO can still stop within ``distance`` (0 if none is left)."""
    return math.sqrt(2.0 * deceleration * distance) if distance > 0.0 else 0.0
