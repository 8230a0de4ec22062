"""One serial link on the asyncio loop: pyserial with ``timeout=0`` and ``loop.add_reader``.

pyserial opens the link (device path or URL, termios raw mode, baud rate);
the bytes then move with ``os.read``/``os.write`` on its non-blocking file
descriptor, because pyserial's own ``write`` with ``write_timeout=0`` retries
EAGAIN in a busy loop, which would freeze the event loop when the peer stops
reading. Both a tty and a ``socket://`` link give such a descriptor.

The link is named by a device path (``/dev/ttyACM0``) or any pyserial URL
(``socket://127.0.0.1:10940``). It keeps itself open: when it is lost (the
device unplugged, the peer closed the socket, the owner asked for a restart)
it tells its owner, waits with a capped, doubling backoff and opens it again.
Nothing raises out of it into the loop; every failure becomes a reason
string passed to ``on_link``.

Why not pyserial-asyncio-fast: it wraps the same pyserial object and the same
``add_reader`` in an asyncio Protocol, which adds a layer but no speed for a
few kB/s, and it still leaves the reconnect to the caller (docs/protocol.md).
"""

from __future__ import annotations

import asyncio
import contextlib
import logging
import os
from collections.abc import Callable
from typing import Any

import serial

log = logging.getLogger(__name__)

READ_CHUNK = 4096  # [bytes] per readiness callback: a 1081-step scan is ~3.3 kB

# A USB device reappears within ~0.1-1 s of a replug, so retrying from 50 ms
# and doubling to 1 s finds it quickly without spinning on an absent device.
BACKOFF_MIN = 0.05  # [s] first retry after a loss
BACKOFF_MAX = 1.0  # [s] cap of the doubling retry interval


class SerialTransport:
    """A reconnecting byte link; bytes go to ``on_data``, ups and downs to ``on_link``."""

    def __init__(
        self,
        name: str,
        url: str,
        on_data: Callable[[bytes], None],
        on_link: Callable[[bool, str], None],
        *,
        baudrate: int = 115200,
        backoff_min: float = BACKOFF_MIN,
        backoff_max: float = BACKOFF_MAX,
    ) -> None:
        self.name = name
        self.url = url
        self._on_data = on_data
        self._on_link = on_link
        self._baudrate = baudrate
        self._backoff_min = backoff_min
        self._backoff_max = backoff_max
        self._port: Any = None
        self._fd: int | None = None
        self._lost: asyncio.Future[str] | None = None
        self._task: asyncio.Task[None] | None = None
        self._closing = False
        self.up = False
        self.opens = 0
        self.losses = 0
        self.short_writes = 0
        self.last_error = ""
        self._got_data = False

    async def start(self) -> None:
        self._task = asyncio.get_running_loop().create_task(self._run(), name=f"link-{self.name}")

    async def close(self) -> None:
        self._closing = True
        port = self._port
        if self._task is not None:
            self._task.cancel()
            with contextlib.suppress(asyncio.CancelledError):
                await self._task
        if port is not None:
            await asyncio.to_thread(_close_quietly, port)

    def write(self, data: bytes) -> bool:
        """Send without blocking; False when the link is down or the bytes did not all fit."""
        if self._fd is None:
            return False
        try:
            n = os.write(self._fd, data)
        except BlockingIOError:
            n = 0
        except OSError as e:  # EIO from an unplugged device, EPIPE from a closed socket
            self.restart(f"write failed: {e}")
            return False
        if n < len(data):
            # The peer is not reading. A frame cut short is garbage the peer's
            # decoder drops at the next delimiter; the next command supersedes
            # this one, so it is counted, not treated as a loss.
            self.short_writes += 1
            return False
        return True

    def restart(self, reason: str) -> None:
        """Drop the connection now; it reopens after the backoff."""
        if self._lost is not None and not self._lost.done():
            self._lost.set_result(reason)

    async def _run(self) -> None:
        loop = asyncio.get_running_loop()
        backoff = self._backoff_min
        while not self._closing:
            try:
                port, fd = await self._open()
            except asyncio.CancelledError:
                raise
            except Exception as e:  # absent device, refused connection, bad URL: retry later
                self.last_error = f"cannot open {self.url}: {e}"
                await asyncio.sleep(backoff)
                backoff = min(2.0 * backoff, self._backoff_max)
                continue
            self._port, self._fd = port, fd
            self._lost = loop.create_future()
            self._got_data = False
            loop.add_reader(fd, self._readable)
            self.up = True
            self.opens += 1
            self._notify(True, f"{self.name} link open on {self.url}")
            try:
                reason = await self._lost
            finally:
                loop.remove_reader(fd)
                self._port = self._fd = None
                self.up = False
            self.losses += 1
            self.last_error = reason
            # The owner hears of the loss (and stops the base) before the port
            # is closed, since closing may take long.
            self._notify(False, f"{self.name} link lost: {reason}")
            await asyncio.to_thread(_close_quietly, port)
            # A link that carried data was good: retry fast. One that failed
            # before any byte keeps backing off, so a broken device is not hammered.
            backoff = self._backoff_min if self._got_data else min(2.0 * backoff, self._backoff_max)
            if not self._closing:
                await asyncio.sleep(backoff)

    async def _open(self) -> tuple[Any, int]:
        """Open in a worker thread: a TCP connect can wait for seconds, never on the loop."""
        fut = asyncio.get_running_loop().run_in_executor(None, self._open_blocking)
        try:
            return await asyncio.shield(fut)
        except asyncio.CancelledError:
            # closed while opening: close the port once the thread has it
            def close_when_open(f: asyncio.Future[tuple[Any, int]]) -> None:
                if not f.cancelled() and f.exception() is None:
                    _close_quietly(f.result()[0])

            fut.add_done_callback(close_when_open)
            raise

    def _open_blocking(self) -> tuple[Any, int]:
        port = serial.serial_for_url(self.url, baudrate=self._baudrate, timeout=0, write_timeout=0)
        try:
            return port, port.fileno()
        except Exception:
            _close_quietly(port)
            raise

    def _readable(self) -> None:
        if self._fd is None:
            return
        try:
            data = os.read(self._fd, READ_CHUNK)
        except BlockingIOError:
            return
        except OSError as e:  # EIO from an unplugged tty or a closed pty
            self.restart(f"read failed: {e}")
            return
        if not data:
            self.restart("end of file (device gone or peer closed)")
            return
        self._got_data = True
        try:
            self._on_data(data)
        except Exception:  # the owner's bug must not take the link down silently
            log.exception("%s: handler failed on %d bytes", self.name, len(data))

    def _notify(self, up: bool, text: str) -> None:
        try:
            self._on_link(up, text)
        except Exception:
            log.exception("%s: link handler failed", self.name)


def _close_quietly(port: Any) -> None:
    # pyserial's socket:// close sleeps 0.3 s ("give the server some time"):
    # callers run this in a worker thread, never on the loop.
    with contextlib.suppress(Exception):
        port.close()
