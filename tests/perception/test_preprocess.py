"""Scan preprocessing: no-return beams, header trouble, outliers and smoothing."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from pico.perception.preprocess import preprocess, usable_beams
from tests.perception.scenes import BEAMS, RANGE_MAX, params, scan_of


def test_readings_outside_the_range_or_not_finite_are_no_return_read_as_far() -> None:
    ranges = np.full(BEAMS, 2.0)
    bad = {10: 0.0, 11: 0.005, 12: math.inf, 13: math.nan, 14: 10.5, 15: -1.0, 16: -math.inf}
    for i, v in bad.items():
        ranges[i] = v
    points = preprocess(scan_of(ranges), params())
    assert not points.valid[list(bad)].any()
    assert points.valid.sum() == BEAMS - len(bad)
    assert np.all(points.ranges[list(bad)] == RANGE_MAX)
    assert np.all(np.isfinite(points.x)) and np.all(np.isfinite(points.y))


def test_points_are_in_the_robot_frame_with_beam_zero_rightmost() -> None:
    points = preprocess(scan_of(np.full(BEAMS, 1.0)), params())
    assert math.isclose(points.angles[0], -2.0) and math.isclose(points.angles[-1], 2.0)
    assert points.y[0] < 0.0 < points.y[-1]  # rightmost first, leftmost last
    mid = BEAMS // 2
    assert points.x[mid] > 0.99 and abs(points.y[mid]) < 0.01  # straight ahead is +x


def test_a_shorter_array_than_the_header_implies_keeps_its_beams_at_their_angles() -> None:
    points = preprocess(scan_of(np.full(400, 1.0)), params())
    assert points.size == 400
    assert math.isclose(points.angles[0], -2.0)
    assert math.isclose(points.angles[-1], -2.0 + 399 * 4.0 / 999)


def test_beams_past_the_header_field_of_view_are_dropped() -> None:
    points = preprocess(scan_of(np.full(1500, 1.0)), params())
    assert points.size == BEAMS
    assert points.angles[-1] <= 2.0 + 1e-9


def test_an_unusable_header_gives_no_beams() -> None:
    good = scan_of(np.full(BEAMS, 1.0))
    for change in (
        {"angle_increment": 0.0},
        {"angle_increment": -0.004},
        {"angle_increment": math.nan},
        {"angle_min": math.inf},
        {"angle_max": -3.0},
        {"range_max": 0.0},
        {"range_max": math.nan},
        {"angle_increment": 1e-9},  # implies a billion beams
    ):
        scan = replace(good, **change)  # type: ignore[arg-type]
        assert usable_beams(scan) == 0
        assert preprocess(scan, params()).size == 0


def test_a_single_wild_reading_inside_a_wall_is_an_outlier() -> None:
    ranges = np.full(BEAMS, 1.0)
    ranges[500] = 7.3
    ranges[700] = 1.2  # 20 cm off: also far beyond the noise
    points = preprocess(scan_of(ranges), params())
    assert not points.valid[500] and not points.valid[700]
    assert points.valid.sum() == BEAMS - 2


def test_a_range_step_is_not_an_outlier() -> None:
    ranges = np.where(np.arange(BEAMS) < 500, 1.0, 2.0)
    points = preprocess(scan_of(ranges), params())
    assert points.valid.all()


def test_smoothing_averages_noise_but_keeps_jumps_and_no_returns_sharp() -> None:
    rng = np.random.default_rng(3)
    ranges = np.where(np.arange(BEAMS) < 500, 1.0, 2.0) + rng.uniform(-0.01, 0.01, BEAMS)
    ranges[700:720] = 0.0  # no return
    p = params(filter_window=7)
    smooth = preprocess(scan_of(ranges), p).ranges
    raw = preprocess(scan_of(ranges), params(filter_window=1)).ranges
    near, far = slice(10, 490), slice(510, 690)
    assert np.abs(smooth[near] - 1.0).std() < 0.6 * np.abs(raw[near] - 1.0).std()
    assert np.all(np.abs(smooth[495:500] - 1.0) < 0.011)  # no beam pulled towards 2 m
    assert np.all(np.abs(smooth[500:505] - 2.0) < 0.011)
    assert np.all(np.abs(smooth[695:700] - 2.0) < 0.011)  # nor towards the far no-return
    assert np.all(smooth[700:720] == RANGE_MAX)
    assert np.abs(smooth[far] - 2.0).max() < 0.011
