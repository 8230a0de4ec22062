"""The goal choice's order of tries: a frontier the graph does not reach comes after the graph's
goals, or by its cost among them with ``strategy.explore.stranded_by_cost`` (metres25)."""

from __future__ import annotations

import dataclasses
import heapq

import numpy as np

from pico.config import Config, default_config
from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind
from pico.strategy.tremaux import Marks, goals
from pico.tasks.goal_choice import GoalChoice
from pico.tasks.params import explore_params
from pico.types import Odometry

CFG = default_config()


def with_explore(cfg: Config, *, by_cost: bool, keep_bonus: float | None = None) -> Config:
    e = cfg.strategy.explore
    explore = dataclasses.replace(
        e, stranded_by_cost=by_cost, keep_bonus=e.keep_bonus if keep_bonus is None else keep_bonus
    )
    return dataclasses.replace(cfg, strategy=dataclasses.replace(cfg.strategy, explore=explore))


def order(cfg: Config, current: tuple[float, float] | None = None) -> list[tuple[int, bool]]:
    """The nodes in the order the choice would plan to them (a key that is a lower bound marked)."""

    def n(kind: NodeKind, x: float) -> GraphNode:
        return GraphNode(kind, x, 0.0, 0.5, False, False, 0.0)

    # PICO at the junction 0; a frontier 6 m along the graph, another 2 m off on no edge (the graph
    # lost its way there: a dead end seen across it, gen:27), and one 9 m off on none.
    graph = JunctionGraph(
        (
            n(NodeKind.JUNCTION, 0.0),
            n(NodeKind.FRONTIER, 6.0),
            n(NodeKind.FRONTIER, -2.0),
            n(NodeKind.FRONTIER, -9.0),
        ),
        (GraphEdge(0, 1, 6.0, np.array([[0.0, 0.0], [6.0, 0.0]])),),
    )
    found = goals(graph, Marks.none(graph), {0: 0.0}, cfg.strategy.tremaux)
    assert [g.node for g in found] == [1]
    queue = GoalChoice(explore_params(cfg))._tries(graph, found, current, Odometry(0.0, 0.0, 0.0, 0.0))
    return [(g.node, bound) for _, _, g, bound in (heapq.heappop(queue) for _ in range(len(queue)))]


def test_a_stranded_frontier_comes_after_every_goal_of_the_graph_by_default() -> None:
    assert order(with_explore(CFG, by_cost=False)) == [(1, False), (2, False), (3, False)]


def test_by_cost_a_near_stranded_frontier_is_tried_before_a_farther_goal_of_the_graph() -> None:
    """Its key is the straight way, a lower bound until it is planned; the far one stays after."""
    assert order(with_explore(CFG, by_cost=True)) == [(2, True), (1, False), (3, True)]


def test_by_cost_the_goal_driven_to_keeps_its_bonus_when_it_is_stranded() -> None:
    """The frontier 9 m off is the goal driven to: ``keep_bonus`` cheaper, still after the graph's 6 m
    with the default 3 m bonus, before it with a larger one."""
    cfg = with_explore(CFG, by_cost=True)
    assert order(cfg, current=(-9.0, 0.0))[1:] == [(1, False), (3, True)]
    assert order(with_explore(cfg, by_cost=True, keep_bonus=4.0), current=(-9.0, 0.0))[1:] == [
        (3, True),
        (1, False),
    ]
