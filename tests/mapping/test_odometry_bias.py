"""Odometry's yaw bias learned from matched headings, and the heading fused by the information of each."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pico.mapping.anchor import AxisSighting
from pico.mapping.localiser import Verdict, scan_points
from pico.mapping.odometry_bias import BiasParams, OdometryBias, body_increment, heading_information
from pico.types import Odometry
from sim.config import load_sim_run_config
from tests.mapping.scenes import cell_centres, laser, localiser_on, mapped, world_of
from tests.perception.scenes import cleaned

PARAMS = BiasParams(heading_drift=0.01, bias_walk=0.02, bias_sigma=0.03, fuse_heading=True)
TRUE_BIAS = np.array([0.03, -0.01, 0.005])  # rad/m along x and y, rad/rad turned: wheels within 1%


def _drive(f: OdometryBias, rng: np.random.Generator, steps: int, *, match: bool) -> float:
    """PICO weaving along x at 5 cm a step; odometry misses the bias; a match of the true heading (1 mrad)
    every step when ``match``. The filter's heading error at the end (rad)."""
    error = 0.0  # the predicted heading minus the true one
    for k in range(steps):
        u = (0.05, 0.004 * math.sin(k / 7.0), 0.03 * math.sin(k / 5.0))  # odometry's increment
        error += f.turn(u) - float(TRUE_BIAS @ np.array(u))  # the bias's turn against the true extra turn
        if match:
            innovation = float(rng.normal(0.0, 0.001)) - error  # the match's heading minus the prediction
            error += f.fuse(innovation, 1.0 / 0.002**2) * innovation
    return error


@pytest.mark.parametrize("fuse_heading", [True, False])
def test_a_constant_yaw_bias_is_learned_from_the_matches_and_turns_the_prediction_between_them(
    fuse_heading: bool,
) -> None:
    rng = np.random.default_rng(0)
    f = OdometryBias(dataclasses.replace(PARAMS, fuse_heading=fuse_heading))
    _drive(f, rng, 200, match=True)  # 10 m of matches
    assert abs(f.bias[0] - TRUE_BIAS[0]) < 0.005  # rad/m along the way PICO drives, within a sixth
    f.fuse(-_drive(f, rng, 0, match=False), 1e12)  # a match as good as the truth: the heading exact
    # 1 m on odometry alone: without the bias 0.03 rad off; with it a fraction of that.
    assert abs(_drive(f, rng, 20, match=False)) < 0.006


def test_the_heading_takes_a_match_by_its_information_against_the_predictions() -> None:
    f = OdometryBias(PARAMS)
    f.turn((0.05, 0.0, 0.1))  # a little travel: the prediction is sure to about a milliradian
    predicted = math.sqrt(f.predicted_variance())
    assert 0.0005 < predicted < 0.005
    weak = f.fuse(0.01, 1.0 / 0.05**2)  # a match the walls hardly pin (3 degrees): a little of it
    assert 0.0 < weak < 0.01
    f.doubt_heading(0.035**2)  # the pose was in doubt: the next match, nearly whole
    assert f.fuse(0.01, 1.0 / 0.002**2) > 0.99
    whole = OdometryBias(dataclasses.replace(PARAMS, fuse_heading=False))
    whole.turn((0.05, 0.0, 0.1))
    assert whole.fuse(0.01, 1.0 / 0.05**2) == 1.0  # taken whole however weak
    assert whole.bias[0] > 0.0  # while the bias learns from it all the same


def test_the_heading_information_is_the_headings_own_with_the_position_marginalised() -> None:
    # Heading and x correlated (a wall seen at an angle): x's doubt takes some of the heading's information.
    info = np.array([[1e5, 0.0, 3e4], [0.0, 1e5, 0.0], [3e4, 0.0, 2e4]])
    assert heading_information(info) == pytest.approx(2e4 - 3e4**2 / 1e5)
    assert heading_information(np.zeros((3, 3))) == 0.0  # no walls: no information
    assert np.allclose(
        body_increment(Odometry(1.0, 1.0, 0.5 * math.pi, 0.0), Odometry(1.0, 1.1, 0.5 * math.pi + 0.1, 0.0)),
        [0.1, 0.0, 0.1],
    )


CFG = load_sim_run_config(overrides=["mapping.scan_matching=true", "mapping.odometry_bias=true"])
NO_AXES = AxisSighting(None, 0.0, 0.0)


def test_between_matches_the_localiser_turns_odometry_by_the_learned_bias_and_the_axes_wait() -> None:
    world = world_of(3, CFG)
    poses = cell_centres(world, CFG)
    here = poses[len(poses) // 2]
    own = laser(world, CFG.sim.laser, seed=3)
    scan = scan_points(cleaned(own.scan(here, 0.0)))
    loc = localiser_on(CFG, mapped(world, CFG, poses))
    assert loc.bias is not None
    loc.bias.bias = np.array([0.03, 0.0, 0.0])
    c, s = math.cos(here.a), math.sin(here.a)
    assert loc.update(scan, NO_AXES, Odometry(here.x, here.y, here.a, 0.0)) is Verdict.ACCEPTED
    before = loc.correction.a
    # 10 cm on, not matched (match_every): the correction turns by the bias's 3 mrad.
    moved = Odometry(here.x + 0.1 * c, here.y + 0.1 * s, here.a, 0.033)
    # Axes 5 degrees off what the heading says: while matches are fused the filter holds the heading.
    skewed = AxisSighting(math.radians(5.0), 10.0, 0.033)
    loc.anchor.axis = 0.0
    loc.update(scan, skewed, moved)
    assert abs(loc.correction.a - before - 0.003) < 1e-6
