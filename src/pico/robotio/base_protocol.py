"""The binary protocol between pico and the base's microcontroller (docs/protocol.md).

A frame is ``type:u8 seq:u8 payload crc:u16be``, COBS-encoded and ended by one
0x00 byte. The CRC is CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF, no
reflection, no final xor; check value 0x29B1 for b"123456789") over type,
seq and payload; the standard library computes it (``binascii.crc_hqx``).
Payloads are little-endian, fixed length per type. Pure: no IO, no clock.
"""

from __future__ import annotations

import binascii
import struct
from dataclasses import dataclass

from cobs import cobs

from pico.robotio.scip import DecoderStats

DELIMITER = b"\x00"
CRC_INIT = 0xFFFF  # CRC-16/CCITT-FALSE starts from all ones
# The longest frame is an error report (4 + 1 + 32 bytes) plus COBS overhead;
# anything longer without a delimiter is garbage and is dropped.
MAX_FRAME_BYTES = 64  # [bytes]
MAX_ERROR_TEXT = 32  # [bytes] of UTF-8 in an error report

# Message types: host -> base below 0x80, base -> host from 0x80.
T_VELOCITY = 0x01
T_OPEN_DOOR = 0x02
T_HEARTBEAT = 0x03
T_ODOMETRY = 0x81
T_ERROR = 0x82
T_BASE_HEARTBEAT = 0x83

# Error codes of an error report.
E_COMMAND_TIMEOUT = 1  # no velocity command for 200 ms: the base stopped itself
E_MOTOR_FAULT = 2
E_BAD_FRAME = 3  # the base received a frame with a bad CRC or length
E_UNKNOWN_TYPE = 4
ERROR_NAMES = {
    E_COMMAND_TIMEOUT: "command timeout, base stopped",
    E_MOTOR_FAULT: "motor fault",
    E_BAD_FRAME: "bad frame received",
    E_UNKNOWN_TYPE: "unknown message type received",
}

_VELOCITY = struct.Struct("<fff")  # vx m/s, vy m/s, va rad/s
_HEARTBEAT = struct.Struct("<I")  # sender's clock, ms
_ODOMETRY = struct.Struct("<fffIB")  # x m, y m, a rad, base clock ms, seq of the last velocity applied
_ERROR_HEAD = struct.Struct("<B")  # code, then UTF-8 text


@dataclass(frozen=True, slots=True)
class Velocity:
    seq: int
    vx: float
    vy: float
    va: float


@dataclass(frozen=True, slots=True)
class OpenDoor:
    seq: int


@dataclass(frozen=True, slots=True)
class Heartbeat:
    """Either direction; ``from_base`` tells which."""

    seq: int
    time_ms: int
    from_base: bool


@dataclass(frozen=True, slots=True)
class OdometryReport:
    seq: int
    x: float
    y: float
    a: float
    time_ms: int
    ack_seq: int  # the velocity command in force, to measure round trips and spot lost commands


@dataclass(frozen=True, slots=True)
class ErrorReport:
    seq: int
    code: int
    text: str

    @property
    def meaning(self) -> str:
        return ERROR_NAMES.get(self.code, f"error code {self.code}")


Message = Velocity | OpenDoor | Heartbeat | OdometryReport | ErrorReport


