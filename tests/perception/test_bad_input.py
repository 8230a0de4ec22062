"""Malformed scans never raise: the result is empty or partial."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from pico.perception.pipeline import Percept, perceive
from pico.types import LaserScan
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


def test_a_scan_of_the_wrong_length_is_seen_as_far_as_it_goes() -> None:
    full = np.array(cast(dead_end(1.0)).ranges)
    half = check(scan_of(full[:500]))  # the right half only
    assert half.segments and all(n.location.phi < 0.01 for n in half.nodes)
    longer = check(scan_of(np.concatenate([full, full])))
    assert len(longer.doors) == 1  # the beams past the header's field of view are dropped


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
