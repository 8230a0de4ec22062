"""The runs of a bench: which worlds, one job per (world, strategy, seed), and one job run in a worker.

A job carries everything its outcome depends on (world, strategy, seed,
budget, config layers), so a worker process can run it alone and a journal
can recognise it later (``job_key``).
"""

from __future__ import annotations

import argparse
import glob
import hashlib
import json
import logging
import os
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pico.brain import require_map
from pico.errors import UserError, WorldError
from pico.runtime.runner import EndReason
from pico.strategy import MAP_STRATEGY, check_strategy
from sim import session
from sim.config import SimRunConfig, load_sim_run_config
from sim.session import GENERATED, load_world_spec

WORLD_SUFFIXES = (".toml", ".pgm", ".png", ".txt", ".maz")
INVALID = "invalid"  # result of a world that is no usable maze: listed, not counted as a run
ERROR = "error"  # result of a run that crashed: a row, never the end of the bench


@dataclass(frozen=True, slots=True)
class Job:
    world_set: str
    world: str
    strategy: str
    seed: int
    time_budget: float | None
    config_files: tuple[str, ...]
    overrides: tuple[str, ...]
    attempts: int = 1  # attempts in the budget (--attempts): a second follows a failure or a restart


def expand_worlds(arg: str) -> list[str]:
    """A file, a directory (its world files, sorted), a glob, or ``gen:A-B`` (generated seeds A..B)."""
    if arg.startswith(GENERATED):
        first, _, last = arg.removeprefix(GENERATED).partition("-")
        if not first.isdigit() or not (last or first).isdigit() or int(last or first) < int(first):
            raise UserError("expected gen:SEED or gen:FIRST-LAST", source=arg)
        return [f"{GENERATED}{seed}" for seed in range(int(first), int(last or first) + 1)]
    path = Path(arg)
    if path.is_dir():
        files = sorted(p for p in path.iterdir() if p.suffix.lower() in WORLD_SUFFIXES and p.is_file())
    elif path.is_file():
        files = [path]
    else:
        files = sorted(Path(p) for p in glob.glob(arg, recursive=True) if Path(p).is_file())
    if not files:
        raise UserError("no world files found", source=arg)
    return [str(f) for f in files]


def unique_worlds(specs: list[str], cfg: SimRunConfig) -> list[str]:
    """Drop every world whose walls repeat an earlier one's exactly (the corpus has duplicates)."""
    seen: set[bytes] = set()
    kept = []
    for spec in specs:
        key = hashlib.sha1(load_world_spec(spec, cfg.sim).walls.tobytes()).digest()
        if key not in seen:
            seen.add(key)
            kept.append(spec)
    return kept


def make_jobs(args: argparse.Namespace) -> list[Job]:
    strategies = [check_strategy(s.strip()) for s in args.strategy.split(",") if s.strip()]
    if not strategies:
        raise UserError("--strategy names no strategy")
    if args.seeds < 1:
        raise UserError("--seeds must be at least 1")
    if args.attempts < 1:
        raise UserError("--attempts must be at least 1")
    cfg = load_sim_run_config(args.config, args.set)
    if MAP_STRATEGY in strategies:
        require_map(cfg, f"--strategy {MAP_STRATEGY}")
    jobs = []
    for world_set in args.worlds:
        specs = expand_worlds(world_set)
        if args.unique:
            specs = unique_worlds(specs, cfg)
        for world in specs:
            for strategy in strategies:
                for seed in range(args.seeds):
                    jobs.append(
                        Job(
                            world_set,
                            world,
                            strategy,
                            seed,
                            args.time_budget,
                            tuple(str(p) for p in args.config),
                            tuple(args.set),
                            args.attempts,
                        )
                    )
    return jobs


def job_key(job: Job) -> str:
    """What identifies a run in a journal: everything that decides its outcome (not the world set's spelling)."""
    world = job.world if job.world.startswith(GENERATED) else key_path(job.world)
    key = {
        "world": world,
        "strategy": job.strategy,
        "seed": job.seed,
        "time_budget": job.time_budget,
        "config_files": [key_path(p) for p in job.config_files],
        "overrides": list(job.overrides),
    }
    if job.attempts != 1:  # one attempt is what every key meant before --attempts: old journals stay valid
        key["attempts"] = job.attempts
    return json.dumps(key, sort_keys=True)  # fmt: skip


def key_path(path: str) -> str:
    """A file as a journal names it: relative to the working directory, however it was spelled.

    Relative, not absolute, so that a journal committed with the repository
    replays in any clone of it (the README's commands run from the root, with
    the shared data beside it as ../shared); resolved first, so that
    ``./a/../b.toml`` and ``b.toml`` are one file.
    """
    return os.path.relpath(Path(path).resolve())


def failure_row(job: Job, result: str, error: str) -> dict[str, Any]:
    return {"world": job.world, "strategy": job.strategy, "seed": job.seed, "attempt": 1, "result": result,
            "error": error}  # fmt: skip


@dataclass(frozen=True)
class RunStopped:
    """A run that a signal broke off: someone stopped the bench's workers; no result, not journaled."""

    detail: str


# ended_because of an attempt the runtime ended on SIGINT or SIGTERM (sim/session.py).
_SIGNALLED = f"{EndReason.SIGNAL.value}:"


def run_job(job: Job) -> list[dict[str, Any]] | RunStopped:
    """One simulated run in a worker process; any failure becomes an error row.

    A worker signalled on its own (``kill`` of the worker, not of the bench) ends
    its run through the runtime's signal handler with a report; that report says
    nothing of the maze, and journaled it would be skipped as done next time.
    """
    logging.getLogger().setLevel(logging.ERROR)
    # The worker's CPU (all its threads) over the whole job, every attempt: a worker runs one job
    # at a time, so this is the run's own cost, whatever else shares the machine.
    cpu = time.process_time()
    try:
        cfg = load_sim_run_config([Path(p) for p in job.config_files], list(job.overrides))
        reports = session.simulate_spec(
            job.world,
            cfg,
            strategy=job.strategy,
            seed=job.seed,
            attempts=job.attempts,
            time_budget=job.time_budget,
        )
        rows = [r.to_dict() for r in reports]
        signalled = [r.ended_because for r in reports if r.ended_because.startswith(_SIGNALLED)]
        if signalled:
            return RunStopped(signalled[0])
    except WorldError as exc:  # not a maze one can leave (e.g. the sealed corpus files): not a run
        rows = [failure_row(job, INVALID, str(exc))]
    except Exception as exc:  # a crashing run is a row, not the end of the bench
        rows = [failure_row(job, ERROR, f"{type(exc).__name__}: {exc}")]
    cpu = time.process_time() - cpu
    for row in rows:
        row["world_set"] = job.world_set
        row["world_spec"] = job.world
        row["job_cpu_s"] = round(cpu, 3)
    return rows
