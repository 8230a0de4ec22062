"""The simulation as a whole: determinism, the physics grid, sensors on the clock."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.maze import Door
from pico.types import Pose2D, Twist
from sim.config import SimConfig
from sim.formats import load_world
from sim.simulation import Simulation
from tests.sim.data_paths import MICROMOUSE, shared
from tests.sim.sim_builders import grid_maze, make_world, quiet_config, sim_config


def drive(sim: Simulation, seconds: float) -> list[tuple[float, ...]]:
    """A fixed pattern of commands, a scan at 30 Hz and odometry at 50 Hz; the whole record."""
    record: list[tuple[float, ...]] = []
    rng = np.random.default_rng(99)  # the pattern, the same for every run
    t = 0.0
    while t < seconds and not sim.finished:
        if round(t * 30) % 15 == 0:
            sim.command(
                Twist(float(rng.uniform(0, 0.4)), float(rng.uniform(-0.1, 0.1)), float(rng.uniform(-1, 1)))
            )
        t += 1.0 / 30.0
        sim.advance_to(t)
        p, o = sim.true_pose, sim.odometry()
        record.append((p.x, p.y, p.a, o.x, o.y, o.a, *sim.scan().ranges.tolist()))
    return record


def maze_sim(cfg: SimConfig, seed: int) -> Simulation:
    world = make_world(
        grid_maze(6, seed=1),
        start=Pose2D(0.5, 0.5, math.pi / 2),
        doors=(Door(3.0, 2.0, 3.0, 3.0, 0.05),),
    )
    return Simulation(world, cfg, np.random.default_rng(seed))


def test_same_world_seed_and_config_give_the_same_run_bit_for_bit() -> None:
    cfg = sim_config(laser={"dropout_probability": 0.01, "outlier_probability": 0.01})
    first, second = drive(maze_sim(cfg, 5), 4.0), drive(maze_sim(cfg, 5), 4.0)
    assert len(first) > 30
    assert first == second
    assert drive(maze_sim(cfg, 6), 4.0) != first


def test_laser_noise_does_not_change_the_trajectory() -> None:
    # The laser and the wheels draw from separate streams of the one generator.
    noisy, quiet = sim_config(), sim_config(laser={"noise": 0.0})
    a, b = drive(maze_sim(noisy, 5), 3.0), drive(maze_sim(quiet, 5), 3.0)
    assert [r[:6] for r in a] == [r[:6] for r in b]
    assert [r[6:] for r in a] != [r[6:] for r in b]


def test_advance_to_steps_on_the_physics_grid() -> None:
    sim = Simulation(
        make_world(grid_maze(3, seed=0), start=Pose2D(0.5, 0.5, 0.0)),
        quiet_config(),
        np.random.default_rng(0),
    )
    sim.advance_to(0.999)  # 99 whole ticks fit
    assert sim.time == pytest.approx(0.99, abs=1e-12)
    sim.command(Twist(0.0, 0.0, 1.0))
    sim.advance_to(0.995)  # no whole tick fits: nothing moves
    assert sim.time == pytest.approx(0.99, abs=1e-12) and sim.true_pose.a == 0.0
    sim.advance_to(1.0)
    assert sim.time == 1.0 and sim.true_pose.a == pytest.approx(0.01, abs=1e-12)
    sim.advance_to(3.0)
    assert sim.time == 3.0


def test_messages_are_stamped_with_the_simulation_time_unless_told() -> None:
    sim = Simulation(
        make_world(grid_maze(3, seed=0), start=Pose2D(0.5, 0.5, 0.0)),
        quiet_config(),
        np.random.default_rng(0),
        start_time=50.0,
    )
    sim.advance_to(50.5)
    assert sim.scan().timestamp == 50.5 and sim.odometry().timestamp == 50.5
    assert sim.scan(7.0).timestamp == 7.0 and sim.odometry(7.0).timestamp == 7.0


def test_a_classic_micromouse_maze_runs() -> None:
    path = shared(MICROMOUSE / "classic" / "13ye.txt")
    cfg = sim_config()
    sim = Simulation(load_world(path, cfg), cfg, np.random.default_rng(0))
    assert not sim.finished
    scan = sim.scan()
    assert scan.valid().mean() > 0.9  # walls all around the start, all within range
    sim.command(Twist(0.0, 0.0, 1.0))
    sim.advance_to(2.0)
    assert not sim.finished
