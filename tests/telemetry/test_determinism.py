"""Recording changes nothing: the same seed drives the same trajectory with and without it."""

from __future__ import annotations

from pathlib import Path

from pico.telemetry.session import Telemetry
from sim.config import default_sim_run_config
from sim.formats import load_world
from tests.telemetry.simrun import run_attempt

WORLDS = Path(__file__).resolve().parents[2] / "sim" / "worlds"


def test_recording_changes_nothing(tmp_path: Path) -> None:
    cfg = default_sim_run_config()
    world = load_world(WORLDS / "default.toml", cfg.sim)
    plain = run_attempt(world, cfg, seed=3, time_budget=8.0)
    telemetry = Telemetry(cfg, record=tmp_path / "run.mcap", world=world)
    recorded = run_attempt(world, cfg, seed=3, time_budget=8.0, telemetry=telemetry)
    telemetry.close()
    assert len(plain.trajectory) > 50
    assert recorded.trajectory == plain.trajectory  # bit for bit, every 0.1 s
    assert recorded.report.path_length_m == plain.report.path_length_m
