"""The explorer's choice of a goal at each rebuild: the junction graph, Trémaux's marks, a plan.

From the localiser's grid it builds the junction graph, marks the door candidates near the doors
perception saw, reads Trémaux's marks (``strategy.passes``), ranks the goals
(``strategy.tremaux.goals``) and plans to the cheapest one it can reach with clearance
(``strategy.planner``). It keeps what the choice needs from one rebuild to the next: the goals
left aside until a time, and the frontiers PICO drove on from (seen as far as they go), but for
those from which the scan showed the outside (``exit_frontier_reach``): past an exit a beam maps
nothing, so the frontier stays one on the map for ever, and reaching it drives on out (once).
State, no IO, no clock: ``now`` comes with each call.
"""

from __future__ import annotations

import heapq
import logging
import math
from dataclasses import dataclass, replace

import numpy as np

from pico.mapping.grid import BoolArray, OccupancyGrid
from pico.strategy.beyond import plausible_doors, sealed_at, sealed_ends
from pico.strategy.door_spots import door_spots
from pico.strategy.graph import (
    GraphNode,
    JunctionGraph,
    NodeKind,
    build_graph,
    mark_doors,
    with_exit_distances,
)
from pico.strategy.hand import hand_order
from pico.strategy.outer import outer_ends
from pico.strategy.passes import PassMarks, marks_for
from pico.strategy.planner import CostMap, Plan, cost_map, plan
from pico.strategy.reach import nearest_seeing, reachable
from pico.strategy.tour import toured
from pico.strategy.tremaux import Goal, Marks, goals, ringable
from pico.strategy.way_out import Sighting
from pico.tasks.explore_params import ExploreParams
from pico.types import FloatArray, Odometry

log = logging.getLogger("pico.tasks.goal_choice")


@dataclass(frozen=True, slots=True)
class Choice:
    """A rebuild's outcome: the graph it chose on and the goal with the way to it, or why none."""

    graph: JunctionGraph  # no nodes: the first scans not yet mapped, or a skeleton of one loop
    goal: Goal | None
    at: tuple[float, float] | None  # the goal node's place (map frame)
    path: FloatArray | None
    why: str  # with no goal: what the graph held, for the log
    reached_frontier: bool = False  # a frontier PICO stands at was counted seen through in this choice
    out: Sighting | None = None  # the goal is the frontier PICO stands at, the outside seen from it: out


