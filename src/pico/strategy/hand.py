"""The goals in a wall follower's order: depth first on the junction graph, the branches by Pledge's hand.

``strategy.tremaux.order = "hand"``. The nearest frontier jumps between branches as the map grows,
leaving half-explored ones to come back to; a wall follower finishes the branch it is in before it
leaves it. This order walks the graph depth first from where PICO is, taking at each junction the
branches right first, then straight, then left, relative to the way it arrives there (the right
hand, as ``strategy.pledge`` follows the right wall), and the way back last. The first goal the walk
meets is the one Pledge's hand would reach next: the subtree ahead is finished before the walk
backtracks to the newest junction with a branch left. The goal set itself (Trémaux's limit,
closed dead ends, the door candidates) is ``tremaux.goals``'s; this only orders it.

Pure functions of the graph and the marks.
"""

from __future__ import annotations

import math

import numpy as np

from pico.strategy.graph import JunctionGraph, NodeKind
from pico.strategy.tremaux import Goal, Marks, closed
from pico.types import FloatArray

# How far along an edge its direction at a node is read (m): past the junction's own cells, short
# of a corridor's first turn.
_REACH = 0.5
# The way back: a branch within this angle (rad) of straight behind is taken last, even if a little
# to the right of behind (the skeleton's lines are not straight at a junction).
_BACK = 0.5


def hand_key(relative: float) -> float:
    """The sort key of a branch leaving at ``relative`` rad from the arrival heading (left positive):
    right first, then straight, left, and straight back last."""
    return (relative + math.pi - _BACK) % (2.0 * math.pi)


def leaving(graph: JunctionGraph, edge: int, node: int) -> float:
    """The heading (rad, map frame) in which ``edge`` leaves ``node``, read ``_REACH`` along it."""
    e = graph.edges[edge]
    pts = e.points if e.a == node else e.points[::-1]
    return _heading_along(pts, 0)


def _heading_along(pts: FloatArray, k: int, start: tuple[float, float] | None = None) -> float:
    """The heading from ``start`` (point ``k`` of a polyline if None) to the polyline's point
    ``_REACH`` past point ``k`` (or its last)."""
    steps = np.hypot(*np.diff(pts[k:], axis=0).T)
    ahead = min(k + 1 + int(np.searchsorted(np.cumsum(steps), _REACH)), len(pts) - 1)
    x0, y0 = (float(pts[k][0]), float(pts[k][1])) if start is None else start
    return math.atan2(float(pts[ahead][1]) - y0, float(pts[ahead][0]) - x0)


def _wrap(a: float) -> float:
    return math.atan2(math.sin(a), math.cos(a))


def starts(graph: JunctionGraph, x: float, y: float, heading: float) -> list[tuple[int, float]]:
    """Where the walk starts from PICO at (x, y) moving along ``heading``: (node, arrival heading)
    in the hand's order. In a junction's crossing (within its clearance), that junction; on an edge,
    its two ends, the one ahead first (right first of two ways ahead), each arrived at along the
    edge."""
    near = [
        (math.hypot(n.x - x, n.y - y), i)
        for i, n in enumerate(graph.nodes)
        if n.kind is NodeKind.JUNCTION and math.hypot(n.x - x, n.y - y) <= n.clearance
    ]
    if near:
        return [(min(near)[1], heading)]
    if not graph.edges:
        return [(graph.nearest_node(x, y), heading)] if graph.nodes else []
    dist = [float(np.min(np.hypot(e.points[:, 0] - x, e.points[:, 1] - y))) for e in graph.edges]
    i = int(np.argmin(dist))
    e = graph.edges[i]
    k = int(np.argmin(np.hypot(e.points[:, 0] - x, e.points[:, 1] - y)))
    if e.a == e.b:
        return [(e.a, heading)]
    out = []
    for end, pts, j in ((e.b, e.points, k), (e.a, e.points[::-1], len(e.points) - 1 - k)):
        towards = _heading_along(pts, j, (x, y))
        arrive = leaving(graph, i, end) + math.pi
        out.append((hand_key(_wrap(towards - heading)), end, arrive))
    return [(n, a) for _, n, a in sorted(out)]


def hand_order(
    graph: JunctionGraph, marks: Marks, found: list[Goal], at: tuple[float, float], heading: float
) -> list[Goal]:
    """``found`` (the goals of ``tremaux.goals``) reordered: first those the hand's depth-first walk
    from PICO at ``at`` (moving along ``heading``) meets, in the order it meets them (through
    passages walked fewer than twice, never through a closed dead end or past an end), then the
    rest by their cost."""
    wanted = {g.node: g for g in found}
    seen: set[int] = set()
    order: list[Goal] = []
    # An explicit stack of (node, arrival heading): the graph of a 16 m maze has a few hundred nodes.
    stack = list(reversed(starts(graph, *at, heading)))
    while stack:
        node, arrive = stack.pop()
        if node in seen:
            continue
        seen.add(node)
        if node in wanted:
            order.append(wanted[node])
        if graph.nodes[node].kind is not NodeKind.JUNCTION:
            continue  # an end leads nowhere further
        branches = []
        for e in graph.incident(node):
            far = graph.edges[e].other(node)
            if far in seen or marks.walked[e] >= 2 or closed(graph, marks, far):
                continue
            turn = _wrap(leaving(graph, e, node) - arrive)
            branches.append((hand_key(turn), e, far))
        for _, e, far in sorted(branches, reverse=True):  # the stack pops the rightmost first
            stack.append((far, leaving(graph, e, far) + math.pi))
    met = {g.node for g in order}
    return order + [g for g in found if g.node not in met]
