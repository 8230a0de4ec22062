"""Trémaux's marks on the junction graph, and the choice at each node.

Trémaux's rules, on the graph's edges (passages) rather than on cells:
each passage PICO walks is marked once more, and none is walked more than
twice. Arriving at a junction seen before by a new passage, PICO turns back
along it; otherwise it takes an unmarked passage if there is one, else a
passage marked once (back the way it came), never one marked twice.

On top of the rules:

- A dead end that the laser shows closed is never entered: its passage is
  not a choice at all.
- Door candidates (dead ends that passed the door checks) are entered and
  rung once each, and (``choose``; ``goals`` with ``ring = "last"``) only when no other way is left: no unmarked passage
  anywhere leads to anything but a dead end. By then Trémaux's walk may have
  passed a candidate's junction for the last time, so the candidates are
  toured by the shortest ways (these walks are outside the marks' limit of
  two). The rules have exactly one door, so once it is found no other dead
  end is rung.
- Among the passages one may take, the frontier heuristic picks the one
  with the shortest way to an unexplored frontier, each frontier's distance
  inflated by ``boundary_weight`` times how far inside the walls' bounding
  box it lies: the exit is on the outer boundary. Without a frontier in
  reach, the shortest passage.

Pure functions of the graph and the marks; marks are immutable values.
"""

from __future__ import annotations

import heapq
import math
from dataclasses import dataclass, replace

from pico.strategy.config import TremauxConfig
from pico.strategy.graph import JunctionGraph, NodeKind


@dataclass(frozen=True, slots=True)
class Marks:
    """How often each edge (by index) was walked, which door candidates were rung, whether the door opened,
    and how many rings were made so far without finding it."""

    walked: tuple[int, ...]
    rung: frozenset[int] = frozenset()
    door_found: bool = False
    rings: int = 0

    @classmethod
    def none(cls, graph: JunctionGraph) -> Marks:
        return cls(walked=(0,) * len(graph.edges))


@dataclass(frozen=True, slots=True)
class Step:
    """What to do at a node: walk ``edge``, ring the door here, or (neither) no way is left."""

    edge: int | None = None
    ring: bool = False


def walked(marks: Marks, edge: int) -> Marks:
    """The marks once ``edge`` has been walked (from either end)."""
    counts = list(marks.walked)
    counts[edge] += 1
    return replace(marks, walked=tuple(counts))


def rang(marks: Marks, node: int, opened: bool) -> Marks:
    """The marks once the bell was rung at ``node`` and the door did or did not open."""
    return replace(marks, rung=marks.rung | {node}, door_found=marks.door_found or opened)


def ringable(graph: JunctionGraph, marks: Marks, node: int) -> bool:
    """A door candidate not rung yet, while the door has not been found."""
    return graph.nodes[node].door_candidate and node not in marks.rung and not marks.door_found


def closed(graph: JunctionGraph, marks: Marks, node: int) -> bool:
    """A dead end PICO may not enter: the laser shows it closed and it is no door left to ring."""
    return graph.nodes[node].kind is NodeKind.DEAD_END and not ringable(graph, marks, node)


def choose(graph: JunctionGraph, marks: Marks, at: int, came_by: int | None, cfg: TremauxConfig) -> Step:
    """The step at node ``at``, reached by edge ``came_by`` (None at the start), ``marks`` including it."""
    node = graph.nodes[at]
    edges = graph.incident(at)
    if node.kind is not NodeKind.JUNCTION:
        if ringable(graph, marks, at):
            return Step(ring=True)
        back = [e for e in edges if marks.walked[e] < 2]
        return Step(edge=back[0]) if back else _tour(graph, marks, at)
    if (
        came_by is not None
        and marks.walked[came_by] == 1
        and graph.edges[came_by].a != graph.edges[came_by].b
    ):
        others = [e for e in edges if e != came_by]
        if any(marks.walked[e] for e in others):
            return Step(edge=came_by)  # a junction seen before, by a new passage: turn back
    fresh = [e for e in edges if marks.walked[e] == 0 and not closed(graph, marks, _far(graph, e, at))]
    ways_on = [e for e in fresh if graph.nodes[_far(graph, e, at)].kind is not NodeKind.DEAD_END]
    if ways_on:
        return Step(edge=_best(graph, marks, at, ways_on, cfg))
    if not _other_way_left(graph, marks):  # door candidates: the last resort
        return Step(edge=_best(graph, marks, at, fresh, cfg)) if fresh else _tour(graph, marks, at)
    once = [e for e in edges if marks.walked[e] == 1]
    if came_by is not None and came_by in once:
        return Step(edge=came_by)
    return Step(edge=once[0] if once else None)


def _tour(graph: JunctionGraph, marks: Marks, at: int) -> Step:
    """The first edge of the shortest way to the nearest door candidate not rung yet, however often
    its passages were walked: Trémaux's walk may have left a candidate's junction behind before no
    other way was left. No step when none is left."""
    dist, first = {at: 0.0}, {at: -1}
    queue = [(0.0, at)]
    while queue:
        d, n = heapq.heappop(queue)
        if d > dist[n]:
            continue
        if ringable(graph, marks, n):
            return Step(edge=first[n])
        for e in graph.incident(n):
            m = graph.edges[e].other(n)
            nd = d + graph.edges[e].length
            if not closed(graph, marks, m) and nd < dist.get(m, math.inf):
                dist[m], first[m] = nd, first[n] if n != at else e
                heapq.heappush(queue, (nd, m))
    return Step()


def _far(graph: JunctionGraph, edge: int, at: int) -> int:
    return graph.edges[edge].other(at)


