"""Odometry's heading error learned on line: a Kalman filter over the heading and a yaw bias.

A three-omni-wheel base whose wheels roll a little more or less than their
encoders say turns by a fixed share of each increment: the true heading
increment is odometry's plus ``b . (dx, dy, da)``, with (dx, dy, da) the
increment in the body frame and ``b`` (rad per metre along x and y, rad per
rad turned) the heading row of the wheels' calibration error. The position
rows of that error (a percent of a 5 cm step between matches) are left out.
On top, odometry's heading walks at random with the turning (wheel slip):
``heading_drift``^2 per radian turned.

State: the heading's error against the prediction (kept in the localiser's
correction, so here only its variance) and ``b``; covariance 4 x 4. Each
scan's increment turns the prediction by ``b . u`` (``turn``); each accepted
match is a measurement of the heading with the match's own heading
information (``fuse``; with ``fuse_heading`` off the heading takes the match
whole and only ``b`` learns from it). Each term of ``b`` moves with a random walk of
``bias_walk``^2 per metre driven along its axis (per radian turned for the
turning term): the wheels' errors change with the floor (the simulator
redraws them every few seconds), and a term the motion does not excite
cannot be seen to change. Pure: no IO, no clock.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from pico.types import FloatArray, Odometry, wrap_angle


@dataclass(frozen=True, slots=True)
class BiasParams:
    heading_drift: float  # rad/sqrt(rad): odometry's heading random walk per radian turned
    bias_walk: float  # rad/m per sqrt(m): how fast the bias may change with travel
    bias_sigma: float  # rad/m: the bias's spread at the start (the wheels' tolerance)
    fuse_heading: bool  # the heading weighs each match against the prediction; False: takes it whole


def body_increment(last: Odometry, now: Odometry) -> tuple[float, float, float]:
    """Odometry's increment from ``last`` to ``now`` in ``last``'s body frame: (dx m, dy m, da rad).

    Plain floats: it runs every scan, where a small numpy array costs more than the arithmetic.
    """
    c, s = math.cos(last.a), math.sin(last.a)
    dx, dy = now.x - last.x, now.y - last.y
    return c * dx + s * dy, -s * dx + c * dy, wrap_angle(now.a - last.a)


def heading_information(information: FloatArray) -> float:
    """A match's heading information (1/rad^2) with its position marginalised out: what the walls
    say of the heading whatever the position (a corridor's length left free costs it nothing)."""
    try:
        covariance = np.linalg.inv(information)
    except np.linalg.LinAlgError:
        return 0.0
    variance = float(covariance[2, 2])
    return 1.0 / variance if variance > 0.0 and math.isfinite(variance) else 0.0


class OdometryBias:
    """The yaw bias of odometry's increments and the predicted heading's variance."""

    def __init__(self, p: BiasParams) -> None:
        self.p = p
        self._bias = (0.0, 0.0, 0.0)  # rad/m along x, rad/m along y, rad/rad turned
        self.covariance = np.zeros((4, 4))  # (heading, bias): the start heading is exact
        self.covariance[1:, 1:] = np.eye(3) * p.bias_sigma**2
        # Odometry since the last fusion, applied to the covariance at the next one (the transition
        # is linear in the increments, so their sums are exact).
        self._increments = [0.0, 0.0, 0.0]
        self._moved = [0.0, 0.0, 0.0]  # |dx| m, |dy| m, |da| rad summed: each bias term walks with its own

    def turn(self, increment: tuple[float, float, float]) -> float:
        """The heading the bias adds to one odometry increment (rad); the increment is kept for ``fuse``."""
        for k, v in enumerate(increment):
            self._increments[k] += v
            self._moved[k] += abs(v)
        return sum(b * v for b, v in zip(self._bias, increment, strict=True))

    @property
    def bias(self) -> FloatArray:
        """b: rad per metre along x and along y, rad per rad turned."""
        return np.array(self._bias)

    @bias.setter
    def bias(self, value: FloatArray) -> None:
        self._bias = (float(value[0]), float(value[1]), float(value[2]))

    def predicted_variance(self) -> float:
        """The predicted heading's variance now (rad^2)."""
        self._predict()
        return float(self.covariance[0, 0])

    def fuse(self, innovation: float, information: float) -> float:
        """A match's heading against the prediction (its ``innovation``, rad), weighed by its heading
        ``information`` (1/rad^2); the share of the innovation the heading takes. The bias learns the rest.
        """
        self._predict()
        if information <= 0.0 or not math.isfinite(information):
            return 0.0
        p = self.covariance
        gain = p[:, 0] / (p[0, 0] + 1.0 / information)
        self.bias = self.bias + gain[1:] * innovation
        self.covariance = p - np.outer(gain, p[0, :])
        if not self.p.fuse_heading:
            # The heading is the match's: the bias learns as above, the heading starts afresh from it.
            self._heading_from(1.0 / information)
            return 1.0
        return float(gain[0])

    def doubt_heading(self, variance: float) -> None:
        """The heading is in doubt (a lost streak ended): the next match is taken nearly whole."""
        self._predict()
        self._heading_from(variance)

    def _heading_from(self, variance: float) -> None:
        """A heading of ``variance`` known apart from the bias (no correlation with it)."""
        self.covariance[0, :] = 0.0
        self.covariance[:, 0] = 0.0
        self.covariance[0, 0] = variance

    def _predict(self) -> None:
        """Carry the covariance over the odometry since the last call."""
        moved = np.array(self._moved)
        if not moved.any():
            return
        f = np.eye(4)
        f[0, 1:] = self._increments
        # A term walks only with its own motion: one the motion does not excite cannot be seen to change.
        q = np.concatenate(([self.p.heading_drift**2 * moved[2]], self.p.bias_walk**2 * moved))
        self.covariance = f @ self.covariance @ f.T + np.diag(q)
        self._increments = [0.0, 0.0, 0.0]
        self._moved = [0.0, 0.0, 0.0]
