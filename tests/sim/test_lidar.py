"""Ray casting against analytic answers, and PICO's laser model on top of it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.maze import wall_rectangles
from pico.types import FloatArray, Pose2D
from sim.lidar import BeamFan, Laser, RayCaster
from sim.spatial import RectangleSet
from tests.sim.sim_builders import grid_maze, room_walls, sim_config

PICO_FAN = BeamFan(-2.0, 4.0 / 999.0, 1000)
FULL_FAN = BeamFan(-math.pi, 2.0 * math.pi / 999.0, 1000)


def caster(rows: FloatArray) -> RayCaster:
    return RayCaster(RectangleSet(wall_rectangles(rows)))


def room_distances(pose: Pose2D, fan: BeamFan, half_x: float, half_y: float) -> FloatArray:
    """Distance along each beam from inside the room to its inner faces, by trigonometry."""
    phi = pose.a + fan.angles()
    c, s = np.cos(phi), np.sin(phi)
    with np.errstate(divide="ignore"):
        to_x = np.where(c > 0, (half_x - pose.x) / c, (-half_x - pose.x) / c)
        to_y = np.where(s > 0, (half_y - pose.y) / s, (-half_y - pose.y) / s)
    return np.minimum(np.where(c != 0, to_x, np.inf), np.where(s != 0, to_y, np.inf))


def brute_force(rows: FloatArray, pose: Pose2D, fan: BeamFan, range_max: float) -> FloatArray:
    """Every beam against every rectangle edge, no index, no culling."""
    rects = wall_rectangles(rows)
    a = rects.reshape(-1, 2)
    b = np.roll(rects, -1, axis=1).reshape(-1, 2)
    phi = pose.a + fan.angles()
    dx, dy = np.cos(phi)[:, None], np.sin(phi)[:, None]
    ex, ey = (b - a)[:, 0][None], (b - a)[:, 1][None]
    wx, wy = (a[:, 0] - pose.x)[None], (a[:, 1] - pose.y)[None]
    den = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (wx * ey - wy * ex) / den
        u = (wx * dy - wy * dx) / den
    hit = (t >= 0) & (u >= 0) & (u <= 1) & (t <= range_max)
    result: FloatArray = np.where(hit, t, np.inf).min(axis=1)
    return result


@pytest.mark.parametrize(
    "pose",
    [Pose2D(0.3, -0.2, 0.4), Pose2D(-1.7, 1.1, -2.9), Pose2D(0.0, 0.0, math.pi), Pose2D(1.9, -1.4, 1.0)],
)
def test_distances_in_a_square_room_match_trigonometry(pose: Pose2D) -> None:
    rc = caster(room_walls(2.0, 1.5))
    got = rc.cast(pose, PICO_FAN, 10.0)
    np.testing.assert_allclose(got, room_distances(pose, PICO_FAN, 2.0, 1.5), rtol=0, atol=1e-9)


@pytest.mark.parametrize("heading", [math.pi - 0.5, -math.pi + 0.3, math.pi, 0.0])
def test_a_wall_straddling_the_seam_of_the_beam_angles_is_seen_on_both_sides(heading: float) -> None:
    # One wall behind the laser across world angle pi; the fans' beams reach
    # it on both sides of the +-pi seam.
    rows = np.array([[-1.0, -3.0, -1.0, 3.0, 0.0]])
    pose = Pose2D(0.0, 0.0, heading)
    for fan in (PICO_FAN, FULL_FAN):
        got = caster(rows).cast(pose, fan, 10.0)
        phi = heading + fan.angles()
        c, s = np.cos(phi), np.sin(phi)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = np.where(c < 0, -1.0 / c, np.inf)
            expected = np.where(np.abs(t * s) <= 3.0, t, np.inf)
        assert np.isfinite(expected).sum() > 40, "the test must cast beams at the wall"
        np.testing.assert_allclose(got, expected, rtol=0, atol=1e-9)


def test_matches_brute_force_in_a_maze() -> None:
    rows = grid_maze(8, seed=3)
    rc = caster(rows)
    rng = np.random.default_rng(7)
    for _ in range(40):
        # Anywhere in a cell but clear of its walls, any heading.
        x, y = rng.integers(8, size=2) + rng.uniform(0.05, 0.95, size=2)
        pose = Pose2D(float(x), float(y), float(rng.uniform(-math.pi, math.pi)))
        for fan, range_max in ((PICO_FAN, 10.0), (FULL_FAN, 2.5)):
            got = rc.cast(pose, fan, range_max)
            got[got > range_max] = np.inf
            expected = brute_force(rows, pose, fan, range_max)
            assert np.array_equal(np.isinf(got), np.isinf(expected))
            finite = np.isfinite(got)
            np.testing.assert_allclose(got[finite], expected[finite], rtol=0, atol=1e-9)


def test_a_beam_that_hits_nothing_reads_the_miss_value() -> None:
    rows = np.array([[2.0, -0.5, 2.0, 0.5, 0.05]])  # one short wall straight ahead
    rects = RectangleSet(wall_rectangles(rows))
    pose = Pose2D()
    for miss, check in (("zero", lambda r: r == 0.0), ("inf", np.isposinf), ("nan", np.isnan)):
        cfg = sim_config(laser={"miss": miss, "noise": 0.0}).laser
        scan = Laser(RayCaster(rects), cfg, np.random.default_rng(0)).scan(pose, 0.0)
        ahead = np.abs(scan.angles) < math.atan2(0.5, 2.0) - 1e-3
        assert np.all(np.abs(scan.ranges[ahead] - 1.975 / np.cos(scan.angles[ahead])) < 1e-5)
        aside = np.abs(scan.angles) > math.atan2(0.5, 1.975) + 1e-3
        assert aside.sum() > 800 and np.all(check(scan.ranges[aside]))


def test_a_wall_beyond_range_max_is_a_miss() -> None:
    rows = room_walls(11.0, 11.0)
    cfg = sim_config(laser={"noise": 0.0}).laser
    scan = Laser(caster(rows), cfg, np.random.default_rng(0)).scan(Pose2D(), 0.0)
    assert np.all(scan.ranges == 0.0)
    scan = Laser(caster(room_walls(9.0, 9.0)), cfg, np.random.default_rng(0)).scan(Pose2D(), 0.0)
    within = np.abs(scan.angles) < math.acos(9.0 / 9.9)  # the near wall's face is 9 m ahead
    assert within.sum() > 100 and np.all(scan.ranges[within] >= 9.0)


def test_a_closed_door_blocks_the_laser_and_an_open_one_does_not() -> None:
    wall = wall_rectangles(np.array([[3.0, -2.0, 3.0, 2.0, 0.05]]))
    door = wall_rectangles(np.array([[1.0, -0.5, 1.0, 0.5, 0.05]]))
    rects = RectangleSet(np.concatenate([wall, door]))
    rc = RayCaster(rects)
    ahead = BeamFan(0.0, 0.0, 1)
    assert rc.cast(Pose2D(), ahead, 10.0)[0] == pytest.approx(0.975)
    rects.set_enabled(1, False)
    assert rc.cast(Pose2D(), ahead, 10.0)[0] == pytest.approx(2.975)


def test_a_laser_inside_a_wall_reads_zero_everywhere() -> None:
    rows = np.array([[0.0, -1.0, 0.0, 1.0, 0.2]])
    got = caster(rows).cast(Pose2D(0.05, 0.3, 0.7), FULL_FAN, 10.0)
    assert np.all(got == 0.0)


def test_a_laser_on_a_wall_face_reads_zero_into_the_wall_only() -> None:
    rows = np.array([[1.0, -1.0, 1.0, 1.0, 0.2]])  # faces at x = 0.9 and x = 1.1
    got = caster(rows).cast(Pose2D(0.9, 0.0, 0.0), FULL_FAN, 10.0)
    phi = FULL_FAN.angles()
    into = np.cos(phi) > 1e-9
    away = np.cos(phi) < -1e-9
    assert np.all(got[into] == 0.0)
    assert np.all(np.isinf(got[away]))


def test_a_single_beam_fan() -> None:
    rc = caster(room_walls(2.0, 1.5))
    fan = BeamFan(0.5, 0.0, 1)
    pose = Pose2D(0.2, 0.1, 0.3)
    np.testing.assert_allclose(rc.cast(pose, fan, 10.0), room_distances(pose, fan, 2.0, 1.5), atol=1e-9)


def test_the_scan_carries_the_header_noise_and_timestamp_of_the_model() -> None:
    cfg = sim_config().laser
    rc = caster(room_walls(2.0, 1.5))
    pose = Pose2D(0.3, -0.2, 0.4)
    scan = Laser(rc, cfg, np.random.default_rng(5)).scan(pose, 12.5)
    assert scan.timestamp == 12.5
    assert scan.ranges.dtype == np.float32 and not scan.ranges.flags.writeable
    assert scan.ranges.size == cfg.beams
    assert scan.angle_min == cfg.angle_min and scan.angle_max == pytest.approx(cfg.angle_max)
    assert scan.angle_increment == pytest.approx(4.0 / 999.0)
    error = scan.ranges - room_distances(pose, BeamFan.from_config(cfg), 2.0, 1.5)
    assert np.max(np.abs(error)) <= cfg.noise + 1e-6
    # Uniform on [-0.01, 0.01]: mean 0, standard deviation 0.01 / sqrt(3).
    assert abs(float(np.mean(error))) < 0.002
    assert np.std(error) == pytest.approx(cfg.noise / math.sqrt(3.0), rel=0.1)


@pytest.mark.parametrize(("value", "check"), [("zero", lambda r: r == 0.0), ("nan", np.isnan)])
def test_dropouts_read_their_value(value: str, check: object) -> None:
    cfg = sim_config(laser={"dropout_probability": 0.3, "dropout_value": value}).laser
    scan = Laser(caster(room_walls(2.0, 1.5)), cfg, np.random.default_rng(1)).scan(Pose2D(), 0.0)
    dropped = check(scan.ranges)  # type: ignore[operator]
    assert 0.25 < float(np.mean(dropped)) < 0.35


def test_outliers_are_uniform_in_the_valid_range() -> None:
    cfg = sim_config(laser={"outlier_probability": 1.0}).laser
    scan = Laser(caster(room_walls(2.0, 1.5)), cfg, np.random.default_rng(1)).scan(Pose2D(), 0.0)
    assert np.all(scan.valid())
    assert float(np.mean(scan.ranges)) == pytest.approx(0.5 * (cfg.range_min + cfg.range_max), rel=0.1)


def test_a_cast_again_from_the_same_pose_is_the_last_one_to_the_bit_and_a_new_array() -> None:
    """Standing still, the laser casts from the same pose scan after scan: the last cast is kept,
    handed out as a fresh array each time, and any other pose (a bit off, or -0.0 for 0.0) or
    fan is cast anew."""
    rows = grid_maze(8, seed=3)
    rc = caster(rows)
    pose = Pose2D(2.5, 3.5, 0.0)
    first = rc.cast(pose, PICO_FAN, 10.0)
    want = first.tobytes()
    first[:] = -1.0  # the caller's own array
    again = rc.cast(pose, PICO_FAN, 10.0)
    assert again.tobytes() == want
    again[:] = -2.0  # this one too
    assert rc.cast(pose, PICO_FAN, 10.0).tobytes() == want
    for other, fan in (
        (Pose2D(2.5, 3.5, -0.0), PICO_FAN),
        (Pose2D(2.5, 3.5, math.ulp(0.0)), PICO_FAN),
        (Pose2D(2.5, math.nextafter(3.5, 4.0), 0.0), PICO_FAN),
        (pose, FULL_FAN),
    ):
        got = rc.cast(other, fan, 10.0)
        assert got.tobytes() == caster(rows).cast(other, fan, 10.0).tobytes()
        assert got.tobytes() == rc.cast(other, fan, 10.0).tobytes()
