"""Trémaux's marks on junction graphs with loops, open spaces, dead ends and door candidates."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pytest

from pico.config import default_config
from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind
from pico.strategy.tremaux import Marks, choose, goals, rang, walked

CFG = default_config().strategy.tremaux
J, D, F = NodeKind.JUNCTION, NodeKind.DEAD_END, NodeKind.FRONTIER


def node(kind: NodeKind, x: float, y: float, **flags: object) -> GraphNode:
    defaults: dict[str, object] = {"open_space": False, "exit_candidate": False, "boundary_distance": 1.0}
    defaults.update(flags)
    return GraphNode(kind=kind, x=x, y=y, clearance=0.5, **defaults)  # type: ignore[arg-type]


def graph_of(nodes: dict[str, GraphNode], edges: list[tuple[str, str]]) -> tuple[JunctionGraph, list[str]]:
    names = list(nodes)
    out = []
    for a, b in edges:
        pa, pb = nodes[a], nodes[b]
        points = np.array([[pa.x, pa.y], [pb.x, pb.y]])
        length = max(float(np.hypot(*(points[1] - points[0]))), 0.5)  # a loop edge has a length too
        out.append(GraphEdge(names.index(a), names.index(b), length, points))
    return JunctionGraph(tuple(nodes.values()), tuple(out)), names


@dataclass
class Run:
    path: list[int]
    marks: Marks
    exited: bool = False
    door: int | None = None
    rings: list[tuple[int, bool]] = field(default_factory=list)  # node, whether another way was left
    explored: Marks | None = None  # the marks once no other way was left: the end of Trémaux's walk proper


def explore(graph: JunctionGraph, start: int, doors: frozenset[int] = frozenset(), cfg: object = CFG) -> Run:
    """Walk by the rules until an exit candidate is reached, the door opens, or no way is left."""
    run = Run([start], Marks.none(graph))
    at, came = start, None
    for _ in range(10 * len(graph.edges) + 10):
        if graph.nodes[at].exit_candidate:
            run.exited = True
            return run
        step = choose(graph, run.marks, at, came, cfg)  # type: ignore[arg-type]
        left = any(
            run.marks.walked[i] == 0 and D not in (graph.nodes[e.a].kind, graph.nodes[e.b].kind)
            for i, e in enumerate(graph.edges)
        )
        if not left and run.explored is None:
            run.explored = run.marks
        if step.ring:
            run.rings.append((at, left))
            run.marks = rang(run.marks, at, at in doors)
            if at in doors:
                run.door = at
                return run
            continue
        if step.edge is None:
            return run
        run.marks = walked(run.marks, step.edge)
        came, at = step.edge, graph.edges[step.edge].other(at)
        run.path.append(at)
    raise AssertionError("the walk did not end")


def lattice(
    extra: dict[str, GraphNode], extra_edges: list[tuple[str, str]]
) -> tuple[JunctionGraph, list[str]]:
    """Nine junctions on a 1 m lattice, all twelve corridors between them (four loops)."""
    nodes = {f"j{i}{k}": node(J, float(i), float(k)) for i in range(3) for k in range(3)}
    edges = [(f"j{i}{k}", f"j{i + 1}{k}") for i in range(2) for k in range(3)]
    edges += [(f"j{i}{k}", f"j{i}{k + 1}") for i in range(3) for k in range(2)]
    nodes.update(extra)
    return graph_of(nodes, edges + extra_edges)


def test_in_a_maze_of_loops_every_passage_is_walked_at_most_twice_and_the_exit_is_found() -> None:
    graph, names = lattice(
        {
            "d1": node(D, 1.0, 3.0),
            "d2": node(D, -1.0, 1.0),
            "exit": node(F, 3.0, 0.0, exit_candidate=True, boundary_distance=-0.1),
        },
        [("j12", "d1"), ("j01", "d2"), ("j20", "exit")],
    )
    assert graph.loops == 4
    run = explore(graph, names.index("j02"))
    assert run.exited and names[run.path[-1]] == "exit"
    assert max(run.marks.walked) <= 2
    assert names.index("d1") not in run.path and names.index("d2") not in run.path  # closed: never entered


def test_the_frontier_nearer_the_outer_boundary_is_tried_first() -> None:
    graph, names = lattice(
        {
            "inner": node(F, 1.5, 1.5, boundary_distance=2.5),  # an opening into an unseen room
            "exit": node(F, 3.0, 0.0, exit_candidate=True, boundary_distance=-0.1),
        },
        [("j11", "inner"), ("j20", "exit")],
    )
    run = explore(graph, names.index("j11"))
    # The inner opening is 0.7 m away, the exit 3 m; 2.5 m inside the boundary costs 2.5 m more.
    assert run.exited and names.index("inner") not in run.path
    unbiased = explore(graph, names.index("j11"), cfg=dataclasses.replace(CFG, boundary_weight=0.0))
    assert unbiased.path[1] == names.index("inner")


def test_open_space_and_loop_edges_keep_the_rules() -> None:
    # A room: four open-space nodes all joined to each other, one with a loop edge round a pillar.
    room = {f"r{i}": node(J, float(i % 2), float(i // 2), open_space=True) for i in range(4)}
    room["dead"] = node(D, -1.0, 0.0)
    room["exit"] = node(F, 2.0, 1.0, exit_candidate=True, boundary_distance=0.0)
    edges = [(f"r{i}", f"r{k}") for i in range(4) for k in range(i + 1, 4)]
    edges += [("r0", "r0"), ("r0", "dead"), ("r3", "exit")]
    graph, _ = graph_of(room, edges)
    for start in range(4):
        run = explore(graph, start)
        assert run.exited and max(run.marks.walked) <= 2


def test_door_candidates_are_rung_once_each_and_only_when_no_other_way_is_left() -> None:
    graph, names = lattice(
        {
            "shut": node(D, 1.0, 3.0),
            "bell1": node(D, -1.0, 1.0, door_candidate=True),
            "bell2": node(D, 3.0, 2.0, door_candidate=True),
            "bell3": node(D, 1.0, -1.0, door_candidate=True),
        },
        [("j12", "shut"), ("j01", "bell1"), ("j22", "bell2"), ("j10", "bell3")],
    )
    door = names.index("bell2")
    run = explore(graph, names.index("j00"), doors=frozenset({door}))
    assert run.door == door
    rung = [n for n, _ in run.rings]
    assert len(rung) == len(set(rung)) and set(rung) <= {names.index(b) for b in ("bell1", "bell2", "bell3")}
    assert not any(left for _, left in run.rings)  # never while another way was left
    assert names.index("shut") not in run.path
    assert run.explored is not None and max(run.explored.walked) <= 2


def test_without_a_door_every_candidate_is_rung_once_then_no_way_is_left() -> None:
    graph, names = lattice(
        {"bell1": node(D, -1.0, 1.0, door_candidate=True), "bell2": node(D, 3.0, 2.0, door_candidate=True)},
        [("j01", "bell1"), ("j22", "bell2")],
    )
    run = explore(graph, names.index("j11"))
    assert sorted(n for n, _ in run.rings) == sorted(names.index(b) for b in ("bell1", "bell2"))
    assert not run.exited and run.explored is not None and max(run.explored.walked) <= 2


@pytest.mark.parametrize("seed", range(40))
def test_on_random_mazes_the_walk_finds_the_exit_walking_no_passage_thrice(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 25))
    pos = rng.uniform(0.0, 10.0, size=(n + 1, 2))
    nodes = {f"n{i}": node(J, *pos[i]) for i in range(n)}
    edges = [(f"n{i}", f"n{int(rng.integers(0, i))}") for i in range(1, n)]  # a spanning tree
    edges += [(f"n{int(a)}", f"n{int(b)}") for a, b in rng.integers(0, n, size=(int(rng.integers(0, n)), 2))]
    for k in range(int(rng.integers(0, 5))):  # closed dead ends and inner frontiers hang off junctions
        nodes[f"leaf{k}"] = node(D if rng.random() < 0.5 else F, *rng.uniform(0, 10, 2))
        edges.append((f"leaf{k}", f"n{int(rng.integers(0, n))}"))
    nodes["exit"] = node(F, *pos[n], exit_candidate=True, boundary_distance=0.0)
    edges.append(("exit", f"n{int(rng.integers(0, n))}"))
    graph, _ = graph_of(nodes, edges)
    run = explore(graph, int(rng.integers(0, n)))
    assert run.exited, (seed, run.path)
    assert max(run.marks.walked) <= 2
    assert not any(graph.nodes[i].kind is D for i in run.path)


def test_once_the_door_is_found_no_other_dead_end_is_rung_nor_entered() -> None:
    graph, names = lattice({"bell": node(D, 1.0, -1.0, door_candidate=True)}, [("j10", "bell")])
    explored = Marks(walked=tuple(0 if e.b == names.index("bell") else 2 for e in graph.edges))
    bell, junction = names.index("bell"), names.index("j10")
    assert choose(graph, explored, bell, None, CFG).ring
    assert choose(graph, explored, junction, None, CFG).edge == graph.incident(bell)[0]
    found = dataclasses.replace(explored, door_found=True)
    assert not choose(graph, found, bell, None, CFG).ring
    assert choose(graph, found, junction, None, CFG).edge is None


def test_a_junction_seen_before_reached_by_a_new_passage_sends_pico_back_along_it() -> None:
    graph, names = lattice({}, [])
    j00, j01, j11, j10 = (names.index(n) for n in ("j00", "j01", "j11", "j10"))
    edge = {frozenset((graph.edges[i].a, graph.edges[i].b)): i for i in range(len(graph.edges))}
    marks = Marks.none(graph)
    for a, b in ((j01, j11), (j11, j10), (j10, j00), (j00, j01)):  # round the first loop
        marks = walked(marks, edge[frozenset((a, b))])
    # j01's passage to j02 is still unmarked, but the loop must not be closed twice.
    back = edge[frozenset((j00, j01))]
    assert choose(graph, marks, j01, back, CFG).edge == back


def test_goals_take_the_frontier_cheapest_with_the_boundary_and_never_a_closed_dead_end() -> None:
    g, names = graph_of(
        {"a": node(J, 0, 0), "dead": node(D, -1, 0), "inner": node(F, 0, 1, boundary_distance=3.0),
         "outer": node(F, 0, -2, boundary_distance=0.0)},
        [("a", "dead"), ("a", "inner"), ("a", "outer")],
    )  # fmt: skip
    found = goals(g, Marks.none(g), {names.index("a"): 0.0}, CFG)
    assert [names[x.node] for x in found] == ["outer", "inner"]  # 2 m on the boundary beats 1 m + 3 m inside
    assert not any(x.ring for x in found)


def test_door_candidates_only_once_no_frontier_is_left_and_none_after_the_door() -> None:
    """``ring = "last"``: the issue's rule."""
    last = dataclasses.replace(CFG, ring="last")
    g, names = graph_of(
        {"a": node(J, 0, 0), "door": node(D, -1, 0, door_candidate=True), "f": node(F, 0, 1)},
        [("a", "door"), ("a", "f")],
    )
    at = {names.index("a"): 0.0}
    assert [names[x.node] for x in goals(g, Marks.none(g), at, last)] == ["f"]
    closed_f = dataclasses.replace(
        g, nodes=tuple(dataclasses.replace(n, kind=D) if n.kind is F else n for n in g.nodes)
    )
    found = goals(closed_f, Marks.none(closed_f), at, last)
    assert [(names[x.node], x.ring) for x in found] == [("door", True)]
    assert goals(closed_f, rang(Marks.none(closed_f), names.index("door"), opened=False), at, last) == []
    door_open = dataclasses.replace(Marks.none(closed_f), door_found=True)
    assert goals(closed_f, door_open, at, last) == []


