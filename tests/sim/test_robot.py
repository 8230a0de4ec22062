"""Kinematics, acceleration limits and the odometry model of the simulated base."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.types import FloatArray, Pose2D, Twist, wrap_angle
from sim.robot import Drive, OdometryModel, ground_matrix, integrate, wheel_matrix
from sim.simulation import Simulation
from tests.sim.sim_builders import make_world, quiet_config, room_walls, sim_config


def test_a_constant_twist_follows_the_circle_it_describes() -> None:
    v, w, t = 0.4, 0.8, 2.5  # forward and turning: a circle of radius v / w
    end = integrate(Pose2D(1.0, 2.0, 0.3), Twist(v, 0.0, w), t)
    r = v / w
    # In the start frame the centre is (0, r); after turning w t the robot is at
    # r (sin wt, 1 - cos wt).
    dx, dy = r * math.sin(w * t), r * (1.0 - math.cos(w * t))
    c, s = math.cos(0.3), math.sin(0.3)
    assert end.x == pytest.approx(1.0 + c * dx - s * dy, abs=1e-12)
    assert end.y == pytest.approx(2.0 + s * dx + c * dy, abs=1e-12)
    assert end.a == pytest.approx(wrap_angle(0.3 + w * t), abs=1e-12)


def test_integration_is_exact_whatever_the_step() -> None:
    twist = Twist(0.3, -0.2, 1.1)
    whole = integrate(Pose2D(0.1, -0.4, 2.0), twist, 3.0)
    pose = Pose2D(0.1, -0.4, 2.0)
    for _ in range(300):
        pose = integrate(pose, twist, 0.01)
    assert (pose.x, pose.y) == pytest.approx((whole.x, whole.y), abs=1e-12)
    assert wrap_angle(pose.a - whole.a) == pytest.approx(0.0, abs=1e-12)


def test_the_small_turn_series_joins_the_closed_form() -> None:
    start = Pose2D(0.0, 0.0, 0.5)
    straight = integrate(start, Twist(0.5, 0.1, 0.0), 1.0)
    assert (straight.x, straight.y) == pytest.approx(
        (0.5 * math.cos(0.5) - 0.1 * math.sin(0.5), 0.5 * math.sin(0.5) + 0.1 * math.cos(0.5)), abs=1e-15
    )
    for w in (1e-7, 0.99e-6, 1.01e-6, 1e-5):
        series_or_not = integrate(start, Twist(0.5, 0.1, w), 1.0)
        # Reference by many small exact-enough steps.
        fine = start
        for _ in range(1000):
            fine = integrate(fine, Twist(0.5, 0.1, w), 0.001)
        # A wrong series would be off by ~v w dt^2 / 2 = 2.5e-7 m here.
        assert (series_or_not.x, series_or_not.y) == pytest.approx((fine.x, fine.y), abs=1e-10)


def test_without_limits_a_command_takes_effect_at_once() -> None:
    drive = Drive(sim_config().robot)
    assert drive.step(Twist(0.5, 0.1, 1.0), 0.01) == Twist(0.5, 0.1, 1.0)


def test_acceleration_limits_ramp_the_twist() -> None:
    drive = Drive(sim_config(robot={"acceleration_limit": 1.0, "angular_acceleration_limit": 2.0}).robot)
    mean = drive.step(Twist(0.5, 0.0, 1.0), 0.1)
    assert drive.twist.vx == pytest.approx(0.1) and drive.twist.va == pytest.approx(0.2)
    assert mean.vx == pytest.approx(0.05) and mean.va == pytest.approx(0.1)
    for _ in range(3):
        drive.step(Twist(0.5, 0.0, 1.0), 0.1)
    assert drive.twist.vx == pytest.approx(0.4) and drive.twist.va == pytest.approx(0.8)
    # Both arrive 0.1 s into a 0.15 s step, then hold: the mean over the step
    # is (0.1 * midway + 0.05 * target) / 0.15.
    mean = drive.step(Twist(0.5, 0.0, 1.0), 0.15)
    assert drive.twist.vx == pytest.approx(0.5) and drive.twist.va == pytest.approx(1.0)
    assert mean.vx == pytest.approx((0.1 * 0.45 + 0.05 * 0.5) / 0.15)
    assert mean.va == pytest.approx((0.1 * 0.9 + 0.05 * 1.0) / 0.15)
    # The translation is limited as a vector: a turn of the velocity by 90
    # degrees changes it by 0.5 * sqrt(2) m/s, which takes 0.707 s at 1 m/s^2.
    drive.step(Twist(0.0, 0.5, 1.0), 0.5)
    assert math.hypot(drive.twist.vx - 0.5, drive.twist.vy) == pytest.approx(0.5)


def test_odometry_heading_wraps_into_minus_pi_pi() -> None:
    odom = OdometryModel(quiet_config().odometry, np.random.default_rng(0))
    heading = 0.0
    for _ in range(700):
        odom.advance(Twist(0.0, 0.0, 1.0), 0.01)
        heading += 0.01
        a = odom.reading(0.0).a
        assert -math.pi < a <= math.pi
        assert wrap_angle(a - heading) == pytest.approx(0.0, abs=1e-9)
    assert wrap_angle(math.pi) == math.pi and wrap_angle(-math.pi) == math.pi


def test_exact_odometry_matches_the_true_pose_relative_to_the_start() -> None:
    start = Pose2D(0.7, -0.3, 2.5)
    world = make_world(room_walls(20.0, 20.0), start=start)
    sim = Simulation(world, quiet_config(), np.random.default_rng(1))
    rng = np.random.default_rng(2)
    for _ in range(40):
        vx, vy, va = rng.uniform(-0.5, 0.5), rng.uniform(-0.5, 0.5), rng.uniform(-1.2, 1.2)
        sim.command(Twist(float(vx), float(vy), float(va)))
        sim.advance_to(sim.time + 0.25)
    odom = sim.odometry()
    expected = start.inverse().compose(sim.true_pose)
    assert (odom.x, odom.y) == pytest.approx((expected.x, expected.y), abs=1e-9)
    assert wrap_angle(odom.a - expected.a) == pytest.approx(0.0, abs=1e-9)


def test_wheel_factors_map_the_commanded_twist_to_the_ground_twist() -> None:
    j = wheel_matrix(0.1)
    assert np.linalg.matrix_rank(j) == 3
    np.testing.assert_allclose(ground_matrix(0.1, np.ones(3)), np.eye(3), atol=1e-15)
    np.testing.assert_allclose(ground_matrix(0.1, np.full(3, 1.001)), 1.001 * np.eye(3), atol=1e-15)
    # The wheel at 0 degrees rolls along y: a faster one pushes a sideways
    # command further and, being off-centre, turns the robot; forward motion
    # does not use it.
    m = ground_matrix(0.1, np.array([1.01, 1.0, 1.0]))
    forward, sideways = m @ [1.0, 0.0, 0.0], m @ [0.0, 1.0, 0.0]
    np.testing.assert_allclose(forward, [1.0, 0.0, 0.0], atol=1e-15)
    assert sideways[1] > 1.0 and sideways[2] > 0.0


def test_wheel_factors_are_drawn_within_the_spread_every_resample_period() -> None:
    cfg = sim_config().odometry
    odom = OdometryModel(cfg, np.random.default_rng(3))
    command = Twist(0.5, 0.0, 0.0)
    factors: list[FloatArray] = []
    for k in range(600):
        t = 0.5 * k  # every half second for 300 s: a new draw every 6 s
        odom.ground_twist(command, t)
        if not factors or not np.array_equal(factors[-1], odom.factors):
            factors.append(odom.factors.copy())
            assert t == pytest.approx(cfg.resample_period * (len(factors) - 1))
    drawn = np.array(factors)
    assert len(drawn) == 50
    spread = cfg.wheel_factor_spread
    assert np.all(np.abs(drawn - 1.0) <= spread)
    # U(-s, s): mean 0, standard deviation s / sqrt(3).
    assert abs(float(np.mean(drawn - 1.0))) < 0.3 * spread
    assert float(np.std(drawn - 1.0)) == pytest.approx(spread / math.sqrt(3.0), rel=0.25)


def test_the_robot_moves_with_the_perturbed_twist_and_odometry_with_the_commanded() -> None:
    world = make_world(room_walls(20.0, 20.0))
    sim = Simulation(world, sim_config(laser={"noise": 0.0}), np.random.default_rng(4))
    sim.command(Twist(0.5, 0.0, 0.0))
    sim.advance_to(5.0)
    odom, true = sim.odometry(), sim.true_pose
    assert odom.x == pytest.approx(2.5, abs=1e-9) and odom.y == 0.0 and odom.a == 0.0
    # Driving forward uses the wheels at 120 and 240 degrees (speeds -+0.866 v);
    # unequal factors turn the robot at omega = 0.866 v (f2 - f1) / (3 L),
    # at most 0.866 * 0.5 * 0.004 / 0.3 = 0.0058 rad/s, so after 5 s the
    # heading is off by at most 0.029 rad and the side by 0.5 v omega t^2.
    omega_max = 0.866 * 0.5 * 2 * 0.002 / (3 * 0.1)
    assert true.x != 2.5 and abs(true.x - 2.5) < 2.5 * 0.002 + 1e-9
    assert 0.0 < abs(true.a) <= omega_max * 5.0
    assert 0.0 < abs(true.y) <= 0.5 * 0.5 * omega_max * 25.0


def test_extra_drift_is_a_random_walk_with_the_configured_spread() -> None:
    cfg = sim_config(odometry={"wheel_factor_spread": 0.0, "drift_per_metre": 0.02, "drift_per_radian": 0.05})
    errors = []
    for seed in range(300):
        odom = OdometryModel(cfg.odometry, np.random.default_rng(seed))
        for _ in range(50):  # 1 m forward, 0.5 rad turned, in 50 steps
            odom.advance(Twist(0.5, 0.0, 0.25), 0.04)
        exact = integrate(Pose2D(), Twist(0.5, 0.0, 0.25), 2.0)
        p = odom.pose
        errors.append((p.x - exact.x, p.y - exact.y, wrap_angle(p.a - exact.a)))
    e = np.array(errors)
    # Position: 0.02 m after 1 m on each axis (the heading noise adds a little
    # more through the rest of the path); heading: 0.05 * sqrt(0.5) rad.
    assert float(np.std(e[:, 2])) == pytest.approx(0.05 * math.sqrt(0.5), rel=0.15)
    assert 0.02 * 0.85 < float(np.std(e[:, 1])) < 0.02 * 1.5
    assert abs(float(np.mean(e[:, 0]))) < 0.005
