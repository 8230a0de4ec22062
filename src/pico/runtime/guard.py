"""The last layer before the robot: nothing leaves pico without passing here.

Whatever the layers above compute, a command that reaches the IO boundary has
|(vx, vy)| <= max_speed and |va| <= max_turn_rate, with direction kept (the
vector is scaled, not clipped per axis), and is never NaN. While the watchdog
holds the base (stale sensors, a fault, shutdown) only zero is sent.
"""

from __future__ import annotations

import enum
import logging
import math

from pico.config import LimitsConfig
from pico.robotio.base import RobotIO
from pico.types import Twist

log = logging.getLogger("pico.runtime.guard")


def limit_twist(vx: float, vy: float, va: float, max_speed: float, max_turn_rate: float) -> Twist:
    """Scale (vx, vy) to at most max_speed keeping its direction; clamp |va|; NaN -> 0."""
    if not (math.isfinite(vx) and math.isfinite(vy)):
        vx = vy = 0.0
    if not math.isfinite(va):
        va = 0.0
    speed = math.hypot(vx, vy)
    if speed > max_speed:
        # Scale by the ratio, then guard against the product rounding a hair above the limit.
        k = max_speed / speed
        vx, vy = vx * k, vy * k
        over = math.hypot(vx, vy)
        if over > max_speed:
            k = max_speed / over * (1.0 - 1e-12)
            vx, vy = vx * k, vy * k
    if abs(va) > max_turn_rate:
        va = math.copysign(max_turn_rate, va)
    return Twist(vx, vy, va)


class Hold(enum.Enum):
    """Why the base is held. A closed set: a release can only name a reason that exists,
    so a misspelt one is an error (mypy, and TypeError at run time), never a base left held."""

    LASER_SILENT = "laser silent"  # released when scans return
    ODOMETRY_SILENT = "odometry silent"  # released when odometry returns
    STAGE_FAULT = "stage fault"  # never released: the run ends
    SIGNAL = "signal received"  # never released: the run ends
    ENDING = "run ending"  # never released: the run ends
    RUN_OVER = "run over"  # never released: the run has ended


class GuardedIO:
    """Wraps the robot IO: limits every command; sends zero while held."""

    def __init__(self, io: RobotIO, limits: LimitsConfig) -> None:
        self._io = io
        self._limits = limits
        self._holds: set[Hold] = set()
        self.last_sent = Twist()
        self.commands_sent = 0

    @property
    def io(self) -> RobotIO:
        return self._io

    @property
    def held(self) -> bool:
        return bool(self._holds)

    def hold(self, reason: Hold, detail: str = "", *, expected: bool = False) -> None:
        """Stop the base now and keep it stopped until ``release(reason)``.

        ``expected`` holds (the run ending as planned) are logged at debug level.
        """
        _check_reason(reason)
        if reason not in self._holds:
            log.log(
                logging.DEBUG if expected else logging.WARNING,
                "base held: %s%s",
                reason.value,
                f" ({detail})" if detail else "",
            )
            self._holds.add(reason)
        self.stop()

    def release(self, reason: Hold) -> None:
        _check_reason(reason)
        if reason in self._holds:
            self._holds.discard(reason)
            log.info("base released: %s", reason.value)

    def send(self, twist: Twist) -> Twist:
        """Send a limited command (zero while held); returns what was sent."""
        if self._holds:
            out = Twist()
        else:
            out = limit_twist(
                twist.vx, twist.vy, twist.va, self._limits.max_speed, self._limits.max_turn_rate
            )
        self._io.send_base_reference(out.vx, out.vy, out.va)
        self.last_sent = out
        self.commands_sent += 1
        return out

    def stop(self) -> None:
        """Zero velocity, at once."""
        self._io.send_base_reference(0.0, 0.0, 0.0)
        self.last_sent = Twist()
        self.commands_sent += 1

    def ring_bell(self) -> None:
        self._io.send_open_door_request()


def _check_reason(reason: object) -> None:
    # mypy catches a string here; this catches it in code mypy does not see (a test, a plugin).
    if not isinstance(reason, Hold):
        raise TypeError(f"a hold reason must be a Hold, not {reason!r}")
