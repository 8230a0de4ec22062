"""The open-door rule: standing still, the whole robot within 1.3 m, open within 5 s."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.maze import Door
from pico.types import Pose2D, Twist
from sim.doors import DoorState, Verdict
from sim.referee import Result
from sim.simulation import Simulation
from tests.sim.sim_builders import make_world, quiet_config, report_of, room_walls

# A 6 m x 2 m room cut in two by a door across it at x = 2 (faces at 1.975 and 2.025).
DOOR = Door(2.0, -1.0, 2.0, 1.0, 0.05)


def door_sim(start: Pose2D, **tables: dict[str, float]) -> Simulation:
    world = make_world(room_walls(3.0, 1.0), doors=(DOOR,), start=start)
    return Simulation(world, quiet_config(**tables), np.random.default_rng(0))


def door_state(sim: Simulation) -> DoorState:
    return sim.doors.states[0]


def ahead(sim: Simulation) -> float:
    scan = sim.scan()
    return float(scan.ranges[np.argmin(np.abs(scan.angles))])


def test_standing_still_near_the_door_opens_it_within_open_time() -> None:
    sim = door_sim(Pose2D(1.0, 0.0, 0.0))  # every corner within 1.1 m of the door
    sim.advance_to(1.0)
    request = sim.request_door()
    assert request.valid and request.reason is Verdict.GRANTED and request.doors == (0,)
    assert request.time == pytest.approx(1.0) and request.pose == sim.true_pose
    # Closed (blocking the laser) until open_time after the request, then gone.
    sim.advance_to(5.95)
    assert door_state(sim) is DoorState.OPENING
    assert ahead(sim) == pytest.approx(0.975, abs=1e-5)
    sim.advance_to(6.0)
    assert door_state(sim) is DoorState.OPEN
    assert ahead(sim) == pytest.approx(2.0, abs=1e-5)
    report = report_of(sim)
    assert report.door_requests == 1 and report.door_opened


def test_a_moving_robot_is_refused() -> None:
    sim = door_sim(Pose2D(1.0, 0.0, 0.0))
    sim.command(Twist(0.0, 0.0, 0.3))  # turning on the spot is moving too
    sim.advance_to(0.5)
    request = sim.request_door()
    assert not request.valid and request.reason is Verdict.MOVING
    sim.advance_to(10.0)
    assert door_state(sim) is DoorState.CLOSED


def test_a_robot_still_decelerating_is_refused() -> None:
    # With an acceleration limit the base is still moving after a zero command.
    sim = door_sim(Pose2D(1.2, 0.0, 0.0), robot={"acceleration_limit": 0.5})
    sim.command(Twist(-0.2, 0.0, 0.0))
    sim.advance_to(1.0)
    sim.command(Twist())
    sim.advance_to(1.1)
    assert sim.request_door().reason is Verdict.MOVING
    sim.advance_to(2.0)
    assert sim.request_door().reason is Verdict.GRANTED


def test_too_far_is_refused() -> None:
    sim = door_sim(Pose2D(0.5, 0.0, 0.0))  # rear corners 1.6 m from the door
    assert sim.request_door().reason is Verdict.TOO_FAR
    assert door_state(sim) is DoorState.CLOSED


def test_the_whole_footprint_must_be_within_the_radius() -> None:
    # Turned sideways, the centre is 1.15 m from the door but the far corners 1.35 m.
    sim = door_sim(Pose2D(0.85, 0.0, math.pi / 2))
    assert sim.request_door().reason is Verdict.TOO_FAR
    sim = door_sim(Pose2D(0.9, 0.0, math.pi / 2))  # far corners exactly 1.3 m
    assert sim.request_door().reason is Verdict.GRANTED


def test_every_request_is_logged() -> None:
    sim = door_sim(Pose2D(0.5, 0.0, 0.0))
    sim.request_door()
    sim.command(Twist(0.4, 0.0, 0.0))
    sim.advance_to(1.0)
    sim.request_door()
    sim.command(Twist())
    sim.advance_to(2.0)
    sim.request_door()
    sim.request_door()  # the door is already opening
    reasons = [r.reason for r in sim.door_log]
    assert reasons == [Verdict.TOO_FAR, Verdict.MOVING, Verdict.GRANTED, Verdict.NO_CLOSED_DOOR]
    assert [r.to_dict()["valid"] for r in sim.door_log] == [False, False, True, False]
    assert sim.door_log[1].time == pytest.approx(1.0)
    assert sim.door_log[1].pose.x == pytest.approx(0.9)
    assert report_of(sim).door_requests == 4


def test_a_world_without_doors_refuses_every_request() -> None:
    sim = Simulation(make_world(room_walls(3.0, 1.0)), quiet_config(), np.random.default_rng(0))
    assert sim.request_door().reason is Verdict.NO_CLOSED_DOOR
    sim.abort()
    assert not report_of(sim).door_opened


def test_a_closed_door_is_an_obstacle_and_an_open_one_is_not() -> None:
    sim = door_sim(Pose2D(1.0, 0.0, 0.0))
    sim.command(Twist(0.5, 0.0, 0.0))
    sim.advance_to(5.0)
    assert sim.result is Result.COLLISION
    # The front face reaches the door face after 1.975 - 1.1 = 0.875 m.
    assert sim.time == pytest.approx(0.875 / 0.5, abs=1e-3)

    sim = door_sim(Pose2D(1.0, 0.0, 0.0))
    sim.request_door()
    sim.advance_to(5.0)
    sim.command(Twist(0.5, 0.0, 0.0))
    sim.advance_to(7.0)
    assert not sim.finished and sim.true_pose.x == pytest.approx(2.0, abs=0.01)
