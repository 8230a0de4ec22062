"""The joint (x, y, a) fusion: a weak heading moves the estimate a little, a strong one nearly whole."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.mapping.anchor import AxisSighting
from pico.mapping.fusion import HeadingFusionParams, doubted, fused_pose, grown, heading_scaled
from pico.mapping.localiser import Verdict, fused, scan_points
from pico.mapping.matcher import Match
from pico.types import FloatArray, Odometry, Pose2D, wrap_angle
from sim.config import load_sim_run_config
from tests.mapping.scenes import cell_centres, laser, localiser_on, mapped, world_of
from tests.perception.scenes import cleaned

SEED = Pose2D(1.0, 2.0, 0.0)
SCALE = 5.0  # robust_scale 5 cm over a beam's 1 cm
# The seed after a match's interval of driving: 1 cm of position, 2 mrad (0.11 deg) of heading.
SEEDED = np.diag([0.01**2, 0.01**2, 0.002**2])
NO_AXES = AxisSighting(None, 0.0, 0.0)  # the anchor stays out of it: only the matcher speaks
P = HeadingFusionParams(turn_drift=0.01, travel_drift=0.01, beam_sigma=0.01, floor=0.0, gate=0.0)
TURN = math.radians(0.5)  # the match's heading 0.5 degrees off the seed's (gen:19's exit matches)


def _match(a: float, information: np.ndarray, x: float = 1.0, y: float = 2.0) -> Match:
    return Match(Pose2D(x, y, a), True, "", 500, 0.95, 0.0, 1.0, information)


def test_a_weak_heading_moves_the_estimate_a_little_and_a_strong_one_nearly_whole() -> None:
    # The exit cell's short side walls: heading information 2500 / rad^2 (1.1 deg) as the matcher counts it.
    weak, _ = fused_pose(
        SEED, SEEDED, _match(TURN, np.diag([1e5, 1e5, 2500.0])), pinned_only=False, heading_scale=SCALE, p=P
    )
    assert 0.0 < weak.a < 0.3 * TURN
    # A corridor's walls: 50 000 / rad^2 (0.26 deg), 5 cm a beam.
    strong, after = fused_pose(
        SEED, SEEDED, _match(TURN, np.diag([1e6, 1e6, 5e4])), pinned_only=False, heading_scale=SCALE, p=P
    )
    assert 0.8 * TURN < strong.a < TURN
    assert after[2, 2] < SEEDED[2, 2]  # surer than the seed


def test_a_heading_the_seed_knows_nothing_of_is_the_match_s_and_the_position_as_before() -> None:
    # The lever: a turn moves the far walls, so the match's x and heading are tied.
    info = np.array([[1e5, 0.0, 2e4], [0.0, 1e5, 0.0], [2e4, 0.0, 1e4]])
    m = _match(0.01, info, x=1.03, y=1.98)
    loose = np.diag([0.01**2, 0.01**2, 1e6])
    pose, _ = fused_pose(SEED, loose, m, pinned_only=False, heading_scale=SCALE, p=P)
    old, _ = fused(SEED, loose[:2, :2], m, pinned_only=False)
    assert pose.x == pytest.approx(old.x, abs=1e-6) and pose.y == pytest.approx(old.y, abs=1e-6)
    # The heading is the match's at the fused position: the walls' tie carries the position's pull.
    scaled = heading_scaled(info, SCALE)
    tied = 0.01 - scaled[2, 0] / scaled[2, 2] * (pose.x - 1.03)
    assert pose.a == pytest.approx(tied, abs=1e-6) and pose.a != pytest.approx(0.01, abs=1e-4)


def test_a_corridor_leaves_its_length_to_odometry_and_still_fuses_its_heading() -> None:
    corridor = np.diag([500.0, 1e6, 5e4])  # along x the walls say nothing
    m = _match(TURN, corridor, x=1.3, y=1.97)
    pose, after = fused_pose(SEED, SEEDED, m, pinned_only=True, heading_scale=SCALE, p=P)
    assert pose.x == pytest.approx(1.0, abs=1e-6) and abs(pose.y - 1.97) < 0.002
    assert after[0, 0] == pytest.approx(SEEDED[0, 0])
    assert 0.8 * TURN < pose.a < TURN


def test_an_exact_seed_does_not_move() -> None:
    pose, _ = fused_pose(
        SEED,
        np.zeros((3, 3)),
        _match(TURN, np.diag([1e6, 1e6, 5e4]), x=1.04),
        pinned_only=False,
        heading_scale=SCALE,
        p=P,
    )
    assert abs(pose.x - 1.0) < 1e-6 and abs(pose.a) < 1e-6


def test_the_seed_s_heading_variance_grows_with_turning_and_travel() -> None:
    p = HeadingFusionParams(turn_drift=0.01, travel_drift=0.01, beam_sigma=0.01, floor=0.0, gate=0.0)
    c = np.zeros((3, 3))
    grown(c, 0.0, 0.0, 0.01, p)
    assert not c.any()  # standing: the seed holds
    grown(c, 0.0, -math.pi, 0.01, p)  # half a turn either way
    assert c[2, 2] == pytest.approx(0.01**2 * math.pi) and c[0, 0] == 0.0
    grown(c, 2.0, 0.0, 0.01, p)
    assert c[2, 2] == pytest.approx(0.01**2 * (math.pi + 2.0)) and c[0, 0] == pytest.approx(0.01**2 * 2.0)


def test_the_heading_scale_leaves_the_position_s_marginal_information_as_it_was() -> None:
    info = np.array([[1e5, 3e3, 2e4], [3e3, 1e5, -1e4], [2e4, -1e4, 1e4]])
    scaled = heading_scaled(info, SCALE)
    assert scaled[2, 2] == pytest.approx(25.0 * info[2, 2])

    def marginal(i: FloatArray) -> FloatArray:
        return np.asarray(i[:2, :2] - np.outer(i[:2, 2], i[2, :2]) / i[2, 2], np.float64)

    np.testing.assert_allclose(marginal(scaled), marginal(info))


def test_a_doubted_pose_has_the_tracking_window_s_spread() -> None:
    c = doubted(0.1, 2.0)
    assert c[0, 0] == pytest.approx(0.01) and c[2, 2] == pytest.approx(math.radians(2.0) ** 2)


@pytest.mark.parametrize("heading_sigma_deg", [0.01, 1.0], ids=["sure-seed", "loose-seed"])
def test_the_localiser_fuses_a_match_s_heading_by_the_seed_s_variance_when_asked(
    heading_sigma_deg: float,
) -> None:
    cfg = load_sim_run_config(
        overrides=[
            "mapping.scan_matching=true",
            "mapping.match_every=1",
            "mapping.match_travel=0",
            "mapping.fuse_heading=true",
            "mapping.fusion_heading_floor=0",  # the fusion itself: no floor, no gate
            "mapping.fusion_heading_gate=0",
        ]
    )
    world = world_of(3, cfg)
    poses = cell_centres(world, cfg)
    loc = localiser_on(cfg, mapped(world, cfg, poses))
    here = poses[len(poses) // 2]
    off = math.radians(0.5)
    odom = Odometry(here.x, here.y, here.a + off, 0.0)  # odometry's heading 0.5 degrees off
    loc.covariance = np.diag([0.003**2, 0.003**2, math.radians(heading_sigma_deg) ** 2])
    own = laser(world, cfg.sim.laser, seed=3)
    assert loc.update(scan_points(cleaned(own.scan(here, 0.0))), NO_AXES, odom) is Verdict.ACCEPTED
    left = wrap_angle(loc.correction.apply(odom).a - here.a)
    if heading_sigma_deg < 0.1:
        assert left > 0.8 * off  # a seed sure to 0.01 degrees keeps its heading
    else:
        assert abs(left) < 0.2 * off  # the walls' heading, nearly whole
    assert loc.covariance.shape == (3, 3) and loc.covariance[2, 2] < math.radians(heading_sigma_deg) ** 2


def test_the_seed_s_heading_is_never_surer_than_the_floor() -> None:
    # A ring's 5 s of matches of one view took the sigma to 0.02 degrees (clean gen:44).
    sure = np.diag([0.01**2, 0.01**2, math.radians(0.02) ** 2])
    floored = HeadingFusionParams(0.01, 0.01, 0.01, floor=math.radians(0.1), gate=0.0)
    strong = _match(TURN, np.diag([1e6, 1e6, 5e4]))
    stiff, _ = fused_pose(SEED, sure, strong, pinned_only=False, heading_scale=SCALE, p=P)
    moved, after = fused_pose(SEED, sure, strong, pinned_only=False, heading_scale=SCALE, p=floored)
    assert stiff.a < 0.2 * TURN < 0.5 * TURN < moved.a
    assert after[2, 2] < math.radians(0.1) ** 2  # the match then makes it surer


def test_a_heading_past_the_gate_keeps_the_seed_s_and_fuses_the_position() -> None:
    # gen:44: a partial match 3.2 degrees off a seed sure to 0.36 degrees.
    seed_cov = np.diag([0.01**2, 0.01**2, math.radians(0.36) ** 2])
    gated = HeadingFusionParams(0.01, 0.01, 0.01, floor=0.0, gate=3.0)
    m = _match(math.radians(3.2), np.diag([1e6, 1e6, 5e4]), x=1.02)
    kept, _ = fused_pose(SEED, seed_cov, m, pinned_only=False, heading_scale=SCALE, p=gated)
    taken, _ = fused_pose(SEED, seed_cov, m, pinned_only=False, heading_scale=SCALE, p=P)
    assert kept.a == pytest.approx(0.0, abs=1e-9) and kept.x > 1.015
    assert taken.a > math.radians(2.5)
    # Within the gate the heading is fused as before.
    near = _match(math.radians(0.5), np.diag([1e6, 1e6, 5e4]))
    inside, _ = fused_pose(SEED, seed_cov, near, pinned_only=False, heading_scale=SCALE, p=gated)
    assert inside.a > math.radians(0.4)
