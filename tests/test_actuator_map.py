"""Rotate-by-angle measured in the map frame: a heading correction during the turn counts."""

from __future__ import annotations

import math

import numpy as np
import pytest

from pico.actuation import Actuator
from pico.brain import make_controller
from pico.config import default_config
from pico.intent import RotateBy
from pico.mapping.frame import MapFromOdom
from pico.runtime.runner import Runtime
from pico.types import Odometry
from tests.fakes import FakeRobot

CFG = default_config().actuation


def test_a_correction_during_the_rotation_shortens_it_by_as_much() -> None:
    """The wheels slip: odometry shows 0.2 rad less than PICO turned, and the anchor says so mid-turn."""
    correction = MapFromOdom()
    act = Actuator(CFG, lambda odom: correction.apply(odom))  # noqa: PLW0108 - the newest correction, rebound below
    heading, t, dt = 0.0, 0.0, 0.02
    for _ in range(1000):
        cmd = act.command(RotateBy(math.pi / 2, token=3), Odometry(0.0, 0.0, heading, t), t)
        if act.feedback.completed_token == 3:
            break
        heading += cmd.twist.va * dt
        t += dt
        if heading > 0.5 and correction.a == 0.0:
            correction = MapFromOdom(0.0, 0.0, 0.2)
    else:
        raise AssertionError("rotation never finished")
    # In odometry 0.2 rad short of 90 degrees; in the map, 90 degrees.
    assert heading == pytest.approx(math.pi / 2 - 0.2, abs=CFG.rotate_tolerance + 0.03)


def test_the_runtime_gives_the_actuator_the_brains_correction() -> None:
    cfg = default_config()
    brain = make_controller(cfg, "pledge", np.random.default_rng(0))
    runtime = Runtime(FakeRobot(), brain, cfg)
    rotate = RotateBy(1.0, token=5)
    runtime.actuator.command(rotate, Odometry(0.0, 0.0, 0.0, 0.0), 0.0)
    brain.localiser.anchor.correction = MapFromOdom(0.0, 0.0, 0.1)  # a scan corrected the heading by 0.1 rad
    runtime.actuator.command(rotate, Odometry(0.0, 0.0, 0.0, 0.02), 0.02)
    assert runtime.actuator.feedback.rotated == pytest.approx(0.1)
