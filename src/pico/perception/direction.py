"""The dominant wall direction: the maze's axes as the robot sees them.

Maze walls are (approximately) axis aligned, so the angles of all wall
segments taken modulo 90 degrees cluster around one value: minus the
robot's heading relative to the maze, modulo 90 degrees. A length-weighted
histogram finds that cluster even when a few segments are clutter; the
segments near its peak then give a precise circular mean.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from pico.types import FloatArray

QUARTER = 0.5 * math.pi


def dominant_direction(angles: Sequence[float], lengths: Sequence[float], window_deg: float) -> float | None:
    """The axis angle in [-pi/4, pi/4) that most wall length lies along, or None.

    The histogram has one bin ``window_deg`` wide (either side) centred on
    each segment's folded angle, so its peak needs no bin-edge luck; the
    segments in the peak bin then give the length-weighted circular mean.
    """
    a = np.asarray(angles, dtype=np.float64)
    w = np.asarray(lengths, dtype=np.float64)
    if a.size == 0 or not (w > 0).any():
        return None
    folded = _fold(a)
    inside = np.abs(_fold(folded[:, None] - folded[None, :])) <= math.radians(window_deg)
    near = inside[int((inside @ w).argmax())]
    # Circular mean in the four-fold domain, where all four axes coincide.
    w_near, a4 = w[near], 4.0 * a[near]
    s = float(w_near @ np.sin(a4))
    c = float(w_near @ np.cos(a4))
    return _fold_float(math.atan2(s, c) / 4.0)


def snap(angle: float, dominant: float | None, tolerance_deg: float) -> float | None:
    """``angle`` moved onto the nearest dominant axis, or None when farther than the tolerance."""
    if dominant is None:
        return None
    off = _fold_float(angle - dominant)
    if abs(off) > math.radians(tolerance_deg):
        return None
    return angle - off


def _fold(a: FloatArray) -> FloatArray:
    """Angles modulo 90 degrees, into [-pi/4, pi/4)."""
    return (a + 0.5 * QUARTER) % QUARTER - 0.5 * QUARTER


def _fold_float(a: float) -> float:
    """``_fold`` of one float: Python's ``%`` on floats is numpy's remainder (fmod, then the
    divisor's sign), so the result is the same to the bit, without a 0-d array's cost."""
    return (a + 0.5 * QUARTER) % QUARTER - 0.5 * QUARTER
