"""How fast PICO may rotate among returns: its outline turned on by the next moments of the rotation.

The follower's turning room (``follow.turn_room``) keeps the circle PICO's corners sweep off every
return: right for a turn of any size, but a wall 0.25 m straight ahead, 0.15 m from PICO's front,
lies inside that circle and holds even the last hundredth of a radian of a turn that has to end
(a spell of Pledge's stood 250 s so: degraded gen:48). Here the outline itself, a rectangle, is
turned by what the rotation would cover over ``horizon`` seconds at the rate asked for, and the
rate is slowed until that turned outline keeps ``margin`` from every return; a turn that takes the
outline no nearer than it is now is never slowed. Pure: numpy over
the returns, no state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.types import FloatArray

_STEPS = 3  # outlines checked along the horizon: a corner moves 0.03 m between two at 1.2 rad/s
_SHARES = (1.0, 0.5, 0.25, 0.125)  # of the rate asked for, tried in turn


@dataclass(frozen=True, slots=True)
class SweepParams:
    half_length: float  # m, PICO's outline along its x
    half_width: float  # m, along its y
    margin: float  # m: a turn keeps the outline this far from every return, else it is slowed
    horizon: float  # s of the rotation looked ahead
    slack: float  # m a turn may bring the outline nearer than the margin
    escape_speed: float  # m/s at most, off the nearest return while a turn is held or slowed


def outline_gap(x: FloatArray, y: FloatArray, half_length: float, half_width: float) -> FloatArray:
    """Per return (robot frame): its distance from PICO's rectangular outline (0 inside it)."""
    return np.hypot(np.maximum(np.abs(x) - half_length, 0.0), np.maximum(np.abs(y) - half_width, 0.0))


def _turned_gaps(x: FloatArray, y: FloatArray, angle: float, p: SweepParams) -> FloatArray:
    """Per return: its distance from PICO's outline turned by ``angle`` (rad) on the spot."""
    c, s = math.cos(angle), math.sin(angle)
    # Turning PICO by a turns each return by -a in its frame.
    return outline_gap(c * x + s * y, -s * x + c * y, p.half_length, p.half_width)


def _worst(x: FloatArray, y: FloatArray, angles: list[float], p: SweepParams) -> tuple[float, int]:
    """The least gap of the outline turned by each of ``angles``, and the return it lies to."""
    worst, k = math.inf, -1
    for a in angles:
        gaps = _turned_gaps(x, y, a, p)
        j = int(np.argmin(gaps))
        if gaps[j] < worst:
            worst, k = float(gaps[j]), j
    return worst, k


def _keeps(worst: float, nearest: float, p: SweepParams) -> bool:
    """Whether a turn whose outline comes ``worst`` near, from ``nearest`` now, may go on."""
    return worst >= p.margin - p.slack or worst >= nearest


def rotation_room(x: FloatArray, y: FloatArray, rate: float, p: SweepParams) -> tuple[float, float, float]:
    """The share of ``rate`` (rad/s) PICO may turn at, and a move (vx, vy, robot frame) off the
    return that holds it while it may not turn at all.

    The rate asked for is tried, then half, a quarter and an eighth of it: the first whose outline,
    turned on over the horizon, keeps ``margin`` less ``slack`` from every return (or comes no nearer
    to any than the outline is now) is taken. With none, PICO does not turn, and moves off the return the
    turn at the full rate would near most, as fast as would take that turn's outline back to the
    margin within the horizon. The slack keeps that move from vanishing: a corner passing over a
    return dips a fraction of a millimetre and held a spell's turn for good, moving at 1e-17 m/s."""
    if x.size == 0 or rate == 0.0:
        return 1.0, 0.0, 0.0
    nearest = float(np.min(outline_gap(x, y, p.half_length, p.half_width)))
    held_by, held_gap = -1, math.inf  # the return the turn at the full rate would near most
    for share in _SHARES:
        worst, k = _worst(
            x, y, [share * rate * p.horizon * step / _STEPS for step in range(1, _STEPS + 1)], p
        )
        if _keeps(worst, nearest, p):
            return share, 0.0, 0.0
        if held_by < 0:
            held_by, held_gap = k, worst
    # Off that return along the outline's outward normal towards it (in the frame PICO has now).
    rx, ry = float(x[held_by]), float(y[held_by])
    ex = max(abs(rx) - p.half_length, 0.0) * math.copysign(1.0, rx)
    ey = max(abs(ry) - p.half_width, 0.0) * math.copysign(1.0, ry)
    norm = math.hypot(ex, ey)
    if norm < 1e-9:
        return 0.0, 0.0, 0.0
    speed = min(p.escape_speed, max(p.margin - held_gap, 0.0) / p.horizon)
    return 0.0, -speed * ex / norm, -speed * ey / norm


def turn_clear(x: FloatArray, y: FloatArray, angle: float, p: SweepParams) -> bool:
    """Whether turning on the spot by ``angle`` (rad) keeps PICO's outline ``margin`` less ``slack``
    from every return (or no nearer to any than it is now) all the way: outlines every 0.05 rad."""
    if x.size == 0:
        return True
    nearest = float(np.min(outline_gap(x, y, p.half_length, p.half_width)))
    steps = max(1, math.ceil(abs(angle) / 0.05))
    return _keeps(_worst(x, y, [angle * k / steps for k in range(1, steps + 1)], p)[0], nearest, p)
