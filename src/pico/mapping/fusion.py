"""The whole pose fused by information: a match's (x, y, a) weighed against the seed's in one 3 x 3 step.

The seed is the estimate carried by odometry since the last match; its
covariance (x, y, a) grows with odometry's travel and turning
(``grown``). A match's Gauss-Newton information counts each beam's residual
as spread by ``robust_scale`` (5 cm, conservative for the position fusion it
was tuned with); for the heading that spread is ``beam_sigma``, so the
heading's row and column are scaled by ``robust_scale / beam_sigma``
(``heading_scaled``). Scaling the heading's axis leaves the position's
information with the heading marginalised out as it was: with a seed heading
known to nothing, the fusion is the position-only ``localiser.fused`` to
rounding, and the match's heading taken whole.

Why joint, not ``info[2, 2]`` nor the heading block with the translation
marginalised out: the match's heading and its position are tied by the lever
of its beams (a turn about PICO moves the far walls), so how much heading a
match says depends on how well the seed already holds the position; the 3 x 3
update weighs that by itself, between ``info[2, 2]`` (position known) and the
marginal (position free). Pure: no IO, no clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.mapping.matcher import Match
from pico.types import FloatArray, Pose2D, wrap_angle

_TINY3 = np.eye(3) * 1e-12  # m^2, rad^2: keeps an exact seed's covariance invertible


@dataclass(frozen=True, slots=True)
class HeadingFusionParams:
    turn_drift: float  # rad/sqrt(rad): odometry's heading random walk per radian turned
    travel_drift: float  # rad/sqrt(m): its heading walk per metre driven (the wheels' yaw bias, not learned)
    beam_sigma: float  # m: a beam's residual spread as the heading fusion counts it
    floor: float  # rad: the seed's heading sigma never falls under this (repeated views are not new)
    gate: float  # [-] a heading innovation past this many sigmas is not fused (the seed's heading kept); 0: none


def grown(
    covariance: FloatArray, travel: float, turn: float, position_drift: float, p: HeadingFusionParams
) -> None:
    """Odometry's random walk over ``travel`` m driven and ``turn`` rad turned added to the seed's
    (x, y, a) ``covariance`` in place."""
    q = position_drift**2 * travel
    covariance[0, 0] += q
    covariance[1, 1] += q
    covariance[2, 2] += p.turn_drift**2 * abs(turn) + p.travel_drift**2 * travel


def heading_scaled(information: FloatArray, scale: float) -> FloatArray:
    """``information`` with its heading axis in units ``scale`` times finer: D I D, D = diag(1, 1, scale)."""
    d = np.array([1.0, 1.0, scale])
    return np.asarray(information * np.outer(d, d), np.float64)


def fused_pose(
    seed: Pose2D,
    covariance: FloatArray,
    m: Match,
    *,
    pinned_only: bool,
    heading_scale: float,
    p: HeadingFusionParams,
) -> tuple[Pose2D, FloatArray]:
    """The match's pose weighed against ``seed`` (its (x, y, a) ``covariance``) by their information;
    the covariance after.

    ``pinned_only`` (a corridor): the direction the walls leave free (the least-pinned of the
    translation's information, the heading marginalised out, as ``localiser.fused``) carries no
    information; the heading and the across direction keep theirs and their tie.
    """
    info = heading_scaled(m.information, heading_scale)
    # Matches of one view while PICO stands (a ring's 5 s) are not independent: fused as if they
    # were, the heading's variance fell to 0.02 degrees and the seed then took nothing right (gen:44).
    covariance = covariance.copy()
    covariance[2, 2] = max(covariance[2, 2], p.floor**2)
    turn = wrap_angle(m.pose.a - seed.a)
    if p.gate > 0.0 and info[2, 2] > 0.0 and turn**2 > p.gate**2 * (covariance[2, 2] + 1.0 / info[2, 2]):
        # A heading the seed and the match's own information cannot both hold (gen:44: a partial
        # match 3.2 degrees off, 9 sigmas): its heading is not fused, the position is, about the seed's.
        keep = np.diag([1.0, 1.0, 0.0])
        info = keep @ info @ keep
    if pinned_only:
        t = info[:2, :2]
        if info[2, 2] > 0.0:
            t = t - np.outer(info[:2, 2], info[2, :2]) / info[2, 2]
        _, vectors = np.linalg.eigh(t)
        free = np.array([vectors[0, 0], vectors[1, 0], 0.0])  # along the corridor
        keep = np.eye(3) - np.outer(free, free)
        info = keep @ info @ keep
    after = np.asarray(np.linalg.inv(np.linalg.inv(covariance + _TINY3) + info), np.float64)
    innovation = np.array([m.pose.x - seed.x, m.pose.y - seed.y, wrap_angle(m.pose.a - seed.a)])
    shift = after @ info @ innovation
    a = wrap_angle(seed.a + float(shift[2]))
    return Pose2D(seed.x + float(shift[0]), seed.y + float(shift[1]), a), after


def doubted(track_xy: float, track_angle: float) -> FloatArray:
    """The covariance of a pose in doubt (a lost streak ended): the tracking window's, so the next
    match is taken nearly whole."""
    return np.diag([track_xy**2, track_xy**2, math.radians(track_angle) ** 2])
