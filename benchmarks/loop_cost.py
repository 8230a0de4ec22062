"""Where a whole simulated run spends its CPU: per stage and per part, per simulated second.

Two measurements per world, both the real controller and simulator in
virtual time (Pledge unless ``--strategy`` says otherwise, seed 0, one attempt):

- the real-time factor, README's method: simulated time over the CPU time of
  the loop's thread, best of ``--repeats`` plain runs (nothing patched);
- the breakdown: one more run with a CPU timer (``time.thread_time_ns``)
  around each stage step and around the parts named in ``PARTS`` (perception's
  steps, the corridor view's skills, the task manager, the simulator's laser,
  physics and odometry). Timers nest: each part's *self* time excludes the
  parts it calls, so the rows add up to the loop's CPU; what is left over is
  the loop itself (asyncio's scheduling, the rate loops, the timers). The
  timers add about 1 us per call, charged to the caller's row.

Rows give CPU ms per simulated second (1000 would be real time), the share
of the loop's CPU, calls per simulated second and us per call.

Run: .venv/bin/python benchmarks/loop_cost.py [--depth 1|2|3] [--repeats 2] [--seconds S]
     [--strategy pledge|random|tremaux] [--set key=value]... [WORLD...]
(worlds default to the default world and the EMC legacy maze when ../shared is present).
Figures are for one core; on a shared machine CPU times grow with the load, so
compare A/B runs back to back.
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import functools
import importlib
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import pico.runtime.runner
import sim.io
from pico.runtime.rate import StageStats, StepFn
from sim.config import SimRunConfig, load_sim_run_config
from sim.session import Attempt, controller_factory, prepare_world, simulate

ROOT = Path(__file__).resolve().parents[1]
LEGACY = ROOT.parent / "shared/data/emc/emc_simulator/data/heightmap_maze_legacy.pgm"

# (depth, module, attribute, row name): the attribute is looked up where the caller finds it
# (a module global or a class attribute), so patching it there times every call.
PARTS: tuple[tuple[int, str, str, str], ...] = (
    (2, "pico.brain", "clean_scan", "perception: clean the scan"),
    (2, "pico.brain", "perceive_lines", "perception: features"),
    (2, "pico.brain", "walls_from_lines", "perception: nodes and doors"),
    (2, "pico.brain", "perceive_walls", "perception: features"),  # before perceive_lines
    (2, "pico.brain", "perceive_clean", "perception: features"),  # before perceive_walls
    (2, "pico.brain", "corridor_view", "skills: corridor view"),
    (2, "pico.brain", "axes_seen", "mapping: axes seen"),
    (2, "pico.brain", "scan_points", "mapping: scan points"),
    (2, "pico.brain:Brain", "localise", "mapping: localise"),
    (2, "pico.brain:Brain", "decide", "tasks: decide"),
    (2, "pico.runtime.runner:Actuator", "command", "actuation: command"),
    (2, "pico.runtime.runner:GuardedIO", "send", "guard: send"),
    (2, "sim.simulation:Simulation", "scan", "sim: laser"),
    (2, "sim.simulation:Simulation", "step", "sim: physics step"),
    (2, "sim.simulation:Simulation", "odometry", "sim: odometry"),
    (3, "pico.perception.pipeline", "preprocess", "perception: preprocess"),
    (3, "pico.perception.pipeline", "find_runs", "perception: runs"),
    (3, "pico.perception.pipeline", "extract_segments", "perception: segments"),
    (3, "pico.perception.pipeline", "dominant_direction", "perception: direction"),
    (3, "pico.perception.pipeline", "nodes_from_segments", "perception: nodes"),
    (3, "pico.perception.pipeline", "walls_of", "perception: walls"),
    (3, "pico.perception.pipeline", "find_doors", "perception: doors"),
    (3, "pico.perception.pipeline", "recognise_space", "perception: space"),
    (3, "pico.skills.view", "side_lanes", "skills: side lanes"),
    (3, "pico.skills.view", "openings", "skills: openings"),
    (3, "pico.skills.view", "refine_edges", "skills: refine edges"),
    (3, "pico.skills.view", "repulsion", "skills: repulsion"),
    (3, "pico.skills.view", "footprint_extent", "skills: footprint extent"),
    (3, "pico.brain:TaskManager", "tick", "tasks: task manager tick"),
    (3, "sim.simulation:Laser", "scan", "sim: ray cast"),
    (3, "sim.simulation:Mover", "move", "sim: collision move"),
    (3, "sim.simulation:Referee", "update", "sim: referee"),
    (3, "sim.simulation:Doors", "update", "sim: doors"),
)


@dataclass
class Row:
    calls: int = 0
    inclusive_ns: int = 0
    children_ns: int = 0

    @property
    def self_ns(self) -> int:
        return self.inclusive_ns - self.children_ns


@dataclass
class Timers:
    """Nested CPU timers: a stack of open frames, self time per row name."""

    rows: dict[str, Row] = field(default_factory=dict)
    stack: list[str] = field(default_factory=list)

    def wrap(self, name: str, fn: Callable[..., Any]) -> Callable[..., Any]:
        rows, stack, clock = self.rows, self.stack, time.thread_time_ns

        @functools.wraps(fn)
        def timed(*args: Any, **kwargs: Any) -> Any:
            stack.append(name)
            t = clock()
            try:
                return fn(*args, **kwargs)
            finally:
                dt = clock() - t
                stack.pop()
                row = rows.setdefault(name, Row())
                row.calls += 1
                row.inclusive_ns += dt
                if stack:
                    rows.setdefault(stack[-1], Row()).children_ns += dt

        return timed


@contextmanager
def instrumented(timers: Timers, depth: int) -> Iterator[None]:
    """Every stage step and the parts up to ``depth`` timed, restored afterwards."""
    undo: list[Callable[[], None]] = []

    def patch(owner: Any, attr: str, value: Any) -> None:
        old = owner.__dict__[attr] if isinstance(owner, type) else getattr(owner, attr)
        setattr(owner, attr, value)
        undo.append(lambda: setattr(owner, attr, old))

    for module in (pico.runtime.runner, sim.io):
        original = module.run_at_rate

        def timed_rate(
            step: StepFn, stats: StageStats, *args: Any, _original: Any = original, **kw: Any
        ) -> Any:
            return _original(timers.wrap(f"stage {stats.name}", step), stats, *args, **kw)

        patch(module, "run_at_rate", timed_rate)
    for level, where, attr, name in PARTS:
        if level > depth:
            continue
        module_name, _, cls = where.partition(":")
        owner: Any = importlib.import_module(module_name)
        if cls:
            owner = getattr(owner, cls)
        if hasattr(owner, attr):  # older checkouts lack some parts: compare them all the same
            patch(owner, attr, timers.wrap(name, getattr(owner, attr)))
    try:
        yield
    finally:
        for restore in reversed(undo):
            restore()


def one_run(spec: str, cfg: SimRunConfig, seconds: float | None, strategy: str = "pledge") -> Attempt:
    (run, *_) = simulate(
        prepare_world(spec, cfg.sim),
        cfg,
        controller_factory(cfg, strategy),
        strategy=strategy,
        seed=0,
        attempts=1,
        time_budget=seconds,
    )
    return run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("worlds", nargs="*")
    ap.add_argument("--depth", type=int, default=2, choices=(1, 2, 3))
    ap.add_argument("--repeats", type=int, default=2, help="plain runs for the real-time factor (best)")
    ap.add_argument("--seconds", type=float, default=None, help="time budget (default: the referee's)")
    ap.add_argument("--config", type=Path, action="append", default=[])
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    ap.add_argument("--strategy", default="pledge", help="pledge, random or tremaux (needs matching on)")
    args = ap.parse_args()
    worlds = args.worlds or [
        str(ROOT / "sim/worlds/default.toml"),
        *([str(LEGACY)] if LEGACY.exists() else []),
    ]
    cfg = load_sim_run_config(args.config, args.overrides)
    for spec in worlds:
        plain = [one_run(spec, cfg, args.seconds, args.strategy) for _ in range(max(1, args.repeats))]
        best = min(plain, key=lambda a: a.loop_cpu_s)
        sim_s = best.report.sim_time_s
        print(f"\n{spec}: {sim_s:.1f} s simulated, {best.report.result.value}")
        cpus = ", ".join(f"{a.loop_cpu_s:.2f}" for a in plain)
        print(f"real-time factor {sim_s / best.loop_cpu_s:.1f}x (loop thread CPU {cpus} s; best used)")
        timers = Timers()
        with instrumented(timers, args.depth):
            timed = one_run(spec, cfg, args.seconds, args.strategy)
        if timed.trajectory != best.trajectory:
            print("WARNING: the timed run drove differently from the plain one")
        total_ns = timed.loop_cpu_s * 1e9
        measured = sum(r.self_ns for r in timers.rows.values())
        rows = sorted(timers.rows.items(), key=lambda kv: -kv[1].self_ns)
        rows.append(("loop itself (asyncio, rate loops, timers)", Row(0, int(total_ns - measured), 0)))
        print(f"breakdown (instrumented run: {timed.loop_cpu_s:.2f} s CPU, self times)")
        print("| part | CPU ms / sim s | share | calls / sim s | us / call |")
        print("|---|---|---|---|---|")
        for name, row in rows:
            per_call = f"{row.self_ns / row.calls / 1e3:.1f}" if row.calls else ""
            calls = f"{row.calls / sim_s:.1f}" if row.calls else ""
            print(
                f"| {name} | {row.self_ns / 1e6 / sim_s:.2f} | {100 * row.self_ns / total_ns:.1f}% "
                f"| {calls} | {per_call} |"
            )
        print(f"| total | {total_ns / 1e6 / sim_s:.2f} | 100% | | |")


if __name__ == "__main__":
    main()
