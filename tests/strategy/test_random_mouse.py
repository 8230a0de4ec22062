"""Random mouse: a random open way at each junction, back only at a dead end, replayable."""

from __future__ import annotations

import collections
import itertools

import numpy as np
import pytest

from pico.errors import UserError
from pico.strategy import MAP_STRATEGY, STRATEGIES, Move, RandomMouse, Spaces, make_strategy, open_moves

ALL_SPACES = [Spaces(left, front, right) for left, front, right in itertools.product((False, True), repeat=3)]


def choices(seed: int, n: int = 200) -> list[Move]:
    mouse = RandomMouse(np.random.default_rng(seed))
    state = mouse.initial()
    out = []
    for spaces in itertools.islice(itertools.cycle(ALL_SPACES), n):
        move = mouse.choose(spaces, state)
        state = mouse.after(state, move)
        out.append(move)
    assert state.choices == n
    return out


def test_the_same_seed_makes_the_same_choices() -> None:
    assert choices(5) == choices(5)
    assert choices(5) != choices(6)


@pytest.mark.parametrize("spaces", ALL_SPACES)
def test_only_open_ways_and_back_only_at_a_dead_end(spaces: Spaces) -> None:
    mouse = RandomMouse(np.random.default_rng(0))
    seen = {mouse.choose(spaces, mouse.initial()) for _ in range(60)}
    if open_moves(spaces):
        assert seen == set(open_moves(spaces))  # every open way turns up, nothing else
    else:
        assert seen == {Move.BACK}
    assert not mouse.follows_wall(mouse.initial())


def test_the_open_ways_are_equally_likely() -> None:
    mouse = RandomMouse(np.random.default_rng(1))
    counts = collections.Counter(mouse.choose(Spaces(True, True, True), mouse.initial()) for _ in range(3000))
    for move in (Move.LEFT, Move.STRAIGHT, Move.RIGHT):
        assert 900 <= counts[move] <= 1100


def test_strategies_by_name() -> None:
    rng = np.random.default_rng(0)
    junctions = [name for name in STRATEGIES if name != MAP_STRATEGY]
    assert [make_strategy(name, rng).name for name in junctions] == junctions
    with pytest.raises(UserError, match="'tremaux' is no junction choice"):
        make_strategy("tremaux", rng)  # the brain runs the explorer for it
    with pytest.raises(UserError, match="unknown strategy 'dfs'"):
        make_strategy("dfs", rng)
