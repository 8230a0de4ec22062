"""Rotate-by-angle measured in the map frame: a heading correction during the turn counts."""

from __future__ import annotations

import math

import pytest

from pico.actuation import Actuator
from pico.config import default_config
from pico.intent import RotateBy
from pico.mapping.frame import MapFromOdom
from pico.types import Odometry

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
