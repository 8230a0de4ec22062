"""Trémaux's marks on the map: passes per cell, read back onto whichever graph is built next."""

from __future__ import annotations

import numpy as np

from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind
from pico.strategy.passes import PassMarks, edge_walks, marks_for


def node(x: float, kind: NodeKind = NodeKind.JUNCTION) -> GraphNode:
    return GraphNode(kind=kind, x=x, y=0.0, clearance=0.3, open_space=False, exit_candidate=False,
                     boundary_distance=1.0)  # fmt: skip


def corridor(*xs: float) -> JunctionGraph:
    """Nodes at ``xs`` along y = 0, an edge between each two in a row (skeleton points every 5 cm)."""
    edges = []
    for i in range(len(xs) - 1):
        x = np.arange(xs[i], xs[i + 1] + 1e-9, 0.05)
        edges.append(GraphEdge(i, i + 1, xs[i + 1] - xs[i], np.column_stack((x, np.zeros_like(x)))))
    return JunctionGraph(tuple(node(x) for x in xs), tuple(edges))


def drive(marks: PassMarks, x0: float, x1: float) -> None:
    for x in np.linspace(x0, x1, int(abs(x1 - x0) / 0.025) + 1):
        marks.visit(float(x), 0.0)


def test_a_walk_there_and_back_marks_the_corridor_twice() -> None:
    marks = PassMarks(0.05, 0.25)
    drive(marks, 0.0, 4.0)
    assert edge_walks(corridor(0.0, 4.0), marks) == (1,)
    drive(marks, 4.0, 0.0)
    assert edge_walks(corridor(0.0, 4.0), marks) == (2,)


def test_the_marks_survive_a_rebuild_that_splits_an_edge() -> None:
    """The first graph has one edge; the next, with a junction found in its middle, two: both
    halves carry the walk, and the corridor beyond (not driven) none."""
    marks = PassMarks(0.05, 0.25)
    drive(marks, 0.0, 4.0)
    assert edge_walks(corridor(0.0, 4.0), marks) == (1,)
    assert edge_walks(corridor(0.0, 2.0, 4.0, 6.0), marks) == (1, 1, 0)


def test_rung_door_candidates_and_the_door_found_carry_over_by_position() -> None:
    g = corridor(0.0, 2.0, 4.0)
    m = marks_for(g, PassMarks(0.05, 0.25), [(4.1, 0.0)], 0.5, door_found=False)
    assert m.rung == frozenset({2}) and not m.door_found and m.walked == (0, 0)
    assert m.rings == 1  # the ring counts, for the next candidate's price (ring_growth)
