"""The maze-challenge rules: collisions, finishing, standing still, time, speed limits, the report."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from pico.maze import Finish, FinishKind
from pico.types import Pose2D, Twist
from sim.referee import Result, format_report
from sim.simulation import Simulation
from tests.sim.sim_builders import make_world, quiet_config, report_of, room_walls


def room_sim(start: Pose2D, **tables: dict[str, float]) -> Simulation:
    """A 4 m x 3 m closed room (inner faces x = +-2, y = +-1.5)."""
    world = make_world(room_walls(2.0, 1.5), start=start)
    return Simulation(world, quiet_config(**tables), np.random.default_rng(0))


def test_driving_into_a_wall_is_a_collision_at_the_touch() -> None:
    sim = room_sim(Pose2D(0.0, 0.0, 0.0))
    sim.command(Twist(0.5, 0.0, 0.0))
    sim.advance_to(10.0)
    assert sim.result is Result.COLLISION
    # The front face (x = 0.1) touches the wall face (x = 2) after 1.9 m.
    assert sim.time == pytest.approx(1.9 / 0.5, abs=1e-3)
    assert sim.true_pose.x == pytest.approx(1.9, abs=2e-4)
    r = report_of(sim)
    assert r.result is Result.COLLISION and r.min_clearance_m == 0.0
    assert r.collision_point is not None and r.collision_point[0] == pytest.approx(2.0, abs=1e-3)
    assert abs(r.collision_point[1]) <= 0.2 + 1e-9
    assert r.path_length_m == pytest.approx(1.9, abs=2e-4)
    # The world is frozen once the attempt has ended.
    pose, t = sim.true_pose, sim.time
    sim.step(1.0)
    assert sim.true_pose == pose and sim.time == t


@pytest.mark.parametrize("dt", [0.01, 0.5, 3.0])
def test_no_step_is_long_enough_to_pass_through_a_wall(dt: float) -> None:
    # A 1 cm wall across the room, and a robot driving at it at 2 m/s.
    walls = np.concatenate([room_walls(3.0, 1.0), [[0.0, -1.0, 0.0, 1.0, 0.01]]])
    sim = Simulation(
        make_world(walls, start=Pose2D(-1.0, 0.0, 0.3)), quiet_config(), np.random.default_rng(0)
    )
    sim.command(Twist(2.0, 0.0, 0.4))
    while not sim.finished and sim.time < 10.0:
        sim.step(dt)
    assert sim.result is Result.COLLISION
    assert sim.true_pose.x < 0.0
    point = report_of(sim).collision_point
    assert point is not None and abs(point[0]) <= 0.005 + 2e-4


def test_the_smallest_clearance_is_tracked() -> None:
    # Along the room 0.3 m from the wall at y = -1.5 (footprint half-width 0.2).
    sim = room_sim(Pose2D(-1.5, -1.0, 0.0))
    sim.command(Twist(0.4, 0.0, 0.0))
    sim.advance_to(2.0)
    sim.command(Twist(0.0, -0.1, 0.0))  # sideways towards the wall: 0.3 -> 0.1 m
    sim.advance_to(4.0)
    sim.command(Twist(0.0, 0.2, 0.0))
    sim.advance_to(6.0)
    sim.abort()
    assert report_of(sim).min_clearance_m == pytest.approx(0.1, abs=1e-9)


def test_a_start_overlapping_a_wall_is_a_collision_at_once() -> None:
    # Across a wall with no corner inside it: the overlap test must still see it.
    walls = np.array([[0.0, -3.0, 0.0, 3.0, 0.05]])
    sim = Simulation(make_world(walls, start=Pose2D(0.0, 0.0, 0.0)), quiet_config(), np.random.default_rng(0))
    assert sim.result is Result.COLLISION and sim.time == 0.0


def test_leaving_the_bounding_box_entirely_is_the_exit() -> None:
    # An open-ended corridor: walls y = +-0.5 from x = -2 to 2; the box spans x in [-2, 2].
    walls = np.array([[-2.0, -0.525, 2.0, -0.525, 0.05], [-2.0, 0.525, 2.0, 0.525, 0.05]])
    world = make_world(walls, start=Pose2D(0.0, 0.0, 0.0), finish=Finish(FinishKind.OUTSIDE_BBOX, margin=0.1))
    sim = Simulation(world, quiet_config(), np.random.default_rng(0))
    sim.command(Twist(0.5, 0.0, 0.0))
    # The rear face leaves x = 2.1 after the centre passes 2.2: at t = 4.4 s.
    sim.advance_to(4.39)
    assert not sim.finished
    sim.advance_to(10.0)
    assert sim.result is Result.EXITED
    assert sim.time == pytest.approx(4.4, abs=0.011)


def test_crossing_the_finish_line_with_the_whole_robot_is_the_exit() -> None:
    # Line from (1, 1) to (1, -1): "left of a->b" is +x.
    walls = room_walls(3.0, 2.0)
    finish = Finish(FinishKind.LINE, a=(1.0, 1.0), b=(1.0, -1.0))
    world = make_world(walls, start=Pose2D(0.0, 0.0, 0.0), finish=finish)
    sim = Simulation(world, quiet_config(), np.random.default_rng(0))
    sim.command(Twist(0.5, 0.0, 0.0))
    sim.advance_to(2.19)  # the rear face passes x = 1 at t = 2.2 s
    assert not sim.finished
    sim.advance_to(3.0)
    assert sim.result is Result.EXITED and sim.time == pytest.approx(2.2, abs=0.011)

    # Beside the segment (y > 1) the line does not count.
    world = make_world(walls, start=Pose2D(0.0, 1.5, 0.0), finish=finish)
    sim = Simulation(world, quiet_config(), np.random.default_rng(0))
    sim.command(Twist(0.5, 0.0, 0.0))
    sim.advance_to(4.0)
    assert not sim.finished and sim.true_pose.x > 1.5


def test_standing_still_for_the_limit_fails_the_attempt() -> None:
    sim = room_sim(Pose2D())
    sim.advance_to(29.99)
    assert not sim.finished
    sim.advance_to(31.0)
    assert sim.result is Result.STANDSTILL and sim.time == pytest.approx(30.0, abs=1e-9)


def test_moving_resets_the_standstill_clock_and_turning_counts_as_moving() -> None:
    sim = room_sim(Pose2D())
    sim.advance_to(20.0)
    sim.command(Twist(0.0, 0.0, 0.1))
    sim.advance_to(21.0)
    sim.command(Twist())
    sim.advance_to(50.0)
    assert not sim.finished
    sim.advance_to(51.5)
    assert sim.result is Result.STANDSTILL and sim.time == pytest.approx(51.0, abs=1e-9)


def test_the_time_budget_ends_the_attempt_exactly() -> None:
    world = make_world(room_walls(2.0, 1.5))
    sim = Simulation(world, quiet_config(), np.random.default_rng(0), start_time=100.0, time_budget=12.345)
    sim.command(Twist(0.0, 0.0, 1.0))
    sim.advance_to(200.0)
    assert sim.result is Result.TIMEOUT
    assert sim.time == pytest.approx(112.345, abs=1e-9)
    assert report_of(sim).sim_time_s == pytest.approx(12.345, abs=1e-9)


def test_commands_over_the_limits_are_counted_as_violations() -> None:
    sim = room_sim(Pose2D())
    sim.command(Twist(0.5, 0.0, 1.2))  # at the limits: fine
    sim.command(Twist(0.3, 0.4, 0.0))  # 0.5 m/s as a vector: fine
    sim.command(Twist(0.4, 0.4, 0.0))  # 0.566 m/s
    sim.command(Twist(0.0, 0.0, -1.5))  # 1.5 rad/s
    sim.command(Twist(0.6, 0.0, 0.0))
    sim.command(Twist())
    sim.abort()
    r = report_of(sim)
    assert r.violations == 3
    assert r.max_speed_mps == pytest.approx(0.6) and r.max_turn_rate_radps == pytest.approx(1.5)


def test_the_report_has_exactly_the_documented_fields_and_serialises() -> None:
    sim = room_sim(Pose2D())
    sim.command(Twist(0.2, 0.0, 0.0))
    sim.advance_to(1.0)
    sim.abort()
    r = report_of(sim)
    d = r.to_dict()
    assert list(d) == [
        "world", "strategy", "seed", "attempt", "result", "sim_time_s", "oracle_time_s", "path_length_m",
        "min_clearance_m", "max_speed_mps", "max_turn_rate_radps", "door_requests", "door_opened",
        "wall_time_s", "violations", "collision_point", "ended_because", "mission_time_s",
        "pose_error_max_m", "pose_error_median_m", "heading_error_max_deg",
    ]  # fmt: skip
    assert d["result"] == "error" and d["seed"] == 3 and d["attempt"] == 2 and d["oracle_time_s"] == 12.5
    assert d["sim_time_s"] == pytest.approx(1.0) and d["path_length_m"] == pytest.approx(0.2)
    assert d["min_clearance_m"] == 1.0  # no wall within the 1 m horizon: capped
    assert json.loads(json.dumps(d)) == d
    text = format_report(r)
    for key in d:
        assert key in text
    assert "error" in text


def test_the_report_is_refused_while_the_attempt_runs() -> None:
    sim = room_sim(Pose2D())
    with pytest.raises(RuntimeError):
        sim.report(strategy="test", seed=0, attempt=1, oracle_time_s=None, wall_time_s=0.0)
    sim.abort()
    sim.abort()  # a second abort changes nothing
    assert report_of(sim).result is Result.ERROR
    assert math.isfinite(report_of(sim).sim_time_s)
