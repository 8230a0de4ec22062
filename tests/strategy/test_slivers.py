"""Unseen strips along walls lead nowhere (``strategy.graph.sliver``, sliver39: on micromouse
Portugal-2024-Final a strip one or two cells wide left unseen along a bay's teeth and end wall made
every bay of a row an end into the unknown, and PICO drove into each)."""

from __future__ import annotations

import dataclasses

import numpy as np

from pico.config import default_config
from pico.mapping.grid import OccupancyGrid
from pico.strategy.graph import build_graph
from pico.strategy.slivers import thick, wall_strips

CFG = default_config()


def test_thick_keeps_only_cells_inside_a_whole_square() -> None:
    mask = np.zeros((8, 10), dtype=np.bool_)
    mask[2, 1:9] = True  # a strip one cell wide
    mask[4:6, 6:9] = True  # two cells wide
    mask[4:8, 0:4] = True  # a block at the grid's edge: past it counts unseen
    kept = thick(mask, 3)
    assert not kept[2].any() and not kept[4:6, 6:9].any()
    assert kept[4:8, 0:4].all() and kept.sum() == 16
    assert (thick(mask, 2)[4:6, 6:9]).all()  # two wide holds a square of two
    assert (thick(mask, 1) == mask).all()


def test_only_thin_unseen_cells_beside_a_wall_are_strips() -> None:
    unseen = np.zeros((12, 12), dtype=np.bool_)
    wall = np.zeros_like(unseen)
    wall[1, 1:11] = True
    unseen[2, 1:11] = True  # a strip along the wall
    unseen[8, 1:11] = True  # a strip as thin, 6 cells from it: between two rays down a corridor
    strips = wall_strips(unseen, wall, 3)
    assert strips[2, 1:11].all() and not strips[8].any()
    assert not wall_strips(unseen, wall, 1).any()


def bay(strip: int, open_end: bool) -> OccupancyGrid:
    """A corridor 1.05 m wide (rows 10-30, 5 cm cells) closed at x = 0.5 m and seen free to x = 3 m;
    ``strip`` columns beside its end wall left unseen (the beams grazed them); with ``open_end``
    unseen past x = 3 m, else closed there too."""
    lo = CFG.occupancy
    logodds = np.zeros((40, 100), dtype=np.float32)
    logodds[10:31, 10:60] = lo.logodds_min
    logodds[9, 9:61] = logodds[31, 9:61] = lo.logodds_max
    logodds[9:32, 9] = lo.logodds_max
    logodds[10:31, 10 : 10 + strip] = 0.0
    if not open_end:
        logodds[9:32, 60] = lo.logodds_max
    grid = OccupancyGrid(lo)
    grid.replace((0, 0), logodds)
    return grid


def kinds(grid: OccupancyGrid, sliver: float) -> list[str]:
    graph = build_graph(grid, dataclasses.replace(CFG.strategy.graph, sliver=sliver))
    return sorted(n.kind.value for n in graph.nodes)


def test_a_strip_unseen_along_an_end_wall_makes_no_frontier() -> None:
    for strip in (1, 2):
        assert kinds(bay(strip, open_end=False), 0.0) == ["dead end", "frontier"]  # the strip's end
        assert kinds(bay(strip, open_end=False), 0.15) == ["dead end", "dead end"]


def test_the_unknown_past_a_corridor_s_open_end_stays_a_frontier() -> None:
    assert kinds(bay(0, open_end=True), 0.15) == ["dead end", "frontier"]
    assert kinds(bay(2, open_end=True), 0.15) == ["dead end", "frontier"]


def test_three_cells_unseen_are_a_way_on_at_a_sliver_of_three_cells() -> None:
    # A strip as wide as the square is not thin: the key takes only what is narrower.
    assert kinds(bay(3, open_end=False), 0.15) == ["dead end", "frontier"]


def test_the_key_is_off_by_default() -> None:
    # Benched and left off: the micromouse sample 2.66 -> 4.63 x the oracle (docs/strategy.md, "sliver39").
    assert CFG.strategy.graph.sliver == 0.0
