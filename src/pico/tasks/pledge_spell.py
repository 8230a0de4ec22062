"""Pledge's spells for the explorer: the 2017 task manager drives while the map is not to be
trusted (the localiser lost, or no goal in reach).

One task manager for the attempt, made on the first spell, so that it remembers where it rang;
each spell starts it afresh from its START (aligning to the walls), as its old leg means nothing
by then. When a spell ends is the explorer's call; this says only when Pledge may hand back.

A spell starts wherever the explorer was, often mid-turn beside a wall's end, and Pledge's first
act may be a turn on the move at full rate: the task manager minds only what the laser sees, and
its turns' back corners swept into walls behind the laser's view (micromouse apec2011 0.063 m,
kilkai 0.094 m, alljapan-018 0.081 m: docs/strategy.md, "spell33"). So in a spell it sees the
map's walls behind the view too, as returns of its view: its caps, its room to turn on the spot
and its moves off the walls mind them. And every turn it drives, on the move or aligning, is
slowed as PICO's outline, turned on by the next moments of it, nears a return (``turn_sweep``).
Its START's rotation on the spot, closed on odometry, cannot be slowed so: it is checked whole
first, and where it would near a return the leg begins along the walls' axis at once.
State, no IO, no clock: ``now`` comes with each tick.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any

from pico.intent import ActuationFeedback, Drive, Intent
from pico.skills.turn_sweep import SweepParams, rotation_room, turn_clear
from pico.tasks.manager import Sight, TaskManager
from pico.tasks.states import State
from pico.types import FloatArray, Odometry, Twist

Points = tuple[FloatArray, FloatArray]


@dataclass(frozen=True, slots=True)
class Around:
    """What lies around PICO in the robot frame: the live scan's returns and the map's walls behind
    the laser's view (``walls_behind``)."""

    moves: Points  # what the translation keeps clear of
    turns: Points  # what PICO's turning outline keeps clear of (a wall's end where it may lie)


def seeing(sight: Sight, moves: Points) -> Sight:
    """``sight`` whose view's returns are ``moves``: its perception (lanes, gaps, door checks) was made
    from the scan alone and stays so."""
    scene = sight.scene
    x, y = moves
    view = replace(scene.view, x=x, y=y)
    return Sight(sight.axes, sight.points, lambda: replace(scene, view=view))


def guarded_turn(twist: Twist, turns: Points, p: SweepParams) -> Twist:
    """``twist`` with its rotation slowed as PICO's outline, turned on by it, nears a return, and the
    move off the nearest return added while it is."""
    factor, ex, ey = rotation_room(*turns, twist.va, p)
    if factor >= 1.0:
        return twist
    return Twist(twist.vx + ex, twist.vy + ey, twist.va * factor)


class PledgeSpells:
    def __init__(self, make: Callable[[], TaskManager[Any]], guard: SweepParams) -> None:
        self._make = make
        self._guard = guard
        self.manager: TaskManager[Any] | None = None
        self.driving = False  # a spell is on

    def tick(
        self, now: float, sight: Sight, odom: Odometry, feedback: ActuationFeedback, around: Around
    ) -> Intent:
        """Pledge's intent for this tick; a spell begins when none is on."""
        if self.manager is None:
            self.manager = self._make()
        f = self.manager
        if not self.driving:
            f.state, self.driving = State.START, True
        seen = seeing(sight, around.moves)
        if f.state is State.START and not f.acting:
            # Its alignment on the spot, closed on odometry, is the one turn the guard cannot slow.
            e = seen.view.heading_error
            if abs(e) > f.p.align_tolerance and not turn_clear(*around.turns, -e, self._guard):
                f.align_on_the_move()
        intent = f.tick(now, seen, odom, feedback)
        if isinstance(intent, Drive):
            return Drive(guarded_turn(intent.twist, around.turns, self._guard))
        return intent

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
