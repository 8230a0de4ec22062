"""What ``--record`` costs the control loop: simulated runs with and without it.

Two measurements, both with the real controller in virtual time (where an
added stage changes nothing for the others, so both runs do exactly the same
work, which is checked):

- time (default): each world ``--repeats`` times without and with recording,
  alternating; the least wall time and the least CPU time of the loop's
  thread over the repeats (other work on the machine only ever adds time).
  On a shared machine these move by several percent from run to run.
- instructions (``--instructions``, needs valgrind): one run of each under
  callgrind, counting the instructions of each thread; exact and immune to
  load. The loop's cost is its thread's count minus that of a child that
  does everything but the run; zstd's compression threads are counted apart.

Also reported: the recording's size per simulated minute and whether the
true trajectories were the same (recording must change nothing).

Run: .venv/bin/python benchmarks/recording_overhead.py [--seconds 60] [--repeats 5] [--instructions] [WORLD...]
"""

from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")

import argparse
import json
import re
import shutil
import statistics
import subprocess
import sys
import tempfile
from dataclasses import asdict, dataclass
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from pico.maze import World
from pico.telemetry.session import Telemetry
from sim.config import SimRunConfig, default_sim_run_config
from sim.formats import load_world
from sim.session import Attempt, resolve_world
from tests.telemetry.simrun import run_attempt


def recorded_attempt(world: World, cfg: SimRunConfig, seconds: float, path: Path) -> tuple[Attempt, int]:
    telemetry = Telemetry(cfg, record=path, world=world, run_info={"world": world.name})
    attempt = run_attempt(world, cfg, time_budget=seconds, telemetry=telemetry)
    telemetry.close()
    return attempt, path.stat().st_size


def measure_time(world: World, cfg: SimRunConfig, seconds: float, repeats: int) -> dict[str, object]:
    plain: list[Attempt] = []
    recorded: list[Attempt] = []
    sizes: list[int] = []
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(repeats):
            for with_recording in (i % 2 == 1, i % 2 == 0):
                if with_recording:
                    attempt, size = recorded_attempt(world, cfg, seconds, Path(tmp) / "run.mcap")
                    recorded.append(attempt)
                    sizes.append(size)
                else:
                    plain.append(run_attempt(world, cfg, time_budget=seconds))
    out: dict[str, object] = {"world": world.name, "sim_seconds": seconds, "repeats": repeats}
    for key in ("wall_s", "loop_cpu_s"):
        base = min(float(getattr(a, key)) for a in plain)
        rec = min(float(getattr(a, key)) for a in recorded)
        out[key] = {"plain": base, "recorded": rec, "overhead_pct": 100.0 * (rec / base - 1.0)}
    sim_minutes = statistics.median(a.report.sim_time_s for a in recorded) / 60.0
    out["mb_per_sim_minute"] = statistics.median(sizes) / 1e6 / max(sim_minutes, 1e-9)
    out["same_trajectory"] = all(a.trajectory == plain[0].trajectory for a in plain + recorded)
    return out


def child(world_name: str, seconds: float, mode: str) -> None:
    """One run under callgrind: ``setup`` (everything but the run), ``plain`` or ``record``."""
    cfg = default_sim_run_config()
    world = load_world(resolve_world(world_name), cfg.sim)
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "run.mcap"
        if mode == "record":
            attempt, _ = recorded_attempt(world, cfg, seconds, path)
        else:
            # Same imports and files as the recorded child, so the difference is the run's.
            Telemetry(cfg, record=path, world=world).close()
            if mode == "setup":
                return
            attempt = run_attempt(world, cfg, time_budget=seconds)
    print(json.dumps(attempt.trajectory[-1]))


def callgrind(world_name: str, seconds: float, mode: str) -> tuple[int, int, str]:
    """(main thread's instructions, other threads', last true pose) of one child run."""
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "cg.%p"
        cmd = [
            "valgrind", "--tool=callgrind", "--separate-threads=yes", f"--callgrind-out-file={out}",
            sys.executable, __file__, "--child", mode, "--seconds", str(seconds), world_name,
        ]  # fmt: skip
        done = subprocess.run(cmd, capture_output=True, text=True, check=True)
        counts = {}
        for f in Path(tmp).glob("cg.*-*"):
            match = re.search(r"^summary: (\d+)", f.read_text(errors="replace"), re.MULTILINE)
            if match:
                counts[int(f.name.rsplit("-", 1)[1])] = int(match.group(1))
    main = counts.pop(1)
    return main, sum(counts.values()), done.stdout.strip()


