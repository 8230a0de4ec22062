"""The base's side of the base protocol: what its firmware must do, without IO or clock.

A test double and ``serve-sim`` wrap this in a transport and call ``feed``
with received bytes and ``step`` at the odometry rate, passing the time in
milliseconds. It is also the executable form of the firmware contract in
docs/protocol.md: integrate the commanded velocity, echo the sequence number
of the command in force, and stop by itself when commands stop for 200 ms.
"""

from __future__ import annotations

import math

from pico.robotio import base_protocol as bp

COMMAND_TIMEOUT_MS = 200  # [ms] the contract: no velocity command for this long -> stop


class BaseDevice:
    def __init__(self) -> None:
        self.decoder = bp.FrameDecoder()
        self.x = self.y = self.a = 0.0
        self.command = (0.0, 0.0, 0.0)
        self.ack_seq = 0
        self.last_command_ms: int | None = None
        self.timed_out = False
        self.door_requests = 0
        self.heartbeats = 0
        self._seq = 0
        self._last_step_ms: int | None = None

    def _next_seq(self) -> int:
        self._seq = (self._seq + 1) & 0xFF
        return self._seq

    def feed(self, data: bytes, now_ms: int) -> bytes:
        """Apply received frames; the replies (error reports for bad frames) out."""
        errors_before = self.decoder.stats.errors
        for msg in self.decoder.feed(data):
            if isinstance(msg, bp.Velocity):
                finite = all(math.isfinite(v) for v in (msg.vx, msg.vy, msg.va))
                self.command = (msg.vx, msg.vy, msg.va) if finite else (0.0, 0.0, 0.0)
                self.ack_seq = msg.seq
                self.last_command_ms = now_ms
                self.timed_out = False
            elif isinstance(msg, bp.OpenDoor):
                self.door_requests += 1
            elif isinstance(msg, bp.Heartbeat):
                self.heartbeats += 1
        if self.decoder.stats.errors > errors_before:
            return bp.encode(bp.ErrorReport(self._next_seq(), bp.E_BAD_FRAME, self.decoder.last_error))
        return b""

    def enforce_timeout(self, now_ms: int) -> bytes:
        """Stop when no velocity command came for 200 ms; the error report out (once)."""
        silent = self.last_command_ms is None or now_ms - self.last_command_ms >= COMMAND_TIMEOUT_MS
        if silent and self.command != (0.0, 0.0, 0.0):
            self.command = (0.0, 0.0, 0.0)
            self.timed_out = True
            return bp.encode(bp.ErrorReport(self._next_seq(), bp.E_COMMAND_TIMEOUT, "no command for 200 ms"))
        return b""

    def odometry_frame(self, x: float, y: float, a: float, now_ms: int) -> bytes:
        """An odometry report of a pose measured elsewhere (``serve-sim``'s wheel model)."""
        return bp.encode(bp.OdometryReport(self._next_seq(), x, y, a, now_ms, self.ack_seq))

    def step(self, now_ms: int) -> bytes:
        """Advance to ``now_ms``: enforce the timeout, integrate, report odometry."""
        out = self.enforce_timeout(now_ms)
        if self._last_step_ms is not None:
            dt = max(now_ms - self._last_step_ms, 0) / 1000.0
            vx, vy, va = self.command
            c, s = math.cos(self.a), math.sin(self.a)
            self.x += (c * vx - s * vy) * dt
            self.y += (s * vx + c * vy) * dt
            self.a = math.remainder(self.a + va * dt, 2.0 * math.pi)
        self._last_step_ms = now_ms
        return out + self.odometry_frame(self.x, self.y, self.a, now_ms)
