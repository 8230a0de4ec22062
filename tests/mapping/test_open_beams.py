"""The beams with no return at an exit's mouth pin PICO along the corridor (docs/mapping.md, "along25")."""

from __future__ import annotations

import copy
import functools
import math

import numpy as np
import pytest

from pico.mapping.anchor import AxisSighting
from pico.mapping.field import distance_field
from pico.mapping.frame import MapFromOdom
from pico.mapping.grid import OccupancyGrid
from pico.mapping.localiser import Verdict, scan_points
from pico.mapping.open_beams import OpenBeamParams, along_shift, open_directions
from pico.mapping.params import open_beam_params
from pico.types import Odometry, Pose2D
from sim.config import SimRunConfig, load_sim_run_config
from tests.mapping.scenes import laser, localiser_on
from tests.perception.scenes import cleaned
from tests.sim.sim_builders import make_world

NO_AXES = AxisSighting(None, 0.0, 0.0)
# A corridor 0.8 m wide, closed 5 m behind, open at x = 2 (the exit's mouth): beyond it nothing.
WALLS = np.array(
    [[-3.0, -0.425, 2.0, -0.425, 0.05], [-3.0, 0.425, 2.0, 0.425, 0.05], [-3.025, -0.45, -3.025, 0.45, 0.05]]
)
TRUTH = Pose2D(1.5, 0.0, 0.0)  # half a metre before the mouth, facing it


def _config(pin: bool) -> SimRunConfig:
    return load_sim_run_config(
        overrides=[
            "mapping.scan_matching=true",
            "mapping.match_every=1",
            "mapping.match_travel=0",
            f"mapping.open_beam_pin={str(pin).lower()}",
        ]
    )


@functools.cache
def _corridor_map() -> OccupancyGrid:
    """The corridor mapped at the true poses, both ways along, up to 0.25 m short of the truth."""
    cfg = _config(False)
    las = laser(make_world(WALLS), cfg.sim.laser, seed=4)
    grid = OccupancyGrid(cfg.occupancy)
    for x in np.arange(-2.5, 1.26, 0.25):
        for a in (0.0, math.pi):
            pose = Pose2D(float(x), 0.0, a)
            grid.integrate(las.scan(pose, 0.0), pose)
    return grid


def _along_error_after(scans: int, pin: bool, behind: float) -> tuple[float, Verdict, bool]:
    """The estimate's error along the corridor (m) after ``scans`` scans at the truth, seeded
    ``behind`` it; the last verdict, and whether the grid took any of them."""
    cfg = _config(pin)
    las = laser(make_world(WALLS), cfg.sim.laser, seed=4)
    loc = localiser_on(cfg, copy.deepcopy(_corridor_map()))
    loc.anchor.correction = MapFromOdom(-behind, 0.0, 0.0)
    odom = Odometry(TRUTH.x, TRUTH.y, TRUTH.a, 0.0)
    version = loc.grid.version
    for k in range(scans):
        verdict = loc.update(scan_points(cleaned(las.scan(TRUTH, k / 10.0))), NO_AXES, odom)
    return loc.correction.apply(odom).x - TRUTH.x, verdict, loc.grid.version != version


def test_the_beams_out_of_the_mouth_pull_an_estimate_left_behind_up_to_the_truth() -> None:
    # Without the pin the corridor's length is odometry's: 6 cm behind stays 6 cm behind.
    off, verdict, wrote = _along_error_after(8, pin=False, behind=0.06)
    assert verdict is Verdict.PARTIAL and off == pytest.approx(-0.06, abs=0.01) and wrote
    # With it, the rays that leave through the mouth at the truth would cross the side walls'
    # mapped ends from 6 cm back: the estimate moves on, a centimetre a match, until (nearly) none
    # do. The grid takes none of those scans: walls written at a moved pose would move the mouth.
    first, _, _ = _along_error_after(1, pin=True, behind=0.06)
    assert first == pytest.approx(-0.05, abs=1e-6)
    on, verdict, wrote = _along_error_after(8, pin=True, behind=0.06)
    assert verdict is Verdict.PARTIAL and abs(on) < 0.025 and not wrote
    # At the truth nothing crosses: it stays, and the grid takes the scan as before.
    at, _, wrote = _along_error_after(8, pin=True, behind=0.0)
    assert abs(at) < 0.01 and wrote


def test_only_runs_of_no_return_beams_are_an_opening() -> None:
    p = OpenBeamParams(
        run=3, reach=2.0, edge=2, max_shift=0.08, step=0.01, min_beams=3, min_alignment=0.94, rate=0.01
    )
    far = np.array(
        [False, True, False, True, True, False, True, True, True, True, True, False, True, True, True]
    )
    angles = np.linspace(-0.5, 0.5, far.size)
    rays = open_directions(far, angles, p)
    # The lone dropout and the pair are not; of the five in a row the two at each end are (the
    # middle one crosses nothing whatever the shift), and the last three, 2 m out along their beams.
    picked = [6, 7, 9, 10, 12, 13, 14]
    np.testing.assert_allclose(np.arctan2(rays[:, 1], rays[:, 0]), angles[picked])
    np.testing.assert_allclose(np.hypot(rays[:, 0], rays[:, 1]), 2.0)


def test_an_estimate_off_to_the_side_is_not_pushed_along() -> None:
    # 3 cm towards one side wall at the right length: the rays at that edge of the mouth run into
    # its end, those at the other edge clear theirs. A shift along would clear both, but the
    # length is not what is wrong: no shift.
    cfg = _config(True)
    las = laser(make_world(WALLS), cfg.sim.laser, seed=4)
    field = distance_field(_corridor_map(), cfg.matching)
    points = scan_points(cleaned(las.scan(TRUTH, 0.0)))
    p = open_beam_params(cfg)
    rays = open_directions(points.no_return, points.angles, p)
    side = Pose2D(TRUTH.x, TRUTH.y + 0.03, TRUTH.a)
    assert along_shift(field, rays, side, (1.0, 0.0), p) == 0.0
    # 6 cm behind, both edges' rays cross: it is pushed on.
    behind = Pose2D(TRUTH.x - 0.06, TRUTH.y, TRUTH.a)
    assert along_shift(field, rays, behind, (1.0, 0.0), p) > 0.03
