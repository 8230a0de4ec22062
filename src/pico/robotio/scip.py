"""Hokuyo SCIP 2.0, both directions, as pure functions over bytes and numpy arrays.

The host side encodes commands and decodes replies with ``ScipStreamDecoder``;
the device side (``encode_reply``, ``encode_scan``, ``parse_command``) lets a
test double or the simulator speak as a sensor. No IO and no clock here.

A reply is: the echoed command line, a status line (two characters and their
checksum), for data a line per block of at most 64 characters plus its
checksum, and an empty line. The checksum of a line is the sum of its bytes,
masked to six bits, plus 0x30. Numbers are written in 6-bit groups, most
significant first, each plus 0x30, in 2, 3 or 4 characters.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np
import numpy.typing as npt

from pico.types import LaserScan

LF = 0x0A
BLOCK = 64  # [bytes] data characters per line, fixed by SCIP 2.0
# A reply never comes near this; a buffer without an empty line beyond it is
# garbage (or a lost LF) and is dropped so memory stays bounded.
MAX_REPLY_BYTES = 16384  # [bytes] a 1081-step 3-char scan is ~3.3 kB

STATUS_OK = "00"
STATUS_DATA = "99"  # a scan of an MD/MS stream follows
# Status codes whose meaning SCIP 2.0 gives for MD/MS; other commands reuse
# 01..07 with their own meanings, so the table is only consulted for scans.
MD_STATUS = {
    "00": "command accepted",
    "01": "start step is not a number",
    "02": "end step is not a number",
    "03": "cluster count is not a number",
    "04": "end step out of range",
    "05": "end step smaller than start step",
    "06": "scan interval is not a number",
    "07": "number of scans is not a number",
    "98": "resumed after the laser was confirmed to work again",
    "99": "scan data follows",
}
BM_STATUS = {
    "00": "laser on",
    "01": "laser cannot be switched on (malfunction)",
    "02": "laser was already on",
}


def status_meaning(command: str, status: str) -> str:
    """The meaning of a status code in the reply to ``command`` (two letters)."""
    if command in ("MD", "MS") and status in MD_STATUS:
        return MD_STATUS[status]
    if command == "BM" and status in BM_STATUS:
        return BM_STATUS[status]
    if status == STATUS_OK:
        return "ok"
    if command in ("MD", "MS") and status.isdigit():
        code = int(status)
        if 21 <= code <= 49:
            return "processing stopped to check an error"
        if 50 <= code <= 97:
            return "hardware trouble (laser, motor or mirror)"
    return f"error status {status!r}"


# --- the character encoding ------------------------------------------------


def checksum(line: bytes) -> int:
    """The SCIP checksum character of ``line``."""
    return (sum(line) & 0x3F) + 0x30


def encode_value(value: int, chars: int) -> bytes:
    """One number in ``chars`` 6-bit characters (2, 3 or 4)."""
    return bytes(((value >> (6 * (chars - 1 - k))) & 0x3F) + 0x30 for k in range(chars))


def encode_values(values: npt.NDArray[np.integer], chars: int) -> bytes:
    """Many numbers at once, as the sensor writes them."""
    v = np.asarray(values, dtype=np.int64)
    shifts = 6 * np.arange(chars - 1, -1, -1, dtype=np.int64)
    groups = ((v[:, None] >> shifts[None, :]) & 0x3F) + 0x30
    return groups.astype(np.uint8).tobytes()


def decode_values(data: bytes, chars: int) -> npt.NDArray[np.int64] | None:
    """The numbers in joined data characters, or None if the text is not valid."""
    return _decode_array(np.frombuffer(data, dtype=np.uint8), chars)


def _decode_array(data: npt.NDArray[np.uint8], chars: int) -> npt.NDArray[np.int64] | None:
    # Vectorised: one reshape and one dot product for the whole scan.
    if data.size % chars:
        return None
    raw = data.astype(np.int64) - 0x30
    if raw.size and (raw.min() < 0 or raw.max() > 0x3F):
        return None
    weights = np.int64(1) << (6 * np.arange(chars - 1, -1, -1, dtype=np.int64))
    out: npt.NDArray[np.int64] = raw.reshape(-1, chars) @ weights
    return out


def _checked_data(lines: list[bytes]) -> npt.NDArray[np.uint8] | None:
    """The data characters of all lines joined, or None if a line's checksum or length is wrong.

    All checksums at once: one sum per line with ``np.add.reduceat``.
    """
    if not lines:
        return np.zeros(0, dtype=np.uint8)
    lengths = np.fromiter(map(len, lines), dtype=np.int64, count=len(lines))
    if lengths.min() < 2 or lengths.max() > BLOCK + 1:
        return None
    arr = np.frombuffer(b"".join(lines), dtype=np.uint8)
    ends = np.cumsum(lengths)
    starts = ends - lengths
    sums = np.add.reduceat(arr.astype(np.int64), starts)
    given = arr[ends - 1].astype(np.int64)
    if not np.array_equal(((sums - given) & 0x3F) + 0x30, given):
        return None
    keep = np.ones(arr.size, dtype=bool)
    keep[ends - 1] = False
    data: npt.NDArray[np.uint8] = arr[keep]
    return data


def split_blocks(data: bytes) -> list[bytes]:
    """Data characters as the sensor sends them: lines of 64 plus a checksum each."""
    return [data[i : i + BLOCK] + bytes([checksum(data[i : i + BLOCK])]) for i in range(0, len(data), BLOCK)]


# --- host side: commands -----------------------------------------------------


def cmd_vv() -> bytes:
    """Version information."""
    return b"VV\n"


def cmd_pp() -> bytes:
    """Sensor parameters (DMIN, DMAX, ARES, AMIN, AMAX, AFRT, SCAN)."""
    return b"PP\n"


def cmd_ii() -> bytes:
    """Status information."""
    return b"II\n"


def cmd_bm() -> bytes:
    """Switch the laser on."""
    return b"BM\n"


def cmd_qt() -> bytes:
    """Switch the laser off; also ends an MD stream."""
    return b"QT\n"


def cmd_rs() -> bytes:
    """Reset the sensor's settings (laser off, stream ended)."""
    return b"RS\n"


