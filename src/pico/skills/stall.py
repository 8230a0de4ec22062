"""Potential-field traps: PICO stuck in a local minimum, or swinging to and fro in one.

A potential field has points where the pushes cancel: PICO then stands
still although it is told to drive, or oscillates (heading or position
reversing again and again without getting anywhere). Either way the field
will not get it out; the task manager hands control back to the strategy.

The verdict is a pure function of a window of recent poses: ``t`` (s), the
position ``x``, ``y`` (m) and the heading ``a`` (rad, unwrapped).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

import numpy as np

from pico.types import FloatArray


class Motion(enum.Enum):
    MOVING = "moving"
    STALLED = "stalled"  # hardly any progress over the whole window
    OSCILLATING = "oscillating"  # heading or position reversing without net progress


@dataclass(frozen=True, slots=True)
class StallParams:
    window: float  # s of history a verdict looks at
    min_progress: float  # m of net displacement in the window below which PICO is stalled
    reversals: int  # this many reversals in the window are an oscillation
    min_swing: float  # m a position must swing back by for a reversal
    min_heading_swing: float  # rad the heading must swing back by for a reversal


def motion_verdict(t: FloatArray, x: FloatArray, y: FloatArray, a: FloatArray, p: StallParams) -> Motion:
    """Whether the poses of the last ``window`` seconds show a stall, an oscillation, or progress."""
    if t.size < 3 or t[-1] - t[0] < p.window:
        return Motion.MOVING  # not enough history to judge
    net = float(np.hypot(x[-1] - x[0], y[-1] - y[0]))
    # Reversals of either coordinate or of the heading, with little to show for them.
    swings = ((x, p.min_swing), (y, p.min_swing), (a, p.min_heading_swing))
    if net < 4.0 * p.min_progress and any(_reversals(v, swing) >= p.reversals for v, swing in swings):
        return Motion.OSCILLATING
    if net < p.min_progress:
        return Motion.STALLED
    return Motion.MOVING


def _reversals(series: FloatArray, min_swing: float) -> int:
    """How often the series turns back after a swing of at least ``min_swing``.

    The series is quantised in half swings; consecutive steps the same way
    form a run, runs shorter than a whole swing (noise at a bin edge) are
    dropped, and each change of direction between the remaining runs is a
    reversal.
    """
    q = np.floor(series / (0.5 * min_swing))
    steps = np.diff(q)
    steps = steps[steps != 0.0]
    if steps.size < 2:
        return 0
    signs = np.sign(steps)
    starts = np.flatnonzero(np.concatenate([[True], signs[1:] != signs[:-1]]))
    runs = np.add.reduceat(steps, starts)
    big = np.sign(runs[np.abs(runs) >= 2.0])
    return int(np.count_nonzero(big[1:] != big[:-1]))
