"""The progress watchdog's nudge for the explorer: a small turn on the spot, the other way each time.

The watchdog asks (``request``); the nudge starts at the next tick, takes the bell's token count
for its rotation (the base reports each by its token) and lasts until the base has turned. State,
no IO, no clock.
"""

from __future__ import annotations

from collections.abc import Callable

from pico.intent import ActuationFeedback, RotateBy


class Nudge:
    def __init__(self, angle: float) -> None:
        self.angle = angle  # rad, the watchdog's nudge_angle
        self.wanted = False
        self.active: tuple[int, float] | None = None  # token, signed angle
        self.sign = 1.0

    def request(self) -> None:
        self.wanted = True

    def step(self, feedback: ActuationFeedback, next_token: Callable[[], int]) -> RotateBy | None:
        """The rotation to ask for this tick, None when no nudge is on (or it has just ended)."""
        if self.active is None and self.wanted:
            self.wanted = False
            self.sign = -self.sign
            self.active = (next_token(), self.sign * self.angle)
        if self.active is None:
            return None
        if feedback.completed_token == self.active[0]:
            self.active = None
            return None
        return RotateBy(self.active[1], self.active[0])