@dataclass(frozen=True, slots=True)
class Counts:
    world: str
    sim_seconds: float
    loop_instructions: int  # the run, on the loop's thread, without recording
    recording_loop_instructions: int  # what recording added on that thread
    compression_thread_instructions: int  # what recording added on other threads (zstd)
    same_trajectory: bool

    @property
    def overhead_pct(self) -> float:
        return 100.0 * self.recording_loop_instructions / self.loop_instructions

    @property
    def compression_pct(self) -> float:
        return 100.0 * self.compression_thread_instructions / self.loop_instructions


def measure_instructions(world_name: str, seconds: float) -> Counts:
    setup, _, _ = callgrind(world_name, seconds, "setup")
    plain, plain_other, plain_end = callgrind(world_name, seconds, "plain")
    rec, rec_other, rec_end = callgrind(world_name, seconds, "record")
    return Counts(
        world_name, seconds, plain - setup, rec - plain, rec_other - plain_other, plain_end == rec_end
    )


def main() -> int:
    parser = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    parser.add_argument("worlds", nargs="*", default=["default"], help="worlds (default: the default world)")
    parser.add_argument(
        "--seconds", type=float, default=None, help="simulated seconds per run (60; 20 counting)"
    )
    parser.add_argument("--repeats", type=int, default=5, help="timed runs with and without recording, each")
    parser.add_argument("--instructions", action="store_true", help="count instructions under valgrind")
    parser.add_argument("--json", action="store_true", help="print JSON instead of a table")
    parser.add_argument("--child", choices=("setup", "plain", "record"), help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.child:
        child(args.worlds[0], args.seconds, args.child)
        return 0
    if args.instructions:
        if shutil.which("valgrind") is None:
            print("--instructions needs valgrind (apt-get install valgrind)", file=sys.stderr)
            return 2
        counts = [measure_instructions(w, args.seconds or 20.0) for w in args.worlds]
        if args.json:
            print(json.dumps([{**asdict(c), "overhead_pct": c.overhead_pct} for c in counts], indent=1))
            return 0
        for c in counts:
            print(
                f"{c.world}: {c.sim_seconds:.0f} s simulated; the loop ran {c.loop_instructions / 1e9:.2f} G"
                f" instructions, recording added {c.recording_loop_instructions / 1e9:.3f} G"
                f" ({c.overhead_pct:.1f}%) on the loop's thread and"
                f" {c.compression_thread_instructions / 1e9:.3f} G ({c.compression_pct:.1f}%)"
                f" on zstd's; same trajectory: {c.same_trajectory}"
            )
        return 0
    cfg = default_sim_run_config()
    seconds = args.seconds or 60.0
    rows = [
        measure_time(load_world(resolve_world(w), cfg.sim), cfg, seconds, args.repeats) for w in args.worlds
    ]
    if args.json:
        print(json.dumps(rows, indent=1))
        return 0
    print(f"{'world':<40} {'wall':>7} {'rec.':>7} {'+%':>6} {'loop cpu':>8} {'rec.':>7} {'+%':>6}")
    for r in rows:
        wall, cpu = r["wall_s"], r["loop_cpu_s"]
        assert isinstance(wall, dict) and isinstance(cpu, dict)
        print(
            f"{str(r['world'])[:40]:<40} {wall['plain']:>6.2f}s {wall['recorded']:>6.2f}s"
            f" {wall['overhead_pct']:>5.1f}% {cpu['plain']:>7.2f}s {cpu['recorded']:>6.2f}s {cpu['overhead_pct']:>5.1f}%"
        )
        print(
            f"{'':<40} {r['mb_per_sim_minute']:.1f} MB per simulated minute;"
            f" same trajectory with and without: {r['same_trajectory']}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
