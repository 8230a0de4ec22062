"""The simulator behind the IO boundary, driven by the real runtime on a virtual clock."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from pico.controller import Controller
from pico.errors import UserError
from pico.intent import HALT, Drive, Intent
from pico.runtime.runner import EndReason
from pico.types import Twist
from sim.config import SimRunConfig, default_sim_run_config
from sim.formats import load_world
from sim.referee import Result
from sim.session import Attempt, resolve_world, simulate
from tests.fakes import ScriptedController

WORLDS = Path(__file__).resolve().parents[2] / "sim" / "worlds"


@pytest.fixture(scope="module")
def cfg() -> SimRunConfig:
    return default_sim_run_config()


def run(
    cfg: SimRunConfig,
    world: str,
    script: Callable[[float], Intent],
    *,
    attempts: int | None = None,
    time_budget: float | None = None,
) -> list[Attempt]:
    def factory(attempt: int, rng: np.random.Generator) -> Controller[Any]:
        return ScriptedController(script)

    world_model = load_world(WORLDS / f"{world}.toml", cfg.sim)
    return simulate(
        world_model, cfg, factory, strategy="test", seed=3, attempts=attempts, time_budget=time_budget
    )


def forward(now: float) -> Intent:
    return Drive(Twist(0.4, 0.0, 0.0))


def test_driving_down_a_corridor_crosses_the_finish_line(cfg: SimRunConfig) -> None:
    (attempt,) = run(cfg, "tiny_corridor", forward)
    r = attempt.report
    assert r.result is Result.EXITED
    assert r.sim_time_s == pytest.approx(3.5 / 0.4 + 0.3, abs=1.0)  # 3.5 m to the line, plus half the robot
    assert r.max_speed_mps == pytest.approx(0.4)
    assert r.violations == 0
    assert r.oracle_time_s is not None and r.oracle_time_s < r.sim_time_s


def test_driving_into_a_wall_is_a_collision(cfg: SimRunConfig) -> None:
    (attempt,) = run(cfg, "tiny_room", lambda now: Drive(Twist(0.0, 0.4, 0.0)))
    assert attempt.report.result is Result.COLLISION
    assert attempt.report.collision_point is not None


def test_the_watchdog_keeps_a_halting_controller_from_a_standstill_failure(cfg: SimRunConfig) -> None:
    (attempt,) = run(cfg, "tiny_room", lambda now: HALT, time_budget=75.0)
    assert attempt.report.result is Result.TIMEOUT  # not STANDSTILL: the watchdog moved the base
    assert attempt.run.standstill_forces >= 3


def test_a_mission_replays_exactly(cfg: SimRunConfig) -> None:
    def weave(now: float) -> Intent:
        return Drive(Twist(0.3, 0.2 * float(np.sin(now)), 0.3 * float(np.cos(0.7 * now))))

    a = run(cfg, "tiny_room", weave, time_budget=20.0)[0]
    b = run(cfg, "tiny_room", weave, time_budget=20.0)[0]
    assert a.trajectory == b.trajectory
    da, db = a.report.to_dict(), b.report.to_dict()
    da.pop("wall_time_s"), db.pop("wall_time_s")
    assert da == db


def test_attempts_share_the_time_budget(cfg: SimRunConfig) -> None:
    attempts = run(cfg, "tiny_corridor", forward, attempts=2, time_budget=60.0)
    assert [a.report.attempt for a in attempts] == [1, 2]
    assert all(a.report.result is Result.EXITED for a in attempts)


def test_shipped_worlds_resolve_by_name() -> None:
    assert resolve_world("default") == WORLDS / "default.toml"
    assert resolve_world("some/file.pgm") == Path("some/file.pgm")


def test_an_unknown_world_name_lists_the_shipped_worlds_not_their_folder() -> None:
    with pytest.raises(UserError) as caught:
        resolve_world("nosuchworld")
    message = str(caught.value)
    assert "nosuchworld" in message and "default" in message and "gen:SEED" in message
    assert str(WORLDS) not in message


def test_an_attempt_the_referee_ends_is_not_a_lost_link(cfg: SimRunConfig) -> None:
    (out,) = run(cfg, "tiny_corridor", forward)
    assert out.run.reason is EndReason.ENDED_BY_BACKEND
    assert "out of the maze" in out.run.detail and "link" not in out.run.detail
