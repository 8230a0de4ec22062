"""A door seen open on the pass that opened no new ground is doubted (``doubt_seen_door``, doubt29:
clean gen:48 read a dead end whose end wall the map had lost for the door open, pushed "through" it
and drove Pledge's spells for 300 s while the door a ring had opened before stayed out of view)."""

from __future__ import annotations

import dataclasses

from pico.config import Config
from pico.strategy.graph import GraphNode, JunctionGraph, NodeKind
from pico.tasks.door_ring import PassRing
from pico.tasks.explore import Explorer
from pico.types import Odometry
from tests.tasks.test_explore_stall import CFG, explorer

AT = Odometry(0.0, 0.0, 0.0, 0.0)


def two_rings(doubt: bool) -> tuple[Explorer, PassRing, PassRing]:
    x = dataclasses.replace(CFG.strategy.explore, doubt_seen_door=doubt)
    cfg: Config = dataclasses.replace(CFG, strategy=dataclasses.replace(CFG.strategy, explore=x))
    e = explorer(cfg)
    door = PassRing(node=(2.0, 0.0), wall=(2.3, 0.0), facing=0.0, token=1, since=10.0, asked=True)
    phantom = PassRing(node=(0.0, 2.0), wall=(0.0, 2.3), facing=1.57, token=2, since=19.9, asked=True)
    e.rung_on_pass.rung(door)
    e.rung_on_pass.rung(phantom)
    e._go_through(20.0, AT, phantom)  # seen open 0.1 s after its ring
    return e, door, phantom


def graph(kind: NodeKind) -> JunctionGraph:
    return JunctionGraph((GraphNode(kind, 1.0, 1.0, 0.5, False, False, 1.0),), ())


def test_off_the_door_seen_open_stays_found_and_the_other_ring_forgotten() -> None:
    e, _, _ = two_rings(False)
    e._doubt_door(60.0, graph(NodeKind.DEAD_END))
    assert e.door_found and e.rung_on_pass.unconfirmed == []


def test_on_with_no_frontier_a_spell_later_the_door_is_sought_again_and_the_other_ring_watched() -> None:
    e, door, _ = two_rings(True)
    spell = CFG.strategy.explore.blocked_time
    e._doubt_door(20.0 + spell - 0.1, graph(NodeKind.DEAD_END))  # not a spell yet
    assert e.door_found
    e._doubt_door(20.0 + spell, graph(NodeKind.FRONTIER))  # new ground left to explore
    assert e.door_found
    e._doubt_door(20.0 + spell, graph(NodeKind.DEAD_END))
    assert not e.door_found and e.rung_on_pass.unconfirmed == [door]


def test_by_default_a_door_that_opened_no_new_ground_is_doubted() -> None:
    """On since stop 29 (docs/bench.md, def29): set back to off, this fails."""
    e, door, _ = two_rings(CFG.strategy.explore.doubt_seen_door)
    e._doubt_door(20.0 + CFG.strategy.explore.blocked_time, graph(NodeKind.DEAD_END))
    assert not e.door_found and e.rung_on_pass.unconfirmed == [door]