def cmd_md(start: int, end: int, cluster: int = 1, interval: int = 0, scans: int = 0) -> bytes:
    """Continuous 3-character scans of steps start..end; ``scans`` 0 streams until QT."""
    if not (0 <= start <= end <= 9999 and 1 <= cluster <= 99 and 0 <= interval <= 9 and 0 <= scans <= 99):
        raise ValueError(f"MD parameters out of range: {start} {end} {cluster} {interval} {scans}")
    return f"MD{start:04d}{end:04d}{cluster:02d}{interval:1d}{scans:02d}\n".encode()


# --- decoded messages --------------------------------------------------------


@dataclass(frozen=True, slots=True)
class ScipReply:
    """A reply without scan data: VV, PP, II, BM, QT, RS or the MD acknowledgement."""

    command: str  # the two letters
    echo: bytes
    status: str
    params: dict[str, str]  # "KEY:value" lines of VV/PP/II

    @property
    def ok(self) -> bool:
        return self.status in (STATUS_OK, STATUS_DATA)

    @property
    def meaning(self) -> str:
        return status_meaning(self.command, self.status)


@dataclass(frozen=True, slots=True, eq=False)
class ScipScan:
    """One MD/MS scan as the sensor sent it: distances in mm, its own clock in ms."""

    start: int
    end: int
    cluster: int
    remaining: int  # scans left in the stream, 0 for an endless one
    timestamp_ms: int  # the sensor's 24-bit millisecond counter
    ranges_mm: npt.NDArray[np.int64]


@dataclass(frozen=True, slots=True)
class SensorParams:
    """The geometry from PP: distances in mm, angles in steps."""

    dmin: int
    dmax: int
    ares: int
    amin: int
    amax: int
    afrt: int
    scan_rpm: int

    @staticmethod
    def from_reply(reply: ScipReply) -> SensorParams | None:
        try:
            p = {k: int(reply.params[k]) for k in ("DMIN", "DMAX", "ARES", "AMIN", "AMAX", "AFRT", "SCAN")}
        except (KeyError, ValueError):
            return None
        if not (0 < p["DMIN"] < p["DMAX"] and p["ARES"] > 0 and 0 <= p["AMIN"] <= p["AMAX"]):
            return None
        return SensorParams(p["DMIN"], p["DMAX"], p["ARES"], p["AMIN"], p["AMAX"], p["AFRT"], p["SCAN"])

    def step_angle(self, step: float) -> float:
        return (step - self.afrt) * 2.0 * math.pi / self.ares


