"""A simulated mission: attempts of the controller in one world, on a virtual clock.

This is what ``./pico --sim`` and every bench job run. The randomness of the
whole mission comes from one seed: a SeedSequence split into one stream for
the simulator of each attempt and one for the controller, so the same seed
replays the same mission exactly.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import logging
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from pico.brain import make_controller, require_map
from pico.controller import Controller, Localising
from pico.errors import MapFileError, UserError
from pico.mapping.grid import OccupancyGrid
from pico.mapping.store import MapStore
from pico.maze import World
from pico.runtime.clock import new_event_loop
from pico.runtime.rate import StepFn
from pico.runtime.runner import EndReason, RunResult, Runtime
from pico.strategy import MAP_STRATEGY
from pico.telemetry.session import Telemetry
from pico.way_notes import WayNotes, load_notes, save_notes
from sim.config import SimConfig, SimRunConfig
from sim.estimate import EstimateErrors
from sim.formats import load_world, validate_world
from sim.generate import generate
from sim.io import SimRobotIO
from sim.oracle import shortest_path
from sim.referee import AttemptReport, Result, format_report, may_start_another
from sim.simulation import Simulation

log = logging.getLogger("pico.sim.session")

WORLDS_DIR = Path(__file__).resolve().parent / "worlds"

GENERATED = "gen:"  # world spec prefix: gen:SEED is the generator's maze of that seed

ControllerFactory = Callable[[int, np.random.Generator], Controller[Any]]


TracePoint = tuple[float, float, float, float]
TRACE_HZ = 10.0  # the true pose is sampled this often for the report's trajectory and the tests


@dataclass(slots=True)
class Attempt:
    report: AttemptReport
    run: RunResult
    trajectory: list[TracePoint]  # t, x, y, a of the true pose at TRACE_HZ
    wall_s: float
    loop_cpu_s: float  # CPU time of the thread that ran the loop
    runtime: Runtime[Any]
    errors: EstimateErrors  # the estimate and odometry against the truth, at TRACE_HZ


def shipped_worlds() -> list[str]:
    """The names of the worlds that ship with pico (``sim/worlds/*.toml``)."""
    return sorted(p.stem for p in WORLDS_DIR.glob("*.toml"))


def resolve_world(name: str) -> Path:
    """A path, or the name of a shipped world (``default``, ``corridor``, ...)."""
    path = Path(name)
    if path.exists() or path.suffix:
        return path
    shipped = WORLDS_DIR / f"{name}.toml"
    if not shipped.exists():
        # Name the choices, not the shipped folder: inside the binary it is a temporary directory.
        raise UserError(
            f"{name}: no such world file, and no shipped world of that name "
            f"(shipped: {', '.join(shipped_worlds())}; or gen:SEED for a generated maze)"
        )
    return shipped


def load_world_spec(spec: str, cfg: SimConfig) -> World:
    """A world file, a shipped world's name, or ``gen:SEED`` for a generated maze."""
    if spec.startswith(GENERATED):
        seed = spec.removeprefix(GENERATED)
        if not seed.isdigit():
            raise UserError(f"expected gen:SEED with a whole number, found {spec!r}")
        return generate(int(seed), cfg.generator)
    return load_world(resolve_world(spec), cfg)


def run_attempt(
    sim: Simulation,
    controller: Controller[Any],
    cfg: SimRunConfig,
    *,
    strategy: str,
    seed: int,
    attempt: int = 1,
    oracle_time_s: float | None = None,
    telemetry: Telemetry | None = None,
    realtime: bool = False,
    time_used: float = 0.0,
) -> Attempt:
    """One attempt: the runtime drives ``controller`` against ``sim`` until either ends;
    ``time_used`` is what earlier attempts took of the budget."""
    runtime: Runtime[Any] = Runtime(SimRobotIO(sim), controller, cfg)
    trajectory: list[TracePoint] = []
    errors = EstimateErrors(sim.true_pose)
    localising = controller if isinstance(controller, Localising) else None  # checked once: it is slow

    def trace(now: float) -> None:
        p = sim.true_pose
        trajectory.append((sim.time, p.x, p.y, p.a))
        if localising is not None:
            # The estimate of the simulator's own odometry reading now: truth and estimate of one instant.
            odom = sim.odometry()
            errors.add(localising.to_map(odom), odom, p)

    stages: list[tuple[str, float, StepFn]] = [("sim.trace", TRACE_HZ, trace)]
    if telemetry is not None:
        stages += telemetry.stages(runtime, sim=sim, attempt=attempt)  # taps the channels: before run()
    loop = new_event_loop(virtual=not realtime)
    wall, cpu = time.perf_counter(), time.thread_time()
    try:
        run = loop.run_until_complete(runtime.run(extra_stages=stages))
    finally:
        loop.close()
    wall, cpu = time.perf_counter() - wall, time.thread_time() - cpu
    if run.reason is EndReason.RESTART:
        sim.referee.restart(sim.time)
    if not sim.finished:
        log.warning("attempt %d ended before the referee's verdict: %s", attempt, run.detail)
        sim.abort()
    report = errors.into(
        sim.report(
            strategy=strategy, seed=seed, attempt=attempt, oracle_time_s=oracle_time_s, wall_time_s=wall
        )
    )
    report = dataclasses.replace(
        report, ended_because=ended_because(report.result, run), mission_time_s=time_used + report.sim_time_s
    )
    if telemetry is not None:
        telemetry.end_attempt(report.to_dict())
    log.info(
        "attempt %d: %s after %.1f s (%.1f s wall)", attempt, report.result.value, report.sim_time_s, wall
    )
    return Attempt(report, run, trajectory, wall, cpu, runtime, errors)


def ended_because(result: Result, run: RunResult) -> str:
    """Why an attempt ended, for its report: the referee's verdict, or why the run broke off."""
    if result is Result.ERROR:
        return f"{run.reason.value}: {run.detail}"
    return {
        Result.EXITED: "exited: the whole robot past the finish",
        Result.COLLISION: "collision: the footprint touched a wall or a closed door",
        Result.STANDSTILL: "standstill: no motion for the referee's limit",
        Result.TIMEOUT: "timeout: the time budget for all attempts ran out",
        Result.RESTARTED: "restart: the controller knows the way out and called a restart",
    }[result]


def simulate(
    world: World,
    cfg: SimRunConfig,
    make_controller: ControllerFactory,
    *,
    strategy: str,
    seed: int,
    attempts: int | None = None,
    time_budget: float | None = None,
    realtime: bool = False,
    telemetry: Telemetry | None = None,
    map_store: MapStore | None = None,
) -> list[Attempt]:
    """Run up to ``attempts`` attempts within ``time_budget`` seconds of simulated time.

    Whether a next attempt starts is the rules' and ``strategy.restart``'s call
    (``referee.may_start_another``); each attempt's clock starts at zero, the budget is shared.
    With ``map_store``, each attempt's map is saved when it ends (a later attempt's controller,
    made by a factory that loads the store, starts from it).
    """
    attempts = cfg.sim.referee.attempts if attempts is None else attempts
    budget = cfg.sim.referee.time_budget if time_budget is None else time_budget
    oracle = shortest_path(world, cfg.sim.oracle)
    oracle_time = None if oracle is None else oracle.time_s
    # attempt k's simulator takes stream k-1, the controller the last one
    seeds = np.random.SeedSequence(seed).spawn(attempts + 1)
    controller_rng = np.random.default_rng(seeds[-1])
    used = 0.0
    results: list[Attempt] = []
    for number in range(1, attempts + 1):
        if budget - used <= 0.0:
            break
        sim = Simulation(world, cfg.sim, np.random.default_rng(seeds[number - 1]), time_budget=budget - used)
        result = run_attempt(
            sim,
            make_controller(number, controller_rng),
            cfg,
            strategy=strategy,
            seed=seed,
            attempt=number,
            oracle_time_s=oracle_time,
            telemetry=telemetry,
            realtime=realtime,
            time_used=used,
        )
        used += result.report.sim_time_s
        results.append(result)
        grid = getattr(result.runtime.controller, "occupancy", None)
        if map_store is not None and isinstance(grid, OccupancyGrid):
            map_store.save(grid)
            notes = getattr(result.runtime.controller, "way_notes", None)
            if isinstance(notes, WayNotes) and grid.shape[0] > 0:
                try:
                    save_notes(map_store.path, notes)  # the doors and the outside seen, with the map
                except OSError as e:
                    log.warning("%s: cannot save the way's notes: %s", map_store.path, e.strerror or e)
        if result.run.reason is EndReason.SIGNAL:
            break  # Ctrl-C or SIGTERM ends the mission, not just this attempt
        if not may_start_another(
            cfg.strategy.restart, result.report, attempts_left=attempts - number, time_left=budget - used
        ):
            break
    return results


def prepare_world(spec: str, cfg: SimConfig) -> World:
    """Load a world spec and check it is a maze one can leave (the user's to fix if not)."""
    world = load_world_spec(spec, cfg)
    validate_world(world, cfg)
    return world


def controller_factory(
    cfg: SimRunConfig, strategy: str, map_store: MapStore | None = None, attempts: int | None = None
) -> ControllerFactory:
    """Fresh controllers of one strategy, one per attempt; each starts from the stored map, if any,
    and the notes stored with it. Under ``strategy.restart = "when_known"`` every attempt but the
    last (of ``attempts``, default the config's) may call a restart; the others never do."""
    last = cfg.sim.referee.attempts if attempts is None else attempts

    def factory(attempt: int, rng: np.random.Generator) -> Controller[Any]:
        grid = None if map_store is None else map_store.load()
        notes = None if map_store is None or grid is None else stored_notes(map_store.path)
        may_restart = cfg.strategy.restart == "when_known" and attempt < last
        return make_controller(cfg, strategy, rng, grid, notes=notes, may_restart=may_restart)

    return factory


def stored_notes(path: Path) -> WayNotes | None:
    """The notes kept with the map at ``path``; None, logged, if they cannot be read."""
    try:
        return load_notes(path)
    except MapFileError as e:
        log.warning("%s; going on without the notes", e)
        return None


def simulate_spec(
    spec: str,
    cfg: SimRunConfig,
    *,
    strategy: str,
    seed: int,
    attempts: int | None = None,
    time_budget: float | None = None,
) -> list[AttemptReport]:
    """A whole mission on a world spec, as a bench job runs it. The map-based strategy with more than
    one attempt keeps its map in a file of a temporary directory between them, as on the robot."""
    world = prepare_world(spec, cfg.sim)
    n = cfg.sim.referee.attempts if attempts is None else attempts
    with tempfile.TemporaryDirectory(prefix="pico-map-") as folder:
        store = (
            MapStore(Path(folder) / "map.yaml", cfg.occupancy) if strategy == MAP_STRATEGY and n > 1 else None
        )
        runs = simulate(
            world,
            cfg,
            controller_factory(cfg, strategy, store, n),
            strategy=strategy,
            seed=seed,
            attempts=n,
            time_budget=time_budget,
            map_store=store,
        )
    return [a.report for a in runs]


def run_cli_session(args: argparse.Namespace, cfg: SimRunConfig) -> int:
    """``./pico --sim [WORLD]``: exit 0 when an attempt exited the maze, else 1."""
    strategy = args.strategy or cfg.strategy.name
    world = prepare_world(args.sim, cfg.sim)
    run_info = {"world": world.name, "strategy": strategy, "seed": args.seed}
    telemetry = Telemetry.from_args(args, cfg, world=world, run_info=run_info)
    if args.map is not None:
        require_map(cfg, f"--map {args.map}")
    if strategy == MAP_STRATEGY:
        require_map(cfg, f"--strategy {strategy}")
    store = None if args.map is None else MapStore(args.map, cfg.occupancy)
    n = cfg.sim.referee.attempts if args.attempts is None else args.attempts
    folder = tempfile.TemporaryDirectory(prefix="pico-map-")
    if store is None and strategy == MAP_STRATEGY and n > 1:
        store = MapStore(Path(folder.name) / "map.yaml", cfg.occupancy)  # attempt 2 starts from it
    try:
        runs = simulate(
            world,
            cfg,
            controller_factory(cfg, strategy, store, args.attempts),
            strategy=strategy,
            seed=args.seed,
            attempts=args.attempts,
            time_budget=args.time_budget,
            realtime=args.realtime,
            telemetry=telemetry,
            map_store=store,
        )
    finally:
        written = telemetry.close()
        folder.cleanup()
    reports = [a.report for a in runs]
    if args.json:
        print(json.dumps([r.to_dict() for r in reports], indent=1))
    else:
        for r in reports:
            print(format_report(r))
            print()
        for path in written:
            print(f"wrote {path}")
    return 0 if any(r.result is Result.EXITED for r in reports) else 1
