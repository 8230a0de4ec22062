"""The serial robot path, measured: SCIP decode time, base round trip, loss-to-zero time.

- decode: one 1081-step MD scan (3-char, 51 data lines) through the stream
  decoder, and the 3-char decode alone, vectorised against a Python loop per
  value (the least of ``--repeats`` batches, per scan);
- round trip over a pty pair: a velocity command from ``SerialRobotIO`` to the
  fake base's odometry echo carrying its sequence number (median, p99);
- loss to zero: the laser pty unplugged while the base link lives, until the
  fake base has read a zero command (median, max over ``--losses``); and the
  same from the moment the sensor falls silent (no EOF: the silence watchdog);
- the base frame codec: encode + decode of one velocity frame.

(Not named serial.py: run as a script, that would shadow pyserial.)

Run: .venv/bin/python benchmarks/serial_links.py [--repeats 2000] [--round-trips 500] [--losses 10]
"""

from __future__ import annotations

import argparse
import asyncio
import math
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pico.robotio import base_protocol as bp
from pico.robotio import scip
from pico.robotio.scip_device import ScipDevice
from pico.robotio.serial_robot import ROBOT_TIMINGS, SerialRobotIO
from tests.robotio.fake_devices import FakeBase, FakeHokuyo, PtyWire


def _least_per_call(fn: object, repeats: int, batches: int = 5) -> float:
    best = math.inf
    for _ in range(batches):
        t0 = time.perf_counter()
        for _ in range(repeats):
            fn()  # type: ignore[operator]
        best = min(best, (time.perf_counter() - t0) / repeats)
    return best


def _decode_loop(data: bytes) -> list[int]:
    # The per-value Python loop the vectorised decode replaces, for comparison only.
    return [
        ((data[i] - 0x30) << 12) | ((data[i + 1] - 0x30) << 6) | (data[i + 2] - 0x30)
        for i in range(0, len(data), 3)
    ]


def bench_decode(repeats: int) -> dict[str, float]:
    dev = ScipDevice()
    dev.feed(scip.cmd_md(0, 1080))
    ranges = np.random.default_rng(0).integers(23, 60000, 1081)
    wire = dev.scan(ranges, 1234)
    joined = scip.encode_values(ranges, 3)
    assert _decode_loop(joined) == ranges.tolist()
    dec = scip.ScipStreamDecoder()
    frame = bp.encode(bp.Velocity(1, 0.3, 0.1, 0.5))
    fdec = bp.FrameDecoder()
    return {
        "scan_stream_decode_us": 1e6 * _least_per_call(lambda: dec.feed(wire), repeats),
        "values_3char_numpy_us": 1e6 * _least_per_call(lambda: scip.decode_values(joined, 3), repeats),
        "values_3char_python_loop_us": 1e6 * _least_per_call(lambda: _decode_loop(joined), repeats // 10),
        "base_frame_encode_decode_us": 1e6
        * _least_per_call(lambda: fdec.feed(bp.encode(bp.Velocity(1, 0.3, 0.1, 0.5))), repeats),
        "base_frame_bytes": float(len(frame)),
    }


async def bench_links(round_trips: int, losses: int) -> dict[str, float]:
    loop = asyncio.get_running_loop()
    tmp = Path(tempfile.mkdtemp())
    laser_wire, base_wire = PtyWire(tmp / "hokuyo"), PtyWire(tmp / "base")
    hokuyo, base = FakeHokuyo(laser_wire), FakeBase(base_wire)
    await laser_wire.plug()
    await base_wire.plug()
    tasks = [loop.create_task(hokuyo.run()), loop.create_task(base.run())]
    robot = SerialRobotIO(laser_wire.url, base_wire.url, miss=math.inf, timings=ROBOT_TIMINGS)
    await robot.start()
    while not robot.linked():
        await asyncio.sleep(0.01)
    rtts: list[float] = []
    for _ in range(round_trips):
        robot.send_base_reference(0.2, 0.0, 0.0)
        assert robot.last_command is not None
        seq, sent = robot.last_command[0], robot.last_command[1]
        while robot.last_ack is None or robot.last_ack[0] != seq:
            await asyncio.sleep(0)
        rtts.append(robot.last_ack[1] - sent)
        await asyncio.sleep(0.005)
    to_zero: list[float] = []
    for _ in range(losses):
        t = loop.time()
        await laser_wire.unplug()
        while not any((v.vx, v.vy, v.va) == (0.0, 0.0, 0.0) for _, v in base.velocities(t)):
            await asyncio.sleep(0)
        to_zero.append(min(tm for tm, v in base.velocities(t) if v.vx == 0.0) - t)
        await laser_wire.plug()
        while not robot.linked():
            robot.send_base_reference(0.2, 0.0, 0.0)
            await asyncio.sleep(0.01)
    silent_to_zero: list[float] = []
    for _ in range(losses):
        await asyncio.sleep(0.1)
        t = loop.time()
        hokuyo.silent = True
        while not any(v.vx == 0.0 for _, v in base.velocities(t)):
            robot.send_base_reference(0.2, 0.0, 0.0)
            await asyncio.sleep(0.02)  # commands at 50 Hz, as the actuation stage sends them
        silent_to_zero.append(min(tm for tm, v in base.velocities(t) if v.vx == 0.0) - t)
        hokuyo.silent = False
        while not robot.linked():
            await asyncio.sleep(0.01)
    for task in tasks:
        task.cancel()
    await robot.close()
    await laser_wire.unplug()
    await base_wire.unplug()
    q = statistics.quantiles(rtts, n=100)
    return {
        "round_trip_median_ms": 1e3 * statistics.median(rtts),
        "round_trip_p99_ms": 1e3 * q[98],
        "loss_to_zero_median_ms": 1e3 * statistics.median(to_zero),
        "loss_to_zero_max_ms": 1e3 * max(to_zero),
        "silence_to_zero_median_ms": 1e3 * statistics.median(silent_to_zero),
        "silence_to_zero_max_ms": 1e3 * max(silent_to_zero),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=2000)
    ap.add_argument("--round-trips", type=int, default=500)
    ap.add_argument("--losses", type=int, default=10)
    args = ap.parse_args()
    results = bench_decode(args.repeats)
    results |= asyncio.run(bench_links(args.round_trips, args.losses))
    for key, value in results.items():
        print(f"{key:32s} {value:10.2f}")


if __name__ == "__main__":
    main()
