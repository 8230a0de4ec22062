"""Worlds and laser scans for the mapping tests and benchmarks/matching.py (the simulator's laser)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pico.mapping.anchor import HeadingAnchor
from pico.mapping.grid import OccupancyGrid
from pico.mapping.localiser import Localiser
from pico.mapping.params import anchor_params, localiser_params
from pico.maze import World, door_rows, wall_rectangles
from pico.types import LaserScan, Pose2D
from sim.config import LaserConfig, SimRunConfig, default_sim_run_config
from sim.generate import generate
from sim.lidar import Laser, RayCaster
from sim.spatial import RectangleSet


def solid(world: World) -> RectangleSet:
    """The world's walls and (closed) doors as the ray caster's rectangles."""
    rects = wall_rectangles(world.walls)
    if world.doors:
        rects = np.concatenate([rects, wall_rectangles(door_rows(world.doors))])
    return RectangleSet(rects)


def laser(world: World, cfg: LaserConfig, seed: int, dropout: float = 0.0, outlier: float = 0.0) -> Laser:
    lc = dataclasses.replace(cfg, dropout_probability=dropout, outlier_probability=outlier)
    return Laser(RayCaster(solid(world)), lc, np.random.default_rng(seed))


def world_of(seed: int, cfg: SimRunConfig | None = None) -> World:
    cfg = cfg or default_sim_run_config()
    return generate(seed, cfg.sim.generator)


def cell_centres(world: World, cfg: SimRunConfig) -> list[Pose2D]:
    """Poses at the centres of the generated maze's cells (row-major), heading along +x."""
    x0, y0, x1, y1 = world.bbox()
    gc = cfg.sim.generator
    pitch_x, pitch_y = (x1 - x0) / gc.cols, (y1 - y0) / gc.rows
    return [
        Pose2D(x0 + (c + 0.5) * pitch_x, y0 + (r + 0.5) * pitch_y, 0.0)
        for r in range(gc.rows)
        for c in range(gc.cols)
    ]


def mapped(world: World, cfg: SimRunConfig, poses: list[Pose2D], seed: int = 0) -> OccupancyGrid:
    """A grid built from clean scans at the true poses, four headings each (a full look around)."""
    grid = OccupancyGrid(cfg.occupancy)
    las = laser(world, cfg.sim.laser, seed)
    for p in poses:
        for k in range(4):
            pose = Pose2D(p.x, p.y, p.a + k * math.pi / 2)
            grid.integrate(las.scan(pose, 0.0), pose)
    return grid


def localiser_on(cfg: SimRunConfig, grid: OccupancyGrid | None = None) -> Localiser:
    """The localiser as ``cfg`` builds it, with a fresh heading anchor, matching against ``grid``."""
    return Localiser(
        localiser_params(cfg), cfg.occupancy, cfg.matching, HeadingAnchor(anchor_params(cfg)), grid
    )


def scan_at(las: Laser, pose: Pose2D) -> LaserScan:
    return las.scan(pose, 0.0)
