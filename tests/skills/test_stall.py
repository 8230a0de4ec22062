"""Stall and oscillation verdicts over a window of poses."""

from __future__ import annotations

import numpy as np

from pico.skills.stall import Motion, StallParams, motion_verdict

P = StallParams(window=3.0, min_progress=0.05, reversals=4, min_swing=0.04, min_heading_swing=0.08)
T = np.linspace(0.0, 3.0, 61)
ZERO = np.zeros_like(T)
rng = np.random.default_rng(7)


def test_driving_on_is_moving() -> None:
    assert motion_verdict(T, 0.4 * T, ZERO, ZERO, P) is Motion.MOVING


def test_standing_with_odometry_noise_is_a_stall() -> None:
    noise = rng.uniform(-0.002, 0.002, T.size)
    assert motion_verdict(T, noise, noise[::-1], ZERO, P) is Motion.STALLED


def test_swinging_sideways_without_progress_is_an_oscillation() -> None:
    y = 0.1 * np.sin(2.0 * np.pi * 1.0 * T)
    assert motion_verdict(T, 0.005 * T, y, ZERO, P) is Motion.OSCILLATING


def test_heading_swinging_on_the_spot_is_an_oscillation() -> None:
    a = 0.3 * np.sin(2.0 * np.pi * 1.0 * T)
    assert motion_verdict(T, ZERO, ZERO, a, P) is Motion.OSCILLATING


def test_a_gentle_weave_while_making_progress_is_moving() -> None:
    y = 0.1 * np.sin(2.0 * np.pi * 1.0 * T)
    assert motion_verdict(T, 0.3 * T, y, ZERO, P) is Motion.MOVING


def test_noise_at_a_bin_edge_is_not_a_swing() -> None:
    # Flicker of 1 mm around 0.02 m (the edge of a half-swing bin) while driving slowly.
    y = 0.02 + 0.001 * np.where(np.arange(T.size) % 2 == 0, 1.0, -1.0)
    assert motion_verdict(T, 0.1 * T, y, ZERO, P) is Motion.MOVING


def test_too_little_history_is_no_verdict() -> None:
    short = T[T <= 1.0]
    assert motion_verdict(short, short * 0.0, short * 0.0, short * 0.0, P) is Motion.MOVING
