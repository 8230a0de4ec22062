"""The seed's potential field on analytic scans."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from pico.perception.scan import beams_for
from pico.skills.repulsion import RepulsionParams, repulsion
from pico.types import LaserScan, Pose2D
from tests.perception.scenes import cleaned
from tests.synthetic import scan_from

P = RepulsionParams(
    gain=0.005,
    width_correction=1.0,
    front_half_angle=0.5,
    influence=0.2,
    min_gap=0.02,
    half_length=0.1,
    half_width=0.2,
)


def force(walls: list[tuple[float, float, float, float]], p: RepulsionParams = P) -> tuple[float, float]:
    scan = scan_from(walls, Pose2D())
    c = cleaned(scan)
    f = repulsion(c.ranges, c.beams, p)
    return f.fx, f.fy


def corridor(right: float, left: float) -> list[tuple[float, float, float, float]]:
    return [(-5.0, -right, 5.0, -right), (-5.0, left, 5.0, left)]


def test_a_centred_corridor_pushes_nowhere() -> None:
    fx, fy = force(corridor(0.3, 0.3))
    assert fy == pytest.approx(0.0, abs=1e-6)
    assert fx == pytest.approx(0.0, abs=1e-6)


def test_the_nearer_wall_pushes_away_and_harder_the_nearer() -> None:
    _, to_left = force(corridor(0.28, 0.35))
    _, to_right = force(corridor(0.35, 0.28))
    _, harder = force(corridor(0.25, 0.35))
    assert to_left > 0.0 > to_right
    assert to_left == pytest.approx(-to_right)
    assert harder > 2.0 * to_left


def test_only_the_front_beams_make_the_forward_force() -> None:
    fx, fy = force([(0.25, -2.0, 0.25, 2.0)])  # a wall 0.15 m ahead of PICO's nose
    assert fx < 0.0
    assert fy == pytest.approx(0.0, abs=1e-9)


def test_walls_beyond_the_influence_push_nothing() -> None:
    assert force(corridor(0.45, 0.45)) == (0.0, 0.0)  # 0.25 m from PICO's sides
    fx, _ = force([(0.35, -2.0, 0.35, 2.0)])  # 0.25 m from its nose
    assert fx == 0.0


def test_the_width_correction_measures_gaps_from_the_outline() -> None:
    # PICO is twice as wide as long: the same 0.3 m range is a 0.1 m gap at the
    # side but 0.2 m in front, so the side pushes harder.
    seed = replace(P, influence=math.inf)  # the seed's field reaches everywhere
    _, side = force([(-5.0, -0.3, 5.0, -0.3)], seed)
    front, _ = force([(0.3, -5.0, 0.3, 5.0)], seed)
    assert side > -front > 0.0


def test_no_return_readings_count_as_far_as_the_seed_says() -> None:
    for miss in (0.0, 0.005, np.nan, np.inf, 11.0):
        scan = LaserScan(0.01, 10.0, -2.0, 2.0, 4.0 / 999, np.full(1000, miss, dtype=np.float32), 0.0)
        c = cleaned(scan)
        assert np.all(c.ranges == 10.0)
        f = repulsion(c.ranges, c.beams, P)
        assert (f.fx, f.fy) == (0.0, 0.0)


def test_the_force_does_not_depend_on_the_beam_count() -> None:
    """The 1/N normalisation: a laser with half the beams pushes the same."""
    forces = []
    for n in (500, 1000):
        beams = beams_for(-2.0, 4.0 / (n - 1), n)
        # a wall at y = -0.3: range along each beam that hits it
        with np.errstate(divide="ignore"):
            r = np.where(beams.sin < 0.0, -0.3 / beams.sin, 10.0)
        forces.append(repulsion(np.minimum(r, 10.0), beams, P).fy)
    assert forces[0] == pytest.approx(forces[1], rel=0.02)
