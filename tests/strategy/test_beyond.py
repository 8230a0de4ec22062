"""A dead end holds the door only if the map has not seen ground behind its end wall."""

from __future__ import annotations

import numpy as np

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.beyond import plausible_doors
from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind

OCC = default_config().occupancy


def dead_end(seen_behind: bool) -> tuple[JunctionGraph, OccupancyGrid]:
    """A corridor along +x from a junction at x = 0 to a dead end at x = 1 m, its end wall at x = 1.3 m;
    behind the wall free ground (seen from elsewhere) or nothing seen."""
    grid = OccupancyGrid(OCC)
    r = grid.resolution
    logodds = np.zeros((40, 80), dtype=np.float32)  # x from -1 m, y from -1 m, 5 cm cells
    x = -1.0 + (np.arange(80) + 0.5) * r
    logodds[10:30, (x > -0.5) & (x < 1.3)] = OCC.logodds_min  # the corridor, free
    logodds[10:30, (x >= 1.3) & (x < 1.35)] = OCC.logodds_max  # the end wall
    if seen_behind:
        logodds[10:30, (x >= 1.35) & (x < 2.5)] = OCC.logodds_min
    grid.replace((-20, -20), logodds)
    pts = np.column_stack((np.arange(0.0, 1.001, 0.05), np.zeros(21)))
    nodes = (
        GraphNode(NodeKind.JUNCTION, 0.0, 0.0, 0.5, False, False, 1.0),
        GraphNode(NodeKind.DEAD_END, 1.0, 0.0, 0.3, False, False, 1.0, door_candidate=True),
    )
    return JunctionGraph(nodes, (GraphEdge(0, 1, 1.0, pts),)), grid


def test_a_candidate_with_seen_ground_behind_its_end_wall_is_dropped_one_with_none_kept() -> None:
    depth = default_config().strategy.explore.beyond_depth
    kept = plausible_doors(*dead_end(seen_behind=False), depth)
    dropped = plausible_doors(*dead_end(seen_behind=True), depth)
    assert kept.nodes[1].door_candidate and not dropped.nodes[1].door_candidate
    assert dropped.nodes[1].kind is NodeKind.DEAD_END
