"""The Pledge algorithm, right-hand version, exactly as the seed's rule lists.

The counter adds 1 for every right turn and subtracts 1 for every left one
(a 180-degree turn is two left turns). At 0 PICO is in its preferred
direction (the heading it started with) and drives straight on as long as
it can; otherwise it follows the wall on its right.

In the preferred direction (counter 0):
  front open                          -> straight
  front closed, left open             -> left
  front and left closed               -> back (180 degrees, to the left)
  (The seed lists this rule for the right closed too and none for it open.
  Pledge turns left at an obstacle until the way is free, so that the
  obstacle is on its right hand: two left turns, whatever is on the right.
  Turning right there instead puts the obstacle on the left hand, and PICO
  can then circle a free-standing wall for ever, the counter growing by 4
  per lap.)
Otherwise:
  right open                          -> right
  right closed, front open            -> straight
  right and front closed, left open   -> left
  all closed                          -> back (180 degrees, to the left)
"""

from __future__ import annotations

from dataclasses import dataclass

from pico.strategy.base import Move, OpenSides


@dataclass(frozen=True, slots=True)
class PledgeState:
    counter: int = 0  # right turns minus left turns since the start


class Pledge:
    name = "pledge"

    def initial(self) -> PledgeState:
        return PledgeState()

    def choose(self, spaces: OpenSides, state: PledgeState) -> Move:
        key = (spaces.left, spaces.front, spaces.right)
        return _PREFERRED[key] if state.counter == 0 else _FOLLOWING[key]

    def after(self, state: PledgeState, move: Move) -> PledgeState:
        return PledgeState(state.counter - move.quarter_turns)

    def follows_wall(self, state: PledgeState) -> bool:
        return state.counter != 0


# Keys are (left, front, right) open. Every one of the eight cases is listed.
_PREFERRED: dict[tuple[bool, bool, bool], Move] = {
    (False, True, False): Move.STRAIGHT,
    (True, True, False): Move.STRAIGHT,
    (False, True, True): Move.STRAIGHT,
    (True, True, True): Move.STRAIGHT,
    (True, False, False): Move.LEFT,
    (True, False, True): Move.LEFT,
    (False, False, True): Move.BACK,
    (False, False, False): Move.BACK,
}
_FOLLOWING: dict[tuple[bool, bool, bool], Move] = {
    (False, False, True): Move.RIGHT,
    (True, False, True): Move.RIGHT,
    (False, True, True): Move.RIGHT,
    (True, True, True): Move.RIGHT,
    (False, True, False): Move.STRAIGHT,
    (True, True, False): Move.STRAIGHT,
    (True, False, False): Move.LEFT,
    (False, False, False): Move.BACK,
}
