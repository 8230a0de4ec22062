"""The tremaux explorer: it gives up a goal it makes no headway towards (and only then), knows the
walls behind it, and offers the planner the frontiers the graph does not reach."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pico.config import Config, default_config
from pico.intent import HALT, ActuationFeedback
from pico.mapping.grid import OccupancyGrid
from pico.strategy.graph import GraphEdge, GraphNode, JunctionGraph, NodeKind
from pico.strategy.pledge import Pledge
from pico.strategy.tremaux import Marks, goals
from pico.tasks.door_ring import PassRing
from pico.tasks.explore import Explorer
from pico.tasks.explore_mode import Mode
from pico.tasks.manager import Sight, TaskManager
from pico.tasks.params import explore_params, manager_params
from pico.tasks.walls_behind import Ends, behind
from pico.types import Odometry, Pose2D, Twist
from tests.synthetic import scan_from
from tests.tasks.harness import Kinematic
from tests.tasks.test_door_ring import SIDES

CFG = default_config()
NO_VOIDS = np.zeros((0, 4))  # a scan with a return on every beam: no outside seen


def still_sight() -> Sight:
    """A perceived sight between two walls: a spell reads its view's returns (and the map's walls behind)."""
    seen = Kinematic(SIDES, Pose2D()).brain.perceive(scan_from(SIDES, Pose2D(), stamp=30.0))
    assert seen is not None
    return seen


def explorer(cfg: Config = CFG) -> Explorer:
    grid = OccupancyGrid(cfg.occupancy)
    return Explorer(
        explore_params(cfg), lambda: grid, lambda: False, lambda: TaskManager(Pledge(), manager_params(cfg))
    )


def test_standing_while_following_leaves_the_goal_aside_after_stall_time_not_before() -> None:
    """gen:3 stood 400 s at a wall's end on its way to one frontier: the runtime's nudge turned PICO
    and gave it back the same path. Standing ``stall_time`` leaves that goal aside."""
    e, stall = explorer(), CFG.strategy.explore.stall_time
    e.goal_at = (3.0, 0.0)
    ticks = [0.05 * k for k in range(int(stall / 0.05) + 2)]
    for now in ticks[:-2]:
        e._check_stall(now, Odometry(0.0, 0.0, 0.0, now))
        assert e.goal_at is not None, now
    e._check_stall(ticks[-1], Odometry(0.0, 0.0, 0.0, ticks[-1]))
    assert e.goal_at is None and e.choice.blocked and e.choice.blocked[0][:2] == (3.0, 0.0)


def test_headway_or_a_pause_in_following_keeps_the_goal() -> None:
    """Creeping on (more than ``stall_distance`` per ``stall_time``) is headway; a door wait between
    two spells of following is no stall."""
    e, x = explorer(), explorer().p.explore
    e.goal_at = (3.0, 0.0)
    for k in range(400):  # 20 s at 20 Hz, 1.5 stall_distance per stall_time
        now = 0.05 * k
        e._check_stall(now, Odometry(1.5 * x.stall_distance * now / x.stall_time, 0.0, 0.0, now))
    assert e.goal_at is not None
    e._check_stall(30.0, Odometry(1.0, 1.0, 0.0, 30.0))
    e._check_stall(30.0 + 0.8 * x.stall_time, Odometry(1.0, 1.0, 0.0, 0.0))
    e._check_stall(50.0, Odometry(1.0, 1.0, 0.0, 50.0))  # after a pause of 19 s
    assert e.goal_at is not None


def test_the_walls_behind_pico_come_from_the_map_and_those_in_view_do_not() -> None:
    """Turning round a wall's end, PICO swung its back corner into the end it no longer saw (gen:32,
    0.024 m): the follower gets the map's walls outside the laser's view. In view the live scan rules
    alone: an opened door stays a wall on the map for a while."""
    grid = OccupancyGrid(CFG.occupancy)
    r = grid.resolution
    logodds = np.zeros((40, 40), dtype=np.float32)  # cells -20..19 each way: -1 m .. 1 m
    logodds[:, 20 - round(0.3 / r)] = CFG.occupancy.logodds_max  # a wall across x = -0.3 m, behind
    logodds[:, 20 + round(0.3 / r)] = CFG.occupancy.logodds_max  # and one across x = +0.3 m, ahead
    grid.replace((-20, -20), logodds)
    beams = np.linspace(-2.0, 2.0, 81)
    x, y = behind(grid, np.cos(beams), np.sin(beams), Odometry(0.0, 0.0, 0.0, 0.0), 0.7, ends="off")
    assert x.size > 0 and np.all(x < -0.25) and np.all(np.abs(np.arctan2(y, x)) > 2.0)
    assert np.all(np.hypot(x, y) <= 0.7)
    turned = behind(grid, np.cos(beams), np.sin(beams), Odometry(0.0, 0.0, math.pi, 0.0), 0.7, ends="off")[0]
    assert turned.size == x.size and np.all(turned < -0.25)  # the same wall count, the other one now


def test_a_frontier_the_graph_does_not_reach_is_still_offered_to_the_planner() -> None:
    """The skeleton breaks where the map is rough: gen:5 had six frontiers on pieces of the graph
    not joined to PICO's and gave them to Pledge's spells. They come after the graph's goals,
    nearest first, at most ``stranded_tries`` of them, none left aside."""

    def n(kind: NodeKind, x: float) -> GraphNode:
        return GraphNode(kind, x, 0.0, 0.5, False, False, 0.0)

    pts = np.array([[0.0, 0.0], [1.0, 0.0]])
    graph = JunctionGraph(
        (
            n(NodeKind.JUNCTION, 0.0),
            n(NodeKind.DEAD_END, 1.0),
            n(NodeKind.FRONTIER, 3.0),
            n(NodeKind.FRONTIER, 9.0),
        ),
        (GraphEdge(0, 1, 1.0, pts),),
    )
    e = explorer()
    found = goals(graph, Marks.none(graph), {0: 0.0}, CFG.strategy.tremaux)
    assert found == []
    stranded = e.choice.stranded(graph, found, Odometry(0.0, 0.0, 0.0, 0.0))
    assert [g.node for g in stranded] == [2, 3] and not any(g.ring for g in stranded)
    e.choice.leave_aside((3.0, 0.0), 1e9)
    assert [g.node for g in e.choice.stranded(graph, found, Odometry(0.0, 0.0, 0.0, 0.0))] == [3]


def test_the_push_through_an_opened_door_is_not_cut_short_by_the_next_rebuild() -> None:
    """Just after the door opens the map still holds its cells: a rebuild then finds no way on
    (gen:4 gave up the open door to Pledge). During the push no rebuild is due; at its end one is."""
    e = explorer()
    e._through(10.0, Odometry(1.0, 0.0, 0.0, 10.0), 0.0)
    assert e._push is not None and e._push[-1, 0] == 1.0 + e.p.explore.door_push
    assert not e.wants_rebuild(10.05) and not e.wants_rebuild(10.0 + 2.0 * e.p.explore.rebuild_period)
    e._push = None  # the push ended
    e._next_build = -math.inf
    assert e.wants_rebuild(12.0)


def test_with_no_goal_left_and_no_door_found_every_candidate_is_rung_again_once_with_the_wait() -> None:
    """A ring on the pass made out of the door's reach opens nothing, and its candidate was seen shut
    (gen:40: then 120 s of Pledge's spells). Once a run the rings are forgotten and the candidates
    rung again standing at them, after a spell of Pledge found nothing either; the second time no
    goal is left, Pledge drives."""
    again = dataclasses.replace(CFG.strategy.explore, ring_again=True)
    cfg = dataclasses.replace(CFG, strategy=dataclasses.replace(CFG.strategy, explore=again))
    off = explorer(
        dataclasses.replace(
            cfg,
            strategy=dataclasses.replace(cfg.strategy, explore=dataclasses.replace(again, ring_again=False)),
        )
    )
    off.rung_at = [(1.0, 0.0)]
    off._no_goal(1.0, "none")
    assert not off._ring_again(21.0)  # strategy.explore.ring_again off
    e = explorer(cfg)
    e._no_goal(1.0, "none")
    assert not e._ring_again(21.0)  # nothing rung yet: nothing to ring again
    e.rung_at = [(1.0, 0.0), (2.0, 3.0)]
    fresh = explorer(cfg)
    fresh.rung_at = list(e.rung_at)
    assert not fresh._ring_again(21.0)  # no spell of Pledge yet: it may find the way out first
    assert e._ring_again(21.0)
    assert e.rung_at == [] and not e._passing and e._next_build == 21.0
    e.rung_at = [(1.0, 0.0)]
    e._no_goal(40.0, "none")
    assert not e._ring_again(60.0)
    found = explorer(cfg)
    found.rung_at, found.door_found = [(1.0, 0.0)], True
    found._no_goal(1.0, "none")
    assert not found._ring_again(21.0)


def test_a_door_pledge_s_ring_opened_is_driven_through_at_once(monkeypatch: pytest.MonkeyPatch) -> None:
    """Left to its spell, Pledge turned away from the door its ring had opened and the map kept the
    door's cells shut (gen:26, gen:47: 140-200 s of spells): the explorer takes over and pushes on
    through it, the way PICO faces, as after its own ring."""
    e = explorer()
    pledge = TaskManager(Pledge(), manager_params(CFG))
    monkeypatch.setattr(pledge, "tick", lambda *_: HALT)
    e._spells.manager = pledge
    odom = Odometry(1.0, 2.0, math.pi / 2, 30.0)
    e._no_goal(30.0, "none")
    e._pledge(30.0, still_sight(), odom, ActuationFeedback())
    assert e.pledging and e.mode is Mode.PLEDGE and not e.door_found  # no door yet: Pledge drives on
    pledge._door_opened = True
    assert e._pledge(31.0, still_sight(), odom, ActuationFeedback()) == HALT
    assert e.door_found and not e.pledging and e.mode is Mode.PUSH and e._push is not None
    assert np.allclose(e._push[-1], (1.0, 2.0 + e.p.explore.door_push), atol=1e-9)
    assert not e.wants_rebuild(31.5) and e._after_door  # then towards the outside seen, else Pledge


def test_a_candidate_rung_on_the_pass_and_never_seen_open_or_shut_is_looked_at_before_any_other_goal() -> (
    None
):
    """The door rung on the pass opened out of view while PICO drove on; looked at only once no goal
    was left, it cost 58-75 s of exploring (gen:3, 4, 41). Once its watch has run out the next rebuild
    goes back to it, not on to the goals; while it is watched, or with ``look_overdue`` off, not."""

    def rung_explorer(cfg: Config) -> Explorer:
        e = explorer(cfg)
        e.rung_on_pass.rung(PassRing(node=(1.0, 0.0), wall=(1.6, 0.0), facing=0.0, token=1, since=0.0))
        return e

    at = Odometry(0.0, 0.0, 0.0, 0.0)
    watch = CFG.strategy.explore.door_watch
    on = dataclasses.replace(CFG.strategy.explore, look_overdue=True)
    e = rung_explorer(dataclasses.replace(CFG, strategy=dataclasses.replace(CFG.strategy, explore=on)))
    e._rebuild(watch - 0.5, at, NO_VOIDS)
    assert e.rung_on_pass.look is None  # still watched: the goals as usual
    e._rebuild(watch + 0.5, at, NO_VOIDS)
    assert e.rung_on_pass.look is e.rung_on_pass.unconfirmed[0]
    assert e.mode is Mode.LOOK or e.goal_at == (1.0, 0.0)
    off = dataclasses.replace(on, look_overdue=False)
    late = rung_explorer(dataclasses.replace(CFG, strategy=dataclasses.replace(CFG.strategy, explore=off)))
    late._rebuild(watch + 0.5, at, NO_VOIDS)
    assert late.rung_on_pass.look is None  # only once no goal is left
    assert CFG.strategy.explore.look_overdue  # the default since stop 30 (docs/bench.md, def30b)


def test_a_dead_end_a_ring_may_have_opened_is_looked_into_when_the_way_there_is_short() -> None:
    """gen:21, 40, 49: the ring opened the door of the dead end beside its candidate, out of view.
    The next rebuild drives to look into it (``tasks.door_beside``) when its way is at most
    ``beside_look``; farther, or with ``beside_look`` 0, it is only watched."""

    grid = OccupancyGrid(CFG.occupancy)
    grid.replace((-40, -40), np.full((80, 80), CFG.occupancy.logodds_min, dtype=np.float32))  # free: 4 x 4 m

    def beside_explorer(look: float) -> Explorer:
        x = dataclasses.replace(CFG.strategy.explore, beside_look=look)
        p = explore_params(dataclasses.replace(CFG, strategy=dataclasses.replace(CFG.strategy, explore=x)))
        e = Explorer(p, lambda: grid, lambda: False, lambda: TaskManager(Pledge(), manager_params(CFG)))
        e.rung_on_pass.rung(PassRing(node=(1.0, 0.0), wall=(1.6, 0.0), facing=0.0, token=-1, since=0.0), True)
        return e

    at = Odometry(0.0, 0.0, 0.0, 0.0)
    e = beside_explorer(4.0)
    e._rebuild(1.0, at, NO_VOIDS)
    assert e.rung_on_pass.look is e.rung_on_pass.unconfirmed[0]
    assert e.goal_at == (1.0, 0.0) and e.mode is Mode.FOLLOW
    for look in (0.0, 0.5):  # off; the way (1 m) longer than that
        e = beside_explorer(look)
        e._rebuild(1.0, at, NO_VOIDS)
        assert e.rung_on_pass.look is None and e.rung_on_pass.unconfirmed  # watched, no look
    assert e.rung_on_pass.beside_due() == []  # given up: looked at only with no goal left


def test_reaching_the_last_frontier_looks_on_once_before_pledge_takes_a_spell(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Degraded legacy maze: PICO reached the frontier that was its last goal and Pledge drove for
    20 s, though a scan later the dead end beside it was a goal. PICO first stands
    ``look_on_time`` and chooses again; only a second rebuild without a goal hands over to Pledge."""
    from pico.tasks import goal_choice

    e, x = explorer(), CFG.strategy.explore
    empty = JunctionGraph((GraphNode(NodeKind.FRONTIER, 0.0, 0.0, 0.5, False, False, 1.0),), ())
    no_goal = goal_choice.Choice(empty, None, None, None, "no goal in reach", reached_frontier=True)
    monkeypatch.setattr(e.choice, "choose", lambda *a, **k: no_goal)
    odom = Odometry(0.0, 0.0, 0.0, 10.0)
    e._rebuild(10.0, odom, NO_VOIDS)
    first = e.mode
    assert first is not Mode.PLEDGE and e.path is None
    assert not e.wants_rebuild(10.0 + 0.9 * x.look_on_time)
    assert e.wants_rebuild(10.0 + x.look_on_time)
    e._rebuild(10.0 + x.look_on_time, odom, NO_VOIDS)
    assert e.mode is Mode.PLEDGE


def test_a_wall_end_behind_pico_counts_at_its_cells_nearest_corner_with_memory_ends() -> None:
    """86: the map saw a wall's one face; PICO passed its end and swung its back corner into the end's
    corner on the unseen face (0.088 m), 3.6 cm nearer than the end cell's mean return. With
    ``end_corners`` the end cell counts at its square's point nearest PICO; the wall's middle cells
    keep their mean returns."""
    grid = OccupancyGrid(CFG.occupancy)
    r = grid.resolution
    logodds = np.zeros((40, 40), dtype=np.float32)  # cells -20..19 each way: -1 m .. 1 m
    # A wall along y = -0.3 .. -0.25 m from x = -1 m to its end at x = -0.2 m (cells up to -0.25..-0.2).
    logodds[20 - round(0.3 / r), : 20 - round(0.2 / r)] = CFG.occupancy.logodds_max
    grid.replace((-20, -20), logodds)
    beams = np.linspace(-1.5, 1.5, 61)  # the laser sees ahead; the wall lies behind to the right
    odom = Odometry(0.0, 0.0, 0.0, 0.0)
    x0, y0 = behind(grid, np.cos(beams), np.sin(beams), odom, 0.7, ends="off")
    x1, y1 = behind(grid, np.cos(beams), np.sin(beams), odom, 0.7, ends="cell")
    assert x0.size == x1.size > 1
    moved = (x0 != x1) | (y0 != y1)
    assert moved.sum() == 1  # the end cell only
    k = int(np.argmax(moved))
    assert x1[k] == pytest.approx(-0.2) and y1[k] == pytest.approx(-0.25)  # its corner nearest PICO
    assert math.hypot(x1[k], y1[k]) < math.hypot(x0[k], y0[k]) - 0.02
    x2, y2 = behind(grid, np.cos(beams), np.sin(beams), odom, 0.7, ends="cell", end_reach=0.05)
    assert ((x0 != x2) | (y0 != y2)).tolist() == moved.tolist()  # grown, still the end cell alone
    assert x2[k] == pytest.approx(-0.15) and y2[k] == pytest.approx(-0.2)  # into the cells beside


def test_with_memory_ends_unseen_a_wall_end_keeps_the_face_the_laser_saw_and_reaches_to_its_unseen_side() -> (
    None
):
    """chubu2017 ran out of time with ``memory_ends`` "cell": an end cell's square's nearest point
    also stood in front of the face the map saw. With "unseen", along an axis on which all the
    cell's returns came from one side the point keeps their mean on PICO's side: seen from PICO's
    side, the end moves only along the wall; seen from the far side (PICO came round, 86), it
    reaches the square's edge as with "cell"."""

    def end_point(quadrants: tuple[int, ...], ends: Ends, end_reach: float = 0.0) -> tuple[float, float]:
        grid = OccupancyGrid(CFG.occupancy)
        r = grid.resolution
        logodds = np.zeros((40, 40), dtype=np.float32)
        row, last = 20 - round(0.3 / r), 20 - round(0.2 / r) - 1  # y -0.3 .. -0.25 m, x up to -0.2 m
        logodds[row, : last + 1] = CFG.occupancy.logodds_max
        grid.replace((-20, -20), logodds)
        grid.hit_scans[row, : last + 1, list(quadrants)] = 1  # mean returns at the cells' centres
        beams = np.linspace(-1.5, 1.5, 61)
        odom = Odometry(0.0, 0.0, 0.0, 0.0)
        x, y = behind(grid, np.cos(beams), np.sin(beams), odom, 0.7, ends=ends, end_reach=end_reach)
        k = int(np.argmax(x))  # the end cell: the wall's point nearest x = 0
        return float(x[k]), float(y[k])

    from_above, from_below = (0, 2), (1, 3)  # beams going -y (PICO's side) or +y (the far side)
    assert end_point(from_above, "off") == pytest.approx((-0.225, -0.275), abs=1e-4)
    assert end_point(from_above, "cell") == pytest.approx((-0.2, -0.25), abs=1e-4)
    assert end_point(from_above, "unseen") == pytest.approx((-0.2, -0.275), abs=1e-4)  # the seen face stays
    # PICO on the far side of the face seen: the unseen face may lie anywhere up to the square's edge.
    assert end_point(from_below, "unseen") == pytest.approx((-0.2, -0.25), abs=1e-4)
    # sd2p01, minos19: the wall ran on 2.5 cm into the next cell, not marked occupied. Grown by
    # end_reach on its open sides the end reaches into it, along the wall; the seen face still stays.
    assert end_point(from_above, "unseen", 0.05) == pytest.approx((-0.15, -0.275), abs=1e-4)
    assert end_point(from_below, "unseen", 0.05) == pytest.approx((-0.15, -0.2), abs=1e-4)
    assert end_point(from_above, "cell", 0.05) == pytest.approx((-0.15, -0.2), abs=1e-4)


def test_unseen_bounds_cut_a_square_at_the_mean_return_on_the_side_its_beams_came_from() -> None:
    """Beams all going +x met a face turned to -x: the material lies at x >= their mean; all going
    -y: at y <= it; beams from both sides along an axis leave the square whole along it."""
    from pico.tasks.walls_behind import _unseen_bounds

    lo, hi = np.array([[0.0, 0.0], [0.0, 0.0]]), np.array([[0.05, 0.05], [0.05, 0.05]])
    mean = np.array([[0.02, 0.03], [0.02, 0.03]])
    scans = np.array([[0, 0, 1, 0], [1, 1, 1, 1]], dtype=np.uint16)  # quadrant 2: dx > 0, dy <= 0; all
    a, b = _unseen_bounds(scans, mean, lo, hi)
    assert a[0].tolist() == [0.02, 0.0] and b[0].tolist() == [0.05, 0.03]
    assert a[1].tolist() == [0.0, 0.0] and b[1].tolist() == [0.05, 0.05]


def ring_corridor() -> OccupancyGrid:
    """A corridor 1.3 m wide round a 1.5 m block, every cell seen: its skeleton is one loop, with no
    end and no junction, so the graph has no node (micromouse ``empty``'s arena round its centre)."""
    lo = CFG.occupancy
    logodds = np.full((90, 90), lo.logodds_min, dtype=np.float32)
    logodds[:2, :] = logodds[-2:, :] = logodds[:, :2] = logodds[:, -2:] = lo.logodds_max
    logodds[30:60, 30:60] = lo.logodds_max
    grid = OccupancyGrid(lo)
    grid.replace((0, 0), logodds)
    return grid


def test_a_mapped_graph_with_no_node_hands_pledge_a_spell_not_a_wait_for_the_map() -> None:
    """Micromouse ``empty``: the map's skeleton became one loop, the graph had no node, and the
    explorer took that for "no scan in the map yet", choosing again every tick for 1185 s with PICO
    halted. A graph without a node past the first scans is no goal left: Pledge drives."""
    grid = ring_corridor()
    e = Explorer(
        explore_params(CFG), lambda: grid, lambda: False, lambda: TaskManager(Pledge(), manager_params(CFG))
    )
    at = Odometry(0.7, 0.7, 0.0, 0.0)
    modes = []
    for now in (0.0, 1.9, 2.0):  # the first scans, the map perhaps still coming; then two seconds on
        e._rebuild(now, at, NO_VOIDS)
        assert e.graph is not None and not e.graph.nodes
        modes.append(e.mode)
    assert modes == [Mode.FOLLOW, Mode.FOLLOW, Mode.PLEDGE]
    assert e.path is None


def test_a_push_held_mid_turn_goes_on_and_one_held_facing_its_way_ends(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """A push is over when the follower neither moves nor turns facing it: the live scan closes the
    way. Held while PICO must still turn to face it (a wall near its outline holds the turn), it is
    not: degraded gen:30 took a push back to a door 3.7 m off, held mid-turn, for the door passed."""
    monkeypatch.setattr("pico.tasks.explore.follow", lambda *a, **k: Twist(0.0, 0.0, 0.0))
    sight, odom = still_sight(), Odometry(0.0, 0.0, 0.0, 10.0)
    behind_it = explorer()
    behind_it._start_push(np.array([[0.0, 0.0], [-3.0, 0.0]]), 10.0, 3.0)
    behind_it._drive(10.05, sight, odom)
    assert behind_it.mode is Mode.PUSH and behind_it._push is not None
    ahead = explorer()
    ahead._start_push(np.array([[0.0, 0.0], [3.0, 0.0]]), 10.0, 3.0)
    assert ahead._drive(10.05, sight, odom) is HALT
    assert ahead._push is None