def to_laser_scan(scan: ScipScan, params: SensorParams, miss: float, timestamp: float) -> LaserScan:
    """A sensor scan as pico's ``LaserScan`` (metres, radians, index 0 rightmost).

    Hokuyo writes readings below DMIN as error codes and nothing beyond DMAX;
    both become ``miss`` (0, inf or NaN, as the simulator's ``miss`` setting),
    so every consumer applies the one rule "outside [range_min, range_max] is
    no return". A clustered value stands for the middle of its steps.
    """
    mm = scan.ranges_mm
    ranges = mm.astype(np.float32) / np.float32(1000.0)
    ranges[(mm < params.dmin) | (mm > params.dmax)] = np.float32(miss)
    first = scan.start + (scan.cluster - 1) / 2.0
    increment = scan.cluster * 2.0 * math.pi / params.ares
    angle_min = params.step_angle(first)
    return LaserScan(
        range_min=params.dmin / 1000.0,
        range_max=params.dmax / 1000.0,
        angle_min=angle_min,
        angle_max=angle_min + increment * max(mm.size - 1, 0),
        angle_increment=increment,
        ranges=ranges,
        timestamp=timestamp,
    )


# --- host side: the stream decoder ------------------------------------------

_MD_ECHO = re.compile(rb"^(M[DS])(\d{4})(\d{4})(\d{2})(\d)(\d{2})(;[\x21-\x7e]{0,16})?$")
_CMD_ECHO = re.compile(rb"^([A-Z]{2})[\x20-\x7e]{0,64}$")


@dataclass
class DecoderStats:
    """What the decoder had to throw away, by reason, for the log and the link state."""

    messages: int = 0
    dropped: dict[str, int] = field(default_factory=dict)
    dropped_bytes: int = 0

    def drop(self, reason: str, nbytes: int) -> None:
        self.dropped[reason] = self.dropped.get(reason, 0) + 1
        self.dropped_bytes += nbytes

    @property
    def errors(self) -> int:
        return sum(self.dropped.values())


class ScipStreamDecoder:
    """Bytes in, SCIP messages out; never raises.

    A reply ends at an empty line (LF LF), so after any damage (garbage, a bit
    flip, a truncated reply) the decoder drops the damaged reply whole and is
    in step again at the next LF LF. Every drop is counted in ``stats`` and the
    reason of the last one is kept in ``last_error``.
    """

    def __init__(self) -> None:
        self._buf = bytearray()
        self.stats = DecoderStats()
        self.last_error = ""

    def reset(self) -> None:
        """Forget a partial reply (the link was reopened)."""
        self._buf.clear()

    def feed(self, data: bytes) -> list[ScipReply | ScipScan]:
        self._buf += data
        out: list[ScipReply | ScipScan] = []
        while True:
            end = self._buf.find(b"\n\n")
            if end < 0:
                break
            block = bytes(self._buf[:end])
            del self._buf[: end + 2]
            # LFs in a row between replies (a resync, a device's keep-alive) carry nothing.
            block = block.lstrip(b"\n")
            if not block:
                continue
            msg = self._decode(block)
            if isinstance(msg, str):
                self.last_error = msg
                self.stats.drop(msg, len(block) + 2)
            else:
                self.stats.messages += 1
                out.append(msg)
        if len(self._buf) > MAX_REPLY_BYTES:
            self.last_error = "no end of reply"
            self.stats.drop(self.last_error, len(self._buf))
            self._buf.clear()
        return out

    def _decode(self, block: bytes) -> ScipReply | ScipScan | str:
        lines = block.split(b"\n")
        if len(lines) < 2:
            return "truncated reply"
        echo, status_line, body = lines[0], lines[1], lines[2:]
        if len(status_line) != 3 or checksum(status_line[:2]) != status_line[2]:
            return "status checksum"
        status = status_line[:2].decode("ascii", "replace")
        md = _MD_ECHO.match(echo)
        if md is not None and status == STATUS_DATA:
            return _decode_scan(md, body)
        if _CMD_ECHO.match(echo) is None:
            return "bad echo"
        command = echo[:2].decode("ascii")
        params: dict[str, str] = {}
        for line in body:
            # "KEY:value;c": the checksum covers "KEY:value", not the semicolon.
            if len(line) < 3 or line[-2] != ord(";") or checksum(line[:-2]) != line[-1]:
                return "parameter line checksum"
            key, sep, value = line[:-2].decode("ascii", "replace").partition(":")
            if not sep:
                return "parameter line without key"
            params[key] = value
        return ScipReply(command=command, echo=echo, status=status, params=params)


