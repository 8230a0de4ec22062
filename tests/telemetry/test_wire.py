"""The hand-encoded LaserScan is byte for byte what foxglove-sdk's encoder writes."""

from __future__ import annotations

import math

import numpy as np
import pytest
from foxglove.messages import LaserScan, Timestamp
from hypothesis import given, settings
from hypothesis import strategies as st

from pico.telemetry import wire


def reference(ns: int, frame_id: str, start: float, end: float, ranges: list[float]) -> bytes:
    sec, nsec = divmod(ns, 1_000_000_000)
    return LaserScan(
        timestamp=Timestamp(sec, nsec), frame_id=frame_id, start_angle=start, end_angle=end, ranges=ranges
    ).encode()


@pytest.mark.parametrize(
    ("ns", "frame_id", "start", "end", "ranges"),
    [
        (0, "", 0.0, 0.0, []),
        (5, "base_link", -2.0, 2.0, [1.0, math.nan, 2.5]),
        (3_000_000_000, "base_link", -2.0, 0.0, [0.0]),
        (1_234_567_891_011, "laser", 0.0, 1.5, [math.inf, -0.0, 9.99]),
    ],
)
def test_known_scans(ns: int, frame_id: str, start: float, end: float, ranges: list[float]) -> None:
    got = wire.laser_scan_bytes(ns, frame_id, start, end, np.array(ranges, dtype=np.float32))
    assert got == reference(ns, frame_id, start, end, [float(np.float32(r)) for r in ranges])


@settings(max_examples=60, deadline=None)
@given(
    ns=st.integers(0, (2**32 - 1) * 1_000_000_000),  # foxglove-sdk takes 32-bit seconds
    start=st.floats(-4.0, 4.0),
    end=st.floats(-4.0, 4.0),
    ranges=st.lists(st.floats(0.0, 20.0, width=32), max_size=300),
)
def test_any_scan(ns: int, start: float, end: float, ranges: list[float]) -> None:
    got = wire.laser_scan_bytes(ns, "base_link", start, end, np.array(ranges, dtype=np.float32))
    assert got == reference(ns, "base_link", start, end, ranges)


@pytest.mark.parametrize(
    ("n", "encoded"), [(0, b"\x00"), (1, b"\x01"), (127, b"\x7f"), (128, b"\x80\x01"), (300, b"\xac\x02")]
)
def test_varint(n: int, encoded: bytes) -> None:
    assert wire.varint(n) == encoded
