"""``pico bench``: many independent simulated runs on a process pool, one table per world set.

Each (world, strategy, seed) is one job in its own process: a run that
crashes becomes an error row and never stops the bench. Every attempt's
report goes into the JSON list; the tables summarise per world set (one
WORLD argument: a file, a directory or a glob) and strategy.
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import sys
import threading
import time
from pathlib import Path
from typing import Any

from pico.bench.jobs import ERROR, INVALID, Job, RunStopped, failure_row, job_key, make_jobs, run_job
from pico.bench.journal import UNRECORDED, Journal
from pico.bench.machine import describe, machine
from pico.bench.pool import WorkerDied, WorkerPool
from pico.bench.table import format_table, summarise
from pico.errors import UserError
from pico.progress import Progress

_STOP_POLL = 0.2  # [s] how soon a stop request is seen while every worker is busy with a run


def _run(jobs: list[Job], workers: int, journal: Journal | None) -> list[dict[str, Any]]:
    """Run the jobs on ``workers`` processes; each finished one goes into the journal at once.

    On Ctrl-C or SIGTERM the workers are killed rather than waited for (a run
    can take a minute): what finished is in the journal, the rest runs next time.
    SIGTERM matters because a bench started in the background ignores SIGINT.
    The signal handler only sets a flag, which the pool sees within ``_STOP_POLL``:
    raised from the handler, the interrupt could land anywhere in the parent.
    """
    rows: list[dict[str, Any]] = []
    if not jobs:
        return rows
    progress = Progress(len(jobs), "bench", sys.stderr)
    stop = threading.Event()
    previous = {
        s: signal.signal(s, lambda signum, frame: stop.set()) for s in (signal.SIGINT, signal.SIGTERM)
    }
    try:
        with WorkerPool(run_job, workers) as pool:
            for job, result in pool.results(jobs, stop, _STOP_POLL):
                if isinstance(result, RunStopped):  # a worker signalled alone: the bench is being stopped
                    stop.set()
                    continue
                if isinstance(result, WorkerDied):  # the worker process itself died
                    new = [failure_row(job, ERROR, f"worker died (exit code {result.exitcode})")]
                    new[0] |= {"world_set": job.world_set, "world_spec": job.world}
                else:
                    new = result
                if journal is not None:
                    journal.record(job_key(job), new)
                rows.extend(new)
                progress.update(
                    1, f"{Path(job.world).name} {job.strategy} seed {job.seed}: {new[-1]['result']}"
                )
        if stop.is_set():
            if journal is not None:
                print(
                    f"\n{len(journal)} finished runs are in {journal.path}: run the same command to go on",
                    file=sys.stderr,
                )
            raise KeyboardInterrupt
    finally:
        for sig, handler in previous.items():
            signal.signal(sig, handler)
    progress.close()
    return rows


def bench_command(args: argparse.Namespace) -> int:
    jobs = make_jobs(args)
    workers = args.workers or os.cpu_count() or 1
    if workers < 1:
        raise UserError("--workers must be at least 1")
    if args.json is not None:
        _check_writable(args.json)  # now, not after hours of runs
    journal = Journal(args.journal, machine()) if args.journal is not None else None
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
        for made_on, count in journal.made_elsewhere([job_key(job) for job in jobs]).items():
            where = "on a machine the journal does not name" if made_on == UNRECORDED else f"on {made_on}"
            print(
                f"{count} of them were made {where}, not on this one ({describe(journal.here)}):"
                " they may not replay here to the bit (docs/bench.md)",
                file=sys.stderr,
            )
    rows.extend(_run(pending, workers, journal))
    rows.sort(key=lambda r: (r["world_set"], r["world_spec"], r["strategy"], r["seed"], r.get("attempt", 1)))
    print(format_table(summarise(rows)))
    invalid = [r for r in rows if r["result"] == INVALID]
    if invalid:
        print(f"{len(invalid)} worlds are no usable maze and were not run, e.g. {invalid[0]['error']}")
    print(f"{len(pending)} runs on {workers} workers in {time.perf_counter() - started:.1f} s wall time")
    if args.json is not None:
        try:
            args.json.write_text(json.dumps(rows, indent=1) + "\n", encoding="utf-8")
        except OSError as exc:
            raise UserError(f"cannot write the reports: {exc.strerror}", source=str(args.json)) from exc
        print(f"reports written to {args.json}")
    return 0


def _check_writable(path: Path) -> None:
    try:
        with path.open("a", encoding="utf-8"):
            pass
    except OSError as exc:
        raise UserError(f"cannot write the reports: {exc.strerror}", source=str(path)) from exc
