"""The simulator behind the IO boundary, driven by the real runtime on a virtual clock."""

from __future__ import annotations

import dataclasses
import math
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
    restart_at: float = math.inf,
) -> list[Attempt]:
    def factory(attempt: int, rng: np.random.Generator) -> Controller[Any]:
        controller = ScriptedController(script)
        controller.restart_at = restart_at if attempt == 1 else math.inf
        return controller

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


def with_restart(cfg: SimRunConfig, restart: str) -> SimRunConfig:
    return dataclasses.replace(cfg, strategy=dataclasses.replace(cfg.strategy, restart=restart))  # type: ignore[arg-type]


def test_attempts_share_the_time_budget_and_each_starts_its_clock_at_zero(cfg: SimRunConfig) -> None:
    into_wall = run(cfg, "tiny_room", lambda now: Drive(Twist(0.0, 0.4, 0.0)), attempts=2, time_budget=60.0)
    assert [a.report.result for a in into_wall] == [Result.COLLISION, Result.COLLISION]
    first, second = (a.report for a in into_wall)
    assert second.sim_time_s == pytest.approx(first.sim_time_s, abs=0.1)  # the attempt's time reset
    assert first.mission_time_s == first.sim_time_s
    assert second.mission_time_s == pytest.approx(first.sim_time_s + second.sim_time_s)  # the total ran on


def test_no_second_attempt_after_a_successful_first(cfg: SimRunConfig) -> None:
    for restart in ("on_failure", "when_known"):
        attempts = run(with_restart(cfg, restart), "tiny_corridor", forward, attempts=2, time_budget=60.0)
        assert [a.report.result for a in attempts] == [Result.EXITED]
        assert attempts[0].report.ended_because.startswith("exited")


def test_a_failed_first_attempt_is_followed_by_a_second_unless_the_team_never_restarts(
    cfg: SimRunConfig,
) -> None:
    def into_wall(restart: str) -> list[Attempt]:
        return run(
            with_restart(cfg, restart), "tiny_room", lambda now: Drive(Twist(0.0, 0.4, 0.0)), attempts=2
        )

    assert len(into_wall("on_failure")) == len(into_wall("when_known")) == 2
    (only,) = into_wall("never")
    assert only.report.result is Result.COLLISION and only.report.ended_because.startswith("collision")


def test_a_restart_call_ends_the_attempt_and_the_second_gets_the_rest_of_the_budget(
    cfg: SimRunConfig,
) -> None:
    known = with_restart(cfg, "when_known")
    first, second = run(
        known, "tiny_corridor", lambda now: HALT, attempts=2, time_budget=30.0, restart_at=4.0
    )
    assert first.run.reason is EndReason.RESTART
    assert first.report.result is Result.RESTARTED and first.report.ended_because.startswith("restart")
    assert first.report.sim_time_s == pytest.approx(4.0, abs=0.1)
    assert second.report.result is Result.TIMEOUT
    assert second.report.sim_time_s == pytest.approx(26.0, abs=0.1)
    assert second.report.mission_time_s == pytest.approx(30.0, abs=0.01)
    # Only "when_known" honours the call; the attempt still ends.
    (alone,) = run(
        with_restart(cfg, "on_failure"), "tiny_corridor", lambda now: HALT, attempts=2, restart_at=4.0
    )
    assert alone.report.result is Result.RESTARTED
    (single,) = run(known, "tiny_corridor", lambda now: HALT, attempts=1, time_budget=30.0, restart_at=4.0)
    assert single.report.result is Result.RESTARTED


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
