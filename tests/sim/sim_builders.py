"""Small worlds and configs for the physics, sensor, door and referee tests."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from pico.maze import Door, Finish, FinishKind, World
from pico.types import FloatArray, Pose2D
from sim.config import SimConfig, default_sim_run_config
from sim.referee import AttemptReport
from sim.simulation import Simulation

WALL = 0.05  # m: wall thickness of the test worlds, as the scaled micromouse walls


def room_walls(half_x: float, half_y: float, thickness: float = WALL) -> FloatArray:
    """Four walls whose inner faces are the lines x = +-half_x and y = +-half_y.

    Each wall runs past the corners by its thickness so that the corners are closed.
    """
    h = 0.5 * thickness
    x, y = half_x + h, half_y + h
    return np.array(
        [
            [-x - h, -y, x + h, -y, thickness],
            [-x - h, y, x + h, y, thickness],
            [-x, -y - h, -x, y + h, thickness],
            [x, -y - h, x, y + h, thickness],
        ]
    )


def make_world(
    walls: FloatArray,
    *,
    doors: tuple[Door, ...] = (),
    start: Pose2D | None = None,
    finish: Finish | None = None,
) -> World:
    return World(
        name="test",
        walls=walls,
        doors=doors,
        start=start or Pose2D(),
        finish=finish or Finish(FinishKind.OUTSIDE_BBOX),
    )


def grid_maze(n: int, seed: int, pitch: float = 1.0, thickness: float = WALL) -> FloatArray:
    """A perfect n x n maze (depth-first search), one wall row per cell side, origin at a corner."""
    rng = np.random.default_rng(seed)
    east = np.ones((n, n), dtype=bool)  # wall on the east side of cell (i, j)
    north = np.ones((n, n), dtype=bool)
    seen = np.zeros((n, n), dtype=bool)
    stack, seen[0, 0] = [(0, 0)], True
    while stack:
        i, j = stack[-1]
        options = [
            (i + di, j + dj)
            for di, dj in ((1, 0), (-1, 0), (0, 1), (0, -1))
            if 0 <= i + di < n and 0 <= j + dj < n and not seen[i + di, j + dj]
        ]
        if not options:
            stack.pop()
            continue
        ni, nj = options[int(rng.integers(len(options)))]
        if ni != i:
            east[min(i, ni), j] = False
        else:
            north[i, min(j, nj)] = False
        seen[ni, nj] = True
        stack.append((ni, nj))
    h = 0.5 * thickness
    rows = []
    for i in range(n):
        for j in range(n):
            if east[i, j] and i < n - 1:
                rows.append(((i + 1) * pitch, j * pitch - h, (i + 1) * pitch, (j + 1) * pitch + h, thickness))
            if north[i, j] and j < n - 1:
                rows.append((i * pitch - h, (j + 1) * pitch, (i + 1) * pitch + h, (j + 1) * pitch, thickness))
    for k in range(n):
        lo, hi = k * pitch - h, (k + 1) * pitch + h
        rows += [(lo, 0.0, hi, 0.0, thickness), (lo, n * pitch, hi, n * pitch, thickness)]
        rows += [(0.0, lo, 0.0, hi, thickness), (n * pitch, lo, n * pitch, hi, thickness)]
    return np.array(rows)


def sim_config(**tables: dict[str, Any]) -> SimConfig:
    """The shipped simulator config with some keys replaced, e.g. ``laser={"noise": 0.0}``."""
    cfg = default_sim_run_config().sim
    changes = {name: dataclasses.replace(getattr(cfg, name), **values) for name, values in tables.items()}
    return dataclasses.replace(cfg, **changes)


def quiet_config(**tables: dict[str, Any]) -> SimConfig:
    """A noise-free simulator (exact odometry, no laser noise), with further changes."""
    base: dict[str, dict[str, Any]] = {"laser": {"noise": 0.0}, "odometry": {"model": "exact"}}
    for name, values in tables.items():
        base[name] = {**base.get(name, {}), **values}
    return sim_config(**base)


def report_of(sim: Simulation) -> AttemptReport:
    """The attempt's report (ending a running attempt as an error first)."""
    if not sim.finished:
        sim.abort()
    return sim.report(strategy="test", seed=3, attempt=2, oracle_time_s=12.5, wall_time_s=0.25)
