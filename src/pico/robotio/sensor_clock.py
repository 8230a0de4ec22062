"""A device's millisecond counter mapped onto loop time, so a message carries when it was taken.

A message arrives some transfer delay after it was taken, never before, so
``arrival - device_time`` is at least the true offset and the smallest value
seen is the best estimate of it. The minimum is taken over a window of recent
messages so that the estimate follows the slow drift between the two clocks.
The counter wraps (24 bits for SCIP, 32 for the base); a jump back by more
than half its range is a wrap, a smaller one a device reset (start afresh).
"""

from __future__ import annotations

from collections import deque

WINDOW = 200  # [messages] 5 s of 40 Hz scans: long enough to catch a fast transfer, short against drift


class SensorClock:
    def __init__(self, bits: int) -> None:
        self._modulus = 1 << bits
        self._offsets: deque[float] = deque(maxlen=WINDOW)
        self._last_raw: int | None = None
        self._wraps = 0

    def reset(self) -> None:
        """Forget the mapping: the device was reopened and may have restarted its counter."""
        self._offsets.clear()
        self._last_raw = None
        self._wraps = 0

    def stamp(self, raw_ms: int, arrival: float) -> float:
        """The loop time at which the device took the message stamped ``raw_ms``."""
        raw_ms %= self._modulus
        if self._last_raw is not None and raw_ms < self._last_raw:
            if self._last_raw - raw_ms > self._modulus // 2:
                self._wraps += 1
            else:
                self.reset()
        self._last_raw = raw_ms
        device_time = (self._wraps * self._modulus + raw_ms) / 1000.0
        self._offsets.append(arrival - device_time)
        # Never later than the arrival: the offset estimate is a minimum.
        return min(device_time + min(self._offsets), arrival)