def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE."""
    return binascii.crc_hqx(data, CRC_INIT)


def _frame(kind: int, seq: int, payload: bytes) -> bytes:
    body = bytes([kind, seq & 0xFF]) + payload
    encoded: bytes = cobs.encode(body + crc16(body).to_bytes(2, "big"))
    return encoded + DELIMITER


def encode(msg: Message) -> bytes:
    """One message as the bytes on the wire, delimiter included."""
    if isinstance(msg, Velocity):
        return _frame(T_VELOCITY, msg.seq, _VELOCITY.pack(msg.vx, msg.vy, msg.va))
    if isinstance(msg, OpenDoor):
        return _frame(T_OPEN_DOOR, msg.seq, b"")
    if isinstance(msg, Heartbeat):
        kind = T_BASE_HEARTBEAT if msg.from_base else T_HEARTBEAT
        return _frame(kind, msg.seq, _HEARTBEAT.pack(msg.time_ms & 0xFFFFFFFF))
    if isinstance(msg, OdometryReport):
        payload = _ODOMETRY.pack(msg.x, msg.y, msg.a, msg.time_ms & 0xFFFFFFFF, msg.ack_seq & 0xFF)
        return _frame(T_ODOMETRY, msg.seq, payload)
    text = msg.text.encode("utf-8")[:MAX_ERROR_TEXT]
    return _frame(T_ERROR, msg.seq, _ERROR_HEAD.pack(msg.code) + text)


def _parse(kind: int, seq: int, p: bytes) -> Message | str:
    if kind == T_VELOCITY and len(p) == _VELOCITY.size:
        return Velocity(seq, *_VELOCITY.unpack(p))
    if kind == T_OPEN_DOOR and not p:
        return OpenDoor(seq)
    if kind in (T_HEARTBEAT, T_BASE_HEARTBEAT) and len(p) == _HEARTBEAT.size:
        return Heartbeat(seq, _HEARTBEAT.unpack(p)[0], kind == T_BASE_HEARTBEAT)
    if kind == T_ODOMETRY and len(p) == _ODOMETRY.size:
        x, y, a, t, ack = _ODOMETRY.unpack(p)
        return OdometryReport(seq, x, y, a, t, ack)
    if kind == T_ERROR and 1 <= len(p) <= 1 + MAX_ERROR_TEXT:
        return ErrorReport(seq, p[0], p[1:].decode("utf-8", "replace"))
    if kind in (T_VELOCITY, T_OPEN_DOOR, T_HEARTBEAT, T_BASE_HEARTBEAT, T_ODOMETRY, T_ERROR):
        return "payload length"
    return "unknown type"


class FrameDecoder:
    """Bytes in, messages out; never raises.

    Frames end at 0x00, which COBS keeps out of every frame, so after any
    damage the decoder is in step again at the next delimiter. Drops are
    counted by reason in ``stats``; ``lost`` counts sequence numbers skipped
    by the sender's frames that did arrive (frames lost on the way).
    """

    def __init__(self) -> None:
        self._buf = bytearray()
        self.stats = DecoderStats()
        self.last_error = ""
        self.lost = 0
        self._last_seq: int | None = None

    def reset(self) -> None:
        self._buf.clear()
        self._last_seq = None

    def feed(self, data: bytes) -> list[Message]:
        self._buf += data
        out: list[Message] = []
        while True:
            end = self._buf.find(DELIMITER)
            if end < 0:
                break
            chunk = bytes(self._buf[:end])
            del self._buf[: end + 1]
            if not chunk:
                continue  # a lone delimiter: senders may lead with one to flush noise
            msg = self._decode(chunk)
            if isinstance(msg, str):
                self.last_error = msg
                self.stats.drop(msg, len(chunk) + 1)
                continue
            if self._last_seq is not None:
                self.lost += (msg.seq - self._last_seq - 1) & 0xFF
            self._last_seq = msg.seq
            self.stats.messages += 1
            out.append(msg)
        if len(self._buf) > MAX_FRAME_BYTES:
            self.last_error = "no delimiter"
            self.stats.drop(self.last_error, len(self._buf))
            self._buf.clear()
        return out

    @staticmethod
    def _decode(chunk: bytes) -> Message | str:
        if len(chunk) > MAX_FRAME_BYTES:
            return "frame too long"
        try:
            body: bytes = cobs.decode(chunk)
        except cobs.DecodeError:
            return "cobs"
        if len(body) < 4:
            return "frame too short"
        if crc16(body[:-2]) != int.from_bytes(body[-2:], "big"):
            return "crc"
        return _parse(body[0], body[1], body[2:-2])
