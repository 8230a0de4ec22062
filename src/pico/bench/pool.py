"""The bench's worker processes: each runs one job at a time, handed over and answered on its own pipe.

Why not ``concurrent.futures.ProcessPoolExecutor``: a worker the OS kills breaks that
pool for every job still queued, and its manager thread is joined when the interpreter
exits, so a bench stopped by killing its workers could hang there. Here the parent
has no threads of its own: it waits on the pipes and the processes' sentinels, a dead
worker costs only its own job and is replaced, and stopping is terminate, join, kill.

Workers are forked (a test patches the parent and the workers inherit the patch) and
take Ctrl-C from nobody: the parent decides when they stop.
"""

from __future__ import annotations

import multiprocessing
import signal
import threading
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from multiprocessing.process import BaseProcess
from typing import Generic, TypeVar

J = TypeVar("J")
R = TypeVar("R")

_STOP_SIGNALS = {signal.SIGINT, signal.SIGTERM}
_JOIN_TIMEOUT = 5.0  # [s] how long a terminated worker may take to die before it is killed


@dataclass(frozen=True)
class WorkerDied:
    """A job whose worker process ended before it answered (killed by the OS, or ``os._exit``)."""

    exitcode: int | None


@dataclass
class _Worker:
    process: BaseProcess
    conn: Connection  # the parent's end of the worker's pipe


def _serve(conn: Connection, run: Callable[[J], R]) -> None:
    """A worker's life: answer each job sent until the pipe closes."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the parent's handler, inherited through fork
    signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOP_SIGNALS)  # blocked by the parent across the fork
    while True:
        try:
            job = conn.recv()
        except EOFError:
            return
        conn.send(run(job))


class WorkerPool(Generic[J, R]):
    """``workers`` forked processes running ``run`` on jobs; closed, every worker is gone."""

    def __init__(self, run: Callable[[J], R], workers: int) -> None:
        if workers < 1:
            raise ValueError("a pool needs at least one worker")
        self._run = run
        self._size = workers
        self._context = multiprocessing.get_context("fork")
        self._idle: list[_Worker] = []
        self._busy: dict[Connection, tuple[_Worker, J]] = {}

    def __enter__(self) -> WorkerPool[J, R]:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def results(
        self, jobs: Iterable[J], stop: threading.Event, poll: float
    ) -> Iterator[tuple[J, R | WorkerDied]]:
        """Each job with its result, in the order they finish, until all are done or ``stop`` is set.

        ``poll`` [s] is how soon ``stop`` is seen while every worker is busy with a long job.
        """
        queue = deque(jobs)
        while (queue or self._busy) and not stop.is_set():
            while queue and len(self._busy) < self._size:
                worker = self._take_idle() or self._start()
                job = queue.popleft()
                worker.conn.send(job)
                self._busy[worker.conn] = (worker, job)
            owner: dict[Connection | int, Connection] = {}
            for conn, (w, _) in self._busy.items():
                owner[conn] = owner[w.process.sentinel] = conn
            for ready in wait(list(owner), timeout=poll):
                conn = owner[ready]  # type: ignore[index]  # wait() returns what it was given
                if conn not in self._busy:  # its answer and its exit were both ready: answered above
                    continue
                worker, job = self._busy.pop(conn)
                yield job, self._answer(worker)

    def _answer(self, worker: _Worker) -> R | WorkerDied:
        """The worker's result, or how it died; a live worker goes back to the idle ones."""
        if worker.conn.poll():
            try:
                result: R = worker.conn.recv()
            except EOFError:  # closed with nothing (more) to read: it died
                pass
            else:
                self._idle.append(worker)
                return result
        worker.process.join(_JOIN_TIMEOUT)  # its sentinel said it ended, or its pipe did
        worker.conn.close()
        return WorkerDied(worker.process.exitcode)

    def _take_idle(self) -> _Worker | None:
        """A waiting worker that is still alive (one may die after its answer), or None."""
        while self._idle:
            worker = self._idle.pop()
            if worker.process.is_alive():
                return worker
            worker.process.join()
            worker.conn.close()
        return None

    def _start(self) -> _Worker:
        parent_end, child_end = self._context.Pipe()
        process = self._context.Process(target=_serve, args=(child_end, self._run), daemon=True)
        # A stop signal between the fork and the worker's own handlers would run the parent's
        # handler in the worker and leave it alive: blocked across the fork, the worker unblocks them.
        previous = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS)
        try:
            process.start()
        finally:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
        child_end.close()  # so that the parent reads end-of-file once the worker is gone
        return _Worker(process, parent_end)

    def close(self) -> None:
        """Terminate every worker, busy or not, and wait until each has gone (killing the stubborn)."""
        workers = self._idle + [w for w, _ in self._busy.values()]
        self._idle, self._busy = [], {}
        for w in workers:
            w.process.terminate()
        for w in workers:
            w.process.join(_JOIN_TIMEOUT)
            if w.process.exitcode is None:
                w.process.kill()
                w.process.join()
            w.conn.close()
