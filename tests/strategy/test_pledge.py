"""Pledge: the rule tables, the counter, and escaping cell mazes when walked abstractly."""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pytest

from pico.perception.space import Space
from pico.strategy import Move, Pledge, PledgeState, Spaces
from pico.strategy.base import OpenSides

ALL_SPACES = [Spaces(left, front, right) for left, front, right in itertools.product((False, True), repeat=3)]


@pytest.mark.parametrize("spaces", ALL_SPACES)
def test_in_the_preferred_direction_straight_on_or_turn_left(spaces: Spaces) -> None:
    move = Pledge().choose(spaces, PledgeState(0))
    if spaces.front:
        assert move is Move.STRAIGHT
    elif spaces.left:
        assert move is Move.LEFT
    else:
        assert move is Move.BACK  # the seed's 180 to the left, whatever is on the right


@pytest.mark.parametrize("counter", [-3, -1, 1, 2])
@pytest.mark.parametrize("spaces", ALL_SPACES)
def test_following_the_right_hand_wall(spaces: Spaces, counter: int) -> None:
    move = Pledge().choose(spaces, PledgeState(counter))
    expected = (
        Move.RIGHT
        if spaces.right
        else Move.STRAIGHT
        if spaces.front
        else Move.LEFT
        if spaces.left
        else Move.BACK
    )
    assert move is expected


def test_the_counter_adds_right_turns_and_subtracts_left_ones() -> None:
    p = Pledge()
    s = p.initial()
    assert s == PledgeState(0) and not p.follows_wall(s)
    for move, counter in (
        (Move.LEFT, -1),
        (Move.LEFT, -2),
        (Move.RIGHT, -1),
        (Move.BACK, -3),
        (Move.STRAIGHT, -3),
    ):
        s = p.after(s, move)
        assert s.counter == counter
        assert p.follows_wall(s)
    for _ in range(3):
        s = p.after(s, Move.RIGHT)
    assert s.counter == 0 and not p.follows_wall(s)


def test_perceptions_space_beams_work_as_spaces() -> None:
    beams: OpenSides = Space(True, False, False, 0.9, 0.4, 0.3)
    assert Pledge().choose(beams, PledgeState(0)) is Move.LEFT


# -- walking cell mazes with the strategy alone ---------------------------------------

HEADINGS = ((1, 0), (0, 1), (-1, 0), (0, -1))  # east, north, west, south: counter-clockwise


@dataclass
class CellMaze:
    """Cells (x, y) in [0, w) x [0, h); ``open`` holds the passable edges between neighbours
    (and out of the grid, for the exit)."""

    w: int
    h: int
    open: set[frozenset[tuple[int, int]]]

    def passable(self, a: tuple[int, int], b: tuple[int, int]) -> bool:
        return frozenset((a, b)) in self.open


def walk(maze: CellMaze, p: Pledge, start: tuple[int, int], heading: int, steps: int) -> int | None:
    """Steps Pledge needs to leave the grid, or None if it comes back to a state (it never leaves)."""
    cell, state = start, p.initial()
    seen = set()
    for step in range(steps):
        key = (cell, heading, state.counter)
        if key in seen:
            return None
        seen.add(key)

        def free(turn: int, cell: tuple[int, int] = cell, heading: int = heading) -> bool:
            dx, dy = HEADINGS[(heading + turn) % 4]
            return maze.passable(cell, (cell[0] + dx, cell[1] + dy))

        move = p.choose(Spaces(left=free(1), front=free(0), right=free(-1)), state)
        heading = (heading + move.quarter_turns) % 4
        state = p.after(state, move)
        dx, dy = HEADINGS[heading]
        cell = (cell[0] + dx, cell[1] + dy)
        if not (0 <= cell[0] < maze.w and 0 <= cell[1] < maze.h):
            return step + 1
    return None


def room(w: int, h: int, exit_edge: tuple[tuple[int, int], tuple[int, int]]) -> CellMaze:
    edges = set()
    for x, y in itertools.product(range(w), range(h)):
        for dx, dy in ((1, 0), (0, 1)):
            if x + dx < w and y + dy < h:
                edges.add(frozenset(((x, y), (x + dx, y + dy))))
    edges.add(frozenset(exit_edge))
    return CellMaze(w, h, edges)


def random_maze(rng: np.random.Generator, w: int, h: int, loops: int) -> CellMaze:
    """A depth-first perfect maze plus ``loops`` extra openings and an exit on the outer wall."""
    edges: set[frozenset[tuple[int, int]]] = set()
    seen = {(0, 0)}
    stack = [(0, 0)]
    while stack:
        x, y = stack[-1]
        nxt = [(x + dx, y + dy) for dx, dy in HEADINGS if 0 <= x + dx < w and 0 <= y + dy < h]
        nxt = [c for c in nxt if c not in seen]
        if not nxt:
            stack.pop()
            continue
        c = nxt[int(rng.integers(len(nxt)))]
        edges.add(frozenset(((x, y), c)))
        seen.add(c)
        stack.append(c)
    interior = [
        frozenset(((x, y), (x + dx, y + dy)))
        for x, y in itertools.product(range(w), range(h))
        for dx, dy in ((1, 0), (0, 1))
        if x + dx < w and y + dy < h
    ]
    closed = [e for e in interior if e not in edges]
    for i in rng.choice(len(closed), size=min(loops, len(closed)), replace=False):
        edges.add(closed[int(i)])
    side = int(rng.integers(4))
    k = int(rng.integers(w if side % 2 else h))
    inside, outside = {
        0: ((w - 1, k), (w, k)),
        1: ((k, h - 1), (k, h)),
        2: ((0, k), (-1, k)),
        3: ((k, 0), (k, -1)),
    }[side]
    edges.add(frozenset((inside, outside)))
    return CellMaze(w, h, edges)


def test_pledge_leaves_a_room_where_turning_right_in_a_corner_circles_for_ever() -> None:
    """The seed's lists have no rule for 'front and left closed, right open' in the preferred
    direction. Turning right there sends PICO round and round the room's corner."""
    maze = room(4, 4, ((0, 0), (0, -1)))  # exit at the bottom-left, south
    start, east = (1, 3), 0  # top row, facing the east wall
    assert walk(maze, Pledge(), start, east, 500) is not None

    class TurnRightInCorners(Pledge):
        def choose(self, spaces: OpenSides, state: PledgeState) -> Move:
            if state.counter == 0 and not spaces.front and not spaces.left and spaces.right:
                return Move.RIGHT
            return super().choose(spaces, state)

    assert walk(maze, TurnRightInCorners(), start, east, 500) is None


@pytest.mark.parametrize("seed", range(30))
def test_pledge_escapes_random_mazes_with_loops_from_anywhere(seed: int) -> None:
    rng = np.random.default_rng(seed)
    maze = random_maze(rng, 7, 6, loops=int(rng.integers(0, 8)))
    start = (int(rng.integers(7)), int(rng.integers(6)))
    steps = walk(maze, Pledge(), start, int(rng.integers(4)), 20_000)
    assert steps is not None
