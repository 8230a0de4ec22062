"""A simulated mission: attempts of the controller in one world, on a virtual clock.

This is what ``./pico --sim`` and every bench job run. The randomness of the
whole mission comes from one seed: a SeedSequence split into one stream for
the simulator of each attempt and one for the controller, so the same seed
replays the same mission exactly.
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pico.config import Config
from pico.controller import Controller
from pico.errors import UserError
from pico.runtime.clock import new_event_loop
from pico.runtime.runner import RunResult, Runtime
from sim.config import SimConfig
from sim.formats import load_world, validate_world
from sim.generate import generate
from sim.io import SimRobotIO
from sim.oracle import shortest_path
from sim.referee import AttemptReport, Result, format_report
from sim.simulation import Simulation
from sim.world import World

log = logging.getLogger("pico.sim.session")

WORLDS_DIR = Path(__file__).resolve().parent / "worlds"

ControllerFactory = Callable[[int, np.random.Generator], Controller[Any]]


@dataclass(slots=True)
class Attempt:
    report: AttemptReport
    run: RunResult
    trajectory: list[tuple[float, float, float, float]]  # t, x, y, a of the true pose


GENERATED = "gen:"  # world spec prefix: gen:SEED is the generator's maze of that seed


def resolve_world(name: str) -> Path:
    """A path, or the name of a shipped world (``default``, ``corridor``, ...)."""
    path = Path(name)
    if path.exists() or path.suffix:
        return path
    return WORLDS_DIR / f"{name}.toml"


def load_world_spec(spec: str, cfg: SimConfig) -> World:
    """A world file, a shipped world's name, or ``gen:SEED`` for a generated maze."""
    if spec.startswith(GENERATED):
        seed = spec.removeprefix(GENERATED)
        if not seed.isdigit():
            raise UserError(f"expected gen:SEED with a whole number, found {spec!r}")
        return generate(int(seed), cfg.generator)
    return load_world(resolve_world(spec), cfg)


def simulate(
    world: World,
    cfg: Config,
    make_controller: ControllerFactory,
    *,
    strategy: str,
    seed: int,
    attempts: int | None = None,
    time_budget: float | None = None,
    realtime: bool = False,
) -> list[Attempt]:
    """Run up to ``attempts`` attempts within ``time_budget`` seconds of simulated time."""
    attempts = cfg.sim.referee.attempts if attempts is None else attempts
    budget = cfg.sim.referee.time_budget if time_budget is None else time_budget
    oracle = shortest_path(world, cfg.sim.oracle)
    oracle_time = None if oracle is None else oracle.time_s
    sim_seeds = np.random.SeedSequence(seed).spawn(attempts + 1)
    controller_rng = np.random.default_rng(sim_seeds[-1])
    used = 0.0
    results: list[Attempt] = []
    for number in range(1, attempts + 1):
        if budget - used <= 0.0:
            break
        sim = Simulation(
            world, cfg.sim, np.random.default_rng(sim_seeds[number - 1]), time_budget=budget - used
        )
        controller = make_controller(number, controller_rng)
        runtime: Runtime[Any] = Runtime(SimRobotIO(sim), controller, cfg)
        trajectory: list[tuple[float, float, float, float]] = []

        def trace(
            now: float, sim: Simulation = sim, out: list[tuple[float, float, float, float]] = trajectory
        ) -> None:
            p = sim.true_pose
            out.append((sim.time, p.x, p.y, p.a))

        loop = new_event_loop(virtual=not realtime)
        started = time.perf_counter()
        try:
            run = loop.run_until_complete(runtime.run(extra_stages=[("sim.trace", 10.0, trace)]))
        finally:
            loop.close()
        wall = time.perf_counter() - started
        if not sim.finished:
            log.warning("attempt %d ended before the referee's verdict: %s", number, run.detail)
            sim.abort()
        report = sim.report(
            strategy=strategy, seed=seed, attempt=number, oracle_time_s=oracle_time, wall_time_s=wall
        )
        used += report.sim_time_s
        results.append(Attempt(report, run, trajectory))
        log.info(
            "attempt %d: %s after %.1f s (%.1f s wall)", number, report.result.value, report.sim_time_s, wall
        )
    return results


def simulate_spec(
    spec: str,
    cfg: Config,
    *,
    strategy: str,
    seed: int,
    attempts: int | None = None,
    time_budget: float | None = None,
    realtime: bool = False,
) -> list[AttemptReport]:
    from pico.brain import make_controller

    world = load_world_spec(spec, cfg.sim)
    validate_world(world, cfg.sim)  # a start inside a wall or no way out is the user's to fix

    def factory(attempt: int, rng: np.random.Generator) -> Controller[Any]:
        return make_controller(cfg, strategy, rng)

    runs = simulate(
        world,
        cfg,
        factory,
        strategy=strategy,
        seed=seed,
        attempts=attempts,
        time_budget=time_budget,
        realtime=realtime,
    )
    return [a.report for a in runs]


def run_cli_session(args: argparse.Namespace, cfg: Config) -> int:
    """``./pico --sim [WORLD]``: exit 0 when an attempt exited the maze, else 1."""
    strategy = args.strategy or "pledge"
    reports = simulate_spec(
        args.sim,
        cfg,
        strategy=strategy,
        seed=args.seed,
        attempts=args.attempts,
        time_budget=args.time_budget,
        realtime=args.realtime,
    )
    if args.json:
        print(json.dumps([r.to_dict() for r in reports], indent=1))
    else:
        for r in reports:
            print(format_report(r))
            print()
    return 0 if any(r.result is Result.EXITED for r in reports) else 1
