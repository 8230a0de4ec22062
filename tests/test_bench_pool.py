"""The bench's own worker pool: a dead worker costs only its job, and a closed pool leaves no process."""

from __future__ import annotations

import multiprocessing
import os
import signal
import threading
import time

import pytest

import pico.bench.pool
from pico.bench.pool import WorkerDied, WorkerPool


def _tenfold_but_two_dies(job: int) -> int:
    if job == 2:
        os._exit(3)  # as a worker the OS kills would
    return job * 10


def _sleeps(job: float) -> float:
    time.sleep(job)
    return job


def _sleeps_deaf_to_sigterm(job: float) -> float:
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    time.sleep(job)
    return job


def test_a_worker_that_dies_costs_its_own_job_and_the_rest_still_run() -> None:
    with WorkerPool(_tenfold_but_two_dies, 1) as pool:
        got = dict(pool.results([1, 2, 3, 4], threading.Event(), poll=0.05))
    assert got == {1: 10, 2: WorkerDied(3), 3: 30, 4: 40}
    assert not multiprocessing.active_children()


def test_every_job_is_answered_once_on_more_workers_than_jobs() -> None:
    with WorkerPool(_sleeps, 4) as pool:
        got = dict(pool.results([0.02, 0.0, 0.01], threading.Event(), poll=0.05))
    assert got == {0.02: 0.02, 0.0: 0.0, 0.01: 0.01}


def test_a_stop_ends_the_results_and_closing_kills_the_busy_workers_at_once() -> None:
    stop = threading.Event()
    threading.Timer(0.3, stop.set).start()
    started = time.monotonic()
    with WorkerPool(_sleeps, 2) as pool:
        got = list(pool.results([60.0, 60.0, 60.0], stop, poll=0.05))
    assert got == []
    assert time.monotonic() - started < 3.0
    assert not multiprocessing.active_children()


def test_a_worker_deaf_to_sigterm_is_killed(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(pico.bench.pool, "_JOIN_TIMEOUT", 0.2)
    stop = threading.Event()
    threading.Timer(0.3, stop.set).start()
    pool = WorkerPool(_sleeps_deaf_to_sigterm, 1)
    try:
        assert list(pool.results([60.0], stop, poll=0.05)) == []
        closing = threading.Thread(target=pool.close, daemon=True)  # a hang fails below, not the suite
        closing.start()
        closing.join(5.0)
        assert not closing.is_alive(), "close() waited on a worker that ignores SIGTERM"
        assert not multiprocessing.active_children()
    finally:  # whatever failed, no deaf worker outlives the test (the suite's exit would wait on it)
        for child in multiprocessing.active_children():
            child.kill()
            child.join()
