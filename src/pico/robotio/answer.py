"""Before any motion: does each device answer? One clear line for the one that does not.

``./pico`` on the robot first opens each link by itself and asks: the laser
for its version (VV) and geometry (PP), the base for odometry (sent a zero
velocity and a heartbeat, it must report within the timeout). A device that
is missing, a URL pyserial cannot open, or a device that stays silent is a
``DeviceError`` naming the device and its path: exit 2 before the runtime
starts, so the robot never moves on half a link. The links are closed again;
``SerialRobotIO`` opens its own.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import serial

from pico.errors import UserError
from pico.robotio import base_protocol as bp
from pico.robotio import scip

BAUDRATE = 115200  # as transport.SerialTransport: ignored by USB CDC and socket://
READ_TIMEOUT = 0.05  # [s] one read's wait, so the deadline is kept to within 50 ms


class DeviceError(UserError):
    """A device that cannot be opened or does not answer (exit 2)."""


def _open(device: str, url: str) -> Any:
    try:
        return serial.serial_for_url(url, baudrate=BAUDRATE, timeout=READ_TIMEOUT, write_timeout=1.0)
    except (ValueError, serial.SerialException, OSError) as e:
        raise DeviceError(f"{device} {url}: cannot open: {e}") from None


def _exchange(
    device: str,
    url: str,
    request: bytes,
    answered: Callable[[bytes], str | None],
    *,
    timeout: float,
    silent: str,
) -> str:
    """Send ``request`` and feed what comes back to ``answered`` until it returns a result."""
    port = _open(device, url)
    try:
        port.write(request)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            data = port.read(4096)
            result = answered(data) if data else None
            if result is not None:
                return result
    except (serial.SerialException, OSError) as e:
        raise DeviceError(f"{device} {url}: link failed while asking: {e}") from None
    finally:
        port.close()
    raise DeviceError(f"{device} {url}: {silent} within {timeout:g} s")


def check_laser(url: str, timeout: float) -> str:
    """VV and PP answered by a SCIP 2.0 sensor with a usable geometry; returns its description."""
    decoder = scip.ScipStreamDecoder()
    found: dict[str, scip.ScipReply] = {}

    def answered(data: bytes) -> str | None:
        for msg in decoder.feed(data):
            if isinstance(msg, scip.ScipReply) and msg.command in ("VV", "PP") and msg.ok:
                found[msg.command] = msg
        if "VV" not in found or "PP" not in found:
            return None
        params = scip.SensorParams.from_reply(found["PP"])
        if params is None:
            raise DeviceError(f"laser {url}: PP reply without a usable geometry")
        vv = found["VV"].params
        return (
            f"{vv.get('VEND', '?')} {vv.get('PROD', '?')} ({vv.get('PROT', '?')}), "
            f"steps {params.amin}-{params.amax} of {params.ares}"
        )

    # QT first: a sensor left streaming by an earlier run stops and answers.
    request = scip.cmd_qt() + scip.cmd_vv() + scip.cmd_pp()
    return _exchange(
        "laser", url, request, answered, timeout=timeout, silent="no SCIP 2.0 answer to VV and PP"
    )


def check_base(url: str, timeout: float) -> str:
    """A base that reports odometry after a zero velocity and a heartbeat; returns where it is."""
    decoder = bp.FrameDecoder()

    def answered(data: bytes) -> str | None:
        for msg in decoder.feed(data):
            if isinstance(msg, bp.OdometryReport):
                return f"odometry ({msg.x:.2f}, {msg.y:.2f}, {msg.a:.2f})"
        return None

    request = (
        b"\x00" + bp.encode(bp.Velocity(1, 0.0, 0.0, 0.0)) + bp.encode(bp.Heartbeat(2, 0, from_base=False))
    )
    return _exchange("base", url, request, answered, timeout=timeout, silent="no odometry report")


def check_devices(laser_url: str, base_url: str, timeout: float) -> list[str]:
    """Both devices, the laser first; one line each for the log."""
    return [
        f"laser {laser_url}: {check_laser(laser_url, timeout)}",
        f"base {base_url}: {check_base(base_url, timeout)}",
    ]
