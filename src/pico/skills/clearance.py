"""How far PICO can move before it touches something: its outline swept along a direction.

PICO is a rectangle centred on the laser. Translating it by t along a unit
direction u, a return p is inside it when |p_x - t u_x| <= half_length and
|p_y - t u_y| <= half_width: two intervals of t whose overlap is when p is
hit. The free travel is the smallest such t over all returns: one
vectorised pass over returns and directions together. Returns already
inside the (grown) outline block only a motion towards them, so PICO can
always back away.
"""

from __future__ import annotations

import math

import numpy as np

from pico.types import FloatArray


def free_travels(
    x: FloatArray, y: FloatArray, angles: FloatArray, *, half_length: float, half_width: float
) -> FloatArray:
    """For each direction (rad, robot frame): how far the outline moves before touching a return."""
    if x.size == 0:
        return np.full(angles.shape, np.inf)
    ux, uy = np.cos(angles)[:, None], np.sin(angles)[:, None]
    lo_x, hi_x = _slab(x[None, :], ux, half_length)
    lo_y, hi_y = _slab(y[None, :], uy, half_width)
    lo, hi = np.maximum(lo_x, lo_y), np.minimum(hi_x, hi_y)
    inside = (lo <= 0.0) & (hi >= 0.0)
    towards = x[None, :] * ux + y[None, :] * uy > 0.0
    hit = np.where(inside, np.where(towards, 0.0, np.inf), np.where((lo <= hi) & (lo > 0.0), lo, np.inf))
    result: FloatArray = hit.min(axis=1)
    return result


def free_travel(
    x: FloatArray, y: FloatArray, ux: float, uy: float, *, half_length: float, half_width: float
) -> float:
    """Distance (m) the outline [-hl, hl] x [-hw, hw] can move along (ux, uy) before touching a return."""
    if (ux == 0.0 and uy == 0.0) or x.size == 0:
        return math.inf
    # ``free_travels`` for one direction, element for element the same arithmetic (so the same
    # bits) without the broadcasting: the task manager asks this every control tick.
    angle = np.array([math.atan2(uy, ux)])
    cx, cy = float(np.cos(angle)[0]), float(np.sin(angle)[0])
    lo_x, hi_x = _slab_along(x, cx, half_length)
    lo_y, hi_y = _slab_along(y, cy, half_width)
    lo, hi = np.maximum(lo_x, lo_y), np.minimum(hi_x, hi_y)
    # ``free_travels``' minimum, read off in two steps: a return inside the outline that the
    # motion is towards stops it at once (0), else the nearest entry ahead (lo > 0, so never
    # one inside); a minimum is exact, so the same value.
    inside = (lo <= 0.0) & (hi >= 0.0)
    if (inside & (x * cx + y * cy > 0.0)).any():
        return 0.0
    return float(np.where((lo <= hi) & (lo > 0.0), lo, np.inf).min())


def _slab(p: FloatArray, u: FloatArray, half: float) -> tuple[FloatArray, FloatArray]:
    """The interval of t for which |p - t u| <= half (empty: lo > hi), broadcast over p and u."""
    flat = np.abs(u) < 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        a, b = (p - half) / u, (p + half) / u
    inside = np.abs(p) <= half
    lo = np.where(flat, np.where(inside, -np.inf, np.inf), np.minimum(a, b))
    hi = np.where(flat, np.where(inside, np.inf, -np.inf), np.maximum(a, b))
    return lo, hi


def _slab_along(p: FloatArray, u: float, half: float) -> tuple[FloatArray, FloatArray]:
    """``_slab`` for one direction component ``u``: the flat case is one branch, not a mask."""
    inside = np.abs(p) <= half
    if abs(u) < 1e-12:
        return np.where(inside, -np.inf, np.inf), np.where(inside, np.inf, -np.inf)
    # |u| >= 1e-12: no division by zero. Division by u > 0 keeps the order of p - half <= p + half
    # (rounding is monotonic), by u < 0 swaps it: the minimum and maximum without computing them.
    a, b = (p - half) / u, (p + half) / u
    return (a, b) if u > 0.0 else (b, a)


def freest_direction(
    x: FloatArray, y: FloatArray, angles: FloatArray, *, half_length: float, half_width: float, enough: float
) -> float:
    """The direction (rad, robot frame) with the most free travel, counting up to ``enough`` m.

    Among directions that all reach ``enough``, the one nearest straight
    ahead wins, so PICO keeps going the way it was going when it can.
    """
    travel = np.minimum(free_travels(x, y, angles, half_length=half_length, half_width=half_width), enough)
    best = np.flatnonzero(travel >= travel.max() - 1e-9)
    return float(angles[best[np.argmin(np.abs(angles[best]))]])


def stopping_speed(distance: float, deceleration: float) -> float:
    """The highest speed from which PICO can still stop within ``distance`` (0 if none is left)."""
    return math.sqrt(2.0 * deceleration * distance) if distance > 0.0 else 0.0