def _other_way_left(graph: JunctionGraph, marks: Marks) -> bool:
    """Whether some unmarked passage anywhere leads on to something other than a dead end."""
    return any(
        marks.walked[i] == 0
        and graph.nodes[e.a].kind is not NodeKind.DEAD_END
        and graph.nodes[e.b].kind is not NodeKind.DEAD_END
        for i, e in enumerate(graph.edges)
    )


def _best(graph: JunctionGraph, marks: Marks, at: int, choices: list[int], cfg: TremauxConfig) -> int:
    """The choice with the cheapest way to a frontier (boundary-biased), else the shortest."""
    scores = []
    for e in choices:
        far = _far(graph, e, at)
        to_frontier = _nearest_frontier(graph, marks, far, avoid=at, cfg=cfg)
        scores.append((graph.edges[e].length + to_frontier, graph.edges[e].length, e))
    return min(scores)[2]


def _nearest_frontier(
    graph: JunctionGraph, marks: Marks, start: int, *, avoid: int, cfg: TremauxConfig
) -> float:
    """Dijkstra from ``start`` over passages not walked twice, not through ``avoid`` or closed dead
    ends: the least (distance + boundary_weight x inside distance) over the frontiers; 0 when
    ``start`` is one, inf when none is in reach."""
    best = math.inf
    dist = {start: 0.0}
    queue = [(0.0, start)]
    while queue:
        d, n = heapq.heappop(queue)
        if d > dist.get(n, math.inf) or d >= best:
            continue
        node = graph.nodes[n]
        if node.kind is NodeKind.FRONTIER:
            best = min(best, d + cfg.boundary_weight * node.to_exit)
        for e in graph.incident(n):
            m = graph.edges[e].other(n)
            if marks.walked[e] >= 2 or m == avoid or closed(graph, marks, m):
                continue
            nd = d + graph.edges[e].length
            if nd < dist.get(m, math.inf):
                dist[m] = nd
                heapq.heappush(queue, (nd, m))
    return best


@dataclass(frozen=True, slots=True)
class Goal:
    """A node to drive to, with what it costs by the frontier heuristic; ``ring``: ring the bell there."""

    node: int
    cost: float
    ring: bool


def goals(graph: JunctionGraph, marks: Marks, at: dict[int, float], cfg: TremauxConfig) -> list[Goal]:
    """Where to go with a map, cheapest first, from where PICO is: ``at`` gives the way (m) to the
    nodes it may start from (the two ends of the edge it is on). The choice of ``choose`` made for
    a planner that can drive to any node rather than one passage at a time.

    - The frontiers, each costing its way along the graph plus ``boundary_weight`` times how far
      inside the walls' bounding box it lies. The ways run through passages walked less than twice,
      as Trémaux's rule wants; only if that leaves no frontier in reach, through any passage.
    - The door candidates not rung yet, by the same cost (none once the door is found): with
      ``cfg.ring`` "last" only when no frontier is left (the issue's rule), with "by_cost" beside the
      frontiers, each ``ring_cost`` dearer (the stop, the ring and the door's wait, in metres of
      driving), with "passing" beside them, each ``pass_cost`` dearer (a ring on the pass: the stop
      and the request, no wait), through any passage. Each ring made without finding the door adds
      ``ring_growth`` to that: the maze may have no door (the micromouse escape set), and a detour
      into a dead end that was no door is the more likely the more of them were not. A candidate
      whose end wall is the maze's outer wall (``outer_wall``) is ``outer_cost`` dearer still: the
      door closes a way on to the exit, and behind an outer wall lies the outside.
    - Closed dead ends are never a goal, nor a way through.
    """

    def cost(n: int, d: float) -> float:
        return d + cfg.boundary_weight * graph.nodes[n].to_exit

    ends: list[Goal] = []
    for limit in (2, math.inf):
        found = reachable(graph, marks, at, limit)
        ends = [
            Goal(n, cost(n, d), ring=False)
            for n, d in found.items()
            if graph.nodes[n].kind is NodeKind.FRONTIER
        ]
        if ends:
            break
    if ends and cfg.ring == "last":
        return sorted(ends, key=lambda g: g.cost)
    # ``found`` is now every node reachable through any passage: the door candidates among them.
    anywhere = found if limit == math.inf else reachable(graph, marks, at, math.inf)
    stop = cfg.pass_cost if cfg.ring == "passing" else cfg.ring_cost
    extra = stop + cfg.ring_growth * marks.rings if ends else 0.0
    doors = [
        Goal(n, cost(n, d) + extra + (cfg.outer_cost if graph.nodes[n].outer_wall else 0.0), ring=True)
        for n, d in anywhere.items()
        if ringable(graph, marks, n)
    ]
    return sorted(ends + doors, key=lambda g: g.cost)


def reachable(graph: JunctionGraph, marks: Marks, start: dict[int, float], limit: float) -> dict[int, float]:
    """Graph distance from the ``start`` nodes (with their initial distances) to every node
    reachable through passages walked fewer than ``limit`` times, never through a closed dead end
    (one may end there: it is dropped later)."""
    dist = dict(start)
    queue = [(d, n) for n, d in start.items()]
    heapq.heapify(queue)
    while queue:
        d, n = heapq.heappop(queue)
        if d > dist[n]:
            continue
        if n not in start and graph.nodes[n].kind is not NodeKind.JUNCTION:
            continue  # an end leads nowhere further
        for e in graph.incident(n):
            m = graph.edges[e].other(n)
            if marks.walked[e] >= limit or closed(graph, marks, m):
                continue
            nd = d + graph.edges[e].length
            if nd < dist.get(m, math.inf):
                dist[m] = nd
                heapq.heappush(queue, (nd, m))
    return dist
