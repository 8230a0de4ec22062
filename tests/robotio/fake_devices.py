"""Test doubles that speak the real protocols over a real pty or TCP socket on 127.0.0.1.

``FakeHokuyo`` wraps ``ScipDevice`` and streams a scan every 25 ms, as a
UTM-30LX; ``FakeBase`` wraps ``BaseDevice`` and reports odometry at 50 Hz.
Both sit on a ``Wire`` that can be unplugged and plugged in again: a pty
reached through a symlink (as a udev name like /dev/hokuyo) that is pointed
at a fresh pty on replug, or a TCP server that is closed and reopened on the
same port. Faults are injected by the test through a few attributes.
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import tty
from collections.abc import Callable
from pathlib import Path

import numpy as np

from pico.robotio import base_protocol as bp
from pico.robotio.base_device import BaseDevice
from pico.robotio.scip_device import ScipDevice

SCAN_PERIOD = 0.025  # [s] UTM-30LX
ODOMETRY_PERIOD = 0.02  # [s] 50 Hz


class Wire:
    """The device's end of a link; ``on_receive`` gets what the host wrote."""

    url: str
    on_receive: Callable[[bytes], None]
    chunk: int | None = None  # slow device: write in pieces of this many bytes ...
    chunk_delay = 0.0  # ... with this pause between them

    async def plug(self) -> None:
        raise NotImplementedError

    async def unplug(self) -> None:
        raise NotImplementedError

    def connected(self) -> bool:
        raise NotImplementedError

    def _write_now(self, data: bytes) -> int:
        raise NotImplementedError

    async def send(self, data: bytes) -> None:
        step = self.chunk or len(data)
        for i in range(0, len(data), step):
            piece = data[i : i + step]
            deadline = asyncio.get_running_loop().time() + 0.05
            while piece and self.connected():
                n = self._write_now(piece)
                piece = piece[n:]
                if piece:
                    if asyncio.get_running_loop().time() > deadline:
                        return  # the host is not reading: drop, as a device's buffer would
                    await asyncio.sleep(0.001)
            if self.chunk_delay:
                await asyncio.sleep(self.chunk_delay)


class PtyWire(Wire):
    def __init__(self, link: Path) -> None:
        self.link = link
        self.url = str(link)
        self._master: int | None = None
        self._slave: int | None = None

    async def plug(self) -> None:
        master, slave = os.openpty()
        tty.setraw(slave)
        os.set_blocking(master, False)
        # Holding the slave open keeps the master from seeing a hang-up (and
        # its reader from spinning) while the host has the device closed.
        self._master, self._slave = master, slave
        tmp = self.link.with_suffix(".new")
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        tmp.symlink_to(os.ttyname(slave))
        tmp.replace(self.link)
        asyncio.get_running_loop().add_reader(master, self._readable)

    def _readable(self) -> None:
        try:
            data = os.read(self._master, 4096) if self._master is not None else b""
        except OSError:
            return
        if data:
            self.on_receive(data)

    async def unplug(self) -> None:
        if self._master is not None:
            asyncio.get_running_loop().remove_reader(self._master)
            os.close(self._master)
        if self._slave is not None:
            os.close(self._slave)
        self._master = self._slave = None

    def connected(self) -> bool:
        return self._master is not None

    def _write_now(self, data: bytes) -> int:
        assert self._master is not None
        try:
            return os.write(self._master, data)
        except BlockingIOError:
            return 0


class TcpWire(Wire):
    def __init__(self) -> None:
        self.port = 0
        self.url = ""
        self._server: asyncio.Server | None = None
        self._writer: asyncio.StreamWriter | None = None

    async def plug(self) -> None:
        self._server = await asyncio.start_server(self._client, "127.0.0.1", self.port, reuse_address=True)
        self.port = self._server.sockets[0].getsockname()[1]
        self.url = f"socket://127.0.0.1:{self.port}"

    async def _client(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        if self._writer is not None:
            self._writer.close()
        self._writer = writer
        with contextlib.suppress(ConnectionError):
            while data := await reader.read(4096):
                self.on_receive(data)
        if self._writer is writer:
            self._writer = None

    async def unplug(self) -> None:
        if self._server is not None:
            self._server.close()
        if self._writer is not None:
            self._writer.close()
            self._writer = None
        if self._server is not None:
            await self._server.wait_closed()
            self._server = None

    def connected(self) -> bool:
        return self._writer is not None and not self._writer.is_closing()

    def _write_now(self, data: bytes) -> int:
        assert self._writer is not None
        self._writer.write(data)
        return len(data)


class FakeHokuyo:
    def __init__(self, wire: Wire) -> None:
        self.wire = wire
        self.device = ScipDevice()
        self.ranges = np.full(1081, 2000)
        self.silent = False  # stops streaming (the sensor hangs)
        self.mangle: Callable[[bytes], bytes] | None = None  # applied to the next scan only
        # Loop time each scan was taken, by scan number; the number is written
        # into beam 0 (1000 + k mm) so that a test can tell which scan it read.
        self.taken: list[float] = []
        self._t0 = 0.0
        wire.on_receive = self._on_receive

    def _on_receive(self, data: bytes) -> None:
        reply = self.device.feed(data)
        if reply:
            asyncio.get_running_loop().create_task(self.wire.send(reply))

    async def run(self) -> None:
        loop = asyncio.get_running_loop()
        self._t0 = loop.time()
        k = 0
        while True:
            k += 1
            await asyncio.sleep(max(self._t0 + k * SCAN_PERIOD - loop.time(), 0.0))
            if self.silent or not self.wire.connected() or self.device.stream is None:
                continue
            taken = loop.time()
            self.ranges[0] = 1000 + len(self.taken)
            self.taken.append(taken)
            wire = self.device.scan(self.ranges, int((taken - self._t0) * 1000) + 5_000)
            if self.mangle is not None:
                wire, self.mangle = self.mangle(wire), None
            await self.wire.send(wire)

    def taken_at(self, scan_ranges_0: float) -> float:
        """When the scan whose beam 0 reads this (m) was taken."""
        return self.taken[round(scan_ranges_0 * 1000) - 1000]


class FakeBase:
    def __init__(self, wire: Wire) -> None:
        self.wire = wire
        self.device = BaseDevice()
        self.received: list[tuple[float, bp.Message]] = []  # arrival loop time, message
        self._decoder = bp.FrameDecoder()
        wire.on_receive = self._on_receive

    def _now_ms(self) -> int:
        return int(asyncio.get_running_loop().time() * 1000)

    def _on_receive(self, data: bytes) -> None:
        now = asyncio.get_running_loop().time()
        self.received += [(now, m) for m in self._decoder.feed(data)]
        reply = self.device.feed(data, self._now_ms())
        odom = self.device.step(self._now_ms())  # echo at once: the round trip is measured on this
        asyncio.get_running_loop().create_task(self.wire.send(reply + odom))

    async def run(self) -> None:
        while True:
            await asyncio.sleep(ODOMETRY_PERIOD)
            # The firmware runs (and enforces its timeout) whether or not it is plugged in.
            report = self.device.step(self._now_ms())
            if self.wire.connected():
                await self.wire.send(report)

    def velocities(self, since: float = 0.0) -> list[tuple[float, bp.Velocity]]:
        return [(t, m) for t, m in self.received if isinstance(m, bp.Velocity) and t >= since]
