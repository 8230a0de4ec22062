"""``serve-sim``'s device ends: a pty or a TCP port on 127.0.0.1, and the link faults it can inject.

Endpoint syntax (``--laser``/``--base`` of ``pico serve-sim``):

- ``pty`` makes a pseudo-terminal and prints its path (``/dev/pts/N``);
  ``pty:LINK`` also makes the symlink LINK to it, a stable name like a udev rule's;
- ``tcp:PORT`` listens on 127.0.0.1:PORT, ``tcp:0`` on a free port; it prints
  the URL to give pico (``socket://127.0.0.1:P``). One client at a time: a
  new connection replaces the old one, as a replugged cable does.

Fault syntax (``--fault``, repeatable), times in seconds of simulated time:
``DEVICE-KIND@T`` or ``DEVICE-KIND@T:D`` with DEVICE ``laser`` or ``base`` and KIND
``garbage`` (256 random bytes into the stream at T), ``silent`` (nothing sent
for D s) or ``unplug`` (on TCP the connection is dropped and refused for D s;
a pty cannot be unplugged from this side, so there it is ``silent``).
"""

from __future__ import annotations

import asyncio
import contextlib
import os
import re
import tty
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from pico.errors import UserError

READ_CHUNK = 4096
_FAULT = re.compile(r"^(laser|base)-(garbage|silent|unplug)@(\d+(?:\.\d*)?)(?::(\d+(?:\.\d*)?))?$")


@dataclass(frozen=True, slots=True)
class Fault:
    device: str  # "laser" or "base"
    kind: str  # "garbage", "silent" or "unplug"
    at: float  # [s] simulated time
    duration: float  # [s] 0 for garbage

    @staticmethod
    def parse(text: str) -> Fault:
        m = _FAULT.match(text)
        if m is None:
            raise UserError(
                "expected DEVICE-KIND@T[:D], DEVICE laser|base, KIND garbage|silent|unplug "
                "(e.g. laser-garbage@20, base-unplug@30:2)",
                source=f"--fault {text}",
            )
        device, kind, at, duration = m.groups()
        if kind != "garbage" and duration is None:
            raise UserError(f"{kind} needs a duration: {device}-{kind}@{at}:D", source=f"--fault {text}")
        return Fault(device, kind, float(at), float(duration or 0.0))


class Endpoint:
    """One device's end of a link: bytes in to ``on_data``, ``write`` out; ``up`` while a client is there."""

    def __init__(self, name: str, on_data: Callable[[bytes], None]) -> None:
        self.name = name
        self.on_data = on_data
        self.address = ""
        self.clients = 0  # connections seen, for the log and the end of a run

    @property
    def up(self) -> bool:
        raise NotImplementedError

    async def start(self) -> str:
        raise NotImplementedError

    def write(self, data: bytes) -> None:
        raise NotImplementedError

    async def unplug(self, seconds: float) -> None:
        """Drop the client and refuse one for ``seconds`` (a pty only goes quiet: the owner stops sending)."""

    def close(self) -> None:
        raise NotImplementedError


class PtyEndpoint(Endpoint):
    def __init__(self, name: str, on_data: Callable[[bytes], None], link: Path | None) -> None:
        super().__init__(name, on_data)
        self._link = link
        self._master = self._slave = -1

    @property
    def up(self) -> bool:
        return self._master >= 0

    async def start(self) -> str:
        self._master, self._slave = os.openpty()
        # Raw at once, before pico opens it: no echo, no line editing of binary frames.
        tty.setraw(self._slave)
        os.set_blocking(self._master, False)
        # Holding the slave open keeps the master readable without EIO
        # while pico closes and reopens the port (its device check, a reconnect).
        self.address = os.ttyname(self._slave)
        if self._link is not None:
            with contextlib.suppress(FileNotFoundError):
                self._link.unlink()
            self._link.symlink_to(self.address)
            self.address = str(self._link)
        asyncio.get_running_loop().add_reader(self._master, self._readable)
        self.clients = 1
        return self.address

    def _readable(self) -> None:
        try:
            data = os.read(self._master, READ_CHUNK)
        except (BlockingIOError, OSError):
            return
        if data:
            self.on_data(data)

    def write(self, data: bytes) -> None:
        if self._master < 0:
            return
        with contextlib.suppress(BlockingIOError, OSError):
            # A full buffer means pico is not reading: the device, like a
            # Hokuyo, drops what does not fit rather than wait.
            os.write(self._master, data)

    def close(self) -> None:
        if self._master >= 0:
            asyncio.get_running_loop().remove_reader(self._master)
            os.close(self._master)
            os.close(self._slave)
            self._master = self._slave = -1
        if self._link is not None:
            with contextlib.suppress(FileNotFoundError):
                self._link.unlink()


class TcpEndpoint(Endpoint):
    def __init__(self, name: str, on_data: Callable[[bytes], None], port: int) -> None:
        super().__init__(name, on_data)
        self._port = port
        self._server: asyncio.Server | None = None
        self._writer: asyncio.StreamWriter | None = None
        self._refuse_until = 0.0

    @property
    def up(self) -> bool:
        return self._writer is not None

    async def start(self) -> str:
        self._server = await asyncio.start_server(self._client, "127.0.0.1", self._port)
        port = self._server.sockets[0].getsockname()[1]
        self.address = f"socket://127.0.0.1:{port}"
        return self.address

    async def _client(self, reader: asyncio.StreamReader, writer: asyncio.StreamWriter) -> None:
        if asyncio.get_running_loop().time() < self._refuse_until:
            writer.close()
            return
        if self._writer is not None:
            self._writer.close()  # a new connection replaces the old, as a replugged cable
        self._writer = writer
        self.clients += 1
        try:
            while data := await reader.read(READ_CHUNK):
                self.on_data(data)
        except (ConnectionError, OSError):
            pass
        finally:
            if self._writer is writer:
                self._writer = None
            writer.close()

    def write(self, data: bytes) -> None:
        writer = self._writer
        if writer is None or writer.is_closing():
            return
        if writer.transport.get_write_buffer_size() > 1 << 16:
            return  # pico is not reading: drop, as a device does, rather than queue stale data
        writer.write(data)

    async def unplug(self, seconds: float) -> None:
        self._refuse_until = asyncio.get_running_loop().time() + seconds
        if self._writer is not None:
            self._writer.close()
            self._writer = None

    def close(self) -> None:
        if self._writer is not None:
            self._writer.close()
        if self._server is not None:
            self._server.close()


def endpoint(spec: str, name: str, on_data: Callable[[bytes], None]) -> Endpoint:
    """``pty``, ``pty:LINK``, ``tcp:PORT`` (``tcp:0`` a free port)."""
    if spec == "pty":
        return PtyEndpoint(name, on_data, None)
    if spec.startswith("pty:") and len(spec) > 4:
        return PtyEndpoint(name, on_data, Path(spec[4:]))
    m = re.match(r"^tcp:(\d{1,5})$", spec)
    if m and int(m.group(1)) < 65536:
        return TcpEndpoint(name, on_data, int(m.group(1)))
    raise UserError("expected pty, pty:LINK or tcp:PORT (tcp:0 picks a free port)", source=f"--{name} {spec}")