def test_by_cost_a_door_candidate_nearer_than_a_frontier_by_more_than_the_ring_is_rung_first() -> None:
    """``ring = "by_cost"``: a recognised candidate 1 m away beats a frontier 6 m away (1 + ring_cost
    < 6), not one 2 m away; with the frontier closed it is the only goal, at no surcharge."""
    by_cost = dataclasses.replace(CFG, ring="by_cost")
    assert 2.0 < 1.0 + CFG.ring_cost < 6.0
    g, names = graph_of(
        {"a": node(J, 0, 0), "door": node(D, -1, 0, door_candidate=True), "f": node(F, 0, 6)},
        [("a", "door"), ("a", "f")],
    )
    at = {names.index("a"): 0.0}
    found = goals(g, Marks.none(g), at, by_cost)
    assert [(names[x.node], x.ring) for x in found] == [("door", True), ("f", False)]
    assert found[0].cost == pytest.approx(1.0 + CFG.boundary_weight * 1.0 + CFG.ring_cost)
    near = dataclasses.replace(
        g, nodes=tuple(dataclasses.replace(n, y=2.0) if n.kind is F else n for n in g.nodes)
    )
    near = dataclasses.replace(near, edges=(g.edges[0], dataclasses.replace(g.edges[1], length=2.0)))
    assert [names[x.node] for x in goals(near, Marks.none(near), at, by_cost)] == ["f", "door"]
    assert goals(g, rang(Marks.none(g), names.index("door"), opened=False), at, by_cost)[0].ring is False
    assert [x.node for x in goals(g, dataclasses.replace(Marks.none(g), door_found=True), at, by_cost)] == [
        names.index("f")
    ]


