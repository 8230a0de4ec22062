"""The runtime: the stages of one run as named tasks on one loop, and how a run ends.

Stages (each at its configured rate, each a named task):
  sensing     IO -> scan and odometry channels
  perception  scan -> percept channel (controller.perceive)
  control     percept + odometry + feedback -> intent channel (controller.decide)
  actuation   intent -> limited base command (Actuator, GuardedIO)
  watchdog    staleness, standstill, end conditions

A run ends when the controller reports an outcome, the backend stops being
ok(), a stop is requested (SIGINT/SIGTERM) or a stage raises. In every case
the base is sent zero first, and only then are the tasks cancelled and the
backend closed.
"""

from __future__ import annotations

import asyncio
import enum
import functools
import inspect
import logging
import signal
from collections.abc import Awaitable, Callable
from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

from pico.actuation import Actuator
from pico.config import Config
from pico.controller import Controller, Inputs, Localising, Mapping, Outcome, Replanning
from pico.intent import Intent
from pico.robotio.base import RobotIO
from pico.runtime.channel import Latest
from pico.runtime.guard import GuardedIO, Hold
from pico.runtime.rate import StageStats, StepFn, run_at_rate
from pico.runtime.watchdog import ProgressMonitor, Standstill, StandstillMonitor, wiggle
from pico.types import LaserScan, Odometry

log = logging.getLogger("pico.runtime")

P = TypeVar("P")


class EndReason(enum.Enum):
    DONE = "done"  # mission accomplished -> exit 0
    FAILED = "failed"  # the controller gave up -> exit 1
    RESTART = "restart"  # the controller called a restart (Outcome.RESTART) -> exit 1: no exit yet
    LINK_LOST = "link lost"  # the backend is no longer ok() -> exit 1
    ENDED_BY_BACKEND = "the backend ended it"  # by design: the simulator's referee gave its verdict
    FAULT = "fault"  # a stage raised -> exit 1
    SIGNAL = "signal"  # SIGINT / SIGTERM -> exit 1

    @property
    def exit_code(self) -> int:
        return 0 if self is EndReason.DONE else 1


@dataclass(slots=True)
class RunResult:
    reason: EndReason
    detail: str
    stats: dict[str, StageStats] = field(default_factory=dict)
    standstill_asks: int = 0
    standstill_forces: int = 0
    no_progress_asks: int = 0


