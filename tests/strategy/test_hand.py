"""The hand's order: depth first on the junction graph, the branches right first as Pledge's hand."""

from __future__ import annotations

import dataclasses
import math

from pico.config import default_config
from pico.strategy.hand import hand_order, starts
from pico.strategy.tremaux import Goal, Marks, walked
from pico.tasks.goal_choice import GoalChoice
from pico.tasks.params import explore_params
from tests.strategy.test_tremaux import F, J, graph_of, node

# A plus-shaped crossing at the origin, entered from the south: the east branch (right) forks at
# (3, 0) into two frontiers 2 m on, north (straight) and west (left) end in frontiers 1 m away.
NODES = {
    "south": node(J, 0.0, -2.0),
    "cross": node(J, 0.0, 0.0),
    "east": node(J, 3.0, 0.0),
    "east_n": node(F, 3.0, 2.0),
    "east_e": node(F, 5.0, 0.0),
    "north": node(F, 0.0, 1.0),
    "west": node(F, -1.0, 0.0),
}
EDGES = [
    ("south", "cross"),
    ("cross", "east"),
    ("east", "east_n"),
    ("east", "east_e"),
    ("cross", "north"),
    ("cross", "west"),
]
NORTH = math.pi / 2


def frontier_goals(names: list[str]) -> list[Goal]:
    """Every frontier as a goal, nearest first from the crossing (as ``tremaux.goals`` would rank them)."""
    dist = {"north": 1.0, "west": 1.0, "east_n": 5.0, "east_e": 5.0}
    return sorted((Goal(names.index(n), d, ring=False) for n, d in dist.items()), key=lambda g: g.cost)


def named(order: list[Goal], names: list[str]) -> list[str]:
    return [names[g.node] for g in order]


def test_the_hand_takes_the_right_branch_and_finishes_it_before_the_nearer_ones() -> None:
    graph, names = graph_of(NODES, EDGES)
    order = hand_order(graph, Marks.none(graph), frontier_goals(names), (0.0, -0.2), NORTH)
    # Right first and that subtree whole (its own fork right first: east before north, as arriving
    # eastwards), then straight, then left, although north and west are the nearest.
    assert named(order, names) == ["east_e", "east_n", "north", "west"]


def test_the_order_turns_with_the_way_pico_arrives() -> None:
    graph, names = graph_of(NODES, EDGES)
    # Arriving westwards from the east branch (backtracking): right is north, then west; the way
    # back east is last.
    order = hand_order(graph, Marks.none(graph), frontier_goals(names), (0.2, 0.0), math.pi)
    assert named(order, names)[:2] == ["north", "west"]


def test_on_an_edge_the_end_ahead_comes_first() -> None:
    graph, names = graph_of(NODES, EDGES)
    # Halfway along south -> cross, moving south: the walk starts at "south" (ahead), "cross" last.
    assert [names[n] for n, _ in starts(graph, 0.0, -1.0, -NORTH)] == ["south", "cross"]
    assert [names[n] for n, _ in starts(graph, 0.0, -1.0, NORTH)] == ["cross", "south"]


def test_a_passage_walked_twice_is_no_way_for_the_walk() -> None:
    graph, names = graph_of(NODES, EDGES)
    twice = names.index("east")
    edge = next(i for i, e in enumerate(graph.edges) if {e.a, e.b} == {names.index("cross"), twice})
    marks = walked(walked(Marks.none(graph), edge), edge)
    order = hand_order(graph, marks, frontier_goals(names), (0.0, -0.2), NORTH)
    # The east subtree is behind Trémaux's limit: the walk meets north and west; the others follow
    # by their cost.
    assert named(order, names)[:2] == ["north", "west"]


def test_the_goal_being_driven_to_stays_first_and_the_rest_keep_the_hands_order() -> None:
    cfg = default_config()
    hand = dataclasses.replace(cfg.strategy, tremaux=dataclasses.replace(cfg.strategy.tremaux, order="hand"))
    choice = GoalChoice(explore_params(dataclasses.replace(cfg, strategy=hand)))
    graph, names = graph_of(NODES, EDGES)
    order = hand_order(graph, Marks.none(graph), frontier_goals(names), (0.0, -0.2), NORTH)
    assert named(choice.ranked(graph, order, None), names) == ["east_e", "east_n", "north", "west"]
    # Driving to "north" (its frontier moved on 0.5 m as the map grew), it stays the goal.
    assert named(choice.ranked(graph, order, (0.0, 1.5)), names) == ["north", "east_e", "east_n", "west"]
