"""``pico serve-sim [WORLD] --laser EP --base EP``: the simulated PICO as devices, in real time.

The simulation runs on the wall clock and speaks the real protocols: the
laser is a ``ScipDevice`` (SCIP 2.0, a geometry in steps made from
``[sim.laser]``), the base a ``BaseDevice`` (the firmware contract of
docs/protocol.md: it stops by itself 200 ms after the last command) whose
odometry is the simulator's wheel model. ``./pico --laser URL --base URL``
then drives it exactly as it drives the robot.

The attempt starts (simulated time 0) when pico starts the laser stream (MD),
so pico's device check and start-up cost no budget. The referee judges; its
verdict is final. After it the robot drives on, free of walls and referee, so
pico can run out and end its mission itself; serve-sim ends when pico has
sent no command for ``AFTER_VERDICT_QUIET`` s or ``--linger`` s have passed,
prints the report and exits 0 if PICO got out, else 1.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import dataclasses
import logging
import math
import signal
import time

import numpy as np
import numpy.typing as npt

from pico.robotio.base_device import BaseDevice
from pico.robotio.scip_device import DeviceParams, ScipDevice
from pico.types import FloatArray, Odometry, Pose2D, Twist
from sim.config import LaserConfig
from sim.oracle import shortest_path
from sim.referee import Result, format_report
from sim.serve_links import Endpoint, Fault, endpoint
from sim.session import prepare_world
from sim.simulation import Simulation

log = logging.getLogger("pico.sim.serve")

TICK = 0.005  # [s] the device loop: commands take effect within 5 ms, as the base firmware's
AFTER_VERDICT_QUIET = 1.0  # [s] after the verdict, this long without a command means pico has ended
GARBAGE_BYTES = 256  # [bytes] one garbage fault's burst


def scip_geometry(laser: LaserConfig) -> tuple[DeviceParams, LaserConfig]:
    """SCIP steps for ``[sim.laser]``, and the laser config cast on exactly those steps.

    SCIP counts angles in whole steps of 2*pi/ARES; the simulated fan's
    increment rarely divides a turn, so ARES is rounded and the fan is cast at
    the steps' own angles: for PICO's 1000 beams over 4 rad the increment
    changes by 0.01 % and, straight ahead being a whole step, the ends move
    by 1.7 and 2.3 mrad.
    """
    increment = (laser.angle_max - laser.angle_min) / max(laser.beams - 1, 1)
    ares = max(round(2.0 * math.pi / increment), 1)
    step = 2.0 * math.pi / ares
    afrt = round(-laser.angle_min / step)
    params = DeviceParams(
        dmin=max(round(laser.range_min * 1000.0), 1),
        dmax=round(laser.range_max * 1000.0),
        ares=ares,
        amin=0,
        amax=laser.beams - 1,
        afrt=afrt,
        scan_rpm=round(laser.rate_hz * 60.0),
    )
    cast = dataclasses.replace(laser, angle_min=-afrt * step, angle_max=(laser.beams - 1 - afrt) * step)
    return params, cast


def ranges_mm(ranges: FloatArray, laser: LaserConfig) -> npt.NDArray[np.int64]:
    """Metres to the sensor's millimetres; no return (0, inf, NaN, out of range) is 0, a Hokuyo error code."""
    valid = np.isfinite(ranges) & (ranges >= laser.range_min) & (ranges <= laser.range_max)
    return np.where(valid, np.round(np.where(valid, ranges, 0.0) * 1000.0), 0).astype(np.int64)


def _moved(p: Pose2D, twist: Twist, dt: float) -> Pose2D:
    c, s = math.cos(p.a), math.sin(p.a)
    return Pose2D(
        p.x + (c * twist.vx - s * twist.vy) * dt,
        p.y + (s * twist.vx + c * twist.vy) * dt,
        math.remainder(p.a + twist.va * dt, 2.0 * math.pi),
    )


