"""``./pico`` on the robot: check both devices, then drive one mission over the serial links.

The devices come from ``[robot]`` (``laser``, ``base``) unless ``--laser`` or
``--base`` name others. Nothing here imports ``sim``: the robot carries the
simulator in its binary (for ``--sim``) but never loads it for a real run.
Exit codes as the README says: 0 the controller reached the exit, 1 it
failed, a fault stopped it or a signal did, 2 a device is missing or silent.
"""

from __future__ import annotations

import argparse
import logging
import time
from typing import Any

import numpy as np

from pico.brain import make_controller
from pico.config import Config
from pico.errors import UserError
from pico.robotio.answer import check_devices
from pico.robotio.serial_robot import SerialRobotIO
from pico.runtime.clock import new_event_loop
from pico.runtime.runner import Runtime
from pico.telemetry.session import Telemetry

log = logging.getLogger("pico.robot")

# What a beam without a return reads on the robot. Hokuyo error codes (below
# DMIN) and readings past DMAX both become this, outside [range_min,
# range_max] like every "no return" the controller knows (the 2017 convention).
LASER_MISS = 0.0

SIM_ONLY_OPTIONS = (("attempts", "--attempts"), ("time_budget", "--time-budget"), ("realtime", "--realtime"))


def run_robot_session(args: argparse.Namespace, cfg: Config) -> int:
    for name, flag in SIM_ONLY_OPTIONS:
        if getattr(args, name, None):
            raise UserError(f"{flag} is for the simulator (--sim); the robot runs one mission in real time")
    laser = args.laser or cfg.robot.laser
    base = args.base or cfg.robot.base
    for line in check_devices(laser, base, cfg.robot.answer_timeout):
        log.info("%s", line)
    strategy = args.strategy or cfg.strategy.name
    controller = make_controller(cfg, strategy, np.random.default_rng(args.seed))
    io = SerialRobotIO(laser, base, miss=LASER_MISS)
    runtime: Runtime[Any] = Runtime(io, controller, cfg)
    run_info = {"backend": "robot", "laser": laser, "base": base, "strategy": strategy, "seed": args.seed}
    telemetry = Telemetry.from_args(args, cfg, run_info=run_info)
    stages = telemetry.stages(runtime, sim=None)  # taps the channels: before run()
    loop = new_event_loop(virtual=False)
    started = time.perf_counter()
    try:
        run = loop.run_until_complete(runtime.run(extra_stages=stages))
    finally:
        loop.close()
        wall = time.perf_counter() - started
        telemetry.end_attempt({"backend": "robot", "wall_time_s": round(wall, 3)})
        written = telemetry.close()
    for line in io.link_report():
        log.info("%s", line)
    print(f"robot run: {run.reason.value} after {wall:.1f} s ({run.detail})")
    for path in written:
        print(f"wrote {path}")
    return run.reason.exit_code
