"""Making room before PICO stands at a door or rotates on the spot: moving off walls nearer than a margin.

A turn on the move ends wherever the base's wheel factors put it, and in a
short dead end the centring along the leg has no room left to correct that:
the stop for the door, and the rotation on the spot that follows, happen a
few centimetres from a side wall. So before ringing PICO moves its outline
off every wall nearer than a margin, and before rotating on the spot the
circle it sweeps. Each return inside the margin pushes along the outline's
outward normal by how deep it lies inside; the move is the mean push (as
fast as the deepest return asks for when one wall alone pushes), so
between two walls both too near PICO settles in the middle instead of
shuttling, and stops there when the pushes balance.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.skills.view import CorridorView
from pico.tasks.motion import DriveParams, capped
from pico.types import FloatArray, Twist


@dataclass(frozen=True, slots=True)
class Outline:
    """A rectangle rounded by ``radius``: PICO's footprint (radius 0), or the circle a rotation sweeps (sizes 0)."""

    half_length: float  # m along PICO's x
    half_width: float  # m along PICO's y
    radius: float  # m


@dataclass(frozen=True, slots=True)
class ClearParams:
    gain: float  # 1/s: speed per metre the returns lie inside the margin, on average
    max_speed: float  # m/s
    time: float  # s the move may take before PICO goes on anyway
    tolerance: float  # m: returns this little inside the margin count as clear


def outline_gaps(x: FloatArray, y: FloatArray, o: Outline) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per return (robot frame): its distance from the outline and the outline's outward normal towards it."""
    ex = np.maximum(np.abs(x) - o.half_length, 0.0)
    ey = np.maximum(np.abs(y) - o.half_width, 0.0)
    r = np.hypot(ex, ey)
    # A return over the bare rectangle (never seen from its centre, but a wild
    # reading can be) pushes straight away from the centre.
    inside = r == 0.0
    ux = np.where(inside, x, np.sign(x) * ex)
    uy = np.where(inside, y, np.sign(y) * ey)
    norm = np.maximum(np.hypot(ux, uy), 1e-12)
    return r - o.radius, ux / norm, uy / norm


def clearing_push(
    view: CorridorView, o: Outline, margin: float, p: ClearParams
) -> tuple[float, float] | None:
    """The velocity (robot frame) off the returns nearer than ``margin`` to the outline; None once clear or balanced."""
    if view.x.size == 0:
        return None
    gap, nx, ny = outline_gaps(view.x, view.y, o)
    depth = margin - gap
    if not np.any(depth > p.tolerance):
        return None
    w = np.maximum(depth, 0.0)
    # The direction is the depth-weighted mean normal; its length (1 against
    # one wall, 0 between two equally near) scales the deepest return's depth.
    vx = -p.gain * float(np.max(w)) * float(np.sum(w * nx)) / float(np.sum(w))
    vy = -p.gain * float(np.max(w)) * float(np.sum(w * ny)) / float(np.sum(w))
    speed = math.hypot(vx, vy)
    if speed <= p.gain * p.tolerance:
        return None  # the walls push about equally from both sides: as clear as this place allows
    k = min(1.0, p.max_speed / speed)
    return vx * k, vy * k


def clearing_move(
    view: CorridorView, o: Outline, margin: float, p: ClearParams, d: DriveParams
) -> Twist | None:
    """A slow move off the returns nearer than ``margin`` to the outline, capped as any move; None once clear."""
    push = clearing_push(view, o, margin, p)
    if push is None:
        return None
    vx, vy = capped(view, *push, d)
    return Twist(vx, vy, 0.0)
