"""What every maze-solving strategy answers: at a junction, which way?

The task manager evaluates the three spaces (left, front, right) where PICO
could turn, asks ``choose`` once per junction and, only once the move has
been carried out (a turn's rotation is complete), asks ``after`` for the new
state. States are immutable values, so a strategy's memory is exactly what
it returns.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass
from typing import Protocol, TypeVar


class Move(enum.Enum):
    STRAIGHT = "straight"
    LEFT = "left"
    RIGHT = "right"
    BACK = "back"  # the seed's "rotate 180 degrees left"

    @property
    def quarter_turns(self) -> int:
        """Counter-clockwise quarter turns this move makes (BACK turns left twice)."""
        return _QUARTERS[self]


_QUARTERS = {Move.STRAIGHT: 0, Move.LEFT: 1, Move.RIGHT: -1, Move.BACK: 2}


class OpenSides(Protocol):
    """Whether the way to the left, straight ahead and to the right is open.

    The task manager's lane-based ``Spaces`` and perception's ``Space``
    (the seed's three beams) both qualify.
    """

    @property
    def left(self) -> bool: ...

    @property
    def front(self) -> bool: ...

    @property
    def right(self) -> bool: ...


@dataclass(frozen=True, slots=True)
class Spaces:
    """Whether PICO fits into the lane to its left, straight ahead and to its right at a junction."""

    left: bool
    front: bool
    right: bool


def open_moves(spaces: OpenSides) -> tuple[Move, ...]:
    """The forward moves possible, in a fixed order (left, straight, right)."""
    sides = ((Move.LEFT, spaces.left), (Move.STRAIGHT, spaces.front), (Move.RIGHT, spaces.right))
    return tuple(move for move, is_open in sides if is_open)


S = TypeVar("S")


class Strategy(Protocol[S]):
    name: str

    def initial(self) -> S:
        """The state at the start."""
        ...

    def choose(self, spaces: OpenSides, state: S) -> Move:
        """The move at a junction with these spaces."""
        ...

    def after(self, state: S, move: Move) -> S:
        """The state once ``move`` has been completed."""
        ...

    def follows_wall(self, state: S) -> bool:
        """True when PICO should keep to the right-hand wall between junctions."""
        ...
