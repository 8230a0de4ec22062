"""What the task manager asks of the actuation layer, one value per control tick.

Intents that take time (a rotation, ringing the bell) carry a token; the
actuation layer reports the token back when the action is complete, so the
task manager can wait for it without knowing how it is carried out.
"""

from __future__ import annotations

from dataclasses import dataclass

from pico.types import Twist


@dataclass(frozen=True, slots=True)
class Drive:
    """Move with this robot-frame velocity (it is scaled to the limits downstream)."""

    twist: Twist


@dataclass(frozen=True, slots=True)
class RotateBy:
    """Turn on the spot by ``angle`` rad (counter-clockwise positive), closed on odometry."""

    angle: float
    token: int
    max_rate: float = 1.2


@dataclass(frozen=True, slots=True)
class Halt:
    """Stand still."""


@dataclass(frozen=True, slots=True)
class RingBell:
    """Stand still, then send one open-door request."""

    token: int


Intent = Drive | RotateBy | Halt | RingBell

HALT = Halt()


@dataclass(frozen=True, slots=True)
class ActuationFeedback:
    """What the actuation layer reports back: the last completed token and progress."""

    completed_token: int = -1
    rotated: float = 0.0  # rad turned so far in the current RotateBy
    bell_rung_at: float | None = None  # loop time of the last open-door request
