"""Faults on the real transport: ptys and TCP on 127.0.0.1, on the real clock, bounded in time.

Every test drives the robot forward as the actuation stage would (a command
every 20 ms) and reads scans as the sensing stage would; after each fault
the base must receive zero within 100 ms, no scan taken before the fault may
be read after it, and the run must resume after the link is back.
"""

from __future__ import annotations

import asyncio
import contextlib
import math
from collections.abc import AsyncIterator, Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pytest

from pico.robotio import base_protocol as bp
from pico.robotio import scip
from pico.robotio.scip_device import ScipDevice
from pico.robotio.serial_robot import LinkTimings, SerialRobotIO
from pico.types import LaserScan
from tests.robotio.fake_devices import FakeBase, FakeHokuyo, PtyWire, TcpWire, Wire

FAST_RETRY = LinkTimings(
    laser_silence=0.06,
    laser_restart=0.3,
    base_silence=0.1,
    heartbeat_period=0.1,
    check_period=0.01,
    backoff_min=0.02,  # retry fast so that a test takes well under a second per fault
    backoff_max=0.1,
)
ZERO_WITHIN = 0.1  # [s] the bound from fault to a zero command
BOUND = 6.0  # [s] no test may take longer: a hang fails, it does not block the suite


@dataclass
class Rig:
    robot: SerialRobotIO
    hokuyo: FakeHokuyo
    base: FakeBase
    reads: list[tuple[float, LaserScan]] = field(default_factory=list)  # read time, scan

    def now(self) -> float:
        return asyncio.get_running_loop().time()

    async def until(self, cond: Callable[[], bool], within: float, what: str) -> None:
        deadline = self.now() + within
        while not cond():
            if self.now() > deadline:
                raise AssertionError(f"not within {within} s: {what}; {self.robot.status()}")
            await asyncio.sleep(0.005)

    def first_zero_after(self, t: float) -> float:
        zero = [tm for tm, v in self.base.velocities(t) if (v.vx, v.vy, v.va) == (0.0, 0.0, 0.0)]
        assert zero, f"no zero command after the fault; {self.robot.status()}"
        return zero[0] - t

    def moving_after(self, t: float) -> bool:
        return any(v.vx > 0 for _, v in self.base.velocities(t))

    def moved_after_the_zero(self, t: float) -> bool:
        """A motion command reached the base after the first zero since ``t``.

        By order on the wire, not by arrival time: a command sent before the
        fault may be read late by the fake base when the machine is loaded.
        """
        vs = [v for _, v in self.base.velocities(t)]
        first = next(i for i, v in enumerate(vs) if (v.vx, v.vy, v.va) == (0.0, 0.0, 0.0))
        return any(v.vx > 0 for v in vs[first + 1 :])

    def scans_after(self, t: float) -> list[LaserScan]:
        return [s for tr, s in self.reads if tr >= t]


async def _drive(rig: Rig) -> None:
    while True:
        rig.robot.send_base_reference(0.3, 0.0, 0.0)
        scan = rig.robot.read_laser()
        if scan is not None:
            rig.reads.append((rig.now(), scan))
        await asyncio.sleep(0.02)


def _wires(kind: str, tmp_path: Path) -> tuple[Wire, Wire]:
    if kind == "pty":
        return PtyWire(tmp_path / "hokuyo"), PtyWire(tmp_path / "base")
    return TcpWire(), TcpWire()


@contextlib.asynccontextmanager
async def rig_on(kind: str, tmp_path: Path) -> AsyncIterator[Rig]:
    laser_wire, base_wire = _wires(kind, tmp_path)
    hokuyo, base = FakeHokuyo(laser_wire), FakeBase(base_wire)
    await laser_wire.plug()
    await base_wire.plug()
    robot = SerialRobotIO(laser_wire.url, base_wire.url, miss=math.inf, timings=FAST_RETRY)
    rig = Rig(robot, hokuyo, base)
    tasks = [asyncio.create_task(c) for c in (hokuyo.run(), base.run())]
    await robot.start()
    tasks.append(asyncio.create_task(_drive(rig)))
    try:
        async with asyncio.timeout(BOUND):
            await rig.until(
                lambda: robot.linked() and rig.moving_after(0.0) and bool(rig.reads), 2.0, "linked"
            )
            yield rig
    finally:
        for t in tasks:
            t.cancel()
        await robot.close()
        await laser_wire.unplug()
        await base_wire.unplug()


