"""The recorder: taps on the runtime's channels, and one slow stage that writes what they caught.

Cost is what matters here (recording may slow the loop by 10% at most, and
one more 50 Hz stage alone would cost about that), so the work is split:

- while the run goes on, taps (``telemetry.tap``) queue every scan,
  odometry sample, percept and intent as it is published, with what belongs
  to that instant (the command in force, the true pose and the estimate at
  an odometry sample, the task manager's state at an intent): a list append
  each;
- every ``record_period`` (``live_period`` when a live view is served) the
  recorder's stage turns the queue into Foxglove messages and hands them to
  foxglove-sdk, which encodes them and compresses MCAP chunks on zstd's own
  threads. A channel nobody listens to costs one ``has_sinks()`` call.

The recorder only reads, so a run with it takes exactly the decisions it
takes without it. Times in the recording are seconds since the start of the
mission (``base`` plus loop time since the attempt began), so attempts
follow one another on one timeline.
"""

from __future__ import annotations

import asyncio
import logging
import math
from typing import Any, Protocol, TypeVar

from pico.maze import World
from pico.runtime.channel import Sample
from pico.runtime.rate import StepFn
from pico.runtime.runner import Runtime
from pico.telemetry import encode, probe
from pico.telemetry import topics as t
from pico.telemetry.config import TelemetryConfig
from pico.telemetry.sink import FoxgloveSink
from pico.telemetry.tap import Tap
from pico.types import Odometry, Pose2D, Twist

log = logging.getLogger("pico.telemetry")

T = TypeVar("T")

IDENTITY = Pose2D()


class TruthSource(Protocol):
    """What a simulated run adds: the world and where the robot really is (sim.Simulation)."""

    @property
    def world(self) -> World: ...

    @property
    def true_pose(self) -> Pose2D: ...


class LogBuffer(logging.Handler):
    """Queues log records with the loop time they were raised at, for the recorder's next tick."""

    def __init__(self, level: int = logging.INFO) -> None:
        super().__init__(level)
        self.records: list[tuple[logging.LogRecord, float | None]] = []

    def emit(self, record: logging.LogRecord) -> None:
        try:
            now: float | None = asyncio.get_running_loop().time()
        except RuntimeError:  # raised outside the loop (another thread, or after the run)
            now = None
        self.records.append((record, now))

    def take(self) -> list[tuple[logging.LogRecord, float | None]]:
        out, self.records = self.records, []
        return out


class _Every:
    """Lets one time through per ``period``-long slot of the timeline (all of them for period 0).

    Slots rather than "period since the last one": samples that come every
    1/30 s then pass every third, not every fourth when the sum rounds low.
    """

    __slots__ = ("_last", "period")

    def __init__(self, period: float) -> None:
        self.period = period
        self._last = -math.inf

    def due(self, stamp: float) -> bool:
        if self.period <= 0.0:
            return True
        slot = math.floor(stamp / self.period + 1e-6)
        if slot <= self._last:
            return False
        self._last = slot
        return True


def _drain(queue: list[T]) -> list[T]:
    """Everything queued, leaving the list (which a tap appends to) empty."""
    out = queue.copy()
    queue.clear()
    return out


