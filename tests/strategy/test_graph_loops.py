"""The skeleton's lines traced into edges: a staircase's corner beside a junction is no loop with
``strategy.graph.enclosing_loops`` (cand28: degraded gen:51 lost the door's corridor end so)."""

from __future__ import annotations

import numpy as np

from pico.config import default_config
from pico.strategy.graph import _cluster, _trace
from pico.strategy.skeleton import neighbourhood


def corner_junction() -> tuple[np.ndarray, dict[tuple[int, int], int]]:
    """Lines from the west and the north meet at (5, 5); the third leaves south one cell, then a
    corner cell (6, 6), diagonal to the junction, and on south-east to the end (10, 10)."""
    sk = np.zeros((12, 12), dtype=bool)
    sk[5, 0:6] = True
    sk[0:5, 5] = True
    sk[6, 5] = sk[6, 6] = True
    for k in range(7, 11):
        sk[k, k] = True
    count, crossings = neighbourhood(sk)
    return sk, _cluster(sk & ((count == 1) | ((count >= 3) & (crossings >= 3))))


def test_the_nodes_are_the_three_ends_and_the_junction() -> None:
    _, node_of = corner_junction()
    assert sorted(node_of) == [(0, 5), (5, 0), (5, 5), (10, 10)]


def test_off_the_corner_closes_a_loop_and_the_line_beyond_is_lost() -> None:
    sk, node_of = corner_junction()
    j, end = node_of[(5, 5)], node_of[(10, 10)]
    lines = {(a, b) for a, b, _ in _trace(sk, node_of, False)}
    assert (j, j) in lines and (j, end) not in lines and (end, j) not in lines


def test_on_the_line_runs_through_the_corner_to_its_end() -> None:
    sk, node_of = corner_junction()
    j, end = node_of[(5, 5)], node_of[(10, 10)]
    lines = {(a, b): cells for a, b, cells in _trace(sk, node_of, True)}
    assert (j, j) not in lines and lines[(j, end)] == [
        (5, 5),
        (6, 5),
        (6, 6),
        (7, 7),
        (8, 8),
        (9, 9),
        (10, 10),
    ]
    assert len(lines) == 3


def test_on_a_loop_round_a_cell_still_closes() -> None:
    """A junction with a diamond of four cells round (6, 6) beside it: that loop can enclose a cell."""
    sk = np.zeros((10, 10), dtype=bool)
    sk[5, 0:6] = True
    sk[0:5, 5] = True
    sk[6, 5] = sk[7, 6] = sk[6, 7] = sk[5, 6] = False
    for cell in ((6, 5), (7, 6), (6, 7), (5, 6)):
        sk[cell] = True
    count, crossings = neighbourhood(sk)
    node_of = _cluster(sk & ((count == 1) | ((count >= 3) & (crossings >= 3))))
    loops = [cells for a, b, cells in _trace(sk, node_of, True) if a == b]
    assert len(loops) == 1 and len(loops[0]) >= 5


def test_by_default_the_line_runs_through_the_corner() -> None:
    """On since stop 29 (docs/bench.md, def29): set back to off, this fails."""
    sk, node_of = corner_junction()
    j, end = node_of[(5, 5)], node_of[(10, 10)]
    lines = {(a, b) for a, b, _ in _trace(sk, node_of, default_config().strategy.graph.enclosing_loops)}
    assert (j, j) not in lines and (j, end) in lines
