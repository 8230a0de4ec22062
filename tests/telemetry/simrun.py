"""One simulated attempt with the real controller, optionally recorded: for tests and the benchmark.

Seeded as ``sim.session.simulate`` seeds a one-attempt mission, then run by
``sim.session.run_attempt``; a test may swap in its own controller.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from pico.brain import make_controller
from pico.controller import Controller
from pico.maze import World
from pico.telemetry.session import Telemetry
from sim import session
from sim.config import SimRunConfig
from sim.session import Attempt
from sim.simulation import Simulation


def run_attempt(
    world: World,
    cfg: SimRunConfig,
    *,
    seed: int = 0,
    time_budget: float = 10.0,
    telemetry: Telemetry | None = None,
    strategy: str = "pledge",
    controller: Controller[Any] | None = None,
    attempt: int = 1,
) -> Attempt:
    """``controller`` replaces the real one (the strategy is then ignored)."""
    sim_seed, controller_seed = np.random.SeedSequence(seed).spawn(2)  # as simulate() splits one attempt's
    sim = Simulation(world, cfg.sim, np.random.default_rng(sim_seed), time_budget=time_budget)
    if controller is None:
        controller = make_controller(cfg, strategy, np.random.default_rng(controller_seed))
    return session.run_attempt(
        sim, controller, cfg, strategy=strategy, seed=seed, attempt=attempt, telemetry=telemetry
    )