class Recorder:
    """Writes one attempt (one Runtime) to a FoxgloveSink; create it before the run starts."""

    def __init__(
        self,
        runtime: Runtime[Any],
        sink: FoxgloveSink,
        logs: LogBuffer,
        cfg: TelemetryConfig,
        *,
        truth: TruthSource | None = None,
        base: float = 0.0,
        footprint: tuple[float, float] = (0.2, 0.4),
    ) -> None:
        self.runtime = runtime
        self.sink = sink
        self.logs = logs
        self.cfg = cfg
        self.truth = truth
        self.base = base
        self.footprint = footprint
        self.origin: float | None = None  # loop time of the first tick: the attempt's t = 0
        self.last_time = base
        self._scans: list[Sample[Any]] = []
        # each with the command in force, the true pose and the estimate at that instant
        self._odometry: list[tuple[Sample[Odometry], Twist, Pose2D | None, Pose2D | None]] = []
        self._percepts: list[Sample[Any]] = []
        self._intents: list[tuple[Sample[Any], str | None]] = []
        self._pose_due, self._percept_due = _Every(cfg.pose_period), _Every(cfg.percept_period)
        self._map_due = _Every(cfg.map_period)
        self._intent_value: object = None
        self._command: Twist | None = None
        self._state: str | None = None
        self._plan_id: int | None = None
        self._last_grid: probe.GridView | None = None
        self._door_states: tuple[str, ...] | None = None
        runtime.scans = Tap(runtime.scans, self._scans.append)
        runtime.odometry = Tap(runtime.odometry, self._on_odometry)
        runtime.percepts = Tap(runtime.percepts, self._percepts.append)
        runtime.intents = Tap(runtime.intents, self._on_intent)

    # -- the taps: called inside the runtime's stages, so they only queue --

    def _on_odometry(self, sample: Sample[Odometry]) -> None:
        truth = None if self.truth is None else self.truth.true_pose
        estimate = probe.pose_estimate(self.runtime.controller)
        self._odometry.append((sample, self.runtime.guard.last_sent, truth, estimate))

    def _on_intent(self, sample: Sample[Any]) -> None:
        # The task manager's state changes only when it decides: look at it right after.
        self._intents.append((sample, probe.state(self.runtime.controller)))

    # -- the stage ------------------------------------------------------------

    def stage(self, hz: float) -> tuple[str, float, StepFn]:
        return ("telemetry", hz, self.tick)

    def stamp(self, loop_time: float) -> float:
        """Loop time -> mission time (what the recording shows)."""
        origin = self.origin if self.origin is not None else loop_time
        return self.base + (loop_time - origin)

    def tick(self, now: float) -> None:
        if self.origin is None:
            self.origin = now
            self._send_latched(now)
        elif self.sink.take_resend():
            self._send_latched(now)
        self.last_time = self.stamp(now)
        self._write_odometry()
        self._write_scans()
        self._write_percepts()
        self._write_intents()
        self._write_controller(now)
        self._write_world(now)
        self.flush_logs()

    def flush(self) -> None:
        """Write what the taps queued after the last tick (call it once the run has ended)."""
        if self.origin is None:
            return
        self._write_odometry()
        self._write_scans()
        self._write_percepts()
        self._write_intents()
        self.flush_logs()

    def flush_logs(self) -> None:
        records = self.logs.take()
        if not records or not self.sink.log.has_sinks():
            return
        for record, at in records:
            stamp = self.stamp(at) if at is not None and self.origin is not None else self.last_time
            self.sink.log.log(encode.log_entry(record, stamp), log_time=encode.nanoseconds(stamp))

    def _send_latched(self, now: float) -> None:
        """What is sent once: the footprint, the fixed world -> map transform, the last map."""
        stamp, sink = self.stamp(now), self.sink
        ns = encode.nanoseconds(stamp)
        self._door_states = None  # the world scene goes out again on this tick
        if sink.robot.has_sinks():
            sink.robot.log(encode.robot_scene(self.footprint, stamp, self.truth is not None), log_time=ns)
        if self.truth is not None and sink.tf.has_sinks():
            sink.tf.log(encode.transforms([(t.WORLD, t.MAP, self.truth.world.start)], stamp), log_time=ns)
        if self._last_grid is not None and sink.map.has_sinks():
            sink.map.log(encode.occupancy_grid(self._last_grid, stamp), log_time=ns)

    def _write_scans(self) -> None:
        scans = _drain(self._scans)
        if not self.sink.scan.has_sinks():
            return
        for sample in scans:
            stamp = self.stamp(sample.stamp)
            self.sink.scan.log(encode.laser_scan(sample.value, stamp), log_time=encode.nanoseconds(stamp))

    def _write_odometry(self) -> None:
        """Every odometry sample moves the frames; the pose topics follow at pose_period."""
        queued = _drain(self._odometry)
        sink = self.sink
        tf, estimate_ch, truth_ch = (
            sink.tf.has_sinks(),
            sink.pose_estimate.has_sinks(),
            sink.pose_truth.has_sinks(),
        )
        for sample, command, truth, estimate in queued:
            stamp = self.stamp(sample.stamp)
            self.last_time = max(self.last_time, stamp)
            ns = encode.nanoseconds(stamp)
            reading: Odometry = sample.value
            odom = Pose2D(reading.x, reading.y, reading.a)
            believed = odom if estimate is None else estimate
            if tf:
                # map -> odom is what the estimate corrects; without an estimator it is the identity.
                correction = IDENTITY if estimate is None else estimate.compose(odom.inverse())
                frames = [(t.ODOM, t.BASE, odom), (t.MAP, t.ODOM, correction)]
                if truth is not None:
                    frames.append((t.WORLD, t.TRUTH, truth))
                sink.tf.log(encode.transforms(frames, stamp), log_time=ns)
            if command != self._command:
                self._command = command
                if sink.command.has_sinks():
                    sink.command.log({"vx": command.vx, "vy": command.vy, "va": command.va}, log_time=ns)
            if not self._pose_due.due(stamp):
                continue
            if estimate_ch:
                sink.pose_estimate.log(encode.poses_in_frame(t.MAP, [believed], stamp), log_time=ns)
            if truth is not None and truth_ch:
                sink.pose_truth.log(encode.poses_in_frame(t.WORLD, [truth], stamp), log_time=ns)

    def _write_percepts(self) -> None:
        percepts = _drain(self._percepts)
        if not self.sink.perception.has_sinks():
            return
        for sample in percepts:
            stamp = self.stamp(sample.stamp)
            if not self._percept_due.due(stamp):
                continue
            scene = encode.percept_scene(sample.value, stamp)
            self.sink.perception.log(scene, log_time=encode.nanoseconds(stamp))

    def _write_intents(self) -> None:
        intents = _drain(self._intents)
        sink = self.sink
        for sample, state in intents:
            ns = encode.nanoseconds(self.stamp(sample.stamp))
            if sample.value != self._intent_value:
                self._intent_value = sample.value
                if sink.intent.has_sinks():
                    sink.intent.log(encode.json_record(sample.value), log_time=ns)
            if state is not None and state != self._state:
                self._state = state
                if sink.state.has_sinks():
                    sink.state.log({"state": state}, log_time=ns)

    def _write_controller(self, now: float) -> None:
        """What changes slowly: the planned path and the map, looked at once per tick."""
        controller, sink = self.runtime.controller, self.sink
        stamp = self.stamp(now)
        ns = encode.nanoseconds(stamp)
        plan = probe.planned_path(controller)
        if plan is not None and id(plan[0]) != self._plan_id:
            self._plan_id = id(plan[0])
            if sink.plan.has_sinks():
                sink.plan.log(encode.poses_in_frame(t.MAP, plan[1], stamp), log_time=ns)
        # Looked at only when due: reading a grid's probabilities costs a pass over every cell.
        grid = probe.occupancy(controller) if self._map_due.due(stamp) else None
        if grid is not None:
            self._last_grid = grid
            if sink.map.has_sinks():
                sink.map.log(encode.occupancy_grid(grid, stamp), log_time=ns)

    def _write_world(self, now: float) -> None:
        """The maze, sent again whenever a simulated door changes state (an open one is not drawn)."""
        if self.truth is None:
            return
        states = getattr(getattr(self.truth, "doors", None), "states", None)
        labels = tuple(probe.label(s) for s in states) if isinstance(states, (list, tuple)) else ()
        if labels == self._door_states:
            return
        self._door_states = labels
        if self.sink.world.has_sinks():
            stamp = self.stamp(now)
            opened = frozenset(i for i, label in enumerate(labels) if label == "open")
            scene = encode.world_scene(self.truth.world, stamp, opened)
            self.sink.world.log(scene, log_time=encode.nanoseconds(stamp))
