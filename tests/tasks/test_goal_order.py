"""The goal choice's order26 keys: a frontier's nearest point with clearance must be free
(``strategy.explore.reach_free``), and the goal driven to keeps a share of its cost
(``strategy.explore.keep_ratio``)."""

from __future__ import annotations

import dataclasses

import numpy as np

from pico.config import Config, default_config
from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind
from pico.strategy.planner import CostMap
from pico.strategy.tremaux import Marks, goals
from pico.tasks.goal_choice import GoalChoice, reachable_point
from pico.tasks.params import explore_params

CFG = default_config()


def with_explore(cfg: Config, **changes: object) -> Config:
    explore = dataclasses.replace(cfg.strategy.explore, **changes)  # type: ignore[arg-type]
    return dataclasses.replace(cfg, strategy=dataclasses.replace(cfg.strategy, explore=explore))


def half_known() -> CostMap:
    """1 m square, 5 cm cells, no wall near: the left half free, the right half unknown."""
    cost = np.ones((20, 20))
    cost[:, 10:] = np.inf
    return CostMap(0.05, (0.0, 0.0), np.full((20, 20), 1.0), cost, 0.32)


def test_off_a_point_with_clearance_in_the_unknown_is_kept() -> None:
    assert reachable_point(half_known(), (0.56, 0.5), free=False) == (0.56, 0.5)


def test_reach_free_takes_the_nearest_free_cell_instead() -> None:
    """The frontier lies in the unknown just past the free ground: no plan may end there."""
    x, y = reachable_point(half_known(), (0.56, 0.5), free=True)
    assert x < 0.5 and abs(x - 0.475) < 1e-9 and abs(y - 0.5) < 0.03


def test_reach_free_keeps_a_free_point() -> None:
    assert reachable_point(half_known(), (0.3, 0.5), free=True) == (0.3, 0.5)


def ranked(cfg: Config, current: tuple[float, float] | None) -> list[int]:
    """PICO at the junction 0; frontiers 6 m one way and 2.5 m the other."""

    def n(kind: NodeKind, x: float) -> GraphNode:
        return GraphNode(kind, x, 0.0, 0.5, False, False, 0.0)

    graph = JunctionGraph(
        (n(NodeKind.JUNCTION, 0.0), n(NodeKind.FRONTIER, 6.0), n(NodeKind.FRONTIER, -2.5)),
        (
            GraphEdge(0, 1, 6.0, np.array([[0.0, 0.0], [6.0, 0.0]])),
            GraphEdge(0, 2, 2.5, np.array([[0.0, 0.0], [-2.5, 0.0]])),
        ),
    )
    found = goals(graph, Marks.none(graph), {0: 0.0}, cfg.strategy.tremaux)
    return [g.node for g in GoalChoice(explore_params(cfg)).ranked(graph, found, current)]


def test_the_bonus_alone_leaves_a_far_goal_for_a_near_one_the_other_way() -> None:
    """6 m less the 3 m bonus is dearer than 2.5 m: off the goal 6 m away."""
    assert ranked(with_explore(CFG, keep_ratio=1.0), current=(6.0, 0.0)) == [2, 1]


def test_keep_ratio_keeps_the_goal_driven_to() -> None:
    """0.8 x 6 m less 3 m is 1.8 m: the 2.5 m goal is not clearly cheaper; with no goal driven to
    the nearest is first as before."""
    cfg = with_explore(CFG, keep_ratio=0.8)
    assert ranked(cfg, current=(6.0, 0.0)) == [1, 2]
    assert ranked(cfg, current=None) == [2, 1]
