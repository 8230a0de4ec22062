"""The anchored heading on the simulator, in virtual time, with the wheels slipping hard."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from pico.brain import Brain, make_controller
from pico.runtime.clock import new_event_loop
from pico.runtime.runner import Runtime
from pico.types import wrap_angle
from sim.config import load_sim_run_config
from sim.io import SimRobotIO
from sim.session import prepare_world
from sim.simulation import Simulation

# 3x the degraded profile's wheel-factor spread, plus its drift: odometry's heading wanders far.
SLIPPING = [
    "sim.odometry.wheel_factor_spread=0.03",
    "sim.odometry.drift_per_metre=0.01",
    "sim.odometry.drift_per_radian=0.01",
]


def worst_heading_errors(world: str, seconds: float, overrides: list[str]) -> tuple[float, float]:
    """Worst |odometry heading - truth| and |anchored heading - truth| (deg) over a run."""
    cfg = load_sim_run_config(overrides=overrides)
    sim = Simulation(prepare_world(world, cfg.sim), cfg.sim, np.random.default_rng(7), time_budget=seconds)
    brain: Brain[Any] = make_controller(cfg, "pledge", np.random.default_rng(8))
    runtime: Runtime[Any] = Runtime(SimRobotIO(sim), brain, cfg)
    start = sim.true_pose.a
    worst = [0.0, 0.0]

    def compare(now: float) -> None:
        odom = runtime.odometry.value
        if odom is None or odom.timestamp != sim.time:
            return  # compare with the truth of the reading's own time only: turning, 20 ms are 1.4 degrees
        truth = sim.true_pose.a - start  # the map and odometry frames start at PICO's start pose
        worst[0] = max(worst[0], abs(math.degrees(wrap_angle(odom.a - truth))))
        worst[1] = max(worst[1], abs(math.degrees(wrap_angle(brain.to_map(odom).a - truth))))

    loop = new_event_loop(virtual=True)
    try:
        loop.run_until_complete(runtime.run(extra_stages=[("test.compare", 200.0, compare)]))
    finally:
        loop.close()
    return worst[0], worst[1]


def test_the_anchored_heading_stays_within_two_and_a_half_degrees_while_odometry_drifts_far() -> None:
    """Measured over these 30 s: odometry 11.2 degrees off at worst, the anchored heading 1.8 (in a turn,
    the slip unseen until the next scans); over 60 s odometry reaches 25.5, the anchored heading the same 1.8."""
    raw, anchored = worst_heading_errors("default", 30.0, SLIPPING)
    assert raw > 8.0
    assert anchored < 2.5