def test_passing_a_door_candidate_is_a_goal_beside_the_frontiers_at_the_cost_of_a_stop() -> None:
    """``ring = "passing"``: a candidate 1 m away beats a frontier 6 m away by its pass_cost, not
    the ring_cost of a ring with its wait; once rung it is no goal (rung once)."""
    passing = dataclasses.replace(CFG, ring="passing", pass_cost=1.0, ring_cost=10.0)
    g, names = graph_of(
        {"a": node(J, 0, 0), "door": node(D, -1, 0, door_candidate=True), "f": node(F, 0, 6)},
        [("a", "door"), ("a", "f")],
    )
    at = {names.index("a"): 0.0}
    found = goals(g, Marks.none(g), at, passing)
    assert [(names[x.node], x.ring) for x in found] == [("door", True), ("f", False)]
    assert found[0].cost == pytest.approx(1.0 + passing.boundary_weight * 1.0 + passing.pass_cost)
    rung = goals(g, rang(Marks.none(g), names.index("door"), opened=False), at, passing)
    assert [(names[x.node], x.ring) for x in rung] == [("f", False)]


def test_each_ring_made_without_the_door_makes_the_next_candidate_dearer_than_a_frontier() -> None:
    """``ring_growth``: the candidate 1 m away beats the frontier 6 m away while no ring was made;
    after five rings without the door it costs 5 m more, and the frontier comes first."""
    passing = dataclasses.replace(CFG, ring="passing", pass_cost=1.0, ring_growth=1.0)
    g, names = graph_of(
        {"a": node(J, 0, 0), "door": node(D, -1, 0, door_candidate=True), "f": node(F, 0, 6)},
        [("a", "door"), ("a", "f")],
    )
    at = {names.index("a"): 0.0}
    assert [names[x.node] for x in goals(g, Marks.none(g), at, passing)] == ["door", "f"]
    after = dataclasses.replace(Marks.none(g), rings=5)
    found = goals(g, after, at, passing)
    assert [names[x.node] for x in found] == ["f", "door"]
    assert found[1].cost == pytest.approx(1.0 + passing.boundary_weight * 1.0 + 1.0 + 5 * 1.0)
    assert CFG.ring_growth == 2.0  # since stop 32 (docs/strategy.md, ring32)


