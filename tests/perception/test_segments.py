"""Line segments: split-and-merge over runs, end kinds, robustness to bad beams."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.perception.preprocess import preprocess
from pico.perception.runs import EndKind, find_runs
from pico.perception.segments import (
    Segment,
    _dissolve_chamfers,
    _moment_table,
    _not_merged,
    extract_segments,
    fit_lines,
)
from tests.perception.scenes import (
    Wall,
    cast,
    cleaned,
    corridor,
    dead_end,
    params,
    rotate,
    scan_of,
    t_junction,
)


def segments_of(
    walls: list[Wall], pose: tuple[float, float, float] = (0.0, 0.0, 0.0), **kw: object
) -> tuple[Segment, ...]:
    p = params()
    return extract_segments(find_runs(preprocess(cleaned(cast(walls, pose, **kw)), p), p), p)  # type: ignore[arg-type]


def test_a_corridor_is_two_straight_walls() -> None:
    segs = segments_of(corridor(), noise=0.01, rng=np.random.default_rng(1))
    assert len(segs) == 2
    right, left = segs
    for seg, y in ((right, -0.5), (left, 0.5)):
        assert abs(seg.cy - y) < 0.005
        assert abs(math.sin(seg.angle)) < 0.01
        assert seg.rms < 0.01
    assert right.angle == pytest.approx(0.0, abs=0.01)  # scanned right to left: away from PICO
    assert abs(left.angle) == pytest.approx(math.pi, abs=0.01)  # and back towards it
    assert right.start_kind is EndKind.SCAN_EDGE and left.end_kind is EndKind.SCAN_EDGE
    # Far down the corridor the walls are seen edge-on, sparsely: they are not cut there.
    assert right.x1 > 5.5 and left.x0 > 5.5
    assert right.end_kind is EndKind.NO_RETURN and left.start_kind is EndKind.NO_RETURN


def test_a_t_junction_ends_the_corridor_walls_at_range_jumps() -> None:
    segs = segments_of(t_junction())
    assert [s.end_kind for s in segs] == [EndKind.JUMP_NEAR, EndKind.JUMP_FAR, EndKind.SCAN_EDGE]
    assert [s.start_kind for s in segs] == [EndKind.SCAN_EDGE, EndKind.JUMP_FAR, EndKind.JUMP_NEAR]
    far = segs[1]
    assert far.cx == pytest.approx(4.0, abs=1e-6)
    assert far.y0 == pytest.approx(-0.667, abs=0.02) and far.y1 == pytest.approx(0.667, abs=0.02)


def test_walls_meeting_at_a_corner_are_split_there_and_joined() -> None:
    segs = segments_of(dead_end(1.0), noise=0.01, rng=np.random.default_rng(2))
    assert len(segs) == 7
    end_wall = segs[3]
    assert end_wall.cx == pytest.approx(1.5, abs=0.005)
    assert end_wall.length == pytest.approx(1.0, abs=0.03)
    assert all(s.end_kind is EndKind.JOINED for s in segs[:-1])
    assert all(s.start_kind is EndKind.JOINED for s in segs[1:])


def test_a_wall_three_degrees_off_axis_is_still_one_segment() -> None:
    tilt = math.radians(3.0)
    segs = segments_of(rotate(corridor(), tilt), noise=0.01, rng=np.random.default_rng(3))
    assert len(segs) == 2
    assert math.sin(segs[0].angle - tilt) == pytest.approx(0.0, abs=0.005)


def test_dropouts_and_outliers_do_not_break_a_wall() -> None:
    scan = cast(corridor(), noise=0.01, rng=np.random.default_rng(4))
    ranges = np.array(scan.ranges)
    ranges[[100, 101, 102, 300, 650, 800]] = 0.0  # dropouts (the 2017 simulator's miss value)
    ranges[[200, 700]] = np.nan
    ranges[250] = 6.0  # a wild reading
    ranges[[400, 401]] = [0.2, 0.21]  # two of them, close together
    ranges[[600, 601]] = [3.0, 7.0]  # two of them, far apart
    ranges[[550, 551]] = [0.0, 8.0]  # a dropout beside a wild reading
    p = params()
    segs = extract_segments(find_runs(preprocess(cleaned(scan_of(ranges)), p), p), p)
    assert len(segs) == 2
    assert all(s.rms < 0.01 for s in segs)


def test_too_few_points_make_no_segment() -> None:
    ranges = np.zeros(1000)
    ranges[500:503] = 1.0
    p = params()
    assert extract_segments(find_runs(preprocess(cleaned(scan_of(ranges)), p), p), p) == ()


def test_pieces_of_one_straight_wall_are_merged_and_pieces_across_a_corner_or_two_runs_are_not() -> None:
    p = params()
    # Three pieces: 0 and 1 on one straight wall (a bend of 1 degree, well inside the fit's
    # tolerance), 2 turning away from 1 by 90 degrees; then the same with 1 and 2 in other runs.
    t = np.linspace(0.0, 1.0, 40)
    bend = math.radians(1.0)
    xs = [t, 1.0 + t * math.cos(bend), np.full(40, 1.0 + math.cos(bend))]
    ys = [np.full(40, -0.5), -0.5 + t * math.sin(bend), -0.5 + math.sin(bend) + 0.1 + t]
    x, y = np.concatenate(xs), np.concatenate(ys)
    starts = np.array([0, 40, 80])
    moments = np.add.reduceat(_moment_table(x, y), starts, axis=1)
    fits = fit_lines(moments)
    assert _not_merged(moments, fits, np.array([0, 0, 0]), p).tolist() == [True, False, True]
    assert _not_merged(moments, fits, np.array([0, 1, 2]), p).tolist() == [True, True, True]


def test_a_short_piece_cut_across_a_corner_is_given_back_to_its_two_walls() -> None:
    p = params()
    # A wall along y = 0 to the corner (1, 0), a wall up x = 1 from it, and between them a short
    # piece cut across the corner (a split a few beams off it), all one run.
    t = np.linspace(0.0, 1.0, 30)
    xs = [0.96 * t, np.array([0.975, 0.99, 1.0]), np.full(30, 1.0)]
    ys = [np.zeros(30), np.array([0.0, 0.01, 0.025]), 0.04 + 0.96 * t]
    x, y = np.concatenate(xs), np.concatenate(ys)
    starts = np.array([0, 30, 33])
    fits = fit_lines(np.add.reduceat(_moment_table(x, y), starts, axis=1))
    walls = _dissolve_chamfers(x, y, starts, fits, run_of=np.array([0, 0, 0]), params=p)
    assert walls.size == 2 and walls[0] == 0 and 30 <= walls[1] <= 33
    # Pieces of three runs are three surfaces: nothing is given back.
    apart = _dissolve_chamfers(x, y, starts, fits, run_of=np.array([0, 1, 2]), params=p)
    assert apart.tolist() == [0, 30, 33]
