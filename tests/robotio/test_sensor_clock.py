"""Device clocks mapped onto loop time: the smallest transfer delay wins, wraps and resets."""

from __future__ import annotations

import pytest

from pico.robotio.sensor_clock import SensorClock


def test_the_stamp_is_the_arrival_less_the_least_delay_seen() -> None:
    clock = SensorClock(bits=24)
    # taken at device 1000 ms + k*25, which is loop time 100.0 + k*0.025; delays vary 1..9 ms
    delays = [0.009, 0.004, 0.001, 0.006, 0.009]
    stamps = [clock.stamp(1000 + 25 * k, 100.0 + 0.025 * k + d) for k, d in enumerate(delays)]
    assert stamps[0] == pytest.approx(100.009)  # nothing better known yet: the arrival
    for k in range(2, 5):
        assert stamps[k] == pytest.approx(100.0 + 0.025 * k + 0.001)


def test_a_wrap_of_the_counter_keeps_time_going_and_a_reset_starts_afresh() -> None:
    clock = SensorClock(bits=24)
    top = (1 << 24) - 10
    assert clock.stamp(top, 50.0) == pytest.approx(50.0)
    assert clock.stamp(15, 50.025) == pytest.approx(50.025)  # wrapped: 25 ms later
    # the device restarted its counter (a jump back by less than half the range)
    assert clock.stamp(5, 80.0) == pytest.approx(80.0)
    assert clock.stamp(30, 80.03) == pytest.approx(80.025)
