"""The tour estimate (``strategy.tour``, ``strategy.tremaux.tour_weight``): of two goals about as near,
the one beyond which the other goals lie comes later."""

from __future__ import annotations

import numpy as np

from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind
from pico.strategy.tour import onward, toured
from pico.strategy.tremaux import Goal, Marks, reachable


def n(kind: NodeKind, x: float) -> GraphNode:
    return GraphNode(kind, x, 0.0, 0.5, False, False, 0.0)


def edge(a: int, b: int, xa: float, xb: float) -> GraphEdge:
    return GraphEdge(a, b, abs(xb - xa), np.array([[xa, 0.0], [xb, 0.0]]))


# A corridor: frontier 1 at x = -4, PICO at the junction 0 (x = 0), frontier 2 at x = 5 and a
# junction 3 at x = 6 with a frontier 4 at x = 15 beyond it.
GRAPH = JunctionGraph(
    (
        n(NodeKind.JUNCTION, 0.0),
        n(NodeKind.FRONTIER, -4.0),
        n(NodeKind.FRONTIER, 5.0),
        n(NodeKind.JUNCTION, 6.0),
        n(NodeKind.FRONTIER, 15.0),
    ),
    (edge(0, 1, 0.0, -4.0), edge(0, 3, 0.0, 6.0), edge(3, 2, 6.0, 5.0), edge(3, 4, 6.0, 15.0)),
)
FOUND = [Goal(1, 4.0, False), Goal(2, 7.0, False), Goal(4, 15.0, False)]


def test_off_the_goals_are_as_given() -> None:
    assert toured(GRAPH, Marks.none(GRAPH), FOUND, 0.0) is FOUND


def test_the_nearest_neighbour_tour_from_each_goal() -> None:
    ways = {g.node: reachable(GRAPH, Marks.none(GRAPH), {g.node: 0.0}, float("inf")) for g in FOUND}
    nodes = [1, 2, 4]
    assert onward(ways, 1, nodes) == 11.0 + 10.0  # to 2 (via 0 and 3), then on to 4
    assert onward(ways, 2, nodes) == 10.0 + 19.0  # to 4 first (nearer than 1), then all the way back


def test_the_goal_away_from_the_others_comes_first_when_the_tour_counts() -> None:
    """Nearest first goes to 1 anyway here; the far frontier 4 last with either order; and the tour
    keeps 1 before 2 though 2 drawn nearer: 2 first would leave 1 behind, across everything."""
    near2 = [Goal(1, 4.0, False), Goal(2, 3.5, False), Goal(4, 15.0, False)]
    assert [g.node for g in sorted(near2, key=lambda g: g.cost)] == [2, 1, 4]
    assert [g.node for g in toured(GRAPH, Marks.none(GRAPH), near2, 1.0)] == [1, 2, 4]


def test_a_goal_cut_off_from_the_others_adds_no_tour() -> None:
    lone = JunctionGraph(GRAPH.nodes, GRAPH.edges[:1])  # only 0-1: the others are on no way from 1
    ways = {k: reachable(lone, Marks.none(lone), {k: 0.0}, float("inf")) for k in (1, 2)}
    assert onward(ways, 1, [1, 2]) == 0.0
