"""Malformed scans never raise: perception gives an empty or partial result, the controller skips them."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from pico.brain import make_controller
from pico.config import default_config
from pico.controller import Inputs
from pico.intent import ActuationFeedback, Drive, Halt, RingBell, RotateBy
from pico.perception.pipeline import Percept, perceive
from pico.runtime.channel import Sample
from pico.types import LaserScan, Odometry
from tests.perception.scenes import cast, dead_end, params, scan_of


def check(scan: LaserScan) -> Percept:
    """The pipeline's result with the segment detector, after the per-beam one also ran."""
    perceive(scan, params(node_method="beams"))
    return perceive(scan, params())


def test_an_all_zero_scan_sees_nothing_and_space_everywhere() -> None:
    result = check(scan_of(np.zeros(1000)))  # the 2017 simulator's reading when nothing is in range
    assert result.segments == () and result.nodes == () and result.doors == () and result.walls == ()
    assert result.dominant_direction is None
    assert result.space.left and result.space.front and result.space.right


def test_nan_and_inf_readings_are_no_return() -> None:
    good = np.array(cast(dead_end(1.0)).ranges)
    for bad in (math.nan, math.inf, -math.inf):
        ranges = good.copy()
        ranges[::7] = bad
        ranges[600:700] = bad
        result = check(scan_of(ranges))
        assert result.segments  # what is left is still seen
    assert check(scan_of(np.full(1000, math.nan))).nodes == ()


def test_a_scan_of_the_wrong_length_is_rejected_as_a_whole() -> None:
    full = np.array(cast(dead_end(1.0)).ranges)
    for ranges in (full[:500], np.concatenate([full, full])):  # the header no longer says where a beam points
        result = check(scan_of(ranges))
        assert result.segments == () and result.nodes == () and result.doors == ()


def test_one_beam_and_no_beams() -> None:
    for ranges in ([1.0], [], [0.0], [math.nan]):
        result = check(scan_of(np.array(ranges)))
        assert result.segments == () and result.nodes == () and result.doors == ()
    one = check(scan_of(np.array([1.0]), angle_min=0.0, angle_max=0.0)).space
    assert one.front and one.front_distance == 1.0  # the only beam: 1 m straight ahead
    assert not one.left and not one.right and one.left_distance == one.right_distance == 0.0  # not covered


def test_a_broken_header_gives_an_empty_result() -> None:
    good = cast(dead_end(1.0))
    for change in (
        {"angle_increment": 0.0},
        {"angle_min": math.nan},
        {"range_max": -1.0},
        {"angle_max": -5.0},
    ):
        result = check(replace(good, **change))  # type: ignore[arg-type]
        assert result.nodes == () and result.doors == ()
        assert not (result.space.left or result.space.front or result.space.right)  # nothing known is free


readings = st.floats(allow_nan=True, allow_infinity=True, width=32) | st.sampled_from([0.0, 0.5, 1.0, 10.0])


@settings(max_examples=150, deadline=None)
@given(
    ranges=st.lists(readings, max_size=1200),
    angle_min=st.floats(-4.0, 1.0) | st.sampled_from([math.nan, -2.0]),
    span=st.floats(-1.0, 7.0),
    count=st.integers(-5, 3000),
    range_max=st.floats(-1.0, 20.0) | st.sampled_from([math.inf, 10.0]),
)
def test_any_scan_whatsoever_is_handled(
    ranges: list[float], angle_min: float, span: float, count: int, range_max: float
) -> None:
    increment = span / count if count else math.inf
    scan = LaserScan(
        0.01, range_max, angle_min, angle_min + span, increment, np.array(ranges, dtype=np.float32), 0.0
    )
    result = check(scan)
    assert len(result.walls) <= max(len(result.nodes) - 1, 0)


# -- the whole controller: a scan nothing can read is skipped, never a fault ----------------------

huge = st.sampled_from([math.nan, math.inf, -math.inf, 0.0, -0.0, 1e-300, 1e300, -1e300])
any_float = st.floats(allow_nan=True, allow_infinity=True) | huge


@st.composite
def any_header(draw: st.DrawFn, n: int) -> tuple[float, float, float, float, float, float]:
    """(range_min, range_max, angle_min, angle_max, angle_increment, timestamp): consistent or not."""
    if draw(st.booleans()):  # whatever the bytes say
        return tuple(draw(any_float) for _ in range(6))  # type: ignore[return-value]
    angle_min = draw(st.floats(-7.0, 7.0))
    span = draw(st.floats(0.0, 2.0 * math.pi))
    increment = span / (n - 1) if n > 1 else draw(st.floats(1e-6, 1.0))
    range_min = draw(st.floats(0.0, 2.0))
    range_max = draw(st.floats(range_min + 1e-3, 1000.0))
    return range_min, range_max, angle_min, angle_min + span, increment, draw(st.floats(-1e6, 1e6))


@st.composite
def any_scan(draw: st.DrawFn) -> LaserScan:
    ranges = draw(st.lists(readings | st.sampled_from([-1.0, 3e38, -3e38, 1e-30]), max_size=1100))
    return LaserScan(*draw(any_header(len(ranges)))[:5], np.array(ranges, dtype=np.float32), 0.0)


@settings(max_examples=80, deadline=None)
@given(scans=st.lists(any_scan(), min_size=1, max_size=4), stamps=st.lists(any_float, min_size=4, max_size=4))
@example(  # found by this test: a denormal angle made the footprint's extent overflow
    scans=[LaserScan(0.0, 1.0, 5e-324, 1.0, 1.0, np.zeros(2, dtype=np.float32), 0.0)], stamps=[0.0] * 4
)
@example(  # and an increment of 1e-308 rad overflowed a beam index
    scans=[LaserScan(0.0, 1.0, 0.0, 1e-308, 1e-308, np.zeros(2, dtype=np.float32), 0.0)], stamps=[0.0] * 4
)
def test_the_controller_perceives_and_decides_on_any_scan_without_raising(
    scans: list[LaserScan], stamps: list[float]
) -> None:
    brain = make_controller(default_config(), "pledge", np.random.default_rng(0))
    for k, (raw, stamp) in enumerate(zip(scans, stamps, strict=False), start=1):
        scan = replace(raw, timestamp=stamp)
        now = 0.05 * k
        sight = brain.perceive(scan)
        if sight is not None:
            assert math.isfinite(scan.timestamp) and scan.ranges.size > 0  # only a readable scan is seen
        odom = Sample(Odometry(0.01 * k, 0.0, 0.0, now), now, k)
        percept = None if sight is None else Sample(sight, now, k)
        intent = brain.decide(Inputs(now, percept, odom, ActuationFeedback()))
        assert isinstance(intent, Drive | RotateBy | Halt | RingBell)
