"""One simulated attempt with the real controller, optionally recorded: for tests and the benchmark.

Wired like ``sim.session.simulate`` (one seed split into the simulator's and
the controller's streams, the true pose traced at 10 Hz), with the
telemetry's stage added when one is given.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from pico.brain import make_controller
from pico.config import Config
from pico.controller import Controller
from pico.runtime.clock import new_event_loop
from pico.runtime.rate import StepFn
from pico.runtime.runner import RunResult, Runtime
from pico.telemetry.session import Telemetry
from sim.io import SimRobotIO
from sim.referee import AttemptReport
from sim.simulation import Simulation
from sim.world import World

Row = tuple[float, float, float, float]


@dataclass(slots=True)
class Attempt:
    report: AttemptReport
    run: RunResult
    trajectory: list[Row]  # t, x, y, a of the true pose at 10 Hz
    wall_s: float
    loop_cpu_s: float  # CPU time of the thread that ran the loop
    runtime: Runtime[Any]


def run_attempt(
    world: World,
    cfg: Config,
    *,
    seed: int = 0,
    time_budget: float = 10.0,
    telemetry: Telemetry | None = None,
    strategy: str = "pledge",
    controller: Controller[Any] | None = None,
    attempt: int = 1,
) -> Attempt:
    """``controller`` replaces the real one (the strategy is then ignored)."""
    sim_seed, controller_seed = np.random.SeedSequence(seed).spawn(2)
    sim = Simulation(world, cfg.sim, np.random.default_rng(sim_seed), time_budget=time_budget)
    if controller is None:
        controller = make_controller(cfg, strategy, np.random.default_rng(controller_seed))
    runtime: Runtime[Any] = Runtime(SimRobotIO(sim), controller, cfg)
    trajectory: list[Row] = []

    def trace(now: float) -> None:
        p = sim.true_pose
        trajectory.append((sim.time, p.x, p.y, p.a))

    stages: list[tuple[str, float, StepFn]] = [("sim.trace", 10.0, trace)]
    if telemetry is not None:
        stages += telemetry.stages(runtime, sim=sim, attempt=attempt)
    loop = new_event_loop(virtual=True)
    wall, cpu = time.perf_counter(), time.thread_time()
    try:
        run = loop.run_until_complete(runtime.run(extra_stages=stages))
    finally:
        loop.close()
    wall, cpu = time.perf_counter() - wall, time.thread_time() - cpu
    if not sim.finished:
        sim.abort()
    report = sim.report(strategy=strategy, seed=seed, attempt=attempt, oracle_time_s=None, wall_time_s=wall)
    if telemetry is not None:
        telemetry.end_attempt(report.to_dict())
    return Attempt(report, run, trajectory, wall, cpu, runtime)
