"""Break each timing, stop and CLI promise on purpose and check that its test fails.

    .venv/bin/python benchmarks/mutations.py [NAME...]

Each mutation is a textual edit of the source (one promise broken), applied to
a copy of the checkout in a temporary directory; the tests that guard the
promise run there, and the mutation counts as caught when they fail. The
checkout itself is never edited. About 5 s per mutation on an idle core.
Exit 0 when every mutation was caught.
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
COPIED = ("src", "sim", "tests", "docs", "config.toml", "pyproject.toml")

RUNNER = "src/pico/runtime/runner.py"
RUNTIME_TESTS = "tests/test_runtime.py"
CLI_TESTS = "tests/test_cli_sim.py"


@dataclass(frozen=True)
class Mutation:
    name: str
    promise: str
    edits: tuple[tuple[str, str, str], ...]  # (file, old text, new text)
    tests: tuple[str, ...]


MUTATIONS = (
    Mutation(
        "actuation-rate",
        "commands reach the robot at the actuation rate",
        ((RUNNER, '("actuation", rt.actuation_hz', '("actuation", rt.control_hz'),),
        (f"{RUNTIME_TESTS}::test_each_stage_runs_at_its_rate_as_the_robot_sees_it",),
    ),
    Mutation(
        "new-scan-check",
        "perception once per new scan",
        ((RUNNER, "if sample is None or sample.seq == self._last_scan_seq:", "if sample is None:"),),
        (f"{RUNTIME_TESTS}::test_perception_runs_once_per_new_scan_from_a_slower_laser",),
    ),
    Mutation(
        "catch-up-burst",
        "an overrun skips the missed ticks",
        (("src/pico/runtime/rate.py", "            k += missed\n", ""),),
        (f"{RUNTIME_TESTS}::test_an_overrun_skips_the_missed_ticks_instead_of_bursting",),
    ),
    Mutation(
        "stop-delayed",
        "zero within one actuation period of a stop request",
        (
            (
                RUNNER,
                "        self.guard.hold(\n            Hold.ENDING, reason.value, expected=reason is EndReason.DONE"
                " or not self.guard.io.ok()\n        )\n",
                "        asyncio.get_running_loop().call_later(1.0, self.guard.hold, Hold.ENDING)\n",
            ),
        ),
        (f"{RUNTIME_TESTS}::test_a_stop_request_zeroes_the_base_at_once",),
    ),
    Mutation(
        "fault-hold-sync",
        "a stage that raises holds the base inside the call",
        (
            (
                RUNNER,
                "                result = step(now)\n            except Exception:\n"
                "                self.guard.hold(Hold.STAGE_FAULT)\n",
                "                result = step(now)\n            except Exception:\n",
            ),
        ),
        (f"{RUNTIME_TESTS}::test_a_stage_that_raises_stops_the_base_before_any_other_stage_runs",),
    ),
    Mutation(
        "fault-hold-async",
        "an async stage that raises holds the base inside the call",
        (
            (
                RUNNER,
                "                await pending\n            except Exception:\n"
                "                self.guard.hold(Hold.STAGE_FAULT)\n",
                "                await pending\n            except Exception:\n",
            ),
        ),
        (f"{RUNTIME_TESTS}::test_a_stage_that_raises_stops_the_base_before_any_other_stage_runs",),
    ),
    Mutation(
        "stale-by-watchdog-only",
        "zero within one actuation period of stale data or a lost link",
        (
            (
                RUNNER,
                "        if not self._check_inputs(now):\n            return\n        if self._wiggle_from",
                "        if self._wiggle_from",
            ),
        ),
        (
            f"{RUNTIME_TESTS}::test_stale_laser_stops_the_base_until_data_returns",
            f"{RUNTIME_TESTS}::test_silent_odometry_stops_the_base",
            f"{RUNTIME_TESTS}::test_a_lost_link_ends_the_run",
        ),
    ),
    Mutation(
        "link-loss-ignored",
        "a lost link ends the run (fails by the virtual-time limit, not a hang)",
        (
            (
                RUNNER,
                "            self.request_stop(ending, io.status())\n            return False",
                "            return True",
            ),
        ),
        (f"{RUNTIME_TESTS}::test_a_lost_link_ends_the_run",),
    ),
    Mutation(
        "done-ignored",
        "the controller's DONE ends the run",
        ((RUNNER, 'self.request_stop(EndReason.DONE, "the controller reached the exit")', "pass"),),
        (f"{RUNTIME_TESTS}::test_the_controller_finishing_ends_the_run_with_success",),
    ),
    Mutation(
        "failed-ignored",
        "the controller's FAILED ends the run and ./pico --sim exits 1",
        ((RUNNER, 'self.request_stop(EndReason.FAILED, "the controller gave up")', "pass"),),
        (
            f"{RUNTIME_TESTS}::test_the_controller_giving_up_ends_the_run_with_failure",
            f"{CLI_TESTS}::test_the_controller_giving_up_exits_1",
        ),
    ),
    Mutation(
        "signal-late",
        "a signal stops the base within one actuation period",
        (
            (
                RUNNER,
                '        self.guard.hold(Hold.SIGNAL, signame)\n        self.request_stop(EndReason.SIGNAL, f"{signame} received")',
                "        asyncio.get_running_loop().call_later(\n"
                '            1.0, self.request_stop, EndReason.SIGNAL, f"{signame} received"\n        )',
            ),
        ),
        (CLI_TESTS,),
    ),
    Mutation(
        "signal-next-attempt",
        "a signal ends the mission, not only the attempt",
        (("sim/session.py", "            break  # Ctrl-C", "            pass  # Ctrl-C"),),
        (CLI_TESTS,),
    ),
    Mutation(
        "exit-always-0",
        "./pico --sim exits 1 when no attempt got out",
        (
            (
                "sim/session.py",
                "    return 0 if any(r.result is Result.EXITED for r in reports) else 1",
                "    return 0",
            ),
        ),
        (CLI_TESTS,),
    ),
    Mutation(
        "strategy-literal",
        "./pico --sim's default strategy comes from strategy.name",
        (("sim/session.py", "args.strategy or cfg.strategy.name", 'args.strategy or "pledge"'),),
        (f"{CLI_TESTS}::test_the_default_strategy_comes_from_the_config",),
    ),
    Mutation(
        "clock-ties",
        "same-instant timers run first-come",
        (("src/pico/runtime/clock.py", "self._key = (when, sequence)", "self._key = (when,)"),),
        ("tests/test_clock.py",),
    ),
    Mutation(
        "clock-no-snap",
        "the clock jumps exactly onto the next deadline",
        (("src/pico/runtime/clock.py", "            target = scheduled[0].when()\n", "            pass\n"),),
        ("tests/test_clock.py",),
    ),
    Mutation(
        "clock-resolution",
        "only due timers run",
        (("src/pico/runtime/clock.py", "return math.ulp(self._virtual_now)", "return 1e-9"),),
        ("tests/test_clock.py",),
    ),
    Mutation(
        "hold-unchecked",
        "a misspelt hold reason is an error",
        (
            (
                "src/pico/runtime/guard.py",
                "    def release(self, reason: Hold) -> None:\n        _check_reason(reason)\n",
                "    def release(self, reason: Hold) -> None:\n",
            ),
        ),
        ("tests/test_guard.py",),
    ),
    Mutation(
        "footprint-literal",
        "one footprint reaches every layer",
        (("src/pico/tasks/params.py", "sweep_radius=cfg.robot.half_diagonal", "sweep_radius=0.2236"),),
        ("tests/test_params.py",),
    ),
    Mutation(
        "key-dropped",
        "every [tasks] key reaches a parameter object",
        (("src/pico/tasks/params.py", "nudge_angle=t.nudge_angle", "nudge_angle=0.2"),),
        ("tests/test_params.py",),
    ),
)


def copy_checkout(dst: Path) -> None:
    for name in COPIED:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, dst / name, ignore=shutil.ignore_patterns("__pycache__", ".hypothesis"))
        else:
            shutil.copy2(src, dst / name)


def run(m: Mutation) -> tuple[bool, float, str]:
    """(caught, wall seconds, pytest's last line) for one mutation on a fresh copy."""
    with tempfile.TemporaryDirectory(prefix=f"pico-mut-{m.name}-") as tmp:
        root = Path(tmp)
        copy_checkout(root)
        for rel, old, new in m.edits:
            path = root / rel
            text = path.read_text(encoding="utf-8")
            if old not in text:
                return False, 0.0, f"the text to mutate is not in {rel}: the mutation is out of date"
            path.write_text(text.replace(old, new, 1), encoding="utf-8")
        # The copy first on the path, before the checkout the venv's .pth names (subprocesses too).
        env = {**os.environ, "PYTHONPATH": f"{root / 'src'}{os.pathsep}{root}"}
        cmd = [
            sys.executable,
            "-m",
            "pytest",
            "-q",
            "-x",
            "-p",
            "looptime",
            "-p",
            "no:cacheprovider",
            *m.tests,
        ]
        start = time.perf_counter()
        proc = subprocess.run(cmd, cwd=root, env=env, capture_output=True, text=True, check=False)
        wall = time.perf_counter() - start
        lines = [line for line in proc.stdout.splitlines() if line.strip()]
        return proc.returncode == 1, wall, lines[-1] if lines else proc.stderr.strip()[-200:]


def main(names: list[str]) -> int:
    chosen = [m for m in MUTATIONS if not names or m.name in names]
    # The control: unmutated, the same tests must pass on the copy, or a "caught" means nothing.
    control = Mutation("control", "no edit", (), tuple(sorted({t for m in chosen for t in m.tests})))
    failed, wall, last = run(control)
    print(f"control (no edit) {wall:5.1f} s: {last}")
    if failed or "passed" not in last:
        print("the tests fail without any mutation: fix that first")
        return 1
    missed = 0
    for m in chosen:
        caught, wall, last = run(m)
        missed += not caught
        print(f"{'caught' if caught else 'MISSED'}  {m.name:<24} {wall:5.1f} s  {m.promise}\n        {last}")
    print(f"{len(chosen) - missed} of {len(chosen)} mutations caught")
    return 0 if missed == 0 else 1


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