def test_goals_keep_off_passages_walked_twice_while_another_way_leads_to_a_frontier() -> None:
    """A loop a-b-c: the short way a-b to the frontier beyond b was walked twice, the long way round
    a-c-b not: the way goes round. With the long way walked twice too, any way will do."""
    g, names = graph_of(
        {"a": node(J, 0, 0), "b": node(J, 1, 0), "c": node(J, 0.5, 3), "f": node(F, 2, 0)},
        [("a", "b"), ("a", "c"), ("c", "b"), ("b", "f")],
    )
    at = {names.index("a"): 0.0}
    twice = walked(walked(Marks.none(g), 0), 0)
    (direct,) = goals(g, Marks.none(g), at, CFG)
    (round_,) = goals(g, twice, at, CFG)
    assert round_.cost > direct.cost + 4.0
    all_twice = walked(walked(walked(walked(twice, 1), 1), 2), 2)
    (any_way,) = goals(g, all_twice, at, CFG)
    assert any_way.cost == direct.cost


def test_a_candidate_at_the_outer_wall_counts_outer_cost_dearer_and_comes_after_an_inner_one() -> None:
    """``outer_cost``: of two candidates, the nearer one's end wall is the outer wall; at 0 it is
    rung first, with the cost it comes after the farther inner one, each still a goal."""
    passing = dataclasses.replace(CFG, ring="passing", pass_cost=1.0, ring_growth=0.0, outer_cost=0.0)
    g, names = graph_of(
        {
            "a": node(J, 0, 0),
            "outer": node(D, -1, 0, door_candidate=True, outer_wall=True),
            "inner": node(D, 0, 3, door_candidate=True),
        },
        [("a", "outer"), ("a", "inner")],
    )
    at = {names.index("a"): 0.0}
    assert [names[x.node] for x in goals(g, Marks.none(g), at, passing)] == ["outer", "inner"]
    dear = dataclasses.replace(passing, outer_cost=15.0)
    found = goals(g, Marks.none(g), at, dear)
    assert [names[x.node] for x in found] == ["inner", "outer"]
    # No frontier is left, so no stop is priced beside one: the way, the boundary term, the outer cost.
    assert found[1].cost == pytest.approx(1.0 + dear.boundary_weight * 1.0 + 15.0)
