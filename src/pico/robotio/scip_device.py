"""The sensor's side of SCIP 2.0: what a Hokuyo answers, without IO or clock.

Test doubles and ``serve-sim`` wrap this in a transport: commands go in as
bytes, replies come out as bytes, and ``scan`` turns a range array into the
next message of a running MD stream. The default parameters are a UTM-30LX's.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from pico.robotio import scip


@dataclass(frozen=True, slots=True)
class DeviceParams:
    dmin: int = 23  # [mm] shortest valid reading of a UTM-30LX
    dmax: int = 60000  # [mm] longest
    ares: int = 1440  # [steps] per full turn
    amin: int = 0  # [step] first measured step
    amax: int = 1080  # [step] last measured step
    afrt: int = 540  # [step] straight ahead
    scan_rpm: int = 2400  # [rpm] 40 scans per second

    def as_pp(self) -> dict[str, str]:
        return {
            "MODL": "UTM-30LX(pico test double)",
            "DMIN": str(self.dmin),
            "DMAX": str(self.dmax),
            "ARES": str(self.ares),
            "AMIN": str(self.amin),
            "AMAX": str(self.amax),
            "AFRT": str(self.afrt),
            "SCAN": str(self.scan_rpm),
        }


class ScipDevice:
    """One sensor's protocol state: the laser switch and the running MD stream."""

    def __init__(self, params: DeviceParams | None = None) -> None:
        self.params = params or DeviceParams()
        self.laser_on = False
        self.stream: tuple[int, int, int, int, int] | None = None  # start, end, cluster, interval, left
        self._line = bytearray()

    def feed(self, data: bytes) -> bytes:
        """Command bytes in (LF or CR ends a command), the replies out."""
        out = bytearray()
        for byte in data:
            if byte in (0x0A, 0x0D):
                if self._line:
                    out += self._answer(bytes(self._line))
                    self._line.clear()
            elif len(self._line) < 80:  # a longer line is noise; SCIP commands are short
                self._line.append(byte)
        return bytes(out)

    def _answer(self, line: bytes) -> bytes:
        cmd = scip.parse_command(line)
        if cmd is None:
            return scip.encode_reply(line[:64].translate(None, b"\n"), "0E")  # unknown command
        if cmd.md is not None:
            start, end, cluster, interval, scans = cmd.md
            if end > self.params.amax or start < self.params.amin:
                return scip.encode_reply(cmd.line, "04")
            if end < start:
                return scip.encode_reply(cmd.line, "05")
            self.laser_on = True
            self.stream = (start, end, max(cluster, 1), interval, scans)
            return scip.encode_reply(cmd.line, "00")
        if cmd.name == "PP":
            return scip.encode_reply(cmd.line, "00", self.params.as_pp())
        if cmd.name == "VV":
            return scip.encode_reply(
                cmd.line, "00", {"VEND": "pico", "PROD": "SCIP test double", "PROT": "SCIP 2.0"}
            )
        if cmd.name == "II":
            state = "streaming" if self.stream else ("laser on" if self.laser_on else "idle")
            return scip.encode_reply(cmd.line, "00", {"STAT": state})
        if cmd.name == "BM":
            was_on, self.laser_on = self.laser_on, True
            return scip.encode_reply(cmd.line, "02" if was_on else "00")
        if cmd.name in ("QT", "RS"):
            self.laser_on = False
            self.stream = None
            return scip.encode_reply(cmd.line, "00")
        return scip.encode_reply(cmd.line, "0E")

    def scan(self, ranges_mm: npt.NDArray[np.integer], timestamp_ms: int) -> bytes:
        """The next stream message for a full sweep of ``AMIN..AMAX``, or b"" when not streaming."""
        if self.stream is None:
            return b""
        start, end, cluster, interval, left = self.stream
        lo = start - self.params.amin
        values = np.asarray(ranges_mm)[lo : lo + end - start + 1]
        if cluster > 1:
            # A cluster reports the shortest of its steps, as the sensor does.
            pad = (-values.size) % cluster
            padded = np.concatenate([values, np.full(pad, values.max(initial=0))])
            values = padded.reshape(-1, cluster).min(axis=1)
        remaining = max(left - 1, 0) if left else 0
        echo = scip.md_echo(start, end, cluster, interval, remaining)
        if left == 1:
            self.stream = None
        elif left:
            self.stream = (start, end, cluster, interval, left - 1)
        return scip.encode_scan(echo, values, timestamp_ms)