async def _assert_recovers(rig: Rig, t_fault: float) -> None:
    def zero_seen() -> bool:
        return any((v.vx, v.vy, v.va) == (0.0, 0.0, 0.0) for _, v in rig.base.velocities(t_fault))

    await rig.until(zero_seen, t_fault + ZERO_WITHIN + 0.05 - rig.now(), "a zero command")
    assert rig.first_zero_after(t_fault) < ZERO_WITHIN
    # Once the fault is seen, no scan taken before it is read (the sensor's own
    # scan numbers tell when each one was really taken).
    seen = rig.robot.fault_since
    assert seen >= t_fault
    stale = [tr for tr, s in rig.reads if tr >= seen and rig.hokuyo.taken_at(float(s.ranges[0])) < seen]
    assert not stale, stale


KINDS = ["pty", "tcp"]
# TCP costs ~0.3 s per close (pyserial's socket:// waits that long), so the
# faults that do not depend on the kind of link run on a pty only.
PTY = ["pty"]


@pytest.mark.parametrize("kind", KINDS)
async def test_scans_are_stamped_when_taken_and_commands_reach_the_base(kind: str, tmp_path: Path) -> None:
    async with rig_on(kind, tmp_path) as rig:
        await rig.until(lambda: len(rig.reads) >= 6, 1.0, "six scans")
        for read_at, scan in rig.reads[-5:]:
            assert scan.ranges.size == 1081 and scan.valid().all()
            assert scan.timestamp <= read_at
            # the stamp is the sensor's time of the scan, mapped to loop time, within 5 ms
            assert abs(scan.timestamp - rig.hokuyo.taken_at(float(scan.ranges[0]))) < 0.005
        vx, vy, va = rig.base.device.command
        assert math.isclose(vx, 0.3, rel_tol=1e-6) and vy == va == 0.0
        await rig.until(lambda: rig.robot.read_odometry() is not None, 0.5, "odometry")


@pytest.mark.parametrize("kind", PTY)
async def test_garbage_and_bit_flips_and_checksum_errors(kind: str, tmp_path: Path) -> None:
    async with rig_on(kind, tmp_path) as rig:
        faults: list[Callable[[bytes], bytes]] = [
            lambda b: b[:300] + bytes([b[300] ^ 0x10]) + b[301:],  # a bit flip in the data
            lambda b: b"\x00\xff garbage \x13\n" + b,  # garbage glued to the front of a reply
            lambda b: b[:-3] + bytes([(b[-3] - 0x2F) % 64 + 0x30]) + b"\n\n",  # a wrong checksum
            lambda b: b[:200] + b[900:],  # a piece lost in the middle
        ]
        for mangle in faults:
            dropped = rig.robot.scip.stats.errors
            t = rig.now()
            rig.hokuyo.mangle = mangle
            await rig.until(lambda d=dropped: rig.robot.scip.stats.errors > d, 0.5, "the damage seen")  # type: ignore[misc]
            await _assert_recovers(rig, t)
            t_back = rig.now()
            await rig.until(lambda t=t_back: rig.moving_after(t), 0.5, "moving again")  # type: ignore[misc]


