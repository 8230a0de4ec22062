"""Cuts between surfaces: a grazing wall's widening gap is no cut, at either end of the points."""

from __future__ import annotations

import numpy as np

from pico.perception.runs import _cuts, _grazing
from tests.perception.scenes import params


def test_a_grazing_walls_last_gap_is_no_cut_though_only_the_gap_before_it_is_its_neighbour() -> None:
    # One wall seen edge-on: even 0.15 m steps, then 0.25 m, more than the 0.2 m jump distance
    # but within twice the step before it, so the wall goes on; the last gap has no gap after it.
    p = params()
    x = np.array([0.0, 0.15, 0.30, 0.45, 0.60, 0.85])
    beam = np.arange(x.size)
    assert x[-1] - x[-2] > p.jump_distance
    assert not _cuts(beam, x, np.ones_like(x), p).any()
    # The same wall the other way round: the wide gap first, its only neighbour the one after it.
    assert not _cuts(beam, x[::-1].copy(), np.ones_like(x), p).any()


def test_a_jump_much_wider_than_its_neighbours_is_a_cut() -> None:
    p = params()
    x = np.array([0.0, 0.15, 0.30, 0.45, 0.60, 1.20])
    assert _cuts(np.arange(x.size), x, np.ones_like(x), p).tolist() == [False] * 4 + [True]


def test_points_that_fold_back_onto_the_first_are_no_grazing_wall_and_raise_nothing() -> None:
    # Even steps out and back (a wild pair at the laser, as hypothesis found): the chord is zero.
    assert not _grazing([0.0, 0.15, 0.0, 0.1], [0.0, 0.0, 0.0, 0.0], 3, params().split_tolerance)