def _decode_scan(md: re.Match[bytes], body: list[bytes]) -> ScipScan | str:
    start, end, cluster, _interval, remaining = (int(g) for g in md.groups()[1:6])
    chars = 3 if md.group(1) == b"MD" else 2
    if not body:
        return "scan without timestamp"
    ts_line, data_lines = body[0], body[1:]
    if len(ts_line) != 5 or checksum(ts_line[:4]) != ts_line[4]:
        return "timestamp checksum"
    stamp = decode_values(ts_line[:4], 4)
    if stamp is None:
        return "timestamp characters"
    if end < start or cluster < 1:
        return "bad step range"
    data = _checked_data(data_lines)
    if data is None:
        return "data line checksum"
    # A value may straddle two lines: the blocks were joined before decoding.
    expected = -(-(end - start + 1) // cluster)
    if data.size != expected * chars:
        return "truncated scan"
    values = _decode_array(data, chars)
    if values is None:
        return "data characters"
    return ScipScan(
        start=start,
        end=end,
        cluster=cluster,
        remaining=remaining,
        timestamp_ms=int(stamp[0]),
        ranges_mm=values,
    )


# --- device side: what a sensor (or a test double, or serve-sim) writes -----


@dataclass(frozen=True, slots=True)
class ScipCommand:
    """A command as a sensor reads it."""

    line: bytes  # without the LF, echoed in the reply
    name: str
    md: tuple[int, int, int, int, int] | None  # start, end, cluster, interval, scans


def parse_command(line: bytes) -> ScipCommand | None:
    """One command line (LF stripped), or None if it is not SCIP."""
    line = line.rstrip(b"\r")
    md = _MD_ECHO.match(line)
    if md is not None:
        a, b, c, d, e = (int(g) for g in md.groups()[1:6])
        return ScipCommand(line, md.group(1).decode(), (a, b, c, d, e))
    if _CMD_ECHO.match(line) is None:
        return None
    return ScipCommand(line, line[:2].decode(), None)


def status_line(status: str) -> bytes:
    s = status.encode("ascii")
    return s + bytes([checksum(s)])


def encode_reply(echo: bytes, status: str, params: dict[str, str] | None = None) -> bytes:
    """A whole reply without scan data; ``params`` become "KEY:value;c" lines."""
    out = [echo, status_line(status)]
    for key, value in (params or {}).items():
        kv = f"{key}:{value}".encode("ascii")
        out.append(kv + b";" + bytes([checksum(kv)]))
    return b"\n".join(out) + b"\n\n"


def md_echo(start: int, end: int, cluster: int, interval: int, remaining: int, *, tag: bytes = b"") -> bytes:
    return f"MD{start:04d}{end:04d}{cluster:02d}{interval:1d}{remaining:02d}".encode() + tag


def encode_scan(echo: bytes, ranges_mm: npt.NDArray[np.integer], timestamp_ms: int) -> bytes:
    """One scan of an MD stream: echo, "99b", the timestamp, 3-char data in blocks."""
    ts = encode_value(timestamp_ms & 0xFFFFFF, 4)
    lines = [echo, status_line(STATUS_DATA), ts + bytes([checksum(ts)])]
    lines += split_blocks(encode_values(np.asarray(ranges_mm), 3))
    return b"\n".join(lines) + b"\n\n"