class Runtime(Generic[P]):
    """Wires one controller to one robot for one run."""

    def __init__(self, io: RobotIO, controller: Controller[P], cfg: Config) -> None:
        self.cfg = cfg
        self.controller = controller
        self.guard = GuardedIO(io, cfg.limits)
        # Rotations are measured in the map frame when the controller keeps one.
        self.actuator = Actuator(
            cfg.actuation, controller.to_map if isinstance(controller, Localising) else None
        )
        self.scans: Latest[LaserScan] = Latest("scan")
        self.odometry: Latest[Odometry] = Latest("odometry")
        self.percepts: Latest[P] = Latest("percept")
        self.intents: Latest[Intent] = Latest("intent")
        # Checked once: isinstance against a runtime-checkable protocol costs tens of
        # microseconds, and the perception stage would pay it for every scan.
        self._mapping: Mapping[P] | None = controller if isinstance(controller, Mapping) else None
        self.standstill = StandstillMonitor(cfg.watchdog)
        self.progress = ProgressMonitor(cfg.watchdog)
        self.stats: dict[str, StageStats] = {}
        self._end: asyncio.Future[tuple[EndReason, str]] | None = None
        self._started_at = 0.0
        self._wiggle_from: float | None = None
        self._last_scan_seq = 0
        self._asks = 0
        self._forces = 0
        self._no_progress = 0

    # -- ending ----------------------------------------------------------

    def request_stop(self, reason: EndReason, detail: str) -> None:
        """End the run: the base is stopped now, the rest follows on the loop."""
        self.guard.hold(
            Hold.ENDING, reason.value, expected=reason is EndReason.DONE or not self.guard.io.ok()
        )
        if self._end is not None and not self._end.done():
            self._end.set_result((reason, detail))

    # -- stages ----------------------------------------------------------

    def _sense(self, now: float) -> None:
        io = self.guard.io
        scan = io.read_laser()
        if scan is not None:
            self.scans.publish(scan, now)
        odom = io.read_odometry()
        if odom is not None:
            self.odometry.publish(odom, now)

    def _perceive(self, now: float) -> None:
        sample = self.scans.sample
        if sample is None or sample.seq == self._last_scan_seq:
            return
        self._last_scan_seq = sample.seq
        percept = self.controller.perceive(sample.value)
        if percept is not None:
            self.percepts.publish(percept, now)
            if self._mapping is not None:
                self._mapping.localise(percept, self.odometry.value)

    def _control(self, now: float) -> None:
        inputs = Inputs(now, self.percepts.sample, self.odometry.sample, self.actuator.feedback)
        self.intents.publish(self.controller.decide(inputs), now)
        outcome = self.controller.outcome
        if outcome is Outcome.DONE:
            self.request_stop(EndReason.DONE, "the controller reached the exit")
        elif outcome is Outcome.FAILED:
            self.request_stop(EndReason.FAILED, "the controller gave up")
        elif outcome is Outcome.RESTART:
            self.request_stop(EndReason.RESTART, "the controller called a restart: it knows the way out")

    def _actuate(self, now: float) -> None:
        if not self._check_inputs(now):
            return
        if self._wiggle_from is not None:
            forced = wiggle(self.cfg.watchdog, now - self._wiggle_from)
            if forced is not None:
                self.guard.send(forced)
                return
            self._wiggle_from = None
        cmd = self.actuator.command(self.intents.value, self.odometry.value, now)
        self.guard.send(cmd.twist)
        if cmd.ring_bell and not self.guard.held:
            self.guard.ring_bell()

    def _check_inputs(self, now: float) -> bool:
        """Hold the base on stale sensors, end the run when the backend is not ok(); False then.

        Run before every command (actuation) as well as by the watchdog, so the base
        gets zero within one actuation period of data going stale or the link dropping.
        """
        io = self.guard.io
        if not io.ok():
            ending = EndReason.ENDED_BY_BACKEND if io.ended_on_purpose() else EndReason.LINK_LOST
            self.request_stop(ending, io.status())
            return False
        stale_limit = self.cfg.watchdog.stale_after
        in_grace = now - self._started_at < self.cfg.watchdog.startup_grace
        for channel, reason in (
            (self.scans, Hold.LASER_SILENT),
            (self.percepts, Hold.NO_USABLE_SCAN),
            (self.odometry, Hold.ODOMETRY_SILENT),
        ):
            age = channel.age(now) if channel.sample is not None else now - self._started_at
            if age > stale_limit and not in_grace:
                self.guard.hold(reason)
            else:
                self.guard.release(reason)
        return True

    def _watch(self, now: float) -> None:
        if not self._check_inputs(now):
            return
        odom = self.odometry.value
        if odom is None or self.guard.held:
            return
        verdict = self.standstill.update(now, odom)
        if verdict is Standstill.ASK:
            self._asks += 1
            log.warning(
                "standstill for %.1f s: asking the task manager to move", self.cfg.watchdog.standstill_after
            )
            self.controller.on_standstill(now)
        elif verdict is Standstill.FORCE:
            self._forces += 1
            log.warning(
                "standstill for %.1f s: the watchdog wiggles the base",
                self.cfg.watchdog.standstill_force_after,
            )
            self._wiggle_from = now
        if self.progress.update(now, odom):
            self._no_progress += 1
            log.warning(
                "moving for %.0f s without leaving a %.1f m circle: asking for another plan",
                self.cfg.watchdog.progress_window,
                self.cfg.watchdog.progress_radius,
            )
            if isinstance(self.controller, Replanning):
                self.controller.on_no_progress(now)

    def stages(self) -> list[tuple[str, float, StepFn]]:
        rt = self.cfg.runtime
        return [
            ("sensing", rt.sense_hz, self._sense),
            ("perception", rt.perception_hz, self._perceive),
            ("control", rt.control_hz, self._control),
            ("actuation", rt.actuation_hz, self._actuate),
            ("watchdog", rt.watchdog_hz, self._watch),
        ]

    # -- the run ---------------------------------------------------------

    async def run(self, extra_stages: list[tuple[str, float, StepFn]] | None = None) -> RunResult:
        loop = asyncio.get_running_loop()
        self._end = loop.create_future()
        self._started_at = loop.time()
        await self.guard.io.start()
        self.guard.stop()
        tasks: list[asyncio.Task[None]] = []
        for name, hz, step in [*self.stages(), *(extra_stages or [])]:
            stats = StageStats(name, hz)
            self.stats[name] = stats
            coro = run_at_rate(self._stop_base_on_fault(step), stats, self.cfg.runtime.overrun_log_interval)
            task = loop.create_task(coro, name=f"pico.{name}")
            task.add_done_callback(self._on_stage_done)
            tasks.append(task)
        removers = _install_signal_handlers(loop, self._on_signal)
        try:
            reason, detail = await self._end
        finally:
            self.guard.hold(Hold.RUN_OVER, expected=True)  # zero first, whatever happens next
            for remove in removers:
                remove()
            for task in tasks:
                task.cancel()
            await asyncio.gather(*tasks, return_exceptions=True)
            self.guard.stop()
            await self.guard.io.close()
        log.info("run ended: %s (%s)", reason.value, detail)
        return RunResult(reason, detail, self.stats, self._asks, self._forces, self._no_progress)

    def _stop_base_on_fault(self, step: StepFn) -> StepFn:
        """The step, with the base stopped synchronously if it raises, before any other stage runs."""

        async def finish(pending: Awaitable[None]) -> None:
            try:
                await pending
            except Exception:
                self.guard.hold(Hold.STAGE_FAULT)
                raise

        def guarded(now: float) -> Awaitable[None] | None:
            try:
                result = step(now)
            except Exception:
                self.guard.hold(Hold.STAGE_FAULT)
                raise
            if result is None:  # the usual, synchronous step: no isawaitable on every tick
                return None
            return finish(result) if inspect.isawaitable(result) else None

        return guarded

    def _on_stage_done(self, task: asyncio.Task[None]) -> None:
        if task.cancelled():
            return
        exc = task.exception()
        # The stage loops never return, so a finished stage has raised.
        self.guard.hold(Hold.STAGE_FAULT)
        detail = f"stage {task.get_name()} raised {type(exc).__name__}: {exc}"
        log.error("%s", detail)
        log.debug("traceback of the fault", exc_info=exc)
        self.request_stop(EndReason.FAULT, detail)

    def _on_signal(self, signame: str) -> None:
        self.guard.hold(Hold.SIGNAL, signame)
        self.request_stop(EndReason.SIGNAL, f"{signame} received")


def _install_signal_handlers(
    loop: asyncio.AbstractEventLoop, handler: Callable[[str], Any]
) -> list[Callable[[], Any]]:
    """SIGINT/SIGTERM -> handler, where the loop supports it (main thread, Unix)."""
    removers: list[Callable[[], Any]] = []
    for sig in (signal.SIGINT, signal.SIGTERM):
        try:
            loop.add_signal_handler(sig, handler, sig.name)
        except (NotImplementedError, RuntimeError, ValueError):
            continue
        removers.append(functools.partial(loop.remove_signal_handler, sig))
    return removers
