"""New walls held back (``occupancy.wall_baseline``): a wall cell is matched against only once it
was hit from two laser positions that far apart, and until then a beam ending on it is new ground."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pico.mapping.field import distance_field
from pico.mapping.grid import OccupancyGrid
from pico.mapping.matcher import match
from pico.types import Pose2D
from sim.config import default_sim_run_config
from tests.mapping.scenes import laser
from tests.sim.sim_builders import make_world, room_walls

CFG = default_sim_run_config()
HELD = dataclasses.replace(CFG.occupancy, wall_baseline=0.3)
ROOM = room_walls(2.0, 1.5)
# The same room with a new wall 20 cm in front of its right-hand one: within the field's reach
# of it, so a beam ending on the new wall would pair with the old one and pull.
JOG = np.concatenate([ROOM, np.array([[1.8, -0.6, 1.8, 0.6, 0.05]])])


def look_round(grid: OccupancyGrid, walls: np.ndarray, x: float, seed: int) -> None:
    las = laser(make_world(walls), CFG.sim.laser, seed=seed)
    for k in range(4):
        pose = Pose2D(x, 0.0, k * math.pi / 2)
        grid.integrate(las.scan(pose, 0.0), pose)


def test_a_wall_is_matched_against_only_once_seen_from_two_places_apart() -> None:
    grid = OccupancyGrid(HELD)
    look_round(grid, ROOM, 0.0, seed=1)
    # Hit but not yet walls (one return: below the wall threshold) are held back too.
    assert ((grid.logodds > 0) & ~grid.occupied()).any()
    assert grid.held_back().size == (grid.logodds > 0).sum()
    look_round(grid, ROOM, 0.0, seed=2)
    assert grid.occupied().sum() > 200
    assert not grid.matchable().any()  # walls, but all seen from one place
    assert grid.held_back().size == (grid.logodds > 0).sum()
    look_round(grid, ROOM, 0.2, seed=3)  # 20 cm on: under the baseline
    assert not grid.matchable().any()
    look_round(grid, ROOM, 0.5, seed=4)  # 50 cm from the first place
    assert grid.matchable().sum() >= 0.9 * grid.occupied().sum()
    assert not (grid.matchable() & ~grid.occupied()).any()
    # Off (the baseline 0), every wall is matched against at once.
    off = OccupancyGrid(CFG.occupancy)
    look_round(off, ROOM, 0.0, seed=1)
    look_round(off, ROOM, 0.0, seed=2)
    assert np.array_equal(off.matchable(), off.occupied()) and off.held_back().size == 0


def test_a_loaded_map_is_matched_against_from_the_start() -> None:
    built = OccupancyGrid(CFG.occupancy)
    look_round(built, ROOM, 0.0, seed=1)
    look_round(built, ROOM, 0.0, seed=2)
    grid = OccupancyGrid(HELD)
    grid.replace(built.cell0, built.logodds.copy())  # as load_map does
    assert grid.occupied().any() and np.array_equal(grid.matchable(), grid.occupied())
    # Growing the grid keeps what was confirmed.
    look_round(grid, ROOM, 0.0, seed=3)
    assert np.array_equal(grid.matchable(), grid.occupied())


def test_a_beam_on_a_held_wall_is_new_ground_not_pulled_to_the_old_wall_behind_it() -> None:
    grid = OccupancyGrid(HELD)
    for seed, x in enumerate((-0.6, -0.3, 0.0, 0.3, 0.6)):  # the room, from 1.2 m of positions
        look_round(grid, ROOM, x, seed)
    truth = Pose2D(0.5, 0.0, 0.0)
    for seed in (10, 11):  # the new wall, twice from one place: a wall, held back
        look_round(grid, JOG, truth.x, seed)
    field = distance_field(grid, CFG.matching)
    assert field.held is not None
    scan = laser(make_world(JOG), CFG.sim.laser, seed=20).scan(truth, 0.0)
    m = match(field, scan, truth, CFG.matching)
    assert math.hypot(m.pose.x - truth.x, m.pose.y - truth.y) < 0.003
    assert m.accepted
