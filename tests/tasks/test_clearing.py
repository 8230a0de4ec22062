"""Making room before standing at a door and turning: PICO, stopped off centre in a dead end, rings and turns clear."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from pico.types import Pose2D
from sim.config import default_sim_run_config
from sim.referee import Result
from sim.session import controller_factory, prepare_world, run_attempt
from sim.simulation import Simulation

CFG = default_sim_run_config()
WORLD = Path(__file__).with_name("off_centre_dead_end.toml")


def test_off_centre_in_a_dead_end_pico_moves_clear_before_it_rings_and_turns() -> None:
    world = prepare_world(str(WORLD), CFG.sim)
    sim = Simulation(world, CFG.sim, np.random.default_rng(0), time_budget=30.0)
    controller = controller_factory(CFG, "pledge")(1, np.random.default_rng(1))
    attempt = run_attempt(sim, controller, CFG, strategy="pledge", seed=0)
    assert attempt.report.result is Result.EXITED
    (ring,) = sim.door_log
    fresh = Simulation(world, CFG.sim, np.random.default_rng(0))  # its clearance, on any pose
    after = [fresh.clearance(Pose2D(x, y, a)) for t, x, y, a in attempt.trajectory if t >= ring.time]
    assert fresh.clearance(ring.pose) >= CFG.skills.clearance  # where it stands for the whole wait
    assert min(after) >= CFG.skills.clearance  # and the turn back out of the dead end
