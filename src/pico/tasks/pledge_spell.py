"""Pledge's spells for the explorer: the 2017 task manager drives while the map is not to be
trusted (the localiser lost, or no goal in reach).

One task manager for the attempt, made on the first spell, so that it remembers where it rang;
each spell starts it afresh from its START (aligning to the walls), as its old leg means nothing
by then. When a spell ends is the explorer's call; this says only when Pledge may hand back.
State, no IO, no clock: ``now`` comes with each tick.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from pico.intent import ActuationFeedback, Intent
from pico.tasks.manager import Sight, TaskManager
from pico.tasks.states import State
from pico.types import Odometry


class PledgeSpells:
    def __init__(self, make: Callable[[], TaskManager[Any]]) -> None:
        self._make = make
        self.manager: TaskManager[Any] | None = None
        self.driving = False  # a spell is on

    def tick(self, now: float, sight: Sight, odom: Odometry, feedback: ActuationFeedback) -> Intent:
        """Pledge's intent for this tick; a spell begins when none is on."""
        if self.manager is None:
            self.manager = self._make()
        f = self.manager
        if not self.driving:
            f.state, self.driving = State.START, True
        return f.tick(now, sight, odom, feedback)

    def may_stop(self) -> bool:
        """Pledge hands back only between its actions: along a leg, not in a turn or at a door."""
        f = self.manager
        return (
            not self.driving
            or f is None
            or (f.state in (State.STRAIGHT, State.STRAIGHT_PREF) and f.plan is None)
        )

    def end(self) -> None:
        self.driving = False

    def request_replan(self, until: float) -> None:
        """The progress watchdog's call, for Pledge's task manager while it drives."""
        if self.manager is not None and self.driving:
            self.manager.request_replan(until)
