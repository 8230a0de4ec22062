"""The controller's pose estimate against the simulator's truth, over one attempt (the report's errors).

The map frame starts at the start pose (docs/recording.md): the truth in the
map frame is the start pose's inverse composed with the true pose.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pico.types import Odometry, Pose2D, wrap_angle
from sim.referee import AttemptReport


class EstimateErrors:
    """Position and heading errors of samples taken along an attempt."""

    def __init__(self, start: Pose2D) -> None:
        self._from_world = start.inverse()
        self.position: list[float] = []  # m
        self.heading: list[float] = []  # rad, absolute
        self.odometry: list[float] = []  # m: odometry's own position error, what the estimate corrects

    def add(self, estimate: Odometry, odometry: Odometry, truth_in_world: Pose2D) -> None:
        truth = self._from_world.compose(truth_in_world)
        self.position.append(math.hypot(estimate.x - truth.x, estimate.y - truth.y))
        self.heading.append(abs(wrap_angle(estimate.a - truth.a)))
        self.odometry.append(math.hypot(odometry.x - truth.x, odometry.y - truth.y))

    def into(self, report: AttemptReport) -> AttemptReport:
        """The report with the errors filled in (unchanged when nothing was sampled)."""
        if not self.position:
            return report
        return dataclasses.replace(
            report,
            pose_error_max_m=max(self.position),
            pose_error_median_m=float(np.median(self.position)),
            heading_error_max_deg=math.degrees(max(self.heading)),
        )
