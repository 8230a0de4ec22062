"""The contract of ``./pico --sim``: exit codes, --json, the default strategy, signals.

Run through the CLI's entry function in-process (fast, and the controller and
the robot IO can be swapped for recording ones), and once as ``python -m
pico`` in a subprocess, the way the binary is started.
"""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import sim.session
from pico.cli import main
from pico.config import Config
from pico.intent import Drive, Intent
from pico.mapping.grid import OccupancyGrid
from pico.types import Twist
from sim.io import SimRobotIO
from sim.simulation import Simulation
from tests.fakes import ScriptedController

ROOT = Path(__file__).resolve().parents[1]
TINY = "tiny_corridor"  # 3.5 m of straight corridor: pledge is out in about 7 s of simulated time


def documented_report_fields() -> set[str]:
    """The field names in docs/report.md's table: the doc is the contract."""
    text = (ROOT / "docs" / "report.md").read_text(encoding="utf-8")
    return set(re.findall(r"^\| `(\w+)` \|", text, flags=re.MULTILINE))


def reports(out: str) -> list[dict[str, Any]]:
    parsed = json.loads(out)
    assert isinstance(parsed, list)
    return parsed


def test_out_of_a_tiny_world_exits_0_with_the_documented_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--sim", TINY, "--json", "-q"]) == 0
    (report,) = reports(capsys.readouterr().out)
    assert report["result"] == "exited"
    fields = documented_report_fields()
    assert len(fields) >= 15
    assert set(report) == fields


