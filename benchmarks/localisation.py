"""What localisation costs per scan in a whole simulated run, and the run's real-time factor.

Runs the real controller in virtual time on each world (the degraded profile
by default) and times every ``Localiser.update`` (the anchor, the match, the
grid update and the field rebuild on their schedule) with the thread's CPU
clock. Reported per world: scans, the median / p90 / p99 / mean CPU ms per
scan (the mean is the amortised cost), the share of verdicts, and the run's
simulated time over the loop thread's CPU time (README's method).

Run: .venv/bin/python benchmarks/localisation.py [--seconds 120] [--config FILE] [WORLD...]
Figures are for one core; on a shared machine CPU times grow with the load.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pico.brain import Brain
from pico.mapping.anchor import AxisSighting
from pico.mapping.localiser import Localiser, ScanPoints, Verdict
from pico.types import Odometry
from sim.config import load_sim_run_config
from sim.session import controller_factory, prepare_world, simulate

ROOT = Path(__file__).resolve().parents[1]


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("worlds", nargs="*", default=["gen:1", "gen:4", "default"])
    ap.add_argument("--seconds", type=float, default=120.0)
    ap.add_argument("--config", type=Path, default=ROOT / "sim/profiles/degraded.toml")
    args = ap.parse_args()
    cfg = load_sim_run_config([args.config], ["mapping.scan_matching=true"])  # what it measures
    costs: list[float] = []
    update = Localiser.update

    def timed(self: Localiser, points: ScanPoints, axes: AxisSighting, odom: Odometry) -> Verdict:
        t = time.thread_time_ns()
        verdict = update(self, points, axes, odom)
        costs.append((time.thread_time_ns() - t) / 1e6)
        return verdict

    Localiser.update = timed  # type: ignore[method-assign]
    print(
        "| world | scans | median ms | p90 ms | p99 ms | mean ms (amortised) | accepted | real-time factor |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for spec in args.worlds:
        costs.clear()
        (run,) = simulate(
            prepare_world(spec, cfg.sim),
            cfg,
            controller_factory(cfg, "pledge"),
            strategy="pledge",
            seed=0,
            attempts=1,
            time_budget=args.seconds,
        )
        c = np.array(costs)
        brain = run.runtime.controller
        assert isinstance(brain, Brain)
        counts = brain.localiser.counts
        share = counts[Verdict.ACCEPTED] / max(1, sum(counts.values()))
        factor = run.report.sim_time_s / run.loop_cpu_s
        print(
            f"| {spec} | {c.size} | {np.median(c):.2f} | {np.percentile(c, 90):.2f} | "
            f"{np.percentile(c, 99):.2f} | {c.mean():.2f} | {100 * share:.0f}% | {factor:.1f}x |"
        )


if __name__ == "__main__":
    main()