class GoalChoice:
    def __init__(self, p: ExploreParams) -> None:
        self.p = p
        self.blocked: list[tuple[float, float, float]] = []  # goals left aside: x, y, until
        self.visited: list[tuple[float, float]] = []  # frontiers PICO drove on from: seen as far as they go
        # Of those, the ones whose scan showed the outside, not yet pushed out from: still frontiers.
        self.exits: list[tuple[float, float, Sighting]] = []
        self._last: tuple[float, float] | None = None  # PICO's place at the last choice: its way of travel
        self._heading = 0.0
        self._sealed: tuple[tuple[float, float], ...] = ()  # the sealed ends of the last rebuild

    def leave_aside(self, at: tuple[float, float], until: float) -> None:
        self.blocked.append((at[0], at[1], until))

    def reached(self, at: tuple[float, float], out: Sighting | None) -> None:
        """PICO stands at the frontier ``at``: seen as far as it goes, unless the scan shows the
        outside from it (``out``, None with ``exit_frontier_reach`` off)."""
        self.visited.append(at)
        if out is not None:
            self.exits.append((at[0], at[1], out))

    def choose(
        self,
        now: float,
        grid: OccupancyGrid,
        odom: Odometry,
        *,
        doors: list[tuple[float, float]],
        passes: PassMarks,
        rung_at: list[tuple[float, float]],
        door_found: bool,
        current: tuple[float, float] | None,
        outside: Sighting | None = None,
    ) -> Choice:
        """The goal to drive to now, from PICO's pose; ``current`` is the goal driven to so far (kept
        unless another is clearly cheaper). A goal that cannot be planned to is left aside for
        ``blocked_time``; a frontier PICO stands at counts as seen through, but for one from which
        the outside was seen (``outside``: the live scan's, near; or as it was when PICO reached it):
        that one is the goal, with ``out`` to push out through its opening, once."""
        e = self.p.explore
        self.blocked = [b for b in self.blocked if b[2] > now]
        # A frontier PICO drove on from is seen as far as it goes: closed, as a dead end is.
        graph = build_graph(grid, self.p.graph)
        seals, self._sealed = self._sealed, sealed_at(graph)
        graph = self._seen_through(sealed_ends(grid, graph, self.p.graph.exit_margin, seals))
        door_ends = np.array(doors, dtype=np.float64).reshape(-1, 2)
        graph = plausible_doors(mark_doors(graph, door_ends, self.p.graph.door_radius), grid, e.beyond_depth)
        if self.p.tremaux.outer_cost > 0.0:  # every dead end marked: the fallback below rings any of them
            graph = outer_ends(graph, grid, self.p.graph.outer_band)
        if not graph.nodes:
            return Choice(graph, None, None, None, "no end, junction or frontier in the map's graph")
        marks = marks_for(graph, passes, rung_at, self.p.door.revisit_radius, door_found)
        graph = self._with_exit_distances(graph, grid, marks, door_ends)
        at = located(graph, odom.x, odom.y)
        found = goals(graph, marks, at, self.p.tremaux)
        if not found and not door_found:
            # No frontier and no candidate perception saw: every dead end not rung may hold the door.
            every = JunctionGraph(
                tuple(as_candidate(n) if n.kind is NodeKind.DEAD_END else n for n in graph.nodes), graph.edges
            )
            plausible = plausible_doors(every, grid, e.beyond_depth)
            if any(n.door_candidate for n in plausible.nodes):  # else the map may be wrong: try them all
                every = plausible
            found = goals(every, marks, at, self.p.tremaux)
            graph = every
        costs = cost_map(grid, self.p.planner)
        if not found and not door_found and doors:
            # Still none: the doors perception saw at no dead end (``strategy.door_spots``).
            spots = door_spots(graph, doors, costs, self.p.graph.door_radius)
            marks = marks_for(spots, passes, rung_at, self.p.door.revisit_radius, door_found)
            found = goals(spots, marks, at, self.p.tremaux)
            graph = spots
        if self.p.tremaux.order == "nearest":
            found = toured(graph, marks, found, self.p.tremaux.tour_weight)
        if self.p.tremaux.order == "hand":
            found = hand_order(graph, marks, found, (odom.x, odom.y), self._travel(graph, odom))
        seen = len(self.visited)
        queue = self._tries(graph, found, current, odom, marks)
        # The cells a plan reaches and the walls, made only when a frontier has no plan.
        sight: tuple[BoolArray, BoolArray] | None = None
        while queue:
            key, tie, g, bound = heapq.heappop(queue)
            node = graph.nodes[g.node]
            here = math.hypot(node.x - odom.x, node.y - odom.y)
            if node.kind is NodeKind.FRONTIER and here <= e.arrive_radius:
                out = self._exit_at(node) or outside
                self.visited.append((node.x, node.y))  # the laser sees on from here
                if out is not None:
                    # Past an exit the laser maps nothing: on out through the opening, once (visited
                    # and no longer among the exits, a push that did not get out leaves it seen through).
                    self.exits = [x for x in self.exits if not self._near(node, [x[:2]])]
                    log.debug(
                        "%.2f s: at the frontier (%.2f, %.2f), the outside seen: out", now, node.x, node.y
                    )
                    return Choice(graph, g, (node.x, node.y), None, "", out=out)
                continue
            way = plan(costs, (odom.x, odom.y), reachable_point(costs, (node.x, node.y), e.reach_free))
            if way is None and node.kind is NodeKind.FRONTIER and e.frontier_sight > 0.0:
                if sight is None:
                    sight = (reachable(costs, (odom.x, odom.y)), grid.occupied())
                way = self._in_sight_of(costs, sight, odom, node)
                if way is not None and way.length <= e.arrive_radius:
                    # As near as PICO can get, and the laser has it in sight: seen through.
                    self.visited.append((node.x, node.y))
                    log.debug(
                        "%.2f s: the frontier (%.2f, %.2f) seen from as near as a plan gets",
                        now,
                        node.x,
                        node.y,
                    )
                    continue
            if way is None:
                self.leave_aside((node.x, node.y), now + e.blocked_time)
                continue
            if bound:
                # A stranded frontier's key was the straight way: with the planned way's length it
                # may come after a goal of the graph, and is tried again then (planned once more).
                exact = key + way.length - math.hypot(node.x - odom.x, node.y - odom.y)
                if queue and exact > queue[0][0]:
                    heapq.heappush(queue, (exact, tie, g, False))
                    continue
            log.debug(
                "%.2f s: goal %s at (%.2f, %.2f), %.1f m", now, node.kind.value, node.x, node.y, way.length
            )
            return Choice(graph, g, (node.x, node.y), way.waypoints, "")
        kinds = [n.kind for n in graph.nodes]
        why = (
            f"no goal in reach ({kinds.count(NodeKind.FRONTIER)} frontiers, {kinds.count(NodeKind.DEAD_END)} dead "
            f"ends, {len(found)} goals, {len(self.blocked)} left aside, {len(self.visited)} visited, "
            f"{len(doors)} doors seen)"
        )
        return Choice(graph, None, None, None, why, reached_frontier=len(self.visited) > seen)

    def _with_exit_distances(
        self, graph: JunctionGraph, grid: OccupancyGrid, marks: Marks, doors: FloatArray
    ) -> JunctionGraph:
        """The graph's exit distances as ``strategy.graph.boundary`` reads them (``graph.with_exit_distances``);
        with "reach" measured through the end walls of the candidates still to ring: the door closes
        the only way out, and as a wall it made the exit's own corner of the maze look the farthest
        (clean gen:13: the door's dead end left for last, 46 -> 150 s)."""
        cfg = self.p.graph
        if cfg.boundary == "box":
            return graph
        passable = None
        ends = [(n.x, n.y) for i, n in enumerate(graph.nodes) if ringable(graph, marks, i)]
        if cfg.boundary == "reach" and len(doors) and ends:
            e = np.array(ends)
            near = np.array(
                [float(np.hypot(e[:, 0] - x, e[:, 1] - y).min()) <= cfg.door_radius for x, y in doors]
            )
            passable = doors[near]
        return with_exit_distances(graph, grid, grid.occupied(), cfg, doors=passable)

    def _tries(
        self,
        graph: JunctionGraph,
        found: list[Goal],
        current: tuple[float, float] | None,
        odom: Odometry,
        marks: Marks | None = None,
    ) -> list[tuple[float, int, Goal, bool]]:
        """The goals to plan to, as a heap of (key, order, goal, key is a lower bound): the graph's
        goals in ``ranked``'s order, then the stranded frontiers (and with ``stranded_doors`` the
        stranded door candidates among them by cost, given ``marks``). With ``stranded_by_cost`` (the
        nearest order only) a stranded frontier is keyed by its cost instead, the straight way standing
        for the planned one until it is planned (a lower bound), and ``keep_bonus`` cheaper when it is
        the goal driven to: the graph loses a way when a dead end is seen across it, and its frontier
        came after every goal of the graph however near (gen:27: 16 m off to the next and back)."""
        e = self.p.explore
        ranked, stranded = self.ranked(graph, found, current), self.stranded(graph, found, odom)
        if e.stranded_doors and marks is not None:
            doors = self.stranded_doors(graph, marks, found, odom, frontiers=bool(stranded))
            stranded = sorted(stranded + doors, key=lambda g: (g.cost, g.node))
        by_cost = e.stranded_by_cost and self.p.tremaux.order == "nearest"
        out = [(float(i), i, g, False) for i, g in enumerate(ranked)]
        if by_cost:
            out = [(self._keyed(graph, g, current), i, g, False) for _, i, g, _ in out]
        for i, g in enumerate(stranded, start=len(ranked)):
            out.append((self._keyed(graph, g, current) if by_cost else float(i), i, g, by_cost))
        heapq.heapify(out)
        return out

    def _keyed(self, graph: JunctionGraph, g: Goal, current: tuple[float, float] | None) -> float:
        """A goal's key as ``ranked`` orders: ``_kept`` when it is the goal driven to."""
        n = graph.nodes[g.node]
        return self._kept(
            g.cost, current is not None and math.dist(current, (n.x, n.y)) <= self.p.explore.keep_radius
        )

    def _kept(self, cost: float, keep: bool) -> float:
        """A goal's key: the goal driven to ``keep_ratio`` of its cost less ``keep_bonus``, so another
        must be cheaper than that to take PICO off it; a fixed bonus alone let a goal 8.7 m off be
        left for one 5.7 m off in the other way and taken up again 10 s later (gen:13 at 8.5 s)."""
        e = self.p.explore
        return cost * e.keep_ratio - e.keep_bonus if keep else cost

    def _travel(self, graph: JunctionGraph, odom: Odometry) -> float:
        """PICO's way of travel: the chord of its last ``arrive_radius`` of motion (its heading at
        first), kept while it stands in a junction's crossing, where the hand's order is read
        relative to the way it came in: turning there towards the first branch must not change
        which branch is first (PICO swung between two goals for 20 s at the start of gen:3)."""
        here = (odom.x, odom.y)
        if self._last is None:
            self._heading, self._last = odom.a, here
        inside = any(
            n.kind is NodeKind.JUNCTION and math.hypot(n.x - odom.x, n.y - odom.y) <= n.clearance
            for n in graph.nodes
        )
        if inside:
            self._last = here
        elif math.dist(self._last, here) >= self.p.explore.arrive_radius:
            self._heading = math.atan2(here[1] - self._last[1], here[0] - self._last[0])
            self._last = here
        return self._heading

    def _in_sight_of(
        self, costs: CostMap, sight: tuple[BoolArray, BoolArray], odom: Odometry, node: GraphNode
    ) -> Plan | None:
        """The plan to the reachable cell nearest the frontier ``node`` within ``frontier_sight`` that
        has it in sight (``sight``: the reached cells and the walls), or None (``strategy.reach``)."""
        reached, walls = sight
        at = nearest_seeing(costs, walls, reached, (node.x, node.y), self.p.explore.frontier_sight)
        return None if at is None else plan(costs, (odom.x, odom.y), at)

    def way_to(self, grid: OccupancyGrid, odom: Odometry, at: tuple[float, float]) -> FloatArray | None:
        """The planner's way from PICO to ``at`` (or the nearest point with clearance), None if none."""
        costs = cost_map(grid, self.p.planner)
        way = plan(costs, (odom.x, odom.y), reachable_point(costs, at, self.p.explore.reach_free))
        return None if way is None else way.waypoints

    def stranded(self, graph: JunctionGraph, found: list[Goal], odom: Odometry) -> list[Goal]:
        """The frontiers the graph does not connect to PICO, nearest first by the straight way plus the
        boundary term, for the planner to try after the graph's goals: the skeleton breaks where the
        map is rough, and gen:5 left six frontiers to Pledge's spells (114 s of its 224 s)."""
        e, reached = self.p.explore, {g.node for g in found}
        out = []
        for i, n in enumerate(graph.nodes):
            if n.kind is not NodeKind.FRONTIER or i in reached:
                continue
            if self._left_aside(n, e.arrive_radius):
                continue
            straight = math.hypot(n.x - odom.x, n.y - odom.y)
            out.append(Goal(i, straight + self.p.tremaux.boundary_weight * n.to_exit, False))
        return sorted(out, key=lambda g: (g.cost, g.node))[: e.stranded_tries]

    def stranded_doors(
        self, graph: JunctionGraph, marks: Marks, found: list[Goal], odom: Odometry, *, frontiers: bool
    ) -> list[Goal]:
        """The door candidates not rung yet on pieces of the graph not joined to PICO's, nearest first
        by the straight way plus the boundary term and what a ring costs beside a frontier, as
        ``tremaux.goals`` counts it (``frontiers``: some stranded frontier is tried too), for the
        planner to try as the stranded frontiers are. Where the map is rough the skeleton breaks, and
        a candidate past the break was no goal at all: degraded gen:55 with walls_stop_beams passed
        the door's dead end at 18 s, and from 36 s on had "0 frontiers, 7 dead ends, 0 goals" and
        Pledge's spells for 185 s, that dead end plausible, never rung and 12.8 m off by the planner."""
        e, t, reached = self.p.explore, self.p.tremaux, {g.node for g in found}
        frontiers = frontiers or any(not g.ring for g in found)
        if t.ring == "last" and frontiers:
            return []
        stop = t.pass_cost if t.ring == "passing" else t.ring_cost
        extra = stop + t.ring_growth * marks.rings if frontiers else 0.0
        out = []
        for i, n in enumerate(graph.nodes):
            if i in reached or not ringable(graph, marks, i) or self._left_aside(n, e.arrive_radius):
                continue
            straight = math.hypot(n.x - odom.x, n.y - odom.y)
            out.append(Goal(i, straight + t.boundary_weight * n.to_exit + extra, True))
        return sorted(out, key=lambda g: (g.cost, g.node))[: e.stranded_tries]

    def ranked(
        self, graph: JunctionGraph, found: list[Goal], current: tuple[float, float] | None
    ) -> list[Goal]:
        """The goals by cost, the current one's successor ``keep_bonus`` cheaper (PICO keeps to its goal
        unless another is clearly cheaper), the blocked and the visited frontiers dropped. In the
        hand's order (``order = "hand"``) the order is kept, but for the current goal first."""
        e = self.p.explore
        if self.p.tremaux.order == "hand":
            left = [g for g in found if not self._left_aside(graph.nodes[g.node], e.arrive_radius)]
            # The goal driven to stays first while it is a goal: re-read from each new pose, the
            # order swung between two goals on opposite sides (gen:3).
            kept = [
                g
                for g in left
                if current is not None
                and math.dist(current, (graph.nodes[g.node].x, graph.nodes[g.node].y)) <= e.keep_radius
            ]
            return kept[:1] + [g for g in left if g not in kept[:1]]
        out = []
        for g in found:
            n = graph.nodes[g.node]
            if self._left_aside(n, e.arrive_radius):
                continue
            keep = current is not None and math.dist(current, (n.x, n.y)) <= e.keep_radius
            out.append((self._kept(g.cost, keep), g.node, g))
        return [g for _, _, g in sorted(out, key=lambda t: (t[0], t[1]))]

    def _left_aside(self, n: GraphNode, radius: float) -> bool:
        return any(math.hypot(n.x - x, n.y - y) <= radius for x, y, _ in self.blocked)

    def _near(self, n: GraphNode, places: list[tuple[float, float]]) -> bool:
        r = self.p.explore.arrive_radius
        return any(math.hypot(n.x - x, n.y - y) <= r for x, y in places)

    def _exit_at(self, n: GraphNode) -> Sighting | None:
        """The outside as seen from the frontier ``n`` when PICO reached it, if it was, not yet pushed."""
        return next((s for x, y, s in self.exits if self._near(n, [(x, y)])), None)

    def _seen_through(self, graph: JunctionGraph) -> JunctionGraph:
        nodes = tuple(
            replace(n, kind=NodeKind.DEAD_END, exit_candidate=False)
            if n.kind is NodeKind.FRONTIER and self._near(n, self.visited) and self._exit_at(n) is None
            else n
            for n in graph.nodes
        )
        return JunctionGraph(nodes, graph.edges)


