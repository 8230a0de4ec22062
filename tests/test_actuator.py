"""Rotate-by-angle on odometry across the -pi/pi seam, and ringing the bell."""

from __future__ import annotations

import math

import pytest

from pico.actuation import Actuator
from pico.config import default_config
from pico.intent import Drive, Halt, RingBell, RotateBy
from pico.types import Odometry, Twist, wrap_angle

CFG = default_config().actuation


def simulate_rotation(angle: float, start_heading: float, dt: float = 0.02) -> tuple[float, int]:
    """Drive the actuator against an ideal base; return the angle turned and the ticks used."""
    act = Actuator(CFG)
    heading, turned, t = start_heading, 0.0, 0.0
    intent = RotateBy(angle, token=7)
    for tick in range(2000):
        odom = Odometry(0.0, 0.0, wrap_angle(heading), t)
        cmd = act.command(intent, odom, t)
        if act.feedback.completed_token == 7:
            return turned, tick
        heading += cmd.twist.va * dt
        turned += cmd.twist.va * dt
        t += dt
    raise AssertionError("rotation never finished")


@pytest.mark.parametrize("start", [0.0, 3.0, -3.0, math.pi])
@pytest.mark.parametrize("angle", [math.pi / 2, -math.pi / 2, math.pi, -math.pi])
def test_rotate_by_angle_across_the_seam(start: float, angle: float) -> None:
    turned, ticks = simulate_rotation(angle, start)
    assert turned == pytest.approx(angle, abs=CFG.rotate_tolerance + 0.01)
    assert ticks * 0.02 < abs(angle) / 1.2 + 1.5  # about the time at the rate limit, no creeping


def test_drive_and_halt_pass_through() -> None:
    act = Actuator(CFG)
    assert act.command(Drive(Twist(0.1, 0.2, 0.3)), None, 0.0).twist == Twist(0.1, 0.2, 0.3)
    assert act.command(Halt(), None, 0.0).twist == Twist()
    assert act.command(None, None, 0.0).twist == Twist()


def test_the_bell_rings_once_and_only_when_standing_still() -> None:
    act = Actuator(CFG)
    moving = [Odometry(0.01 * i, 0.0, 0.0, 0.02 * i) for i in range(3)]
    rings = [act.command(RingBell(1), o, o.timestamp).ring_bell for o in moving]
    assert not any(rings)
    still = [Odometry(0.03, 0.0, 0.0, 0.06 + 0.02 * i) for i in range(5)]
    commands = [act.command(RingBell(1), o, o.timestamp) for o in still]
    assert [c.ring_bell for c in commands].count(True) == 1
    assert all(c.twist.is_zero() for c in commands)
    assert act.feedback.completed_token == 1


def test_the_bell_waits_for_a_tick_held_at_zero_even_when_odometry_reads_still() -> None:
    """Creeping at a closed door, odometry moves under 1 mm a tick: the command must be zero first."""
    act = Actuator(CFG)
    creep = [Odometry(0.0005 * i, 0.0, 0.0, 0.02 * i) for i in range(3)]
    for o in creep:
        act.command(Drive(Twist(0.025, 0.0, 0.0)), o, o.timestamp)
    rung = [act.command(RingBell(1), o, o.timestamp).ring_bell for o in (Odometry(0.0015, 0.0, 0.0, 0.06),
            Odometry(0.0015, 0.0, 0.0, 0.08))]  # fmt: skip
    assert rung == [False, True]
