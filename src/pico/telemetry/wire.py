"""foxglove.LaserScan encoded straight from the numpy array, for the hottest channel.

Building foxglove-sdk's LaserScan object means a Python list of 1000 floats
and a conversion of each of them (~40 us a scan, the largest cost of
recording); the protobuf wire bytes of the same message are a short header
and the ranges as one packed run of little-endian doubles, which numpy
writes in ~3 us. The bytes are exactly what foxglove-sdk's own encoder
produces (tests compare them) and go out on a channel that carries
foxglove-sdk's own LaserScan schema, so no reader can tell the difference.
(Smaller messages gain nothing this way: foxglove-sdk builds and encodes a
FrameTransforms of three transforms in ~5 us, as fast as Python packs it.)

Wire format (proto3; fields at their default value are left out, a message
field that is set is written even when empty): Timestamp 1 seconds, 2 nanos
(varints); LaserScan 1 timestamp, 2 frame_id, 4 start_angle, 5 end_angle
(doubles), 6 ranges (packed doubles).
"""

from __future__ import annotations

import struct

import numpy as np

from pico.types import Float32Array, FloatArray

_TIMESTAMP, _FRAME_ID, _START, _END, _RANGES = 0x0A, 0x12, 0x21, 0x29, 0x32  # (field << 3) | wire type
_DOUBLE = struct.Struct("<d")


def varint(n: int) -> bytes:
    """Unsigned LEB128, as protobuf writes non-negative integers and lengths."""
    if n < 0x80:
        return bytes((n,))
    out = bytearray()
    while n > 0x7F:
        out.append((n & 0x7F) | 0x80)
        n >>= 7
    out.append(n)
    return bytes(out)


def _length_delimited(tag: int, payload: bytes) -> bytes:
    return bytes((tag,)) + varint(len(payload)) + payload


def _double(tag: int, value: float) -> bytes:
    return b"" if value == 0.0 else bytes((tag,)) + _DOUBLE.pack(value)


def timestamp_field(ns: int) -> bytes:
    sec, nsec = divmod(ns, 1_000_000_000)
    body = (b"\x08" + varint(sec) if sec else b"") + (b"\x10" + varint(nsec) if nsec else b"")
    return _length_delimited(_TIMESTAMP, body)


def laser_scan_bytes(
    ns: int, frame_id: str, start_angle: float, end_angle: float, ranges: FloatArray | Float32Array
) -> bytes:
    """One foxglove.LaserScan: stamp ``ns`` (>= 0), angles in rad, ranges in m (NaN allowed)."""
    parts = [timestamp_field(ns)]
    if frame_id:
        parts.append(_length_delimited(_FRAME_ID, frame_id.encode()))
    parts.append(_double(_START, start_angle))
    parts.append(_double(_END, end_angle))
    if ranges.size:
        parts.append(_length_delimited(_RANGES, np.asarray(ranges, dtype="<f8").tobytes()))
    return b"".join(parts)
