"""The transition table is data: check it as data."""

from __future__ import annotations

import pytest

from pico.strategy import Move
from pico.tasks.states import TRANSITIONS, TURN_EVENTS, TURN_MOVES, Event, State, next_state


def test_every_state_but_finish_can_see_the_exit() -> None:
    for state in State:
        if state is State.FINISH:
            # Only a big room mistaken for the outside leaves it: exploring starts again.
            assert {(e, t) for (s, e), t in TRANSITIONS.items() if s is State.FINISH} == {
                (Event.NOT_OUT, State.START)
            }
        else:
            assert TRANSITIONS[(state, Event.EXITED)] is State.FINISH


def test_every_state_is_reachable_from_start() -> None:
    reached, frontier = {State.START}, [State.START]
    while frontier:
        here = frontier.pop()
        for (source, _), target in TRANSITIONS.items():
            if source is here and target not in reached:
                reached.add(target)
                frontier.append(target)
    assert reached == set(State)


def test_driving_turns_into_the_turn_the_strategy_chose() -> None:
    for driving in (State.STRAIGHT_PREF, State.STRAIGHT):
        for move, event in TURN_EVENTS.items():
            turned = next_state(driving, event)
            assert TURN_MOVES[turned] is move
        assert next_state(driving, Event.DEAD_END) is State.DOOR
    assert set(TURN_EVENTS) == {Move.LEFT, Move.RIGHT, Move.BACK}


def test_after_a_turn_or_a_door_the_strategy_picks_the_straight_state() -> None:
    for state in (State.START, State.TURN_LEFT, State.TURN_RIGHT, State.TURN_180, State.DOOR):
        assert next_state(state, Event.GO_PREF) is State.STRAIGHT_PREF
        assert next_state(state, Event.GO_FOLLOW) is State.STRAIGHT
    # A door that stays shut is a wall: the strategy decides again.
    assert next_state(State.DOOR, Event.TURN_BACK) is State.TURN_180
    assert next_state(State.DOOR, Event.TURN_LEFT) is State.TURN_LEFT


def test_a_pair_not_in_the_table_is_an_error() -> None:
    with pytest.raises(ValueError, match="no transition from turn_left on dead_end"):
        next_state(State.TURN_LEFT, Event.DEAD_END)
    with pytest.raises(ValueError):
        next_state(State.FINISH, Event.GO_PREF)