class ServedSim:
    """One attempt served over a laser and a base endpoint."""

    def __init__(
        self, sim: Simulation, laser_cfg: LaserConfig, params: DeviceParams, faults: list[Fault]
    ) -> None:
        self.sim = sim
        self.laser_cfg = laser_cfg
        self.scip = ScipDevice(params)
        self.base = BaseDevice()
        self.faults = sorted(faults, key=lambda f: f.at)
        self.laser: Endpoint | None = None
        self.base_link: Endpoint | None = None
        self.t0: float | None = None  # loop time of simulated time 0
        self._quiet_until = {"laser": 0.0, "base": 0.0}
        self._rng = np.random.default_rng(0)
        self._door_requests = 0
        self._twist = Twist()
        # After the verdict: the pose and odometry driven on without the referee.
        self._after: tuple[Pose2D, Pose2D, float] | None = None

    # --- bytes in -----------------------------------------------------------------

    def on_laser(self, data: bytes) -> None:
        reply = self.scip.feed(data)
        if self.t0 is None and self.scip.stream is not None:
            self.t0 = asyncio.get_running_loop().time()
            log.info("pico started the laser stream: the attempt begins")
        self._send("laser", reply)

    def on_base(self, data: bytes) -> None:
        self._send("base", self.base.feed(data, self._now_ms()))

    def _send(self, device: str, data: bytes) -> None:
        link = self.laser if device == "laser" else self.base_link
        if data and link is not None and asyncio.get_running_loop().time() >= self._quiet_until[device]:
            link.write(data)

    # --- time ---------------------------------------------------------------------

    def sim_time(self) -> float:
        return 0.0 if self.t0 is None else asyncio.get_running_loop().time() - self.t0

    def _now_ms(self) -> int:
        return int(self.sim_time() * 1000.0)

    # --- the loop -----------------------------------------------------------------

    async def run(self, linger: float) -> None:
        loop = asyncio.get_running_loop()
        cfg = self.sim.cfg
        next_scan = next_odom = 0.0
        verdict_at: float | None = None
        while True:
            await asyncio.sleep(TICK)
            t = self.sim_time()
            await self._inject_faults(t)
            self._send("base", self.base.enforce_timeout(self._now_ms()))
            self._apply_commands(t)
            if self.sim.finished and verdict_at is None:
                verdict_at = loop.time()
                log.info("the referee's verdict: %s", self.sim.result.value if self.sim.result else "?")
            now = loop.time()  # rates on the wall clock: before the attempt simulated time stands still
            if self.t0 is not None and now >= next_scan and self.scip.stream is not None:
                next_scan = max(next_scan + 1.0 / self.laser_cfg.rate_hz, now - TICK)
                ranges = self._scan(t)
                self._send("laser", self.scip.scan(ranges_mm(ranges, self.laser_cfg), self._now_ms()))
            if now >= next_odom:
                next_odom = max(next_odom + 1.0 / cfg.odometry.rate_hz, now - TICK)
                odom = self._odometry(t)
                self._send("base", self.base.odometry_frame(odom.x, odom.y, odom.a, self._now_ms()))
            if verdict_at is not None:
                last = self.base.last_command_ms
                quiet = last is None or self._now_ms() - last > AFTER_VERDICT_QUIET * 1000.0
                if quiet or loop.time() - verdict_at > linger:
                    return

    def _apply_commands(self, t: float) -> None:
        twist = Twist(*self.base.command)
        if self.base.door_requests > self._door_requests:
            self._door_requests = self.base.door_requests
            if not self.sim.finished:
                self.sim.advance_to(t)
                self.sim.request_door()
        if self.sim.finished:
            self._drive_on(t, twist)
        elif self.t0 is not None:
            self.sim.advance_to(t)
            if twist != self._twist and not self.sim.finished:
                self.sim.command(twist)
        self._twist = twist

    def _drive_on(self, t: float, twist: Twist) -> None:
        if self._after is None:
            o = self.sim.odometry(t)
            self._after = (self.sim.true_pose, Pose2D(o.x, o.y, o.a), t)
        pose, odom, since = self._after
        dt = t - since
        self._after = (_moved(pose, twist, dt), _moved(odom, twist, dt), t)

    def _scan(self, t: float) -> FloatArray:
        pose = self._after[0] if self._after is not None else self.sim.true_pose
        return np.asarray(self.sim.laser.scan(pose, t).ranges, dtype=np.float64)

    def _odometry(self, t: float) -> Odometry:
        if self._after is not None:
            o = self._after[1]
            return Odometry(o.x, o.y, o.a, t)
        return self.sim.odometry(t)

    async def _inject_faults(self, t: float) -> None:
        loop = asyncio.get_running_loop()
        while self.faults and self.t0 is not None and t >= self.faults[0].at:
            fault = self.faults.pop(0)
            link = self.laser if fault.device == "laser" else self.base_link
            log.warning("fault at %.2f s: %s %s for %.1f s", t, fault.device, fault.kind, fault.duration)
            if link is None:
                continue
            if fault.kind == "garbage":
                link.write(self._rng.integers(0, 256, GARBAGE_BYTES, dtype=np.uint8).tobytes())
            elif fault.kind == "silent":
                self._quiet_until[fault.device] = loop.time() + fault.duration
            else:
                self._quiet_until[fault.device] = loop.time() + fault.duration
                await link.unplug(fault.duration)


def serve_sim_command(args: argparse.Namespace) -> int:
    """``pico serve-sim``: exit 0 if the attempt got PICO out, 1 if not (or stopped), 2 bad input."""
    from sim.config import load_sim_run_config

    cfg = load_sim_run_config(args.config, args.set)
    faults = [Fault.parse(f) for f in args.fault]
    world = prepare_world(args.world, cfg.sim)
    params, laser_cfg = scip_geometry(cfg.sim.laser)
    sim_cfg = dataclasses.replace(cfg.sim, laser=laser_cfg)
    budget = cfg.sim.referee.time_budget if args.time_budget is None else args.time_budget
    sim = Simulation(world, sim_cfg, np.random.default_rng(args.seed), time_budget=budget)
    served = ServedSim(sim, laser_cfg, params, faults)
    oracle = shortest_path(world, cfg.sim.oracle)
    wall = time.perf_counter()
    asyncio.run(_serve(served, args))
    wall = time.perf_counter() - wall
    if not sim.finished:
        sim.abort()
    report = sim.report(
        strategy="remote", seed=args.seed, attempt=1, oracle_time_s=None if oracle is None else oracle.time_s,
        wall_time_s=wall,
    )  # fmt: skip
    print(format_report(report), flush=True)
    return 0 if report.result is Result.EXITED else 1


async def _serve(served: ServedSim, args: argparse.Namespace) -> None:
    loop = asyncio.get_running_loop()
    served.laser = endpoint(args.laser, "laser", served.on_laser)
    served.base_link = endpoint(args.base, "base", served.on_base)
    try:
        laser, base = await served.laser.start(), await served.base_link.start()
        # The two lines a script (or the end-to-end test) reads to connect pico.
        print(f"laser {laser}", flush=True)
        print(f"base {base}", flush=True)
        print(f"run: ./pico --laser {laser} --base {base}", flush=True)
        task = loop.create_task(served.run(args.linger))
        for sig in (signal.SIGINT, signal.SIGTERM):
            loop.add_signal_handler(sig, task.cancel)
        with contextlib.suppress(asyncio.CancelledError):
            await task
    finally:
        served.laser.close()
        served.base_link.close()
