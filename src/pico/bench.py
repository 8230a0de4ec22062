"""``pico bench``: many independent simulated runs on a process pool, one table per world set.

Each (world, strategy, seed) is one job in its own process: a run that
crashes becomes an error row and never stops the bench. Every attempt's
report goes into the JSON list; the tables summarise per world set (one
WORLD argument: a file, a directory or a glob) and strategy.
"""

from __future__ import annotations

import argparse
import glob
import hashlib
import json
import logging
import math
import multiprocessing
import os
import signal
import statistics
import sys
import time
from collections import defaultdict
from collections.abc import Iterable
from concurrent.futures import Future, ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pico.config import Config, load_config
from pico.errors import UserError, WorldError
from pico.journal import Journal
from pico.progress import Progress
from sim import session
from sim.session import GENERATED, load_world_spec

log = logging.getLogger("pico.bench")

WORLD_SUFFIXES = (".toml", ".pgm", ".png", ".txt", ".maz")
INVALID = "invalid"  # result of a world that is no usable maze: listed, not counted as a run


@dataclass(frozen=True, slots=True)
class Job:
    world_set: str
    world: str
    strategy: str
    seed: int
    time_budget: float | None
    config_files: tuple[str, ...]
    overrides: tuple[str, ...]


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


def unique_worlds(specs: list[str], cfg: Config) -> list[str]:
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
    strategies = [s.strip() for s in args.strategy.split(",") if s.strip()]
    if not strategies:
        raise UserError("--strategy names no strategy")
    if args.seeds < 1:
        raise UserError("--seeds must be at least 1")
    cfg = load_config(args.config, args.set)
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
                        )
                    )
    return jobs


def job_key(job: Job) -> str:
    """What identifies a run in a journal: everything that decides its outcome (not the world set's spelling)."""
    world = job.world if job.world.startswith(GENERATED) else str(Path(job.world).resolve())
    return json.dumps(
        {"world": world, "strategy": job.strategy, "seed": job.seed, "time_budget": job.time_budget,
         "config_files": [str(Path(p).resolve()) for p in job.config_files], "overrides": list(job.overrides)},
        sort_keys=True,
    )  # fmt: skip


def _failure_row(job: Job, result: str, error: str) -> dict[str, Any]:
    return {"world": job.world, "strategy": job.strategy, "seed": job.seed, "attempt": 1, "result": result,
            "error": error}  # fmt: skip


def run_job(job: Job) -> list[dict[str, Any]]:
    """One simulated run in a worker process; any failure becomes an error row."""
    logging.getLogger().setLevel(logging.ERROR)
    try:
        cfg = load_config([Path(p) for p in job.config_files], list(job.overrides))
        reports = session.simulate_spec(
            job.world,
            cfg,
            strategy=job.strategy,
            seed=job.seed,
            attempts=1,
            time_budget=job.time_budget,
        )
        rows = [r.to_dict() for r in reports]
    except WorldError as exc:  # not a maze one can leave (e.g. the sealed corpus files): not a run
        rows = [_failure_row(job, INVALID, str(exc))]
    except Exception as exc:  # a crashing run is a row, not the end of the bench
        rows = [_failure_row(job, "error", f"{type(exc).__name__}: {exc}")]
    for row in rows:
        row["world_set"] = job.world_set
        row["world_spec"] = job.world
    return rows


def summarise(rows: Iterable[dict[str, Any]]) -> list[dict[str, Any]]:
    """One line per (world set, strategy)."""
    groups: dict[tuple[str, str], list[dict[str, Any]]] = defaultdict(list)
    for row in rows:
        if row["result"] != INVALID:
            groups[(row["world_set"], row["strategy"])].append(row)
    table = []
    for (world_set, strategy), group in sorted(groups.items()):
        done = [r for r in group if r["result"] == "exited"]
        ratios = [r["sim_time_s"] / r["oracle_time_s"] for r in done if r.get("oracle_time_s")]
        clearances = [r["min_clearance_m"] for r in group if r.get("min_clearance_m") is not None]
        table.append(
            {
                "world_set": world_set,
                "strategy": strategy,
                "runs": len(group),
                "success_rate": len(done) / len(group),
                "median_time_s": statistics.median(r["sim_time_s"] for r in done) if done else math.nan,
                "median_time_over_oracle": statistics.median(ratios) if ratios else math.nan,
                "min_clearance_m": min(clearances) if clearances else math.nan,
                "collisions": sum(r["result"] == "collision" for r in group),
                "violations": sum(int(r.get("violations", 0)) for r in group),
                "errors": sum(r["result"] == "error" for r in group),
            }
        )
    return table