def located(graph: JunctionGraph, x: float, y: float) -> dict[int, float]:
    """Where PICO is on the graph: the ends of the edge nearest to it, with the way to each along
    the edge (m); the nearest node when the graph has no edges."""
    best: tuple[float, int] | None = None
    for i, e in enumerate(graph.edges):
        d = float(np.min(np.hypot(e.points[:, 0] - x, e.points[:, 1] - y)))
        if best is None or d < best[0]:
            best = (d, i)
    if best is None:
        return {graph.nearest_node(x, y): 0.0}
    e = graph.edges[best[1]]
    k = int(np.argmin(np.hypot(e.points[:, 0] - x, e.points[:, 1] - y)))
    steps = np.hypot(*np.diff(e.points, axis=0).T)
    to_a, to_b = float(steps[:k].sum()), float(steps[k:].sum())
    out = {e.a: to_a + best[0], e.b: to_b + best[0]}
    if e.a == e.b:
        out[e.a] = min(to_a, to_b) + best[0]
    return out


def as_candidate(node: GraphNode) -> GraphNode:
    """The node as a door candidate: with no other goal left, any dead end may hold the door."""
    return replace(node, door_candidate=True)


def reachable_point(costs: CostMap, at: tuple[float, float], free: bool) -> tuple[float, float]:
    """``at``, or the nearest cell centre within 0.3 m of it that keeps the planner's hard clearance;
    with ``free`` (``strategy.explore.reach_free``) also a cell the map holds free: the clearance
    counts only mapped walls, so a frontier's nearest such cell often lay in the unknown, where the
    planner cannot end, and the frontier was left aside for ``blocked_time`` (gen:13 at 18.5 s,
    2 m from it: PICO drove 11 m off and 13 m back at 44.5 s)."""
    row, col = costs.cell(*at)
    ny, nx = costs.clearance.shape
    inside = 0 <= row < ny and 0 <= col < nx
    known = not free or (inside and bool(np.isfinite(costs.cost[row, col])))
    if costs.clearance_at(np.array([at]))[0] >= costs.hard_clearance and known:
        return at
    near = costs.square(at, 0.3)
    window = costs.clearance[near] >= costs.hard_clearance
    if free:
        window &= np.isfinite(costs.cost[near])
    rows, cols = np.nonzero(window)
    if rows.size == 0:
        return at
    xs, ys = costs.centres(near, rows, cols)
    i = int(np.argmin(np.hypot(xs - at[0], ys - at[1])))
    return (float(xs[i]), float(ys[i]))
