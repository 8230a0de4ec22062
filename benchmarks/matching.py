"""Scan matching against ground truth: accuracy, verdicts and time per scan, clean and degraded.

    .venv/bin/python -m benchmarks.matching [--worlds K] [--poses N] [--seed S] [--json FILE]

For each of K generated worlds (``sim.generate.generate(seed, cfg.sim.generator)``)
and each laser, clean and degraded (2% dropouts, 1% wild readings), a grid
is built from that laser's scans at the centre of every cell (four headings
each, at the true poses), timing ``OccupancyGrid.integrate`` and then
``distance_field``. N poses per world (a cell centre jittered by up to 15 cm,
any heading) are scanned with the same laser and matched to its grid from
two seeds:

- "recover": the truth offset by up to 0.3 m and 5 degrees (uniform), with
  the shipped ``[matching]`` window (0.3 m, 6 degrees), as after a long
  blind stretch;
- "track": offset by up to 5 cm and 1 degree, what odometry drifts between
  two matches, with the window narrowed to 0.1 m and 2 degrees (the
  per-scan use in the controller).

Reported per case: the share of matches accepted; of the accepted ones the
position and heading error (median, p99, max) and how many are wrong
(> 5 cm or > 2 degrees); the time per match (median, p99), as wall time and
as the process's CPU time: the machine is shared, and CPU time leaves out
the time another process held the core. One core: the BLAS threads are
pinned before numpy loads. One seeded generator.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import dataclasses
import json
import math
import platform
import time
from pathlib import Path

import numpy as np

from pico.mapping.field import distance_field
from pico.mapping.grid import OccupancyGrid
from pico.mapping.grid_params import MatchingConfig
from pico.mapping.matcher import match
from pico.types import Pose2D, wrap_angle
from sim.config import SimRunConfig, load_sim_run_config
from tests.mapping.scenes import cell_centres, laser, world_of

WRONG_M, WRONG_DEG = 0.05, 2.0  # an accepted match this far off is a wrong answer (issue 13's bounds)
REASONS = {  # a fragment of Match.reason -> what the bench calls it
    "poorly constrained": "corridor",
    "fit the map": "misfit",
    "pass through": "crossing",
    "mapped cells": "unmapped",
}
CASES = {"recover": (0.3, 5.0), "track": (0.05, 1.0)}  # max offset (m, degrees) of the seed


def windows(cfg: SimRunConfig) -> dict[str, MatchingConfig]:
    return {
        "recover": cfg.matching,
        "track": dataclasses.replace(cfg.matching, search_xy=0.1, search_angle=2.0),
    }


def pct(values: list[float], q: float) -> float:
    return float(np.percentile(values, q)) if values else float("nan")


def run(worlds: int, poses: int, seed: int, overrides: list[str]) -> dict[str, object]:
    cfg = load_sim_run_config(None, overrides)
    rng = np.random.default_rng(seed)
    grid_ms: list[float] = []
    field_ms: list[float] = []
    stats: dict[str, dict[str, list[float]]] = {}
    rejections: dict[str, dict[str, int]] = {}
    for w in range(1, worlds + 1):
        world = world_of(w, cfg)
        centres = cell_centres(world, cfg)
        lasers = {
            "clean": laser(world, cfg.sim.laser, seed=int(rng.integers(1 << 30))),
            "degraded": laser(
                world, cfg.sim.laser, seed=int(rng.integers(1 << 30)), dropout=0.02, outlier=0.01
            ),
        }
        fields = {}
        for cond, las in lasers.items():  # each condition maps with its own laser
            grid = OccupancyGrid(cfg.occupancy)
            for p in centres:
                for k in range(4):
                    pose = Pose2D(p.x, p.y, p.a + k * math.pi / 2)
                    scan = las.scan(pose, 0.0)
                    t0 = time.process_time()
                    grid.integrate(scan, pose)
                    grid_ms.append((time.process_time() - t0) * 1e3)
            t0 = time.process_time()
            fields[cond] = distance_field(grid, cfg.matching)
            field_ms.append((time.process_time() - t0) * 1e3)
        for _ in range(poses):
            c = centres[int(rng.integers(len(centres)))]
            truth = Pose2D(
                c.x + rng.uniform(-0.15, 0.15), c.y + rng.uniform(-0.15, 0.15), rng.uniform(-math.pi, math.pi)
            )
            for cond, las in lasers.items():
                scan = las.scan(truth, 0.0)
                for case, mcfg in windows(cfg).items():
                    dxy, dang = CASES[case]
                    r, phi = dxy * math.sqrt(rng.random()), rng.uniform(-math.pi, math.pi)
                    guess = Pose2D(
                        truth.x + r * math.cos(phi),
                        truth.y + r * math.sin(phi),
                        wrap_angle(truth.a + math.radians(rng.uniform(-dang, dang))),
                    )
                    t0, c0 = time.perf_counter(), time.process_time()
                    m = match(fields[cond], scan, guess, mcfg)
                    dt, dc = (time.perf_counter() - t0) * 1e3, (time.process_time() - c0) * 1e3
                    s = stats.setdefault(
                        f"{case}/{cond}", {"ms": [], "cpu_ms": [], "pos": [], "deg": [], "accepted": []}
                    )
                    s["ms"].append(dt)
                    s["cpu_ms"].append(dc)
                    s["accepted"].append(float(m.accepted))
                    if not m.accepted:
                        why = rejections.setdefault(f"{case}/{cond}", {})
                        kind = REASONS.get(next((k for k in REASONS if k in m.reason), ""), "other")
                        why[kind] = why.get(kind, 0) + 1
                    if m.accepted:
                        s["pos"].append(math.hypot(m.pose.x - truth.x, m.pose.y - truth.y))
                        s["deg"].append(math.degrees(abs(wrap_angle(m.pose.a - truth.a))))
    out: dict[str, object] = {
        "machine": platform.processor() or platform.machine(),
        "worlds": worlds,
        "poses_per_world": poses,
        "seed": seed,
        "overrides": overrides,
        "load_average_1min": os.getloadavg()[0],  # a shared machine: times scale with this
        "grid_update_ms": {"median": pct(grid_ms, 50), "p99": pct(grid_ms, 99), "scans": len(grid_ms)},
        "distance_field_ms": {"median": pct(field_ms, 50), "max": max(field_ms)},
    }
    for key, s in stats.items():
        wrong = sum(1 for p, d in zip(s["pos"], s["deg"], strict=True) if p > WRONG_M or d > WRONG_DEG)
        out[key] = {
            "matches": len(s["ms"]),
            "accepted": float(np.mean(s["accepted"])),
            "wrong_accepted": wrong,
            "pos_cm": [
                100 * pct(s["pos"], 50),
                100 * pct(s["pos"], 99),
                100 * max(s["pos"], default=math.nan),
            ],
            "heading_deg": [pct(s["deg"], 50), pct(s["deg"], 99), max(s["deg"], default=math.nan)],
            "ms": [pct(s["ms"], 50), pct(s["ms"], 99)],
            "cpu_ms": [pct(s["cpu_ms"], 50), pct(s["cpu_ms"], 99)],
            "rejected_because": rejections.get(key, {}),
        }
    return out


def print_table(res: dict[str, object]) -> None:
    g, f = res["grid_update_ms"], res["distance_field_ms"]
    assert isinstance(g, dict) and isinstance(f, dict)
    print(f"load average {res['load_average_1min']:.1f} on {os.cpu_count()} cores")
    print("times are CPU time of this process unless said: wall time counts the others' load too")
    print(f"grid update per scan: median {g['median']:.2f} ms, p99 {g['p99']:.2f} ms ({g['scans']} scans)")
    print(f"distance field per build: median {f['median']:.2f} ms, max {f['max']:.2f} ms")
    print(
        f"{'case':<18}{'n':>6}{'accepted':>10}{'wrong':>7}{'pos cm med/p99/max':>22}{'deg med/p99/max':>20}{'wall ms med/p99':>17}{'cpu ms med/p99':>16}"
    )
    for key, v in res.items():
        if not (isinstance(v, dict) and "matches" in v):
            continue
        pos, deg, ms, cpu = v["pos_cm"], v["heading_deg"], v["ms"], v["cpu_ms"]
        print(
            f"{key:<18}{v['matches']:>6}{v['accepted']:>10.1%}{v['wrong_accepted']:>7}"
            f"{pos[0]:>8.2f}/{pos[1]:.2f}/{pos[2]:.2f}{deg[0]:>8.2f}/{deg[1]:.2f}/{deg[2]:.2f}"
            f"{ms[0]:>10.2f}/{ms[1]:.2f}{cpu[0]:>10.2f}/{cpu[1]:.2f}  {v['rejected_because'] or ''}"
        )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--worlds", type=int, default=10)
    parser.add_argument("--poses", type=int, default=30)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--json", type=Path, default=None)
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="a config override")
    args = parser.parse_args()
    res = run(args.worlds, args.poses, args.seed, args.set)
    print_table(res)
    if args.json is not None:
        args.json.write_text(json.dumps(res, indent=2) + "\n")


if __name__ == "__main__":
    main()
