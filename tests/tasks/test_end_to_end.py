"""The whole controller on the simulator, in virtual time: the runtime, the brain, the referee."""

from __future__ import annotations

import pytest

from sim.config import default_sim_run_config
from sim.referee import Result
from sim.session import simulate_spec

CFG = default_sim_run_config()


@pytest.mark.parametrize(
    ("world", "strategy", "doors"),
    [("tiny_door", "pledge", 1), ("tiny_room", "pledge", 0), ("tiny_corridor", "random", 0)],
)
def test_small_worlds_are_left_cleanly(world: str, strategy: str, doors: int) -> None:
    (report,) = simulate_spec(world, CFG, strategy=strategy, seed=3, attempts=1, time_budget=60.0)
    assert report.result is Result.EXITED
    assert report.min_clearance_m >= CFG.skills.clearance
    assert report.violations == 0
    assert report.door_requests == doors
    assert report.door_opened is (doors > 0)


def test_the_corridor_challenge_with_pledge() -> None:
    """Pledge drives on past the exit in its preferred direction (it is Pledge), turns back at
    both ends and takes the exit on its right."""
    (report,) = simulate_spec("corridor", CFG, strategy="pledge", seed=1, attempts=1, time_budget=120.0)
    assert report.result is Result.EXITED
    assert report.min_clearance_m >= CFG.skills.clearance
    assert report.max_speed_mps <= CFG.limits.max_speed + 1e-9
    assert report.max_turn_rate_radps <= CFG.limits.max_turn_rate + 1e-9
    assert report.sim_time_s < 80.0


def test_a_run_replays_exactly() -> None:
    a = simulate_spec("tiny_door", CFG, strategy="pledge", seed=4, attempts=1, time_budget=60.0)[0]
    b = simulate_spec("tiny_door", CFG, strategy="pledge", seed=4, attempts=1, time_budget=60.0)[0]
    assert (a.sim_time_s, a.path_length_m, a.min_clearance_m) == (
        b.sim_time_s,
        b.path_length_m,
        b.min_clearance_m,
    )
