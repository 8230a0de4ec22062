"""A door candidate on a piece of the graph not joined to PICO's is offered to the planner with
``strategy.explore.stranded_doors``, as the stranded frontiers are (cand28: degraded gen:55 with
walls_stop_beams had the door's dead end past a break of the skeleton and no goal for 185 s)."""

from __future__ import annotations

import dataclasses
import heapq
from typing import Literal

import numpy as np

from pico.config import Config, default_config
from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind
from pico.strategy.tremaux import Marks, goals
from pico.tasks.goal_choice import GoalChoice
from pico.tasks.params import explore_params
from pico.types import Odometry

CFG = default_config()
HERE = Odometry(0.0, 0.0, 0.0, 0.0)


def configured(*, on: bool, ring: Literal["last", "by_cost", "passing"] | None = None) -> Config:
    s = CFG.strategy
    explore = dataclasses.replace(s.explore, stranded_doors=on)
    tremaux = s.tremaux if ring is None else dataclasses.replace(s.tremaux, ring=ring)
    return dataclasses.replace(CFG, strategy=dataclasses.replace(s, explore=explore, tremaux=tremaux))


def node(kind: NodeKind, x: float, candidate: bool = False) -> GraphNode:
    return GraphNode(kind, x, 0.0, 0.5, False, False, 0.0, door_candidate=candidate)


def maze(frontier: bool) -> JunctionGraph:
    """PICO at the junction 0, a dead end rung at 2 m (node 1) and, with ``frontier``, a frontier at
    -6 m on its piece; apart, a piece of a junction (4 m) and two candidates at 5 and 7 m, and one at
    -3 m on no piece: the skeleton broke on the way to them."""
    nodes = [
        node(NodeKind.JUNCTION, 0.0),
        node(NodeKind.DEAD_END, 2.0, candidate=True),
        node(NodeKind.JUNCTION, 4.0),
        node(NodeKind.DEAD_END, 5.0, candidate=True),
        node(NodeKind.DEAD_END, 7.0, candidate=True),
        node(NodeKind.DEAD_END, -3.0, candidate=True),
    ]
    edges = [
        GraphEdge(0, 1, 2.0, np.array([[0.0, 0.0], [2.0, 0.0]])),
        GraphEdge(2, 3, 1.0, np.array([[4.0, 0.0], [5.0, 0.0]])),
        GraphEdge(2, 4, 3.0, np.array([[4.0, 0.0], [7.0, 0.0]])),
    ]
    if frontier:
        nodes.append(node(NodeKind.FRONTIER, -6.0))
        edges.append(GraphEdge(0, 6, 6.0, np.array([[0.0, 0.0], [-6.0, 0.0]])))
    return JunctionGraph(tuple(nodes), tuple(edges))


def tries(
    cfg: Config, graph: JunctionGraph, blocked: tuple[float, float] | None = None
) -> list[tuple[int, float]]:
    """The nodes the choice would plan to, in order, with their costs."""
    marks = Marks(walked=(1,) * len(graph.edges), rung=frozenset({1}))
    found = goals(graph, marks, {0: 0.0}, cfg.strategy.tremaux)
    choice = GoalChoice(explore_params(cfg))
    if blocked is not None:
        choice.leave_aside(blocked, 1e9)
    queue = choice._tries(graph, found, None, HERE, marks)
    return [(g.node, round(g.cost, 3)) for _, _, g, _ in (heapq.heappop(queue) for _ in range(len(queue)))]


def test_off_a_candidate_past_a_break_of_the_graph_is_no_goal() -> None:
    assert tries(configured(on=False), maze(frontier=False)) == []


def test_on_the_candidates_past_the_break_are_tried_nearest_first_and_rung() -> None:
    """No frontier left: by the straight way alone; the rung one (node 1) stays out."""
    cfg = configured(on=True)
    assert tries(cfg, maze(frontier=False)) == [(5, 3.0), (3, 5.0), (4, 7.0)]
    marks = Marks(walked=(1,) * 3, rung=frozenset({1}))
    stranded = GoalChoice(explore_params(cfg)).stranded_doors(maze(False), marks, [], HERE, frontiers=False)
    assert all(g.ring for g in stranded)


def test_on_beside_a_frontier_each_costs_a_ring_more_and_comes_after_the_graphs_goals() -> None:
    cfg = configured(on=True)
    extra = cfg.strategy.tremaux.pass_cost
    assert tries(cfg, maze(frontier=True)) == [(6, 6.0), (5, 3.0 + extra), (3, 5.0 + extra), (4, 7.0 + extra)]


def test_on_with_ring_last_none_while_a_frontier_is_left() -> None:
    assert tries(configured(on=True, ring="last"), maze(frontier=True)) == [(6, 6.0)]
    assert [n for n, _ in tries(configured(on=True, ring="last"), maze(frontier=False))] == [5, 3, 4]


def test_on_a_candidate_left_aside_is_not_tried() -> None:
    assert [n for n, _ in tries(configured(on=True), maze(frontier=False), blocked=(5.0, 0.0))] == [5, 4]


def test_by_default_the_candidates_past_the_break_are_tried() -> None:
    """On since stop 29 (docs/bench.md, def29): set back to off, this fails."""
    assert tries(CFG, maze(frontier=False)) == [(5, 3.0), (3, 5.0), (4, 7.0)]