@pytest.mark.parametrize("kind", PTY)
async def test_a_device_that_stops_mid_scan_then_resumes(kind: str, tmp_path: Path) -> None:
    async with rig_on(kind, tmp_path) as rig:
        t = rig.now()
        rig.hokuyo.mangle = lambda b: b[: len(b) // 2]
        rig.hokuyo.silent = True
        await asyncio.sleep(0.15)
        await _assert_recovers(rig, t)
        assert not rig.scans_after(rig.robot.fault_since)
        assert not rig.moved_after_the_zero(t)
        # silent past laser_restart: the host reopens the link and sets the stream up again
        await rig.until(lambda: rig.robot.laser.opens >= 2, 1.0, "laser link reopened")
        rig.hokuyo.silent = False
        t_back = rig.now()
        await rig.until(lambda: rig.moving_after(t_back) and bool(rig.scans_after(t_back)), 1.0, "resumed")


@pytest.mark.parametrize("kind", PTY)
async def test_a_slow_device_still_delivers_whole_scans_stamped_when_taken(kind: str, tmp_path: Path) -> None:
    async with rig_on(kind, tmp_path) as rig:
        await asyncio.sleep(0.2)  # learn the clock offset from fast transfers first
        rig.hokuyo.wire.chunk, rig.hokuyo.wire.chunk_delay = 256, 0.0015  # ~20 ms per scan
        t = rig.now()

        def late() -> list[tuple[float, LaserScan]]:
            return [(tr, s) for tr, s in rig.reads if tr >= t + 0.05]

        # Waited for by count, not for a fixed time: a loaded machine delivers them later, not wrong.
        await rig.until(lambda: len(late()) >= 6, 2.0, "six scans over the slow link")
        for read_at, scan in late():
            taken = rig.hokuyo.taken_at(float(scan.ranges[0]))
            assert read_at - taken > 0.01  # the transfer was slow ...
            assert abs(scan.timestamp - taken) < 0.005  # ... and the stamp is still when it was taken
        assert rig.robot.scip.stats.errors == 0


@pytest.mark.parametrize("kind", KINDS)
async def test_unplug_and_replug_the_laser(kind: str, tmp_path: Path) -> None:
    async with rig_on(kind, tmp_path) as rig:
        t = rig.now()
        await rig.hokuyo.wire.unplug()
        await asyncio.sleep(0.3)
        await _assert_recovers(rig, t)
        assert not rig.scans_after(rig.robot.fault_since)
        assert not rig.moved_after_the_zero(t)
        await rig.hokuyo.wire.plug()
        t_back = rig.now()
        await rig.until(lambda: rig.moving_after(t_back) and bool(rig.scans_after(t_back)), 1.5, "resumed")


@pytest.mark.parametrize("kind", PTY)
async def test_unplug_and_replug_the_base(kind: str, tmp_path: Path) -> None:
    async with rig_on(kind, tmp_path) as rig:
        t = rig.now()
        await rig.base.wire.unplug()
        rig.base.device.timed_out = False  # a loaded machine may have let it time out before
        # Nothing can reach the base now: its firmware stops it 200 ms after the last command.
        await rig.until(lambda: rig.base.device.timed_out, 0.3, "the base stopped itself")
        assert rig.base.device.command == (0.0, 0.0, 0.0)
        assert rig.now() - t < 0.2 + 0.05
        # and pico hands out no odometry measured before the loss
        assert rig.robot.read_odometry() is None
        await rig.base.wire.plug()
        t_back = rig.now()
        await rig.until(lambda: rig.moving_after(t_back), 1.5, "resumed")
        # the first command on a reopened base link is zero, whatever the caller last asked for
        first = rig.base.velocities(t_back)[0][1]
        assert (first.vx, first.vy, first.va) == (0.0, 0.0, 0.0)
        await rig.until(lambda: rig.robot.read_odometry() is not None, 0.5, "odometry again")


async def test_a_scan_pending_at_a_fault_is_never_returned() -> None:
    # No link needed: the bytes go straight to the laser handler of a backend never started.
    robot = SerialRobotIO("/nonexistent/laser", "/nonexistent/base", miss=math.inf, timings=FAST_RETRY)
    dev = ScipDevice()
    robot._on_laser_bytes(dev.feed(scip.cmd_pp() + scip.cmd_md(0, 1080)))
    robot._on_laser_bytes(dev.scan(np.full(1081, 1000), 1))
    first = robot.read_laser()
    assert first is not None and robot.read_laser() is None  # new since the last call, once
    robot._on_laser_bytes(dev.scan(np.full(1081, 1000), 2))
    robot._on_laser_bytes(b"MD0000108001000\n99b\nbroken\n\n")  # a damaged reply: a fault
    assert robot.read_laser() is None
    robot.send_base_reference(0.3, 0.0, 0.0)
    assert robot.zero_overrides == 1  # commands are held at zero until a good scan
    robot._on_laser_bytes(dev.scan(np.full(1081, 1000), 3))
    assert robot.read_laser() is not None


@pytest.mark.looptime
async def test_odometry_that_sat_in_a_buffer_is_not_handed_out() -> None:
    # Virtual time: the sleep below is the 0.4 s a frame waits in a buffer during a stall.
    robot = SerialRobotIO("/nonexistent/laser", "/nonexistent/base", miss=math.inf, timings=FAST_RETRY)
    robot.base.up = True  # as if the link were open; the bytes are handed over directly
    robot._on_base_bytes(bp.encode(bp.OdometryReport(1, 0.0, 0.0, 0.0, 1000, 0)))
    assert robot.read_odometry() is not None
    taken_next = asyncio.get_running_loop().time() + 0.1  # the base measures again 100 ms later ...
    await asyncio.sleep(0.5)  # ... but the frame arrives 400 ms after that
    robot._on_base_bytes(bp.encode(bp.OdometryReport(2, 1.0, 0.0, 0.0, 1100, 0)))
    assert taken_next < asyncio.get_running_loop().time() - 0.3
    assert robot.read_odometry() is None
