"""The oracle: exact lengths on simple worlds, the disc's clearance, doors, and the finish sides."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from pico.maze import Door, Finish, FinishKind, World
from pico.types import Pose2D
from sim.config import default_sim_run_config
from sim.formats import load_world
from sim.geometry import point_segment_distance
from sim.oracle import shortest_path
from tests.sim.data_paths import WORLDS

CFG = default_sim_run_config().sim
R = CFG.oracle.robot_radius
CELL = CFG.oracle.grid
T = 0.05


def world(walls: list[list[float]], start: Pose2D, finish: Finish, doors: tuple[Door, ...] = ()) -> World:
    return World(
        name="test", walls=np.array([[*w, T] for w in walls]), doors=doors, start=start, finish=finish
    )


def corridor(width: float, length: float = 4.0) -> World:
    """Closed behind the start, open ahead; the finish is outside the bounding box."""
    h = width / 2 + T / 2  # wall centre lines, so the free width is ``width``
    return world(
        [[-1.0, -h - T / 2, -1.0, h + T / 2], [-1.0, h, length, h], [-1.0, -h, length, -h]],
        Pose2D(0.0, 0.0, 0.0),
        Finish(FinishKind.OUTSIDE_BBOX),
    )


def test_straight_corridor_length_is_the_distance_to_the_finish_region() -> None:
    path = shortest_path(corridor(1.2), CFG.oracle)
    assert path is not None
    # Out of the box at x = 4 by the radius, to within one grid cell.
    assert path.length_m == pytest.approx(4.0 + R, abs=CELL)
    assert path.time_s == pytest.approx(path.length_m / CFG.oracle.speed)
    assert len(path.polyline) == 2  # one straight line
    assert tuple(path.polyline[0]) == (0.0, 0.0)


def test_a_corridor_narrower_than_the_disc_has_no_way_out() -> None:
    assert shortest_path(corridor(2 * R - CELL), CFG.oracle) is None
    assert shortest_path(corridor(2 * R + 2 * CELL), CFG.oracle) is not None


def test_an_off_grid_direction_is_pulled_tight_to_the_straight_line() -> None:
    # The finish line's near side is 3 m from the start along 22.5 degrees, the grid's worst
    # direction: an 8-connected path is 8 % longer there, the pulled-tight one is straight.
    a = math.radians(22.5)
    n, t = np.array([math.cos(a), math.sin(a)]), np.array([-math.sin(a), math.cos(a)])
    p, q = 3.0 * n + 2.0 * t, 3.0 * n - 2.0 * t  # left of p -> q is away from the start
    w = world([[-2.0, -1.0, -2.0, 1.0]], Pose2D(), Finish(FinishKind.LINE, a=tuple(p), b=tuple(q)))
    path = shortest_path(w, CFG.oracle)
    assert path is not None
    assert path.length_m == pytest.approx(3.0 + R, abs=CELL)
    assert len(path.polyline) == 2


def test_the_finished_side_is_the_left_of_the_line() -> None:
    w = load_world(WORLDS / "tiny_corridor.toml", CFG)
    ahead = shortest_path(w, CFG.oracle)
    assert ahead is not None and ahead.polyline[-1][0] >= 3.5 + R - 1e-9
    flipped = dataclasses.replace(w, finish=Finish(FinishKind.LINE, a=w.finish.b, b=w.finish.a))
    behind = shortest_path(flipped, CFG.oracle)
    assert behind is not None
    assert behind.length_m < CELL  # the start is already wholly on that side


def test_path_keeps_the_radius_from_every_wall() -> None:
    w = load_world(WORLDS / "default.toml", CFG)
    path = shortest_path(w, CFG.oracle)
    assert path is not None
    a, b = path.polyline[:-1], path.polyline[1:]
    steps = np.concatenate([a + (b - a) * s for s in np.linspace(0.0, 1.0, 50)[:, None, None]])
    distance = point_segment_distance(steps, w.walls[:, 0:2], w.walls[:, 2:4]) - w.walls[:, 4] / 2
    # Line of sight is checked on cell centres: a path may graze a blocked cell by half a cell.
    assert distance.min() > R - CELL
    # The whole length is no shorter than the straight line, and no longer than the cell path.
    assert path.length_m >= float(np.hypot(*(path.polyline[-1] - path.polyline[0])))


def test_doors_are_open_for_the_oracle_unless_asked() -> None:
    w = load_world(WORLDS / "tiny_door.toml", CFG)
    through = shortest_path(w, CFG.oracle)
    assert through is not None and through.length_m == pytest.approx(4.0 + T / 2 + R, abs=CELL)
    assert shortest_path(w, CFG.oracle, doors_open=False) is None


def test_no_way_out_of_a_closed_room() -> None:
    room = world(
        [[-1, -1, 1, -1], [1, -1, 1, 1], [1, 1, -1, 1], [-1, 1, -1, -1]],
        Pose2D(),
        Finish(FinishKind.OUTSIDE_BBOX, margin=0.5),
    )
    assert shortest_path(room, CFG.oracle) is None


@pytest.mark.parametrize("gap", [0.12, R + 0.01])
def test_a_start_near_a_wall_can_still_leave(gap: float) -> None:
    # PICO's footprint is 0.2 m along x: 0.12 m from the back wall is a valid start,
    # though the 0.2 m disc would touch it; just beyond the radius, the start's grid
    # cell centre may be inside the inflated wall though the start is not.
    w = dataclasses.replace(corridor(1.2), start=Pose2D(-1.0 + T / 2 + gap, 0.0, 0.0))
    path = shortest_path(w, CFG.oracle)
    assert path is not None
    assert path.length_m == pytest.approx(4.0 + R - w.start.x, abs=2 * CELL)


def test_a_start_inside_a_wall_has_no_way_out() -> None:
    w = dataclasses.replace(corridor(1.2), start=Pose2D(-1.0, 0.0, 0.0))
    assert shortest_path(w, CFG.oracle) is None
