"""The heading anchor on synthetic scans: odometry drifts tens of degrees, the maze's axes hold the heading."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from pico.brain import axes_seen
from pico.config import default_config
from pico.mapping.anchor import AxisSighting, HeadingAnchor, axis_scatter
from pico.mapping.params import anchor_params
from pico.perception.pipeline import perceive
from pico.types import Odometry, Pose2D, wrap_angle
from tests.perception.scenes import rotate
from tests.synthetic import ascii_walls, scan_from

CFG = default_config()

# A ring corridor around one block: PICO can drive round it for ever.
RING = """
+--+--+--+
|        |
+  +--+  +
|  |  |  |
+  +--+  +
|        |
+--+--+--+
"""
LAYOUT = math.radians(4.0)  # the layout is rotated, as EMC mazes are


def ring_route(laps: int, step: float = 0.05, turn_step: float = 0.06) -> list[Pose2D]:
    """True poses round the ring (cell centres of the outer cells), counter-clockwise, in the maze frame."""
    corners = [(0.5, -2.5), (2.5, -2.5), (2.5, -0.5), (0.5, -0.5)]
    poses: list[Pose2D] = []
    heading = 0.0
    for _ in range(laps):
        for i, (x0, y0) in enumerate(corners):
            x1, y1 = corners[(i + 1) % 4]
            n = round(math.dist((x0, y0), (x1, y1)) / step)
            poses += [Pose2D(x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, heading) for k in range(n)]
            target = heading + 0.5 * math.pi
            while heading < target:  # the corner, turned on the spot
                heading = min(target, heading + turn_step)
                poses.append(Pose2D(x1, y1, heading))
    return poses


def in_layout(p: Pose2D) -> Pose2D:
    c, s = math.cos(LAYOUT), math.sin(LAYOUT)
    return Pose2D(c * p.x - s * p.y, s * p.x + c * p.y, p.a + LAYOUT)


def drifting_odometry(truth: list[Pose2D], bias: float, dt: float) -> list[Odometry]:
    """Odometry integrated from the true motion, with ``bias`` rad of unseen yaw each step (wheel slip)."""
    odom = [Odometry(0.0, 0.0, 0.0, 0.0)]
    a = 0.0
    for k in range(1, len(truth)):
        prev, now = truth[k - 1], truth[k]
        # The body-frame step, as the wheels report it.
        c, s = math.cos(prev.a), math.sin(prev.a)
        dx, dy = now.x - prev.x, now.y - prev.y
        fx, fy = c * dx + s * dy, -s * dx + c * dy
        ca, sa = math.cos(a), math.sin(a)
        last = odom[-1]
        a += wrap_angle(now.a - prev.a) + bias
        odom.append(Odometry(last.x + ca * fx - sa * fy, last.y + sa * fx + ca * fy, wrap_angle(a), k * dt))
    return odom


def heading_errors(bias: float, laps: int = 2) -> tuple[float, float, HeadingAnchor]:
    """Worst raw and anchored heading errors (rad) over the route, and the anchor."""
    walls = rotate(ascii_walls(RING), LAYOUT)
    truth = [in_layout(p) for p in ring_route(laps)]
    dt = 0.05
    odom = drifting_odometry(truth, bias, dt)
    anchor = HeadingAnchor(anchor_params(CFG))
    raw = anchored = 0.0
    start = truth[0].a
    rng = np.random.default_rng(5)
    for k, (pose, reading) in enumerate(zip(truth, odom, strict=True)):
        scan = scan_from(walls, pose, noise=0.005 * rng.random(), stamp=k * dt)
        anchor.observe(axes_seen(perceive(scan, CFG.perception), CFG), reading)
        true_heading = pose.a - start
        raw = max(raw, abs(wrap_angle(reading.a - true_heading)))
        anchored = max(anchored, abs(wrap_angle(anchor.correction.apply(reading).a - true_heading)))
    return raw, anchored, anchor


def test_the_maze_holds_the_heading_while_odometry_drifts_tens_of_degrees() -> None:
    raw, anchored, anchor = heading_errors(bias=0.001)
    assert raw > math.radians(30.0)
    assert anchored < math.radians(2.0)
    assert anchor.rejected < 0.1 * anchor.accepted


def test_the_axes_of_a_rotated_layout_are_learned_from_the_first_scans() -> None:
    walls = rotate(ascii_walls(RING), LAYOUT)
    anchor = HeadingAnchor(anchor_params(CFG))
    start = in_layout(Pose2D(0.5, -2.5, math.radians(-7.0)))  # PICO 7 degrees off the layout's axes
    for k in range(CFG.mapping.axis_learn_scans):
        scan = scan_from(walls, start, noise=0.005, stamp=0.05 * k)
        anchor.observe(axes_seen(perceive(scan, CFG.perception), CFG), Odometry(0.0, 0.0, 0.0, 0.05 * k))
    assert anchor.axis is not None
    assert abs(math.degrees(anchor.axis) - 7.0) < 0.5  # the map frame is odometry's start frame


def learned(axis: float = 0.0) -> HeadingAnchor:
    anchor = HeadingAnchor(anchor_params(CFG))
    anchor.axis = axis
    return anchor


def test_a_sighting_beyond_the_gate_is_not_used() -> None:
    anchor = learned()
    odom = Odometry(1.0, 2.0, 0.0, 0.0)
    off = CFG.mapping.heading_gate + 0.05
    assert not anchor.observe(AxisSighting(off, 5.0, 0.0), odom)
    assert anchor.correction.apply(odom) == odom
    assert anchor.observe(AxisSighting(0.5 * off, 5.0, 0.0), odom)


def test_a_sighting_with_too_little_wall_is_not_used() -> None:
    anchor = learned()
    odom = Odometry(0.0, 0.0, 0.0, 0.0)
    weak = 0.5 * CFG.mapping.heading_min_support
    assert not anchor.observe(AxisSighting(0.05, weak, 0.0), odom)
    assert not anchor.observe(AxisSighting(None, 5.0, 0.0), odom)
    assert anchor.correction.apply(odom) == odom


def test_the_heading_unwraps_to_the_nearest_of_the_four_axes() -> None:
    """Odometry says 88 degrees, the walls say 1 degree off an axis: the heading is 89, not 1."""
    anchor = HeadingAnchor(replace(anchor_params(CFG), gain=1.0))
    anchor.axis = 0.0
    odom = Odometry(0.0, 0.0, math.radians(88.0), 0.0)
    assert anchor.observe(
        AxisSighting(math.radians(-1.0), 5.0, 0.0), odom
    )  # walls at -1 deg: heading +1 mod 90
    assert math.isclose(math.degrees(anchor.correction.apply(odom).a), 91.0, abs_tol=1e-9)


def test_a_correction_does_not_move_pico() -> None:
    anchor = HeadingAnchor(replace(anchor_params(CFG), gain=1.0))
    anchor.axis = 0.0
    odom = Odometry(3.0, -1.0, 0.05, 0.0)
    assert anchor.observe(AxisSighting(0.0, 5.0, 0.0), odom)
    here = anchor.correction.apply(odom)
    assert math.isclose(here.x, 3.0) and math.isclose(here.y, -1.0)
    assert abs(here.a) < 1e-12


def test_the_axes_scatter_tells_exact_walls_from_jittered_ones() -> None:
    window = math.radians(CFG.perception.snap_tolerance)
    lengths = [1.0, 1.0, 2.0, 1.0, 0.5, 1.0]
    exact = [0.0, math.pi / 2, 0.0005, -math.pi / 2 - 0.0005, math.pi, 0.0]
    jittered = [0.01, math.pi / 2 - 0.008, -0.012, 0.006, math.pi + 0.015, -0.004]
    sure, walls = axis_scatter(exact, lengths, 0.0, window)
    loose, _ = axis_scatter(jittered, lengths, 0.0, window)
    assert sure < math.radians(0.03) < math.radians(0.3) < loose < math.radians(1.0)
    assert math.isclose(walls, 6.5**2 / 8.25)  # by length: the long wall counts more, the short less
    # A wall off the axes by more than the window (a diagonal, clutter) is not the axes' scatter.
    assert axis_scatter([*exact, 0.5], [*lengths, 3.0], 0.0, window) == (sure, walls)
    assert axis_scatter([0.0], [1.0], 0.0, window) == (math.inf, 0.0)  # one wall: no scatter
    assert axis_scatter(exact, lengths, None, window) == (math.inf, 0.0)


def test_the_anchor_says_the_heading_the_scan_s_axes_gave() -> None:
    anchor = learned()
    odom = Odometry(0.0, 0.0, math.radians(30.0), 0.0)
    assert anchor.observe(AxisSighting(math.radians(-30.5), 5.0, 0.0), odom)
    assert anchor.sighted is not None and math.isclose(math.degrees(anchor.sighted), 30.5, abs_tol=1e-9)
    assert not anchor.observe(AxisSighting(None, 5.0, 0.0), odom)
    assert anchor.sighted is None