def test_a_world_not_left_in_time_exits_1(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--sim", TINY, "--time-budget", "2", "--json", "-q"]) == 1
    (report,) = reports(capsys.readouterr().out)
    assert report["result"] == "timeout"


def test_without_json_each_report_is_printed_as_text(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--sim", TINY, "--time-budget", "1", "-q"]) == 1
    out = capsys.readouterr().out
    assert re.search(r"^result\s+timeout$", out, flags=re.MULTILINE), out
    assert re.search(r"^world\s+tiny corridor$", out, flags=re.MULTILINE), out


def test_an_attempt_that_uses_the_whole_budget_leaves_none_for_the_next(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # the first attempt times out with the whole budget: no second one starts
    assert main(["--sim", TINY, "--attempts", "2", "--time-budget", "1", "--json", "-q"]) == 1
    assert [r["attempt"] for r in reports(capsys.readouterr().out)] == [1]


def test_a_generated_world_runs_and_a_bad_spec_exits_2(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["--sim", "gen:3", "--time-budget", "1", "--json", "-q"]) == 1
    assert [r["world"] for r in reports(capsys.readouterr().out)] == ["generated-3"]
    assert main(["--sim", "gen:three"]) == 2
    assert "expected gen:SEED with a whole number" in capsys.readouterr().err


@pytest.mark.parametrize(
    ("args", "named"),
    [
        (["--sim", TINY, "--time-budget", "-1"], "--time-budget: must be a finite number of seconds above 0"),
        (
            ["--sim", TINY, "--time-budget", "nan"],
            "--time-budget: must be a finite number of seconds above 0",
        ),
        (["--sim", TINY, "--attempts", "0"], "--attempts: must be at least 1, found 0"),
        (["bench", TINY, "--workers", "0"], "--workers: must be at least 1, found 0"),
        (["bench", TINY, "--seeds", "two"], "--seeds: expected a whole number, found 'two'"),
    ],
)
def test_a_count_or_budget_out_of_range_exits_2_naming_the_option(
    capsys: pytest.CaptureFixture[str], args: list[str], named: str
) -> None:
    """These once ran on and exited 1 without a word (a budget of -1 s ends every attempt at once)."""
    assert main(args) == 2
    assert named in capsys.readouterr().err


def test_the_default_strategy_comes_from_the_config(capsys: pytest.CaptureFixture[str]) -> None:
    main(["--sim", TINY, "--json", "-q", "--time-budget", "1", "--set", "strategy.name=random"])
    assert [r["strategy"] for r in reports(capsys.readouterr().out)] == ["random"]


TIMELINE: list[tuple[str, float, Twist]] = []  # the last attempt's commands, marks and close


class RecordingIO(SimRobotIO):
    """The simulated robot, noting every command and the close in TIMELINE."""

    def __init__(self, sim: Simulation) -> None:
        super().__init__(sim)
        TIMELINE.clear()

    def send_base_reference(self, vx: float, vy: float, va: float) -> None:
        super().send_base_reference(vx, vy, va)
        TIMELINE.append(("cmd", self.sim.time, Twist(vx, vy, va)))

    async def close(self) -> None:
        TIMELINE.append(("close", self.sim.time, Twist()))
        await super().close()


def forward(now: float) -> Intent:
    return Drive(Twist(0.3, 0.0, 0.0))


def use_controller(monkeypatch: pytest.MonkeyPatch, controller: ScriptedController) -> None:
    def make(
        cfg: Config, strategy: str, rng: np.random.Generator, grid: OccupancyGrid | None = None, **_: object
    ) -> ScriptedController:
        return controller

    monkeypatch.setattr(sim.session, "make_controller", make)
    monkeypatch.setattr(sim.session, "SimRobotIO", RecordingIO)


def test_the_controller_giving_up_exits_1(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    controller = ScriptedController(forward)  # would drive out of the corridor in about 12 s
    controller.fail_at = 2.0
    use_controller(monkeypatch, controller)
    assert main(["--sim", TINY, "--json", "-q"]) == 1
    (report,) = reports(capsys.readouterr().out)
    assert report["result"] == "error"
    assert report["sim_time_s"] < 3.0


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM])
def test_a_signal_stops_the_base_first_and_exits_1(
    sig: signal.Signals, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    sent: list[float] = []

    def drive_then_signal(now: float) -> Intent:
        if now >= 2.0 and not sent:
            sent.append(now)
            TIMELINE.append(("signal", now, Twist()))
            os.kill(os.getpid(), sig)
        return Drive(Twist(0.3, 0.0, 0.0))

    use_controller(monkeypatch, ScriptedController(drive_then_signal))
    assert main(["--sim", TINY, "--json", "-q", "--attempts", "2"]) == 1
    (report,) = reports(capsys.readouterr().out)  # the signal ends the mission, not only the attempt
    assert report["result"] == "error"
    timeline = list(TIMELINE)
    i = next(i for i, (kind, _, _) in enumerate(timeline) if kind == "signal")
    assert any(kind == "cmd" and not tw.is_zero() for kind, _, tw in timeline[:i])
    # The handler runs on the loop's next turn (the signal only wakes it), so a
    # command may still leave at the same instant; zero follows within one
    # actuation period, nothing moves after it, and the IO is closed last.
    after = timeline[i + 1 :]
    j = next(j for j, (kind, _, tw) in enumerate(after) if kind == "cmd" and tw.is_zero())
    assert after[j][1] - sent[0] <= 0.02 + 1e-9
    assert all(tw.is_zero() for kind, _, tw in after[j:] if kind == "cmd")
    assert after[-1][0] == "close" and after[-2][0] == "cmd"


def _pico(*args: str, **kwargs: Any) -> subprocess.Popen[str]:
    return subprocess.Popen(
        [sys.executable, "-m", "pico", *args],
        cwd=ROOT,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        **kwargs,
    )


def test_python_m_pico_exits_0_out_of_a_tiny_world() -> None:
    proc = _pico("--sim", TINY, "--json", "-q")
    out, err = proc.communicate(timeout=50)
    assert proc.returncode == 0, err
    assert [r["result"] for r in reports(out)] == ["exited"]


def test_ctrl_c_on_a_realtime_run_exits_1_with_the_base_held_first() -> None:
    proc = _pico("--sim", TINY, "--realtime", "--json", "-vv")
    assert proc.stderr is not None
    lines: list[str] = []
    deadline = time.monotonic() + 40.0
    for line in proc.stderr:  # the run is under way once the task manager logs its first move
        lines.append(line)
        if "pico.tasks" in line or time.monotonic() > deadline:
            break
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)
    log = "".join(lines) + err
    assert proc.returncode == 1, log
    assert [r["result"] for r in reports(out)] == ["error"]
    held = log.index("base held: signal received (SIGINT)")
    assert held < log.index("base held: run over")
    assert "Traceback" not in log


def test_a_map_file_needs_scan_matching_and_is_written_with_it(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    map_file = tmp_path / "maze.yaml"
    assert main(["--sim", "tiny_corridor", "--map", str(map_file), "-q"]) == 2
    assert "mapping.scan_matching" in capsys.readouterr().err and not map_file.exists()
    on = ["--set", "mapping.scan_matching=true"]
    assert main(["--sim", "tiny_corridor", "--map", str(map_file), *on, "-q"]) == 0
    assert map_file.exists() and map_file.with_suffix(".pgm").exists()
