"""The whole hardware path, end to end: ``pico serve-sim`` as the devices, ``./pico --laser --base`` driving.

Real processes, real time, the real protocols over TCP on 127.0.0.1 and
over ptys; the simulator's referee judges. A 1.5 m corridor and a short
run-out keep each run to a few seconds.
"""

from __future__ import annotations

import os
import queue
import subprocess
import sys
import threading
import time
from pathlib import Path

from pico.telemetry.readback import read_run

SHORT_CORRIDOR = """
name = "short corridor"
thickness = 0.05
walls = [[-0.5, -0.625, -0.5, 0.625], [-0.525, 0.6, 1.0, 0.6], [-0.525, -0.6, 1.0, -0.6]]
doors = []
[start]
x = 0.0
y = 0.0
heading_deg = 0.0
[finish]
kind = "line"
from = [1.0, 0.6]
to = [1.0, -0.6]
"""
PICO = [sys.executable, "-m", "pico"]
ENV = {**os.environ, "PYTHONUNBUFFERED": "1"}
RUN_OUT = [
    "--set",
    "tasks.finish_run_out=0.5",
]  # the controller's run-out past the exit, shortened for the test


class Lines:
    """serve-sim's stdout, line by line, read in a thread so a wait for a line can time out."""

    def __init__(self, server: subprocess.Popen[str]) -> None:
        assert server.stdout is not None
        self._stdout = server.stdout
        self.queue: queue.Queue[str | None] = queue.Queue()
        self.seen: list[str] = []
        threading.Thread(target=self._pump, daemon=True).start()

    def _pump(self) -> None:
        for line in self._stdout:
            self.queue.put(line)
        self.queue.put(None)

    def endpoints(self, within: float) -> dict[str, str]:
        found: dict[str, str] = {}
        deadline = time.monotonic() + within
        while len(found) < 2:
            line = self.queue.get(timeout=max(deadline - time.monotonic(), 0.01))
            if line is None:
                break
            self.seen.append(line)
            name, _, address = line.strip().partition(" ")
            if name in ("laser", "base"):
                found[name] = address
        assert len(found) == 2, f"serve-sim printed no endpoints: {self.seen}"
        return found

    def rest(self, within: float) -> str:
        deadline = time.monotonic() + within
        while (line := self.queue.get(timeout=max(deadline - time.monotonic(), 0.01))) is not None:
            self.seen.append(line)
        return "".join(self.seen)


CASES = {
    "tcp-with-faults": ("tcp:0", "tcp:0", ["--fault", "laser-garbage@0.5", "--fault", "base-unplug@1.0:0.3"]),
    "pty": ("pty", "pty:LINK", []),
}


class Pair:
    """One serve-sim and the pico that drives it, started without waiting, so both cases run at once."""

    def __init__(self, tmp_path: Path, name: str, world: Path) -> None:
        laser, base, self.faults = CASES[name]
        self.base = base.replace("LINK", str(tmp_path / f"{name}-base"))
        self.server_log = tmp_path / f"{name}-serve-sim.log"
        with self.server_log.open("w") as log_file:
            self.server = subprocess.Popen(
                [*PICO, "serve-sim", str(world), "--laser", laser, "--base", self.base, "--linger", "20",
                 *self.faults],
                stdout=subprocess.PIPE, stderr=log_file, text=True, env=ENV,
            )  # fmt: skip
        self.lines = Lines(self.server)
        self.robot: subprocess.Popen[str] | None = None

    def drive(self) -> None:
        ends = self.lines.endpoints(within=20.0)
        if self.base.startswith("pty:"):
            link = self.base.removeprefix("pty:")
            assert ends["base"] == link and Path(link).resolve().as_posix().startswith("/dev/pts/")
        self.record = self.server_log.with_suffix(".mcap") if self.base.startswith("pty:") else None
        record = ["--record", str(self.record)] if self.record is not None else []
        self.started = time.time()
        self.robot = subprocess.Popen(
            [*PICO, "--laser", ends["laser"], "--base", ends["base"], *RUN_OUT, *record],
            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, env=ENV,
        )  # fmt: skip

    def check(self) -> None:
        assert self.robot is not None
        out, err = self.robot.communicate(timeout=60)
        report = self.lines.rest(within=30.0)
        self.server.wait(timeout=5)
        assert self.robot.returncode == 0, out + err[-3000:]
        assert "robot run: done" in out
        assert self.server.returncode == 0, report + self.server_log.read_text()[-3000:]
        assert "result               exited" in report
        if self.faults:
            assert "laser fault: damaged reply" in err  # the garbage was seen, and the run went on
            assert "base link lost" in err
        if self.record is not None:
            # A robot run's recording: no world, the estimate over time, stamped with the wall clock.
            trace = read_run(self.record)
            assert trace.world is None and trace.run["backend"] == "robot"
            assert self.started <= trace.attempts[0].start <= time.time()
            assert trace.estimate.t.size > 10 and float(trace.estimate.x.max()) > 1.0  # out past x = 1 m

    def kill(self) -> None:
        for proc in (self.server, self.robot):
            if proc is not None:
                proc.kill()
                proc.wait()


def test_pico_drives_the_served_simulator_out_of_the_maze_over_tcp_and_over_ptys(tmp_path: Path) -> None:
    world = tmp_path / "short.toml"
    world.write_text(SHORT_CORRIDOR)
    pairs = [Pair(tmp_path, name, world) for name in CASES]
    try:
        for pair in pairs:
            pair.drive()
        for pair in pairs:
            pair.check()
    finally:
        for pair in pairs:
            pair.kill()
