"""Perception's own step on a cleaned scan: optional smoothing for the segment fits.

Cleaning (the header, what a return is, lone wild readings) happens once per
scan in ``pico.perception.scan`` and is shared with the skills; what is left
here is only what the segment fits may want on top, a moving average that
keeps edges sharp. With ``filter_window`` 1 (the shipped value) the cleaned
scan is used as it is.
"""

from __future__ import annotations

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from pico.perception.params import PerceptionConfig
from pico.perception.scan import BoolArray, CleanScan
from pico.types import FloatArray


def preprocess(scan: CleanScan, params: PerceptionConfig) -> CleanScan:
    """The scan perception fits lines to: smoothed if configured, else ``scan`` itself."""
    if params.filter_window <= 1 or scan.size == 0:
        return scan
    return scan.with_ranges(smooth(scan.ranges, scan.valid, params.filter_window, params.range_step))


def smooth(ranges: FloatArray, valid: BoolArray, window: int, step: float) -> FloatArray:
    """Moving average of the ranges that never mixes a return with a miss or a jump.

    Each beam averages the valid beams of its window whose range is within
    ``step`` of its own, so corners and range jumps stay sharp and a no
    return never pulls a wall outward. Even windows grow by one (centred).
    """
    half = window // 2
    if half == 0 or ranges.size == 0:
        return ranges
    pad_r = np.pad(ranges, half)
    pad_v = np.pad(valid, half)
    win_r = sliding_window_view(pad_r, 2 * half + 1)
    win_v = sliding_window_view(pad_v, 2 * half + 1)
    use = win_v & (np.abs(win_r - ranges[:, None]) <= step)
    count = use.sum(axis=1)
    total = np.where(use, win_r, 0.0).sum(axis=1)
    return np.where(valid & (count > 0), total / np.maximum(count, 1), ranges)