def format_table(table: list[dict[str, Any]]) -> str:
    head = (
        "world set",
        "strategy",
        "runs",
        "success",
        "median s",
        "time/oracle",
        "min clear m",
        "coll",
        "viol",
        "err",
    )
    lines = [head]
    for t in table:
        lines.append(
            (
                t["world_set"],
                t["strategy"],
                str(t["runs"]),
                f"{100 * t['success_rate']:.0f}%",
                f"{t['median_time_s']:.1f}",
                f"{t['median_time_over_oracle']:.2f}",
                f"{t['min_clearance_m']:.3f}",
                str(t["collisions"]),
                str(t["violations"]),
                str(t["errors"]),
            )
        )
    widths = [max(len(row[i]) for row in lines) for i in range(len(head))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)) for row in lines)


def _run(jobs: list[Job], workers: int, journal: Journal | None) -> list[dict[str, Any]]:
    """Run the jobs on a pool of ``workers`` processes; each finished one goes into the journal at once.

    On Ctrl-C the workers are killed rather than waited for (a run can take
    a minute): what finished is in the journal, the rest runs next time.
    """
    rows: list[dict[str, Any]] = []
    if not jobs:
        return rows
    progress = Progress(len(jobs), "bench", sys.stderr)
    pool = ProcessPoolExecutor(max_workers=workers, initializer=_ignore_sigint)
    try:
        futures: dict[Future[list[dict[str, Any]]], Job] = {pool.submit(run_job, job): job for job in jobs}
        for fut in as_completed(futures):
            job = futures[fut]
            try:
                new = fut.result()
            except Exception as exc:  # the worker process itself died
                new = [_failure_row(job, "error", f"worker died: {exc}")]
                new[0] |= {"world_set": job.world_set, "world_spec": job.world}
            if journal is not None:
                journal.record(job_key(job), new)
            rows.extend(new)
            progress.update(1, f"{Path(job.world).name} {job.strategy} seed {job.seed}: {new[-1]['result']}")
    except KeyboardInterrupt:
        pool.shutdown(wait=False, cancel_futures=True)
        for child in multiprocessing.active_children():
            child.terminate()
        if journal is not None:
            print(
                f"\n{len(journal)} finished runs are in {journal.path}: run the same command to go on",
                file=sys.stderr,
            )
        raise
    pool.shutdown()
    progress.close()
    return rows


def _ignore_sigint() -> None:
    """Workers leave Ctrl-C to the parent, which stops them (no traceback from every worker)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def bench_command(args: argparse.Namespace) -> int:
    jobs = make_jobs(args)
    workers = args.workers or os.cpu_count() or 1
    if workers < 1:
        raise UserError("--workers must be at least 1")
    journal = Journal(args.journal) if args.journal is not None else None
    started = time.perf_counter()
    rows: list[dict[str, Any]] = []
    pending: list[Job] = []
    for job in jobs:
        earlier = journal.done(job_key(job)) if journal is not None else None
        if earlier is None:
            pending.append(job)
        else:  # the world set is this command line's, the rest the run's
            rows.extend(row | {"world_set": job.world_set} for row in earlier)
    if journal is not None:
        print(f"{len(jobs) - len(pending)} of {len(jobs)} runs already in {args.journal}", file=sys.stderr)
    rows.extend(_run(pending, workers, journal))
    rows.sort(key=lambda r: (r["world_set"], r["world_spec"], r["strategy"], r["seed"], r.get("attempt", 1)))
    print(format_table(summarise(rows)))
    invalid = [r for r in rows if r["result"] == INVALID]
    if invalid:
        print(f"{len(invalid)} worlds are no usable maze and were not run, e.g. {invalid[0]['error']}")
    print(f"{len(pending)} runs on {workers} workers in {time.perf_counter() - started:.1f} s wall time")
    if args.json is not None:
        args.json.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
        print(f"reports written to {args.json}")
    return 0
