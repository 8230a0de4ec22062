"""The task manager's states and its transition table, as data.

The states are the seed's. Each state's handler reports at most one event
per tick (what happened); this table alone says where that leads. A pair
that is not in the table is a bug in a handler, not a situation to guess at.

  START          align to the walls (the seed: to the wall on the right)
  STRAIGHT_PREF  drive on in the preferred direction (no wall following)
  STRAIGHT       drive on keeping to the wall on the right
  TURN_LEFT      rotate 90 degrees left on the spot, on odometry
  TURN_RIGHT     rotate 90 degrees right
  TURN_180       rotate 180 degrees (to the left, as the seed)
  DOOR           stand still, ring the bell, wait for the door to open
  FINISH         out of the maze: run out clear of it, then stop (or, if walls
                 are all around after all, a big room: start again)
"""

from __future__ import annotations

import enum

from pico.strategy.base import Move


class State(enum.Enum):
    START = "start"
    STRAIGHT_PREF = "straight_pref"
    STRAIGHT = "straight"
    TURN_LEFT = "turn_left"
    TURN_RIGHT = "turn_right"
    TURN_180 = "turn_180"
    DOOR = "door"
    FINISH = "finish"


class Event(enum.Enum):
    GO_PREF = "go_pref"  # drive on in the preferred direction
    GO_FOLLOW = "go_follow"  # drive on along the right-hand wall
    TURN_LEFT = "turn_left"  # the strategy chose left and PICO stands where it turns
    TURN_RIGHT = "turn_right"
    TURN_BACK = "turn_back"
    DEAD_END = "dead_end"  # a closed end that may be the door, not rung at yet
    EXITED = "exited"  # open space all around: out of the maze
    NOT_OUT = "not_out"  # after the run-out, walls within the laser's range all around: a big room


_DRIVING = (State.STRAIGHT_PREF, State.STRAIGHT)
_TURNING = (State.TURN_LEFT, State.TURN_RIGHT, State.TURN_180)
_GO = {Event.GO_PREF: State.STRAIGHT_PREF, Event.GO_FOLLOW: State.STRAIGHT}
_TURN = {
    Event.TURN_LEFT: State.TURN_LEFT,
    Event.TURN_RIGHT: State.TURN_RIGHT,
    Event.TURN_BACK: State.TURN_180,
}
_OUT = {Event.EXITED: State.FINISH}

TRANSITIONS: dict[tuple[State, Event], State] = {
    **{(State.START, e): s for e, s in (_GO | _OUT).items()},
    **{(d, e): s for d in _DRIVING for e, s in (_GO | _TURN | _OUT | {Event.DEAD_END: State.DOOR}).items()},
    **{(t, e): s for t in _TURNING for e, s in (_GO | _OUT).items()},
    **{(State.DOOR, e): s for e, s in (_GO | _TURN | _OUT).items()},
    (State.FINISH, Event.NOT_OUT): State.START,
}

TURN_EVENTS = {Move.LEFT: Event.TURN_LEFT, Move.RIGHT: Event.TURN_RIGHT, Move.BACK: Event.TURN_BACK}
TURN_MOVES = {State.TURN_LEFT: Move.LEFT, State.TURN_RIGHT: Move.RIGHT, State.TURN_180: Move.BACK}


def next_state(state: State, event: Event) -> State:
    try:
        return TRANSITIONS[(state, event)]
    except KeyError:
        raise ValueError(f"no transition from {state.value} on {event.value}") from None
