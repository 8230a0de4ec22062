"""Recording changes nothing: the same seed drives the same trajectory with and without it."""

from __future__ import annotations

from pathlib import Path

from pico.config import default_config
from pico.telemetry.session import Telemetry
from sim.formats import load_world
from tests.telemetry.simrun import run_attempt

WORLDS = Path(__file__).resolve().parents[2] / "sim" / "worlds"


def trajectories(tmp_path: Path, *, replay: bool) -> tuple[list[object], list[object]]:
    cfg = default_config()
    world = load_world(WORLDS / "default.toml", cfg.sim)
    plain = run_attempt(world, cfg, seed=3, time_budget=8.0, replay=replay)
    telemetry = Telemetry(cfg, record=tmp_path / "run.mcap", live=False, world=world)
    recorded = run_attempt(world, cfg, seed=3, time_budget=8.0, replay=replay, telemetry=telemetry)
    telemetry.close()
    assert len(plain.trajectory) > 50
    return list(plain.trajectory), list(recorded.trajectory)


def test_recording_changes_nothing(tmp_path: Path) -> None:
    plain, recorded = trajectories(tmp_path, replay=True)
    assert recorded == plain  # bit for bit, every 0.1 s


def test_recording_changes_nothing_on_the_shipped_loop(tmp_path: Path) -> None:
    plain, recorded = trajectories(tmp_path, replay=False)
    assert recorded == plain
