"""Tiny analytic worlds and an exact ray caster for perception tests.

Independent of ``sim/`` on purpose: the tests check perception against
geometry written down by hand, not against another part of the project.
Walls are zero-thickness segments (x0, y0, x1, y1) in a world frame; the
robot's pose (x, y, heading) places the laser.
"""

from __future__ import annotations

import math

import numpy as np
import numpy.typing as npt

from pico.perception.params import PerceptionConfig
from pico.perception.scan import CleanScan, Rejected, clean_scan
from pico.types import LaserScan

Wall = tuple[float, float, float, float]

BEAMS = 1000
ANGLE_MIN, ANGLE_MAX = -2.0, 2.0
RANGE_MIN, RANGE_MAX = 0.01, 10.0


def cast(
    walls: list[Wall],
    pose: tuple[float, float, float] = (0.0, 0.0, 0.0),
    noise: float = 0.0,
    rng: np.random.Generator | None = None,
    miss: float = 0.0,
) -> LaserScan:
    """PICO's 1000-beam scan of ``walls`` from ``pose``: nearest hit per beam, ``miss`` if none."""
    angles = ANGLE_MIN + (ANGLE_MAX - ANGLE_MIN) / (BEAMS - 1) * np.arange(BEAMS)
    heading = pose[2] + angles
    d = np.stack((np.cos(heading), np.sin(heading)), axis=1)[:, None, :]  # (B, 1, 2)
    w = np.asarray(walls, dtype=np.float64).reshape(-1, 4)
    p, e = w[None, :, 0:2] - np.array(pose[:2]), w[None, :, 2:4] - w[None, :, 0:2]  # (1, W, 2)
    denom = d[..., 0] * e[..., 1] - d[..., 1] * e[..., 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (p[..., 0] * e[..., 1] - p[..., 1] * e[..., 0]) / denom
        u = (p[..., 0] * d[..., 1] - p[..., 1] * d[..., 0]) / denom
    hit = (np.abs(denom) > 1e-12) & (u >= 0.0) & (u <= 1.0) & (t > 0.0)
    dist = np.where(hit, t, np.inf).min(axis=1)
    if noise > 0.0:
        gen = rng if rng is not None else np.random.default_rng(0)
        dist = dist + gen.uniform(-noise, noise, dist.size)
    ranges = np.where(np.isfinite(dist) & (dist <= RANGE_MAX), dist, miss)
    return scan_of(ranges)


def scan_of(ranges: npt.ArrayLike, angle_min: float = ANGLE_MIN, angle_max: float = ANGLE_MAX) -> LaserScan:
    return LaserScan(
        range_min=RANGE_MIN,
        range_max=RANGE_MAX,
        angle_min=angle_min,
        angle_max=angle_max,
        angle_increment=(ANGLE_MAX - ANGLE_MIN) / (BEAMS - 1),
        ranges=np.asarray(ranges, dtype=np.float32),
        timestamp=0.0,
    )


def rotate(walls: list[Wall], angle: float) -> list[Wall]:
    """The walls turned by ``angle`` about the origin."""
    c, s = math.cos(angle), math.sin(angle)
    return [(c * x0 - s * y0, s * x0 + c * y0, c * x1 - s * y1, s * x1 + c * y1) for x0, y0, x1, y1 in walls]


def corridor() -> list[Wall]:
    """A straight 1 m corridor along +x, open at the far end (6 m)."""
    return [(-3.0, -0.5, 6.0, -0.5), (-3.0, 0.5, 6.0, 0.5)]


def t_junction() -> list[Wall]:
    """The 1 m corridor meets a crossing 1 m corridor (x from 3 to 4): convex corners at (3, +-0.5)."""
    return [
        (-3.0, -0.5, 3.0, -0.5),
        (-3.0, 0.5, 3.0, 0.5),
        (3.0, 0.5, 3.0, 6.0),
        (3.0, -0.5, 3.0, -6.0),
        (4.0, -6.0, 4.0, 6.0),
    ]


def dead_end(width: float, depth: float = 1.0, end_x: float = 1.5) -> list[Wall]:
    """A dead end of ``width`` x ``depth`` (end wall at ``end_x``) off a 3 m wide room."""
    h, mouth = 0.5 * width, end_x - depth
    return [
        (end_x, -h, end_x, h),  # end wall: the door
        (mouth, -h, end_x, -h),
        (mouth, h, end_x, h),
        (mouth, -h, mouth, -1.5 - h),  # the room's wall the dead end opens from
        (mouth, h, mouth, 1.5 + h),
        (mouth, -1.5 - h, -3.0, -1.5 - h),
        (mouth, 1.5 + h, -3.0, 1.5 + h),
    ]


def s_curve() -> list[Wall]:
    """A step seen from (0, 1): walls 1-2 and 3-4 leave the middle wall 2-3 to opposite sides."""
    return [(1.0, -0.5, 2.0, -0.5), (2.0, -0.5, 2.0, 0.5), (2.0, 0.5, 3.0, 0.5)]


def params(**changes: object) -> PerceptionConfig:
    """The shipped perception parameters, with ``changes``."""
    from dataclasses import replace

    from pico.config import default_config

    return replace(default_config().perception, **changes)  # type: ignore[arg-type]


def cleaned(scan: LaserScan) -> CleanScan:
    """``scan`` as the controller cleans it; the test's scan must have a usable header."""
    result = clean_scan(scan, params().range_step, past_dropouts=params().mend_past_dropouts)
    assert not isinstance(result, Rejected), result.reason
    return result
