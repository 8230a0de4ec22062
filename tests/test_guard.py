"""Every command that reaches the IO boundary is within the limits, direction kept."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from pico.config import LimitsConfig, default_config
from pico.runtime.guard import GuardedIO, Hold, limit_twist
from pico.types import Twist
from tests.fakes import FakeRobot

LIMITS: LimitsConfig = default_config().limits
anything = st.floats(allow_nan=True, allow_infinity=True, width=64)
sane = st.floats(min_value=-1e6, max_value=1e6, allow_nan=False)


class RecordingRobot(FakeRobot):
    """Records without needing a running loop."""

    def __init__(self) -> None:
        super().__init__()
        self.sent: list[tuple[float, float, float]] = []

    def send_base_reference(self, vx: float, vy: float, va: float) -> None:
        self.sent.append((vx, vy, va))


@given(anything, anything, anything)
def test_no_command_above_the_limits_reaches_the_robot(vx: float, vy: float, va: float) -> None:
    robot = RecordingRobot()
    GuardedIO(robot, LIMITS).send(Twist(vx, vy, va))
    (ovx, ovy, ova) = robot.sent[-1]
    assert all(math.isfinite(v) for v in (ovx, ovy, ova))
    assert math.hypot(ovx, ovy) <= LIMITS.max_speed
    assert abs(ova) <= LIMITS.max_turn_rate


@given(sane, sane, sane)
def test_direction_is_kept(vx: float, vy: float, va: float) -> None:
    out = limit_twist(vx, vy, va, LIMITS.max_speed, LIMITS.max_turn_rate)
    speed = math.hypot(vx, vy)
    if speed > 0:
        # the same direction: parallel (cross ~ 0) and not reversed (dot >= 0)
        assert abs(out.vx * vy - out.vy * vx) <= 1e-9 * speed
        assert out.vx * vx + out.vy * vy >= 0
    if speed <= LIMITS.max_speed:
        assert (out.vx, out.vy) == (vx, vy)
    assert math.copysign(1.0, out.va) == math.copysign(1.0, va) or out.va == 0.0
    if abs(va) <= LIMITS.max_turn_rate:
        assert out.va == va


def test_a_held_guard_sends_only_zero() -> None:
    robot = RecordingRobot()
    guard = GuardedIO(robot, LIMITS)
    guard.hold(Hold.LASER_SILENT)
    guard.hold(Hold.ODOMETRY_SILENT)
    guard.send(Twist(0.3, 0.0, 0.5))
    assert robot.sent[-1] == (0.0, 0.0, 0.0)
    guard.release(Hold.LASER_SILENT)
    guard.send(Twist(0.3, 0.0, 0.5))
    assert robot.sent[-1] == (0.0, 0.0, 0.0)  # one reason left: still held
    guard.release(Hold.ODOMETRY_SILENT)
    guard.send(Twist(0.3, 0.0, 0.5))
    assert robot.sent[-1] == (0.3, 0.0, 0.5)


def test_a_misspelt_reason_is_an_error_not_a_base_left_held() -> None:
    guard = GuardedIO(RecordingRobot(), LIMITS)
    guard.hold(Hold.LASER_SILENT)
    with pytest.raises(TypeError, match="Hold"):
        guard.release("laser silnet")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="Hold"):
        guard.hold("laser silent")  # type: ignore[arg-type]
    assert guard.held
