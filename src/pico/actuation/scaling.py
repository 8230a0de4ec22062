"""The seed's scaling of the skills' outputs to PICO's limits.

A force (Fx, Fy) becomes a velocity in the same direction: at the
translational limit once the force reaches ``saturation``, proportionally
less below it, so a force that fades near a goal slows PICO smoothly instead
of leaving it at full speed until the force vanishes. A rotation rate above
the limit is scaled back to the limit keeping its sign, so PICO still turns
the right way. (The guard downstream enforces the same limits again; these
are the layer that means to respect them.)
"""

from __future__ import annotations

import math

from pico.types import Twist


def scale_force(fx: float, fy: float, max_speed: float, saturation: float) -> tuple[float, float]:
    """Velocity (vx, vy) along (fx, fy), |v| = max_speed * min(1, |F| / saturation)."""
    magnitude = math.hypot(fx, fy)
    if not math.isfinite(magnitude) or magnitude == 0.0:
        return 0.0, 0.0
    speed = max_speed * min(1.0, magnitude / saturation) if saturation > 0.0 else max_speed
    k = speed / magnitude
    return fx * k, fy * k


def scale_rate(rate: float, max_rate: float) -> float:
    """The rotation rate within +-max_rate, sign kept; NaN -> 0."""
    if not math.isfinite(rate):
        return 0.0 if math.isnan(rate) else math.copysign(max_rate, rate)
    return max(-max_rate, min(max_rate, rate))


def scaled_twist(
    fx: float, fy: float, rate: float, *, max_speed: float, saturation: float, max_rate: float
) -> Twist:
    vx, vy = scale_force(fx, fy, max_speed, saturation)
    return Twist(vx, vy, scale_rate(rate, max_rate))
