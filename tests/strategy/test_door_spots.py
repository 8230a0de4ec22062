"""The doors perception saw at no dead end become door candidates of their own, standing square to them."""

from __future__ import annotations

import numpy as np
import pytest

from pico.strategy.beyond import outward
from pico.strategy.door_spots import door_spots
from pico.strategy.planner import CostMap
from tests.strategy.test_tremaux import D, J, graph_of, node

RES = 0.05


def below_a_wall() -> CostMap:
    """Open ground from y = -3 m up to a wall along y = 2 m, x from -3 to 3 m: the clearance is the
    way up to the wall."""
    ny, nx = round(5.0 / RES), round(6.0 / RES)
    y = -3.0 + (np.arange(ny) + 0.5) * RES
    clearance = np.repeat(np.clip(2.0 - y, 0.0, None)[:, None], nx, axis=1)
    return CostMap(RES, (-3.0, -3.0), clearance, np.ones((ny, nx)), hard_clearance=0.25)


def test_a_door_at_no_dead_end_becomes_a_candidate_in_front_of_it() -> None:
    graph, _ = graph_of({"j": node(J, 0.0, -1.0), "d": node(D, 2.5, -1.0)}, [("j", "d")])
    out = door_spots(graph, [(0.0, 2.0)], below_a_wall(), near=0.8)
    assert len(out.nodes) == 3 and len(out.edges) == 2
    spot = out.nodes[2]
    assert spot.kind is D and spot.door_candidate
    # The most clearance: 0.75 m out, below the door (to a cell: within 20 degrees of square).
    assert np.hypot(spot.x, spot.y - 2.0) == pytest.approx(0.75)
    assert abs(spot.x) <= 0.75 * np.sin(np.radians(20.0))
    to_door = np.array([0.0 - spot.x, 2.0 - spot.y]) / 0.75
    assert outward(out, 2) == pytest.approx(tuple(to_door), abs=1e-6)  # its end faces the door
    assert {out.edges[1].a, out.edges[1].b} == {0, 2}  # joined to the nearest node


def test_a_door_at_a_dead_end_adds_nothing() -> None:
    graph, _ = graph_of({"j": node(J, 0.0, -1.0), "d": node(D, 0.0, 1.4)}, [("j", "d")])
    out = door_spots(graph, [(0.0, 2.0)], below_a_wall(), near=0.8)
    assert out is graph or len(out.nodes) == 2
