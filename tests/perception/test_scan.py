"""Cleaning a scan once: the header checked, no-return beams, lone wild readings, smoothing on top."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from pico.perception.preprocess import preprocess
from pico.perception.scan import Rejected, beams_for, clean_scan, header_fault, mend_lone_readings
from tests.perception.scenes import BEAMS, RANGE_MAX, cleaned, params, scan_of


def test_readings_outside_the_range_or_not_finite_are_no_return_read_as_far() -> None:
    ranges = np.full(BEAMS, 2.0)
    bad = {10: 0.0, 12: math.inf, 14: math.nan, 16: 10.5, 18: -1.0, 20: -math.inf, 22: RANGE_MAX}
    for i, v in bad.items():
        ranges[i] = v
    scan = cleaned(scan_of(ranges))
    assert np.all(scan.ranges[list(bad)] == 2.0)  # lone misses inside a wall are mended
    ranges[100:110] = math.nan  # a real no-return stretch
    ranges[200:203] = 0.005  # below range_min
    scan = cleaned(scan_of(ranges))
    assert not scan.valid[100:110].any() and np.all(scan.ranges[100:110] == RANGE_MAX)
    assert not scan.valid[201] and scan.ranges[201] == RANGE_MAX
    assert np.array_equal(scan.valid, scan.ranges < RANGE_MAX)  # one meaning of "a return"
    assert np.all(np.isfinite(scan.x)) and np.all(np.isfinite(scan.y))


def test_points_are_in_the_robot_frame_with_beam_zero_rightmost() -> None:
    scan = cleaned(scan_of(np.full(BEAMS, 1.0)))
    assert math.isclose(scan.angles[0], -2.0) and math.isclose(scan.angles[-1], 2.0)
    assert scan.y[0] < 0.0 < scan.y[-1]  # rightmost first, leftmost last
    mid = BEAMS // 2
    assert scan.x[mid] > 0.99 and abs(scan.y[mid]) < 0.01  # straight ahead is +x


def test_the_beams_of_one_header_are_computed_once() -> None:
    a, b = cleaned(scan_of(np.full(BEAMS, 1.0))), cleaned(scan_of(np.full(BEAMS, 2.0)))
    assert a.beams is b.beams and a.beams is beams_for(-2.0, 4.0 / (BEAMS - 1), BEAMS)
    assert not a.beams.cos.flags.writeable


def test_a_single_wild_reading_inside_a_wall_is_replaced_and_a_step_is_kept() -> None:
    ranges = np.where(np.arange(BEAMS) < 500, 1.0, 2.0)
    ranges[300] = 7.3
    ranges[700] = 1.2
    scan = cleaned(scan_of(ranges))
    assert scan.ranges[300] == 1.0 and scan.ranges[700] == 2.0
    assert np.array_equal(scan.ranges, np.where(np.arange(BEAMS) < 500, 1.0, 2.0))  # the step stays put
    assert scan.valid.all()


def test_only_lone_readings_are_mended() -> None:
    r = np.array(
        [1.0, 1.0, 5.0, 1.0, 1.0, 2.0, 2.0, 2.04, 0.3, 2.0, 10.0, 10.0, 1.0, 10.0, 10.0, 3.0, 7.0, 1.0]
    )
    want = [1.0, 1.0, 1.0, 1.0, 1.0, 2.0, 2.0, 2.04, 2.02, 2.0, 10.0, 10.0, 10.0, 10.0, 10.0, 7.0, 7.0, 1.0]
    # A pair of wild readings is not lone; its inner one (3.0, nearer than both neighbours) is a spike.
    np.testing.assert_allclose(mend_lone_readings(r, 0.05, None), want)
    corner = np.array([1.0, 1.01, 1.02, 1.01, 1.0, 2.0, 2.0])  # a corner's peak and a step: not lone
    np.testing.assert_array_equal(mend_lone_readings(corner, 0.05, None), corner)


def test_a_wild_reading_between_disagreeing_neighbours_is_mended_when_it_is_nearer_than_both() -> None:
    # Down a side corridor the far wall is oblique: neighbours differ by 0.1 m, more than step.
    far_wall = np.array([3.0, 3.1, 3.2, 3.3, 3.4, 3.5])
    wild = far_wall.copy()
    wild[3] = 1.2
    np.testing.assert_allclose(mend_lone_readings(wild, 0.05, None), [3.0, 3.1, 3.2, 3.2, 3.4, 3.5])
    np.testing.assert_array_equal(mend_lone_readings(far_wall, 0.05, None), far_wall)  # the wall itself stays
    # A grazing wall's beam beside a dropout (read as range_max) stays where it is.
    grazing = np.array([2.64, 2.59, 2.54, 10.0, 2.44])
    np.testing.assert_array_equal(mend_lone_readings(grazing, 0.05, None), grazing)
    np.testing.assert_array_equal(mend_lone_readings(grazing, 0.05, grazing < 10.0), grazing)


def test_a_wild_reading_beside_a_dropout_is_mended_past_the_dropout() -> None:
    # Harsh gen:36 at 27.30 s: a wild 0.02 m and 0.2 m beside dropouts, in the front lane.
    r = np.array([1.04, 1.04, 1.03, 0.02, 10.0, 1.08, 1.06, 1.4, 1.41, 1.43, 0.2, 10.0, 1.5, 1.5])
    returns = r < 10.0
    np.testing.assert_array_equal(mend_lone_readings(r, 0.05, None), r)  # neither rule sees them
    mended = mend_lone_readings(r, 0.05, returns)
    np.testing.assert_allclose(mended[[3, 10]], [1.03, 1.43])  # each the nearer return either side
    np.testing.assert_array_equal(
        np.delete(mended, [3, 10]), np.delete(r, [3, 10])
    )  # the rest, the dropouts too
    # Two dropouts in a row are a real no-return stretch: nothing is looked past.
    wide = np.array([1.04, 1.03, 0.02, 10.0, 10.0, 1.08, 1.06])
    np.testing.assert_array_equal(mend_lone_readings(wide, 0.05, wide < 10.0), wide)
    # Looking out of the maze every beam reads no return: two wild readings one beam apart are each
    # lone between no-returns, and stay mended (harsh gen:36 at 80.40 s, past the door).
    outside = np.array([10.0, 10.0, 0.07, 10.0, 0.3, 10.0, 10.0])
    np.testing.assert_array_equal(mend_lone_readings(outside, 0.05, outside < 10.0), np.full(7, 10.0))


def test_an_array_one_beam_off_the_header_is_read_as_it_is() -> None:
    for n in (BEAMS - 1, BEAMS + 1):  # drivers round angle_max either way
        scan = cleaned(scan_of(np.full(n, 1.0)))
        assert scan.size == n and math.isclose(scan.angles[0], -2.0)


def test_an_unusable_header_is_rejected_with_its_reason() -> None:
    good = scan_of(np.full(BEAMS, 1.0))
    assert header_fault(good) is None
    for change, reason in (
        ({"angle_increment": 0.0}, "angle_increment 0.0 is not positive"),
        ({"angle_increment": -0.004}, "not positive"),
        ({"angle_increment": math.nan}, "angle_increment is nan"),
        ({"angle_min": math.inf}, "angle_min is inf"),
        ({"timestamp": math.nan}, "timestamp is nan"),
        ({"angle_max": -3.0}, "field of view"),
        ({"range_max": 0.0}, "range limits"),
        ({"range_min": -1.0}, "range limits"),
        ({"range_max": 1e9}, "range limits"),
        ({"range_max": math.nan}, "range_max is nan"),
        ({"angle_increment": 1e-9}, "finer than any laser"),
        ({"angle_increment": 4e-5}, "the header implies 100001 beams, the scan has 1000"),
        ({"ranges": np.full(500, 1.0, dtype=np.float32)}, "the header implies 1000 beams, the scan has 500"),
        ({"ranges": np.zeros(0, dtype=np.float32)}, "no beams"),
        ({"angle_increment": 1.0, "angle_max": 997.0}, "not within one turn"),
    ):
        result = clean_scan(replace(good, **change), 0.05, past_dropouts=False)
        assert isinstance(result, Rejected), change
        assert reason in result.reason, (change, result.reason)


def test_smoothing_averages_noise_but_keeps_jumps_and_no_returns_sharp() -> None:
    rng = np.random.default_rng(3)
    ranges = np.where(np.arange(BEAMS) < 500, 1.0, 2.0) + rng.uniform(-0.01, 0.01, BEAMS)
    ranges[700:720] = 0.0  # no return
    p = params(filter_window=7)
    smooth = preprocess(cleaned(scan_of(ranges)), p).ranges
    raw = preprocess(cleaned(scan_of(ranges)), params(filter_window=1)).ranges
    near, far = slice(10, 490), slice(510, 690)
    assert np.abs(smooth[near] - 1.0).std() < 0.6 * np.abs(raw[near] - 1.0).std()
    assert np.all(np.abs(smooth[495:500] - 1.0) < 0.011)  # no beam pulled towards 2 m
    assert np.all(np.abs(smooth[500:505] - 2.0) < 0.011)
    assert np.all(np.abs(smooth[695:700] - 2.0) < 0.011)  # nor towards the far no-return
    assert np.all(smooth[700:720] == RANGE_MAX)
    assert np.abs(smooth[far] - 2.0).max() < 0.011
