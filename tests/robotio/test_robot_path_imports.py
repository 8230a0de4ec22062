"""The robot path loads no simulator: ``sim`` is bundled for ``--sim`` but never imported on the robot."""

from __future__ import annotations

import subprocess
import sys

# Runs in a fresh interpreter: in the test process other tests' imports of sim would hide one.
PROBE = """
import sys
import pico.brain, pico.cli, pico.config, pico.robot_session, pico.runtime, pico.robotio.serial_robot
from pico.cli import main
code = main(["--laser", "/dev/pico-test-no-such-laser", "-q"])  # the whole robot command path, up to the device check
cfg = pico.config.load_config()  # config.toml with its [sim.*] tables
loaded = sorted(m for m in sys.modules if m == "sim" or m.startswith("sim."))
print(code, loaded)
"""


def test_the_robot_command_path_imports_no_sim_module() -> None:
    out = subprocess.run(
        [sys.executable, "-c", PROBE], capture_output=True, text=True, timeout=60, check=True
    )
    assert out.stdout.strip() == "2 []", out.stdout + out.stderr
    assert "pico-test-no-such-laser: cannot open" in out.stderr
