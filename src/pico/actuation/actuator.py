"""Intent -> base command, with rotate-by-angle closed on odometry.

A rotation integrates the heading's increments, each wrapped to (-pi, pi],
so a turn across the -pi/pi seam of the odometry counts correctly (the seed's
fix for the same problem). The heading is odometry's, or with ``to_map`` the
newest map -> odom correction applied to the newest odometry: then the
rotation is measured against the maze, not against the wheels' slip. Ringing the bell waits until the base
has been commanded to zero for a whole tick and odometry shows it still over that tick, then sends one
request: odometry alone reads still while PICO creeps (4 cm/s is 1 mm a tick) or leans on a closed door,
and the rule (and the simulator's referee) wants the commanded and the actual velocity zero.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

from pico.config import ActuationConfig
from pico.intent import ActuationFeedback, Drive, Halt, Intent, RingBell, RotateBy
from pico.types import Odometry, Twist, wrap_angle

_STILL_DISTANCE = 1e-3  # m between two odometry readings: standing still for the door rule
_STILL_ANGLE = 2e-3  # rad between two odometry readings


@dataclass(frozen=True, slots=True)
class BaseCommand:
    """One actuation tick's output: a velocity and whether to ring the bell now."""

    twist: Twist
    ring_bell: bool = False


class Actuator:
    """Stateful only in what an action in progress needs (rotation so far, bell rung)."""

    def __init__(self, cfg: ActuationConfig, to_map: Callable[[Odometry], Odometry] | None = None) -> None:
        self._cfg = cfg
        self._to_map = to_map
        self._token = -1
        self._completed = -1
        self._rotated = 0.0
        self._last_heading: float | None = None
        self._prev_odom: Odometry | None = None
        self._bell_rung_at: float | None = None
        self._held = False  # the last command sent was zero

    @property
    def feedback(self) -> ActuationFeedback:
        return ActuationFeedback(self._completed, self._rotated, self._bell_rung_at)

    def command(self, intent: Intent | None, odom: Odometry | None, now: float) -> BaseCommand:
        out = self._command(intent, odom, now)
        self._held = out.twist.is_zero()
        return out

    def _command(self, intent: Intent | None, odom: Odometry | None, now: float) -> BaseCommand:
        prev, self._prev_odom = self._prev_odom, odom
        if isinstance(intent, Drive):
            return BaseCommand(intent.twist)
        if isinstance(intent, RotateBy):
            return BaseCommand(self._rotate(intent, odom))
        if isinstance(intent, RingBell):
            return self._ring(intent, prev, odom, now)
        assert intent is None or isinstance(intent, Halt)
        return BaseCommand(Twist())

    def _start(self, token: int) -> bool:
        """True when ``token`` is new; resets the per-action state."""
        if token == self._token:
            return False
        self._token, self._rotated, self._last_heading = token, 0.0, None
        return True

    def _rotate(self, intent: RotateBy, odom: Odometry | None) -> Twist:
        self._start(intent.token)
        if intent.token == self._completed or odom is None:
            return Twist()
        heading = odom.a if self._to_map is None else self._to_map(odom).a
        if self._last_heading is not None:
            self._rotated += wrap_angle(heading - self._last_heading)
        self._last_heading = heading
        remaining = intent.angle - self._rotated
        if abs(remaining) <= self._cfg.rotate_tolerance:
            self._completed = intent.token
            return Twist()
        rate = min(intent.max_rate, max(self._cfg.rotate_min_rate, self._cfg.rotate_gain * abs(remaining)))
        return Twist(0.0, 0.0, math.copysign(rate, remaining))

    def _ring(
        self, intent: RingBell, prev: Odometry | None, odom: Odometry | None, now: float
    ) -> BaseCommand:
        self._start(intent.token)
        if intent.token == self._completed:
            return BaseCommand(Twist())
        still = (
            self._held  # held at zero since ``prev`` was read: the motion since is the base's own
            and prev is not None
            and odom is not None
            and odom.timestamp > prev.timestamp
            and math.hypot(odom.x - prev.x, odom.y - prev.y) < _STILL_DISTANCE
            and abs(wrap_angle(odom.a - prev.a)) < _STILL_ANGLE
        )
        if not still:
            return BaseCommand(Twist())
        self._completed = intent.token
        self._bell_rung_at = now
        return BaseCommand(Twist(), ring_bell=True)
