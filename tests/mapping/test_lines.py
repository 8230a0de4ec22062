"""Wall faces on their wall's line (``occupancy.line_window``): a new stretch of a mapped wall,
written at an estimate a few cm off, lands on the line of the wall it continues."""

from __future__ import annotations

import dataclasses

import numpy as np

from pico.mapping.grid import OccupancyGrid
from pico.mapping.matcher import distance_field
from pico.types import FloatArray, Pose2D
from sim.config import default_sim_run_config

CFG = default_sim_run_config()
WALL_Y = 0.52  # the wall's face (m), mid-cell: its returns fall in one row of cells
OFF = 0.02  # m: the estimate's error across the wall while the new stretch is written (its faces stay in the old row of cells)


def write_stretch(
    grid: OccupancyGrid, x0: float, x1: float, *, estimate_dy: float, writes: int, seed: int
) -> None:
    """Returns from the face y = WALL_Y over x0..x1 seen from below, written at an estimate
    ``estimate_dy`` off across the wall (the laser's points land that far off)."""
    rng = np.random.default_rng(seed)
    for _ in range(writes):
        xs = np.linspace(x0, x1, 200)
        pose = Pose2D(0.5 * (x0 + x1), estimate_dy, 0.0)
        local = np.column_stack((xs - pose.x, np.full(xs.size, WALL_Y) + rng.normal(0.0, 0.002, xs.size)))
        grid.integrate_points(local, np.hypot(local[:, 0], local[:, 1]), pose)


def faces_seen_from_below(window: int) -> tuple[FloatArray, FloatArray, FloatArray]:
    """Per wall cell seen from below: the centre's x, the field's face and the grid's raw face."""
    grid = OccupancyGrid(dataclasses.replace(CFG.occupancy, line_window=window))
    write_stretch(grid, 0.0, 1.0, estimate_dy=0.0, writes=30, seed=1)  # the old stretch, at the truth
    write_stretch(grid, 1.05, 1.5, estimate_dy=OFF, writes=3, seed=2)  # the new one, at an estimate 2 cm off
    field = distance_field(grid, CFG.matching)
    cells = np.flatnonzero(grid.matchable())
    x: FloatArray = np.asarray(
        grid.origin[0] + (cells % grid.shape[1] + 0.5) * grid.resolution, dtype=np.float64
    )
    below = field.face_seen[:, 1] | field.face_seen[:, 3]  # quadrants with dy > 0
    q = np.where(field.face_seen[:, 1], 1, 3)
    rows = np.arange(cells.size)
    return x[below], field.faces[rows, q][below], grid.face_points(cells)[rows, q][below]


def test_a_new_stretch_collinear_with_a_mapped_wall_lands_on_its_line() -> None:
    x, face, raw = faces_seen_from_below(5)
    new = (x > 1.05) & (x < 1.2)  # three or more of the old stretch's cells within the window (25 cm)
    assert new.sum() >= 3
    assert np.all(np.abs(raw[new, 1] - (WALL_Y + OFF)) < 0.005)  # where the estimate put it
    assert np.all(np.abs(face[new, 1] - WALL_Y) < 0.005)  # on the old wall's line
    old = x < 0.95
    assert np.all(np.abs(face[old, 1] - WALL_Y) < 0.003)  # the old stretch holds its line
    assert np.all(np.abs(face[:, 0] - raw[:, 0]) < 0.001)  # along the wall nothing moves (but the tilt)


def test_off_every_face_is_its_own_mean_return() -> None:
    x, face, raw = faces_seen_from_below(0)
    assert np.array_equal(face, raw)
    new = (x > 1.05) & (x < 1.25)
    assert np.all(np.abs(face[new, 1] - (WALL_Y + OFF)) < 0.005)
