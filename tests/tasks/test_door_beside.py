"""The dead ends a ring on the pass may have opened besides its candidate: the rules open any closed
door with all of PICO within the bell's reach of it (gen:21, 40, 49: the door beside, out of view)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.graph import NodeKind
from pico.tasks.door_beside import BesideRings
from pico.types import Odometry
from tests.strategy.test_tremaux import D, J, graph_of, node

CFG = default_config()
HALF_LENGTH, HALF_WIDTH = 0.2, 0.2


def walls(*segments: tuple[float, float, float, float]) -> OccupancyGrid:
    """A grid over x -4..7 m, y -2..4 m with the given segments (x0, y0, x1, y1) mapped as walls, the
    rest unknown."""
    grid = OccupancyGrid(CFG.occupancy)
    r = grid.resolution
    c0 = (round(-4.0 / r), round(-2.0 / r))
    logodds = np.zeros((round(6.0 / r), round(11.0 / r)), dtype=np.float32)
    for x0, y0, x1, y1 in segments:
        t = np.linspace(0.0, 1.0, 200)
        ix = np.floor((x0 + t * (x1 - x0)) / r).astype(int) - c0[0]
        iy = np.floor((y0 + t * (y1 - y0)) / r).astype(int) - c0[1]
        logodds[iy, ix] = CFG.occupancy.logodds_max
    grid.replace(c0, logodds)
    return grid


# The end walls: the candidate's across y = 1.5, b's and r's across x = +-0.7, f's across x = 3.5; the
# dead end u below b's has none mapped (its end unseen).
GRID = walls((-0.5, 1.5, 0.5, 1.5), (0.7, 1.1, 0.7, 2.1), (-0.7, 1.1, -0.7, 2.1), (3.5, -0.5, 3.5, 0.5))


def maze() -> tuple[list[tuple[float, float]], BesideRings]:
    """The candidate rung at (0, 1), its way out +y; beside it the dead end ``b`` at (1.2, 1.6), its
    way out -x (end wall x = 0.7, from y = 1.1 to 2.1), whose wall's middle lies 1.5 m from PICO's far
    corner but the segment within 1.3 m; ``f`` 4 m off; ``r`` rung already."""
    rings = BesideRings(reach=1.3, rung_radius=0.5)
    rings.rang(10.0, Odometry(0.0, 0.6, math.pi / 2, 10.0), HALF_LENGTH, HALF_WIDTH)
    return [(0.0, 1.0), (-1.2, 1.6)], rings


def test_a_dead_end_whose_end_wall_lies_within_the_bells_reach_of_a_ring_is_taken_once() -> None:
    rung_at, rings = maze()
    graph, names = graph_of(
        {
            "j": node(J, 0.0, 0.0),
            "c": node(D, 0.0, 1.0),  # the candidate rung
            "jb": node(J, 2.5, 1.6),
            "b": node(D, 1.2, 1.6),  # beside: its end wall x = 0.7, y 1.1 .. 2.1
            "jf": node(J, 5.0, 0.0),
            "f": node(D, 4.0, 0.0),  # far
            "jr": node(J, -2.5, 1.6),
            "r": node(D, -1.2, 1.6),  # beside too, but rung already
            "ju": node(J, 2.5, -0.4),
            "u": node(D, 1.2, -0.4),  # its end (x = 0.7) in reach, but no wall mapped there
        },
        [("j", "c"), ("jb", "b"), ("jf", "f"), ("jr", "r"), ("ju", "u")],
    )
    far_corner = max(math.dist(p, (0.7, 1.6)) for p in rings.rings[0][1])
    assert far_corner > 1.3  # only the wall's segment is in reach, not its middle
    found = rings.opened_maybe(graph, GRID, rung_at)
    assert [r.node for r in found] == [(1.2, 1.6)]
    b = found[0]
    assert b.wall == pytest.approx((0.7, 1.6), abs=GRID.resolution) and b.facing == pytest.approx(math.pi)
    assert b.since == 10.0 and b.asked  # as if rung then: its door opens 5 s after that ring
    assert rings.opened_maybe(graph, GRID, rung_at) == []  # taken once
    assert graph.nodes[names.index("b")].kind is NodeKind.DEAD_END


def test_a_dead_end_seen_after_the_ring_counts_and_none_without_a_ring() -> None:
    """gen:21: the door's dead end was not on the map yet when the ring opened its door."""
    rung_at, rings = maze()
    graph, _ = graph_of({"j": node(J, 0.0, 0.0), "c": node(D, 0.0, 1.0)}, [("j", "c")])
    assert rings.opened_maybe(graph, GRID, rung_at) == []
    later, _ = graph_of(
        {"j": node(J, 0.0, 0.0), "c": node(D, 0.0, 1.0), "jb": node(J, 2.5, 1.6), "b": node(D, 1.2, 1.6)},
        [("j", "c"), ("jb", "b")],
    )
    assert [r.node for r in rings.opened_maybe(later, GRID, rung_at)] == [(1.2, 1.6)]
    assert BesideRings(reach=1.3, rung_radius=0.5).opened_maybe(later, GRID, []) == []
