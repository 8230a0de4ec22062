"""How fast the simulator runs on its own: scans per second and the real-time factor.

The robot wanders (drive at 0.5 m/s, turn on the spot at 1.2 rad/s when the
way ahead is short) with physics at the configured 100 Hz, a scan at 30 Hz
and odometry at 50 Hz, for a fixed simulated time per world; after a
collision it starts again from the start pose. The worlds: a classic 16x16
micromouse maze and the EMC legacy maze (from ../shared/data when present,
else a generated EMC-style maze), plus the micromouse maze tiled 2x2 and 4x4
to show that a scan's cost does not grow with the world.

Run: .venv/bin/python benchmarks/sim_speed.py [--seconds 60] [--json]
Figures are for one core.
"""

from __future__ import annotations

import os

# One core: pin the BLAS threads before anything imports numpy.
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import dataclasses
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pico.maze import World
from pico.types import LaserScan, Twist
from sim.config import SimConfig, default_sim_run_config
from sim.formats import load_world
from sim.generate import generate
from sim.simulation import Simulation

SHARED = Path(__file__).resolve().parents[1] / ".." / "shared" / "data"
MICROMOUSE = SHARED / "micromouse" / "classic" / "13ye.txt"
EMC_LEGACY = SHARED / "emc" / "emc_simulator" / "data" / "heightmap_maze_legacy.pgm"

FRONT_HALF_ANGLE = 0.6  # rad: the beams that decide whether the way ahead is free
FRONT_CLEAR = 0.55  # m: turn when anything in front is nearer than this


def wander(scan: LaserScan) -> Twist:
    """A fixed, sensor-driven pattern: ahead while clear, else turn left on the spot."""
    front = np.abs(scan.angles) < FRONT_HALF_ANGLE
    r = scan.ranges[front]
    r = r[np.isfinite(r) & (r >= scan.range_min)]
    if r.size and float(r.min()) < FRONT_CLEAR:
        return Twist(0.0, 0.0, 1.2)
    return Twist(0.5, 0.0, 0.0)


@dataclasses.dataclass
class Figures:
    world: str
    walls: int
    sim_seconds: float
    wall_seconds: float
    real_time_factor: float
    scans: int
    scans_per_second: float
    scan_ms_median: float
    scan_ms_p90: float
    physics_steps: int
    path_m: float
    restarts: int


def run(world: World, cfg: SimConfig, seconds: float, seed: int = 0) -> Figures:
    """Drive ``seconds`` of simulated time; time the whole loop and every scan."""
    rng = np.random.default_rng(seed)
    sim = Simulation(world, cfg, rng)
    scan_period, odom_period = 1.0 / cfg.laser.rate_hz, 1.0 / cfg.odometry.rate_hz
    scan_times: list[float] = []
    restarts, done, steps, path = 0, 0.0, 0, 0.0
    k_scan = k_odom = 0
    begin = time.perf_counter()
    while done + sim.time < seconds:
        t_scan, t_odom = k_scan * scan_period, k_odom * odom_period
        t = min(t_scan, t_odom)
        sim.advance_to(t)
        if sim.finished:  # a collision (or an exit): start again from the start
            done += sim.time
            steps += round(sim.time * cfg.robot.physics_rate_hz)
            path += sim.referee.path_length
            sim, restarts, k_scan, k_odom = Simulation(world, cfg, rng), restarts + 1, 0, 0
            continue
        if t == t_scan:
            t0 = time.perf_counter()
            scan = sim.scan()
            scan_times.append(time.perf_counter() - t0)
            sim.command(wander(scan))
            k_scan += 1
        if t == t_odom:
            sim.odometry()
            k_odom += 1
    wall = time.perf_counter() - begin
    simulated = done + sim.time
    steps += round(sim.time * cfg.robot.physics_rate_hz)
    ms = np.array(scan_times) * 1e3
    return Figures(
        world=world.name,
        walls=len(world.walls) + len(world.doors),
        sim_seconds=simulated,
        wall_seconds=wall,
        real_time_factor=simulated / wall,
        scans=len(scan_times),
        scans_per_second=1e3 / float(np.mean(ms)),
        scan_ms_median=float(np.median(ms)),
        scan_ms_p90=float(np.percentile(ms, 90)),
        physics_steps=steps,
        path_m=path + sim.referee.path_length,
        restarts=restarts,
    )


def tiled(world: World, n: int) -> World:
    """``world`` repeated n x n times side by side: a bigger world of the same density."""
    x0, y0, x1, y1 = world.bbox()
    w, h = x1 - x0, y1 - y0
    parts = []
    for i in range(n):
        for j in range(n):
            shifted = world.walls.copy()
            shifted[:, [0, 2]] += i * w
            shifted[:, [1, 3]] += j * h
            parts.append(shifted)
    return dataclasses.replace(world, name=f"{world.name} tiled {n}x{n}", walls=np.concatenate(parts))


def worlds(cfg: SimConfig) -> list[World]:
    found = []
    for path in (MICROMOUSE, EMC_LEGACY):
        if path.exists():
            found.append(load_world(path, cfg))
    if not found:  # no shared data: an EMC-style maze of the project's own
        found.append(generate(1, cfg.generator))
    return found


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per world")
    parser.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = parser.parse_args(argv)
    cfg = default_sim_run_config().sim
    base = worlds(cfg)
    todo = list(base)
    if MICROMOUSE.exists():
        todo += [tiled(base[0], 2), tiled(base[0], 4)]
    figures = [run(world, cfg, args.seconds) for world in todo]
    if args.json:
        print(json.dumps([dataclasses.asdict(f) for f in figures], indent=2))
        return 0
    print(
        f"{'world':<30} {'walls':>6} {'RTF':>7} {'scans/s':>8} {'scan ms':>8} {'p90':>6} {'path m':>7} {'restarts':>8}"
    )
    for f in figures:
        print(
            f"{f.world:<30} {f.walls:>6} {f.real_time_factor:>6.1f}x {f.scans_per_second:>8.0f} "
            f"{f.scan_ms_median:>8.3f} {f.scan_ms_p90:>6.3f} {f.path_m:>7.1f} {f.restarts:>8}"
        )
    if any(not math.isfinite(f.real_time_factor) for f in figures):
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
