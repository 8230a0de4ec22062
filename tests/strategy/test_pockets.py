"""Sealed pockets: unseen cells ringed round by seen ones hold no exit, and an end into one is a dead end."""

from __future__ import annotations

import dataclasses

import numpy as np

from pico.mapping.grid import BoolArray, OccupancyGrid
from pico.strategy.beyond import sealed_at, sealed_ends
from pico.strategy.graph import NodeKind, build_graph
from pico.strategy.pockets import open_unseen
from tests.strategy.test_graph import CFG, EXIT, POCKET_END, maze_grid, near


def cells(picture: str) -> BoolArray:
    """A mask from rows of '#' (unseen) and '.' (seen), the first row the grid's first."""
    return np.array([[c == "#" for c in line] for line in picture.split()], dtype=np.bool_)


EVERYWHERE = (0, 100, 0, 100)  # a bounding box past the grid: only the grid's edge is outside


def open_cells(unseen: BoolArray, inside: tuple[int, int, int, int] = EVERYWHERE) -> BoolArray:
    """The open unseen cells."""
    return open_unseen(unseen, inside)


def test_a_region_ringed_round_by_seen_cells_is_sealed_and_one_joined_to_the_edge_is_open() -> None:
    unseen = cells(
        """
        ##########
        #........#
        #.##.###.#
        #.##.#.#.#
        #....###.#
        #........#
        #.####...#
        #....#...#
        ######...#
        """
    )
    # The pocket in the top left and the ring round a seen cell are sealed; the region at the
    # bottom left runs on to the grid's last row, so is open, as is the frame round the grid.
    unseen[6, 5] = True
    unseen[7, 1:5] = True
    unseen[8, 1:5] = True  # the bottom pocket touches the grid's last row
    got = open_cells(unseen)
    assert not got[2:4, 2:4].any() and not got[2:5, 5:8].any()
    assert got[6, 2:6].all() and got[7, 1:5].all()
    assert got[0].all() and got[:, 0].all() and got[:, -1].all()


def test_a_diagonal_staircase_of_seen_cells_still_seals() -> None:
    unseen = cells(
        """
        .......
        .......
        ..##...
        ..#.#..
        ...###.
        ....#..
        ....#..
        """
    )
    # The top-left blob meets the region below the staircase (2, 4), (3, 3), (4, 2) only at the
    # corners (2, 3)-(3, 4) and (3, 2)-(4, 3); that region runs down to the grid's last row.
    got = open_cells(unseen)
    assert got[3, 4] and got[4, 3:6].all() and got[6, 4]
    assert not got[2, 2:4].any() and not got[3, 2]


def test_an_unseen_region_reaching_out_of_the_walls_box_is_open() -> None:
    unseen = cells(
        """
        .......
        .##....
        .##....
        .......
        """
    )
    assert not open_cells(unseen).any()
    assert open_cells(unseen, (0, 4, 0, 2))[1:3, 1:3].all()  # the box ends in the region's second column


def test_an_end_into_a_sealed_pocket_is_a_dead_end_and_the_exit_stays_a_frontier() -> None:
    grid = shadowed(2.1)  # the pocket's far half not seen yet
    off = build_graph(grid, CFG.strategy.graph)
    on = build_graph(grid, dataclasses.replace(CFG.strategy.graph, sealed_pockets=True))
    assert near(off, NodeKind.FRONTIER, POCKET_END, 0.9), off.nodes  # without: a frontier to look into
    assert not near(on, NodeKind.FRONTIER, POCKET_END, 0.9), on.nodes
    (end,) = near(on, NodeKind.DEAD_END, POCKET_END, 0.9)
    assert on.nodes[end].sealed and not any(off.nodes[i].sealed for i in range(len(off.nodes)))
    for graph in (off, on):  # the exit's opening runs on to cells never seen, past the walls' box
        assert near(graph, NodeKind.FRONTIER, EXIT, 0.9), graph.nodes


def shadowed(x_to: float) -> OccupancyGrid:
    """The maze's grid with the pocket's cells west of ``x_to`` unseen and its walls seen: the
    laser looked in from the entrance (the pocket spans x 1-3 m, entered from below at x 2-3 m)."""
    grid = maze_grid()
    logodds = grid.logodds.copy()
    ys, xs = np.mgrid[0 : grid.shape[0], 0 : grid.shape[1]]
    ox, oy = grid.origin
    x, y = ox + (xs + 0.5) * grid.resolution, oy + (ys + 0.5) * grid.resolution
    shadow = (x > 1.05) & (x < x_to) & (y < -1.05) & (y > -1.95) & (logodds < CFG.occupancy.logodds_max)
    logodds[shadow] = 0.0
    grid.replace(grid.cell0, logodds)
    return grid


def test_a_sealed_end_with_its_end_wall_mapped_near_is_a_frontier_and_a_deep_one_a_dead_end() -> None:
    on = dataclasses.replace(CFG.strategy.graph, sealed_pockets=True)
    near_wall, deep = (shadowed(2.1), shadowed(2.95))
    a, b = (build_graph(g, on) for g in (near_wall, deep))
    a, b = (
        sealed_ends(near_wall, a, on.exit_margin, sealed_at(a)),
        sealed_ends(deep, b, on.exit_margin, sealed_at(b)),
    )
    # The end wall 0.5 m past the end: driven into to look, as before (the wall may be the door).
    assert near(a, NodeKind.FRONTIER, POCKET_END, 0.9) and not any(n.sealed for n in a.nodes)
    (end,) = [n for n in b.nodes if n.sealed]  # the whole pocket unseen, its walls seen: no door inside
    assert end.kind is NodeKind.DEAD_END and not end.door_candidate


def test_a_seal_counts_only_when_the_last_rebuild_had_it_too() -> None:
    on = dataclasses.replace(CFG.strategy.graph, sealed_pockets=True)
    grid = shadowed(2.95)
    graph = build_graph(grid, on)
    ((x, y),) = sealed_at(graph)  # the pocket's entrance, 1.2 m from its far end
    first = sealed_ends(grid, graph, on.exit_margin, ())  # sealed for the first time: still a frontier
    assert near(first, NodeKind.FRONTIER, (x, y), 0.05) and not any(n.sealed for n in first.nodes)
    elsewhere = ((0.5, -0.5),)  # a seal the last rebuild had, but not this one's
    assert not any(n.sealed for n in sealed_ends(grid, graph, on.exit_margin, elsewhere).nodes)
    assert any(n.sealed for n in sealed_ends(grid, graph, on.exit_margin, sealed_at(graph)).nodes)
