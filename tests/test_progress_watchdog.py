"""The progress watchdog: moving without covering new ground is seen, and PICO gets out of the pocket."""

from __future__ import annotations

import itertools
import math

import pytest

from pico.runtime.watchdog import ProgressMonitor
from pico.types import Odometry
from sim.config import SimRunConfig, default_sim_run_config, load_sim_run_config
from sim.referee import Result
from sim.session import simulate_spec

CFG = default_sim_run_config()
W = CFG.watchdog


def feed(monitor: ProgressMonitor, seconds: float, where: object, hz: float = 20.0) -> list[float]:
    """Times the monitor fired, with PICO at ``where(t)`` = (x, y)."""
    fired = []
    for k in range(int(seconds * hz)):
        t = k / hz
        x, y = where(t)  # type: ignore[operator]
        if monitor.update(t, Odometry(x, y, 0.0, t)):
            fired.append(t)
    return fired


def shuttle(t: float) -> tuple[float, float]:
    """Back and forth over 0.4 m at 0.2 m/s, as in the pocket."""
    return 0.2 * math.sin(1.5 * t), 0.0


def test_shuttling_on_the_spot_is_seen_once_per_window() -> None:
    fired = feed(ProgressMonitor(W), 3.5 * W.progress_window, shuttle)
    assert len(fired) == 3
    assert W.progress_window <= fired[0] <= W.progress_window + 0.1
    assert all(b - a >= W.progress_window for a, b in itertools.pairwise(fired))


def test_driving_on_and_standing_still_are_progress_enough() -> None:
    assert feed(ProgressMonitor(W), 3.0 * W.progress_window, lambda t: (0.3 * t, 0.0)) == []
    assert (
        feed(ProgressMonitor(W), 3.0 * W.progress_window, lambda t: (1.0, 2.0)) == []
    )  # the standstill rule's


def test_circling_a_room_wider_than_the_radius_is_progress() -> None:
    r = 2.0 * W.progress_radius

    def circle(t: float) -> tuple[float, float]:
        return r * math.cos(0.3 * t), r * math.sin(0.3 * t)

    assert feed(ProgressMonitor(W), 3.0 * W.progress_window, circle) == []


# 140 simulated seconds: 15 s of CPU, 45 s of wall time when benches share the two cores
# (measured), too near the suite's 60 s hang limit.
@pytest.mark.timeout(240)
def test_the_pocket_start_livelocks_without_the_watchdog_and_escapes_with_it() -> None:
    """sim/worlds/pocket.toml: a 0.7 m pocket, its end wall 0.5 m ahead, the layout turned 3 degrees.

    Making room before turns and rings (tasks/clearing.py) now centres PICO in
    this pocket and it gets out unaided, so both runs keep the margins from
    before that (the livelock as it was found): the watchdog alone must escape.
    """
    budget = 70.0
    (stuck,) = simulate_spec(
        "pocket", _without_progress_watchdog(), strategy="pledge", seed=0, attempts=1, time_budget=budget
    )
    assert stuck.result is Result.TIMEOUT
    assert stuck.path_length_m > 10.0  # moving all the time, never standing still
    (free,) = simulate_spec(
        "pocket", _old_margins(), strategy="pledge", seed=0, attempts=1, time_budget=budget
    )
    assert free.result is Result.EXITED
    assert free.violations == 0


OLD_MARGINS = ["tasks.rotate_margin=0.05", "tasks.outline_margin=0.0"]


def _old_margins() -> SimRunConfig:
    return load_sim_run_config(overrides=OLD_MARGINS)


def _without_progress_watchdog() -> SimRunConfig:
    # no window ever fills in 70 s
    return load_sim_run_config(overrides=["watchdog.progress_window=420.0", *OLD_MARGINS])
