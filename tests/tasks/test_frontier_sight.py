"""A frontier no plan reaches is driven to the nearest reachable cell that has it in sight
(``strategy.explore.frontier_sight``, sight29: degraded gen:23 left three frontiers aside at 66.6 s
and Pledge drove for 111 s). On the synthetic corridor of ``test_outside_seen``, its open end
beyond a cross wall with a gap too narrow for the planner's clearance."""

from __future__ import annotations

import dataclasses
import math

from pico.config import Config
from pico.mapping.grid import OccupancyGrid
from pico.tasks.goal_choice import Choice, GoalChoice
from pico.tasks.params import explore_params
from pico.types import Odometry
from tests.tasks.test_exit_frontier import first_choice
from tests.tasks.test_outside_seen import CFG, corridor

AT = Odometry(1.0, 1.0, 0.0, 0.0)


def scene() -> OccupancyGrid:
    """The corridor open to the unseen at x = 3.5 m, a cross wall at x = 3.0 m with a 0.65 m gap
    (its middle 0.325 m from the gap's ends): all of it seen."""
    grid = corridor(True)
    lo = CFG.occupancy
    grid.logodds[8:33, 60] = lo.logodds_max
    grid.logodds[13:26, 60] = lo.logodds_min
    return grid


def choose(sight: float) -> tuple[GoalChoice, Choice]:
    # The graph keeps 0.3 m from walls and passes the gap; the planner, here 0.45 m, does not (the
    # corridor's middle is 0.55 m from its walls): as a gap half seen, or a wall's end drawn thick.
    x = dataclasses.replace(CFG.strategy.explore, frontier_sight=sight)
    planner = dataclasses.replace(CFG.strategy.planner, hard_clearance=0.45)
    cfg: Config = dataclasses.replace(
        CFG, strategy=dataclasses.replace(CFG.strategy, explore=x, planner=planner)
    )
    c = GoalChoice(explore_params(cfg))
    got = first_choice(c, 10.0, scene(), AT)
    return c, got


def test_off_the_frontier_past_the_gap_is_left_aside_and_no_goal_is_left() -> None:
    c, got = choose(0.0)
    assert got.goal is None and "no goal in reach" in got.why
    assert any(x > 3.0 for x, _, _ in c.blocked)


def test_on_pico_drives_to_look_through_the_gap_from_as_near_as_a_plan_gets() -> None:
    c, got = choose(1.0)
    assert got.goal is not None and got.at is not None and got.at[0] > 3.0  # the frontier itself
    assert got.path is not None
    end = (float(got.path[-1][0]), float(got.path[-1][1]))
    assert 2.4 < end[0] < 2.7 and abs(end[1] - 1.0) < 0.15  # short of the wall, facing the gap
    assert math.dist(end, got.at) <= 1.0
    assert not c.blocked


def test_by_default_the_frontier_past_the_gap_is_driven_to() -> None:
    """On since stop 29 (docs/bench.md, def29): set back to 0, this fails."""
    _, got = choose(CFG.strategy.explore.frontier_sight)
    assert got.goal is not None and got.at is not None and got.at[0] > 3.0
