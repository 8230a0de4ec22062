"""A side of the free space that borders the unseen, with no line's end reaching it, is a frontier
of its own (``strategy.graph.side_frontier``, side29: clean gen:12 with walls_stop_beams left a
room's 3 m side unseen, had "0 frontiers" from 87 s on and ran out of time)."""

from __future__ import annotations

import dataclasses

import numpy as np

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.graph import NodeKind, build_graph

CFG = default_config()


def room(side_seen: bool) -> OccupancyGrid:
    """A closed corridor 1.2 m wide from x = 0.5 to 4.5 m whose upper wall is seen only over
    x 0.5-1.5 and 3.5-4.5 m: between, the free cells end at y = 1.55 m on cells not yet free nor
    a wall (a ray or two crossed them), the rest unseen (with ``side_seen``, a wall all along)."""
    lo = CFG.occupancy
    logodds = np.zeros((60, 100), dtype=np.float32)
    logodds[8:32, 10:91] = lo.logodds_min
    logodds[8, 10:91] = lo.logodds_max
    logodds[8:33, 10] = logodds[8:33, 90] = lo.logodds_max
    logodds[32, 10:31] = logodds[32, 70:91] = lo.logodds_max
    if side_seen:
        logodds[32, 31:70] = lo.logodds_max
    else:
        logodds[32, 31:70] = -0.8  # crossed once or twice: known, not free
    grid = OccupancyGrid(lo)
    grid.replace((0, 0), logodds)
    return grid


def frontiers(grid: OccupancyGrid, side: float) -> list[tuple[float, float]]:
    cfg = dataclasses.replace(CFG.strategy.graph, side_frontier=side)
    graph = build_graph(grid, cfg)
    assert not [e for e in graph.edges if e.a >= len(graph.nodes) or e.b >= len(graph.nodes)]
    return [(round(n.x, 2), round(n.y, 2)) for n in graph.nodes if n.kind is NodeKind.FRONTIER]


def test_off_the_unseen_side_holds_no_frontier() -> None:
    assert frontiers(room(False), 0.0) == []


def test_on_the_unseen_side_is_one_frontier_at_its_middle_on_no_edge() -> None:
    (at,) = frontiers(room(False), 0.5)
    assert 2.2 < at[0] < 2.8 and 1.4 < at[1] < 1.6  # on the free cells' edge, midway along the gap
    graph = build_graph(room(False), dataclasses.replace(CFG.strategy.graph, side_frontier=0.5))
    (i,) = [k for k, n in enumerate(graph.nodes) if n.kind is NodeKind.FRONTIER]
    assert not graph.incident(i)  # stranded: the planner tries it


def test_a_walled_side_or_a_stretch_shorter_than_the_key_is_none() -> None:
    assert frontiers(room(True), 0.5) == []
    assert frontiers(room(False), 2.5) == []  # the gap is 1.95 m long


def test_by_default_the_unseen_side_is_a_frontier() -> None:
    """On since stop 29 (docs/bench.md, def29): set back to 0, this fails."""
    assert len(frontiers(room(False), CFG.strategy.graph.side_frontier)) == 1


def mouth() -> OccupancyGrid:
    """The corridor of ``room`` with its upper wall seen all along but for a 1 m stretch (x 2-3 m)
    crossed by a ray or two: the mouth of a side corridor seen in part."""
    grid = room(True)
    logodds = grid.logodds.copy()
    logodds[32, 40:60] = -0.8
    grid.replace((0, 0), logodds)
    return grid


def test_a_side_corridor_s_mouth_is_a_frontier_by_default_and_not_at_half_a_metre() -> None:
    """Micromouse other-world85fin-1985 (mouth40): beside a 1 m mouth the free cells with the graph's
    clearance run 0.4 m at most, short of the 0.5 m the key was; the way out lay behind it, and the
    graph held "0 frontiers" from 725 s to the end of time."""
    assert frontiers(mouth(), 0.5) == []
    (at,) = frontiers(mouth(), CFG.strategy.graph.side_frontier)
    assert 2.3 < at[0] < 2.7 and 1.4 < at[1] < 1.6
