"""The occupancy grid: walls where the world's walls are, bounded memory, no update from a missing return."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from pico.mapping.grid import BoolArray, OccupancyGrid, within
from pico.maze import rectangle_edges, wall_rectangles
from pico.types import FloatArray, LaserScan, Pose2D
from sim.config import default_sim_run_config
from sim.geometry import point_segment_distance
from tests.mapping.scenes import laser
from tests.sim.sim_builders import make_world, room_walls

CFG = default_sim_run_config()
# A 4 x 3 m room with a free-standing 5 cm wall across its middle, seen from both sides.
ROOM = np.concatenate([room_walls(2.0, 1.5), np.array([[0.0, -0.8, 0.0, 0.8, 0.05]])])
VIEWS = [
    Pose2D(x, y, a)
    for x in (-1.2, 1.2)
    for y in (-0.9, 0.0, 0.9)
    for a in (0.0, math.pi / 2, math.pi, -math.pi / 2)
]


def room_grid() -> OccupancyGrid:
    grid = OccupancyGrid(CFG.occupancy)
    las = laser(make_world(ROOM), CFG.sim.laser, seed=1)
    for pose in VIEWS:
        grid.integrate(las.scan(pose, 0.0), pose)
    return grid


def centres(grid: OccupancyGrid, mask: BoolArray) -> FloatArray:
    iy, ix = np.nonzero(mask)
    ox, oy = grid.origin
    r = grid.resolution
    return np.column_stack((ox + (ix + 0.5) * r, oy + (iy + 0.5) * r))


def wall_distance(points: FloatArray) -> FloatArray:
    edges = rectangle_edges(wall_rectangles(ROOM))
    dist: FloatArray = point_segment_distance(points, edges[:, 0:2], edges[:, 2:4]).min(axis=1)
    return dist


def test_the_grid_of_a_small_world_matches_its_walls() -> None:
    grid = room_grid()
    # The recorder's view: NaN never seen, a probability elsewhere.
    p = grid.probabilities
    assert np.isnan(p[~grid.known()]).all() and ((p[grid.known()] > 0) & (p[grid.known()] < 1)).all()
    walls = centres(grid, grid.occupied())
    # Every wall cell's centre lies within a cell diagonal of a wall's face.
    assert wall_distance(walls).max() <= grid.resolution * math.sqrt(2) / 2 + 0.011
    # Every 5 cm of the room's inner faces is a wall cell.
    t = np.arange(-1.45, 1.45, 0.05)
    faces = np.concatenate([np.column_stack((np.full_like(t, s * 2.0), t)) for s in (-1, 1)])
    ix, iy = grid.cells(faces[:, 0] - np.sign(faces[:, 0]) * 0.005, faces[:, 1])
    assert grid.occupied()[iy, ix].mean() >= 0.97
    # Cells 15 cm or more from any wall, inside the room, are free.
    every = centres(grid, np.ones(grid.shape, dtype=bool))
    pts = every[(np.abs(every[:, 0]) < 1.85) & (np.abs(every[:, 1]) < 1.35)]
    pts = pts[wall_distance(pts) > 0.15]
    ix, iy = grid.cells(pts[:, 0], pts[:, 1])
    assert grid.free()[iy, ix].mean() >= 0.97


def test_each_face_of_a_thin_wall_keeps_its_own_position_within_its_cells() -> None:
    grid = room_grid()
    # The middle wall's cells: faces at x = -0.025 (hit going +x, quadrants 2 and 3) and x = +0.025.
    mid = centres(grid, grid.occupied())
    iy, ix = np.nonzero(grid.occupied())
    middle = (np.abs(mid[:, 0]) < 0.06) & (np.abs(mid[:, 1]) < 0.7)
    cells = iy[middle] * grid.shape[1] + ix[middle]
    faces = grid.face_points(cells)
    seen = grid.hit_scans.reshape(-1, 4)[cells] > 0
    for quads, face_x in (((2, 3), -0.025), ((0, 1), 0.025)):
        got = np.concatenate([faces[seen[:, q], q, 0] for q in quads])
        assert got.size > 20
        assert np.abs(got - face_x).max() < 0.006


def test_a_beam_without_a_return_changes_nothing() -> None:
    grid = OccupancyGrid(CFG.occupancy)
    lc = CFG.sim.laser
    ranges = np.array(
        [0.0, np.inf, np.nan, -1.0, lc.range_max + 1.0, lc.range_min / 2] * 10, dtype=np.float32
    )
    scan = LaserScan(lc.range_min, lc.range_max, -1.0, 1.0, 2.0 / (ranges.size - 1), ranges, 0.0)
    grid.integrate(scan, Pose2D(0.3, 0.2, 0.1))
    assert grid.shape == (0, 0)
    assert grid.version == 0


def test_memory_grows_with_the_area_seen_not_with_the_time_run() -> None:
    grid = OccupancyGrid(CFG.occupancy)
    las = laser(make_world(ROOM), CFG.sim.laser, seed=2)
    pose = Pose2D(-1.0, 0.2, 0.3)
    grid.integrate(las.scan(pose, 0.0), pose)
    shape = grid.shape
    for _ in range(200):
        grid.integrate(las.scan(pose, 0.0), pose)
    assert grid.shape == shape
    assert grid.logodds.max() == CFG.occupancy.logodds_max
    assert grid.logodds.min() == CFG.occupancy.logodds_min
    assert grid.hit_scans.max() == CFG.occupancy.hit_memory


def test_the_grid_never_grows_past_its_cap_and_keeps_what_it_has() -> None:
    cfg = dataclasses.replace(CFG.occupancy, max_side=6.0, chunk=1.0)
    grid = OccupancyGrid(cfg)
    lc = CFG.sim.laser
    ranges = np.full(360, 3.0, dtype=np.float32)
    scan = LaserScan(lc.range_min, lc.range_max, -math.pi, math.pi, 2 * math.pi / 360, ranges, 0.0)
    first = Pose2D(0.0, 0.0, 0.0)
    grid.integrate(scan, first)
    before = grid.logodds.copy()
    origin = grid.origin
    for x in np.arange(0.5, 20.0, 0.5):
        grid.integrate(scan, Pose2D(float(x), float(x), 0.0))
        ny, nx = grid.shape
        assert ny * cfg.resolution <= cfg.max_side + 1e-9
        assert nx * cfg.resolution <= cfg.max_side + 1e-9
    # The first scan's cells are still in the grid (possibly updated, never dropped).
    i0 = round((origin[0] - grid.origin[0]) / cfg.resolution)
    j0 = round((origin[1] - grid.origin[1]) / cfg.resolution)
    assert i0 >= 0 and j0 >= 0
    kept = grid.logodds[j0 : j0 + before.shape[0], i0 : i0 + before.shape[1]]
    assert kept.shape == before.shape
    assert np.count_nonzero(kept[before != 0]) >= 0.99 * np.count_nonzero(before)


def test_wild_readings_do_not_grow_the_grid_past_the_walls() -> None:
    grid = OccupancyGrid(CFG.occupancy)
    las = laser(make_world(ROOM), CFG.sim.laser, seed=3, outlier=0.03)
    for _ in range(10):
        for pose in VIEWS:
            grid.integrate(las.scan(pose, 0.0), pose)
    # The room spans [-2.1, 2.1] x [-1.6, 1.6]: the grid is the whole 2 m chunks that hold it.
    ny, nx = grid.shape
    assert grid.origin == (-4.0, -2.0)
    assert (nx * grid.resolution, ny * grid.resolution) == (8.0, 4.0)


def test_free_samples_between_the_laser_and_returns_in_the_grid_find_the_cells_the_floor_does() -> None:
    grid = room_grid()
    ox, oy = grid.origin
    ny, nx = grid.shape
    rng = np.random.default_rng(5)
    # Returns anywhere in the grid (edges included), the laser in it and just outside it.
    ex = ox + rng.uniform(0.0, nx * grid.resolution, 400)
    ey = oy + rng.uniform(0.0, ny * grid.resolution, 400)
    for pose in (
        Pose2D(0.3, -0.2, 0.0),
        Pose2D(ox - 0.01, oy + 0.5, 0.0),
        Pose2D(ox + 0.001, oy + 0.001, 0.0),
    ):
        t = rng.uniform(0.0, 1.0, (400, 8))  # fractions of the way to each return
        sx = (pose.x + t * (ex - pose.x)[:, None]).ravel()
        sy = (pose.y + t * (ey - pose.y)[:, None]).ravel()
        floor, _ = grid._flat(sx, sy)
        assert np.array_equal(grid._flat_between(sx, sy, pose), floor)


def test_within_is_the_four_comparisons() -> None:
    """Two reductions over the indices read as unsigned say what the four range tests do: at the
    edges, past them on either side, far negative (a NaN's or an overflow's index) and empty."""
    rng = np.random.default_rng(11)
    nx, ny = 7, 5
    edge = np.array([0, nx - 1, nx, -1, np.iinfo(np.intp).min, np.iinfo(np.intp).max], dtype=np.intp)
    for _ in range(500):
        size = int(rng.integers(0, 6))
        ix = rng.choice(np.concatenate((edge, np.arange(-2, nx + 2, dtype=np.intp))), size)
        iy = rng.choice(np.concatenate((edge - nx + ny, np.arange(-2, ny + 2, dtype=np.intp))), size)
        ix, iy = ix.astype(np.intp), iy.astype(np.intp)
        want = bool(ix.size) and bool(((ix >= 0) & (ix < nx) & (iy >= 0) & (iy < ny)).all())
        assert within(ix, iy, nx, ny) == want, (ix, iy)
