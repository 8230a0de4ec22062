"""When the localiser matches and writes the grid: set by how far PICO moved, not by how many scans came.

Odometry's error grows with travel and turning, not with time, so a match (or a grid write)
is due once PICO has driven ``travel`` or turned ``turn`` since the last one. Standing at a
door or waiting for a ring, a match or write every ``period`` seconds is still due, so that
what changes in view (a door opening, a person passing) shows. Pure: the scan's stamp and the
odometry increments come in.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True, slots=True)
class MotionGate:
    travel: float  # m of path driven since the last one that make the next due
    turn: float  # rad turned (summed, either way) since the last one that make the next due
    period: float  # s since the last one that make the next due however PICO moved


class SinceLast:
    """Path length, turning and time since the last event (a match, a grid write)."""

    def __init__(self, gate: MotionGate) -> None:
        self.gate = gate
        self.travel = 0.0
        self.turn = 0.0
        self._at: float | None = None  # stamp of the last event; None: none yet, so the first is due

    def move(self, travel: float, turn: float) -> None:
        self.travel += travel
        self.turn += abs(turn)

    def due(self, stamp: float) -> bool:
        g = self.gate
        return (
            self._at is None or self.travel >= g.travel or self.turn >= g.turn or stamp - self._at >= g.period
        )

    def mark(self, stamp: float) -> None:
        self.travel = 0.0
        self.turn = 0.0
        self._at = stamp
