"""The real PICO as a ``RobotIO``: a Hokuyo on SCIP 2.0 and the base on the base protocol.

Two reconnecting links (``transport.SerialTransport``). The laser is set up
on every (re)connect: QT ends a stream left running, PP gives the geometry,
MD starts continuous scans over AMIN..AMAX. The safety rules live here, at
the boundary, because only here is a fault seen first:

- a laser fault (link lost, a damaged reply, no scan for ``laser_silence``)
  sends zero velocity at once and replaces every command by zero until a
  good scan arrives after the fault; the scan pending at the fault is
  dropped, so no stale scan is ever returned;
- a laser silent for ``laser_restart`` is reopened (a hung sensor);
- the base's firmware stops by itself 200 ms after the last command, so a
  lost base link stops the robot without pico;
- ``ok()`` stays true while a link reconnects: the runtime's stale-sensor
  hold keeps the base at zero and the run resumes when data flows again.
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
from dataclasses import dataclass

from pico.robotio import base_protocol as bp
from pico.robotio import scip
from pico.robotio.base import RobotIO
from pico.robotio.sensor_clock import SensorClock
from pico.robotio.transport import BACKOFF_MAX, BACKOFF_MIN, SerialTransport
from pico.types import LaserScan, Odometry

log = logging.getLogger(__name__)


@dataclass(frozen=True, slots=True)
class LinkTimings:
    laser_silence: float  # [s] no good scan for this long is a laser fault
    laser_restart: float  # [s] no good scan for this long reopens the laser link
    base_silence: float  # [s] no frame from the base for this long marks it silent
    heartbeat_period: float  # [s] between host heartbeats
    check_period: float  # [s] of the link watchdog
    backoff_min: float  # [s] first reconnect retry
    backoff_max: float  # [s] cap of the reconnect backoff


# A UTM-30LX scans every 25 ms: 60 ms is two missed scans, and with the 10 ms
# check the base gets zero within 70 ms of the last scan, inside the 100 ms
# the issue allows. The base reports odometry at 50 Hz (20 ms).
ROBOT_TIMINGS = LinkTimings(
    laser_silence=0.06,
    laser_restart=0.5,
    base_silence=0.1,
    heartbeat_period=0.1,
    check_period=0.01,
    backoff_min=BACKOFF_MIN,
    backoff_max=BACKOFF_MAX,
)


class SerialRobotIO(RobotIO):
    def __init__(
        self, laser_url: str, base_url: str, miss: float, timings: LinkTimings = ROBOT_TIMINGS
    ) -> None:
        """``miss`` is what a beam without a return reads (0, inf or NaN, as the simulator's)."""
        self._miss = miss
        self._t = timings
        self.laser = SerialTransport(
            "laser", laser_url, self._on_laser_bytes, self._on_laser_link,
            backoff_min=timings.backoff_min, backoff_max=timings.backoff_max,
        )  # fmt: skip
        self.base = SerialTransport(
            "base", base_url, self._on_base_bytes, self._on_base_link,
            backoff_min=timings.backoff_min, backoff_max=timings.backoff_max,
        )  # fmt: skip
        self.scip = scip.ScipStreamDecoder()
        self.frames = bp.FrameDecoder()
        self._laser_clock = SensorClock(bits=24)
        self._base_clock = SensorClock(bits=32)
        self._params: scip.SensorParams | None = None
        self._scan: LaserScan | None = None
        self._odom: Odometry | None = None
        self._laser_fault: str | None = "laser not yet connected"
        self._last_scan_at = 0.0
        self._last_base_at = 0.0
        self._seq = 0
        self._closed = False
        self._watch: asyncio.Task[None] | None = None
        self.laser_faults = 0
        self.fault_since = 0.0  # loop time the current (or last) laser fault was seen
        self.zero_overrides = 0
        self.last_base_error: bp.ErrorReport | None = None
        self.last_command: tuple[int, float, float, float, float] | None = None  # seq, t, vx, vy, va
        self.last_ack: tuple[int, float] | None = None  # ack_seq, arrival

    # --- RobotIO -----------------------------------------------------------

    async def start(self) -> None:
        loop = asyncio.get_running_loop()
        self._last_scan_at = self._last_base_at = loop.time()
        await self.laser.start()
        await self.base.start()
        self._watch = loop.create_task(self._watchdog(), name="serial-watchdog")

    async def close(self) -> None:
        self._closed = True
        if self._watch is not None:
            self._watch.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._watch
        self._send_velocity(0.0, 0.0, 0.0)
        await asyncio.gather(self.laser.close(), self.base.close())

    def read_laser(self) -> LaserScan | None:
        scan, self._scan = self._scan, None
        return None if self._laser_fault else scan

    def read_odometry(self) -> Odometry | None:
        odom, self._odom = self._odom, None
        # Judged by when it was measured (the base's clock), not when it was
        # read: a frame that sat in a buffer during a loss is as stale as it looks.
        if odom is None or not self.base.up:
            return None
        return odom if asyncio.get_running_loop().time() - odom.timestamp <= self._t.base_silence else None

    def send_base_reference(self, vx: float, vy: float, va: float) -> None:
        if self._laser_fault is not None and (vx, vy, va) != (0.0, 0.0, 0.0):
            self.zero_overrides += 1
            vx = vy = va = 0.0
        self._send_velocity(vx, vy, va)

    def send_open_door_request(self) -> None:
        self.base.write(bp.encode(bp.OpenDoor(self._next_seq())))

    def ok(self) -> bool:
        return not self._closed

    def status(self) -> str:
        return "; ".join(self.link_report())

    def link_report(self) -> list[str]:
        """One line per link for the log: state, decode drops, the last fault."""
        laser = "up" if self.laser.up else f"down ({self.laser.last_error})"
        base = "up" if self.base.up else f"down ({self.base.last_error})"
        lines = [
            f"laser {laser}, {self.scip.stats.messages} replies, dropped {self.scip.stats.dropped}",
            f"base {base}, {self.frames.stats.messages} frames, dropped {self.frames.stats.dropped}, "
            f"{self.frames.lost} lost",
        ]
        if self._laser_fault:
            lines.append(f"laser fault: {self._laser_fault}")
        if self.last_base_error is not None:
            lines.append(f"base error: {self.last_base_error.meaning} ({self.last_base_error.text})")
        return lines

    def linked(self) -> bool:
        """Both links up and the laser delivering scans."""
        return self.laser.up and self.base.up and self._laser_fault is None

    # --- the laser -----------------------------------------------------------

    def _fault(self, reason: str) -> None:
        """Stop now, forget the pending scan; commands stay zero until a good scan arrives."""
        self._scan = None
        if self._laser_fault is None:
            self.laser_faults += 1
            with contextlib.suppress(RuntimeError):  # no running loop during teardown
                self.fault_since = asyncio.get_running_loop().time()
            log.warning("laser fault: %s", reason)
        self._laser_fault = reason
        self._send_velocity(0.0, 0.0, 0.0)

    def _on_laser_link(self, up: bool, text: str) -> None:
        log.info("%s", text)
        self.scip.reset()
        self._params = None
        self._laser_clock.reset()
        if up:
            self._last_scan_at = asyncio.get_running_loop().time()
            self.laser.write(scip.cmd_qt() + scip.cmd_pp())
        else:
            self._fault(text)

    def _on_laser_bytes(self, data: bytes) -> None:
        now = asyncio.get_running_loop().time()
        errors = self.scip.stats.errors
        messages = self.scip.feed(data)
        if self.scip.stats.errors > errors:
            self._fault(f"damaged reply: {self.scip.last_error}")
        for msg in messages:
            if isinstance(msg, scip.ScipScan):
                self._on_scan(msg, now)
            elif msg.command == "PP" and msg.ok:
                self._params = scip.SensorParams.from_reply(msg)
                if self._params is None:
                    self._fault("PP reply without a usable geometry")
                else:
                    self.laser.write(scip.cmd_md(self._params.amin, self._params.amax))
            elif msg.command in ("MD", "MS") and not msg.ok:
                self._fault(f"laser refused MD: {msg.meaning}")

    def _on_scan(self, msg: scip.ScipScan, now: float) -> None:
        if self._params is None:
            return  # a stream left running from before PP: its geometry is unknown
        stamp = self._laser_clock.stamp(msg.timestamp_ms, now)
        self._scan = scip.to_laser_scan(msg, self._params, self._miss, stamp)
        self._last_scan_at = now
        if self._laser_fault is not None:
            log.info("laser back after: %s", self._laser_fault)
            self._laser_fault = None

    # --- the base ------------------------------------------------------------

    def _next_seq(self) -> int:
        self._seq = (self._seq + 1) & 0xFF
        return self._seq

    def _send_velocity(self, vx: float, vy: float, va: float) -> None:
        seq = self._next_seq()
        if self.base.write(bp.encode(bp.Velocity(seq, vx, vy, va))):
            with contextlib.suppress(RuntimeError):  # no running loop during teardown
                self.last_command = (seq, asyncio.get_running_loop().time(), vx, vy, va)

    def _on_base_link(self, up: bool, text: str) -> None:
        log.info("%s", text)
        self.frames.reset()
        self._base_clock.reset()
        self._odom = None
        if up:
            self._last_base_at = asyncio.get_running_loop().time()
            self._send_velocity(0.0, 0.0, 0.0)

    def _on_base_bytes(self, data: bytes) -> None:
        now = asyncio.get_running_loop().time()
        for msg in self.frames.feed(data):
            self._last_base_at = now
            if isinstance(msg, bp.OdometryReport):
                stamp = self._base_clock.stamp(msg.time_ms, now)
                self._odom = Odometry(msg.x, msg.y, msg.a, stamp)
                self.last_ack = (msg.ack_seq, now)
            elif isinstance(msg, bp.ErrorReport):
                self.last_base_error = msg
                log.warning("base error: %s (%s)", msg.meaning, msg.text)

    # --- the watchdog ----------------------------------------------------------

    async def _watchdog(self) -> None:
        loop = asyncio.get_running_loop()
        next_heartbeat = loop.time()
        while True:
            await asyncio.sleep(self._t.check_period)
            now = loop.time()
            silent = now - self._last_scan_at
            if silent > self._t.laser_silence and self._laser_fault is None:
                self._fault(f"no scan for {silent * 1000:.0f} ms")
            if silent > self._t.laser_restart and self.laser.up:
                self._last_scan_at = now
                self.laser.restart(f"no scan for {silent:.2f} s")
            if now - self._last_base_at > self._t.base_silence:
                self._odom = None
            if now >= next_heartbeat:
                next_heartbeat = now + self._t.heartbeat_period
                self.base.write(bp.encode(bp.Heartbeat(self._next_seq(), int(now * 1000), from_base=False)))
