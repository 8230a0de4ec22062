"""The doors perception saw away from every dead end, as door candidates of their own: the last resort.

The junction graph's door candidates are its dead ends near a recognised door (``graph.mark_doors``).
A door that closes a corridor close to a junction, or one the skeleton's line does not reach, lies
at no dead end, and once every dead end is rung PICO had no goal left and drove Pledge's spells
until Pledge happened to ring it (gen:2 under ``order = "hand"``: 260 s of spells; three doors seen,
two at the dead ends rung, the third 2 m from any end). With no other goal left, each such door
becomes a dead end node at a stand in front of it, joined to the nearest node by a straight edge
that ends square to the door (so ``beyond.outward`` and the ring's end wall point at it).

Pure numpy on the planner's clearance; no IO.
"""

from __future__ import annotations

import math

import numpy as np

from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind
from pico.strategy.planner import CostMap

# The stand is looked for this far from the door's centre (m): the band's 0.3 m and a little, well
# within the rules' 1.3 m.
_RADII = (0.45, 0.6, 0.75)
_DIRECTIONS = 24
_APPROACH = 0.5  # m of the edge's straight end before the stand, along the door's normal


def door_spots(
    graph: JunctionGraph, doors: list[tuple[float, float]], costs: CostMap, near: float
) -> JunctionGraph:
    """``graph`` with a door candidate for each door in ``doors`` farther than ``near`` from every
    dead end (those are candidates already), standing where the planner's clearance is greatest
    around it; a door with no such stand is left out."""
    if not graph.nodes:
        return graph
    ends = [(n.x, n.y) for n in graph.nodes if n.kind is NodeKind.DEAD_END]
    angles = np.linspace(0.0, 2.0 * math.pi, _DIRECTIONS, endpoint=False)
    nodes, edges = list(graph.nodes), list(graph.edges)
    for dx, dy in doors:
        if any(math.hypot(dx - x, dy - y) <= near for x, y in ends):
            continue
        r = np.repeat(np.array(_RADII), _DIRECTIONS)
        a = np.tile(angles, len(_RADII))
        spots = np.column_stack([dx + r * np.cos(a), dy + r * np.sin(a)])
        clear = costs.clearance_at(spots)
        if not np.any(clear >= costs.hard_clearance):
            continue
        k = int(np.argmax(np.where(clear >= costs.hard_clearance, clear, -np.inf)))
        sx, sy = float(spots[k, 0]), float(spots[k, 1])
        ux, uy = (dx - sx) / r[k], (dy - sy) / r[k]  # the stand's way to the door
        join = graph.nearest_node(sx, sy)
        start = np.array([[nodes[join].x, nodes[join].y]])
        approach = np.column_stack(
            [sx - ux * np.linspace(_APPROACH, 0.0, 11), sy - uy * np.linspace(_APPROACH, 0.0, 11)]
        )
        points = np.vstack([start, approach])
        length = float(np.hypot(*np.diff(points, axis=0).T).sum())
        nodes.append(
            GraphNode(
                kind=NodeKind.DEAD_END,
                x=sx,
                y=sy,
                clearance=float(clear[k]),
                open_space=False,
                exit_candidate=False,
                boundary_distance=graph.nodes[join].boundary_distance,
                exit_distance=graph.nodes[join].exit_distance,
                door_candidate=True,
            )
        )
        edges.append(GraphEdge(join, len(nodes) - 1, length, points))
    return JunctionGraph(tuple(nodes), tuple(edges))
