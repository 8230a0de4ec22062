"""The maze generator: determinism and the rules' guarantees, checked on the world it makes."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from pico.maze import World, door_rows
from sim.config import default_sim_run_config
from sim.formats import load_world, validate_world
from sim.formats.heightmap import write_heightmap
from sim.generate import SIDES, Layout, generate, generate_layout, main
from sim.oracle import shortest_path
from tests.sim.data_paths import WORLDS

CFG = default_sim_run_config().sim
GEN = CFG.generator
SEEDS = range(8)


def test_same_seed_same_world_and_other_seeds_differ() -> None:
    a, b, c = generate(7, GEN), generate(7, GEN), generate(8, GEN)
    np.testing.assert_array_equal(a.walls, b.walls)
    assert a.doors == b.doors and a.start == b.start
    assert a.walls.shape != c.walls.shape or not np.array_equal(a.walls, c.walls)


def test_shipped_default_world_is_the_generator_output_of_its_header(tmp_path: Path) -> None:
    header = (WORLDS / "default.toml").read_text().splitlines()[0]
    assert "--seed 2017" in header
    out = tmp_path / "default.toml"
    assert main(["--seed", "2017", "--name", "x", str(out)]) == 0
    fresh, shipped = load_world(out, CFG), load_world(WORLDS / "default.toml", CFG)
    np.testing.assert_array_equal(fresh.walls, shipped.walls)  # regenerate it when the generator changes
    assert fresh.doors == shipped.doors


@pytest.mark.parametrize("seed", SEEDS)
def test_the_door_is_on_every_way_out(seed: int) -> None:
    world = generate(seed, GEN)
    validate_world(world, CFG)
    assert len(world.doors) == 1
    assert shortest_path(world, CFG.oracle) is not None
    assert shortest_path(world, CFG.oracle, doors_open=False) is None


@pytest.mark.parametrize("seed", SEEDS)
def test_the_door_closes_a_dead_end(seed: int) -> None:
    """Seen from the way in, the door is the end wall of a corridor with side walls >= 0.3 m."""
    world = generate(seed, GEN)
    (door,) = world.doors
    assert 0.5 <= door.length <= 1.5
    ends = np.array([[door.x0, door.y0], [door.x1, door.y1]])
    along = (ends[1] - ends[0]) / door.length
    normal = np.array([-along[1], along[0]])
    # The way in: the side of the door the shortest path comes from, where it passes the door.
    path = shortest_path(world, CFG.oracle)
    assert path is not None
    side = (path.polyline - ends[0]) @ normal
    t = (path.polyline - ends[0]) @ along
    crossings = [
        i
        for i in range(len(side) - 1)
        if side[i] * side[i + 1] < 0
        and 0.0 <= t[i] + (t[i + 1] - t[i]) * side[i] / (side[i] - side[i + 1]) <= door.length
    ]
    assert len(crossings) == 1
    way_in = normal * np.sign(side[crossings[0]])
    for end in ends:
        assert _side_wall_length(world.walls, end, way_in, GEN.wall_thickness) >= 0.3


def _side_wall_length(walls: np.ndarray, end: np.ndarray, away: np.ndarray, t: float) -> float:
    """Length, on the ``away`` side, of the wall leaving the door's end roughly along ``away``."""
    best = 0.0
    for x0, y0, x1, y1, _ in walls:
        a, b = np.array([x0, y0]), np.array([x1, y1])
        for p, q in ((a, b), (b, a)):
            direction = (q - p) / float(np.hypot(*(q - p)))
            if np.hypot(*(p - end)) < t + 2 * GEN.jitter and direction @ away > math.cos(math.radians(10)):
                best = max(best, float((q - end) @ away))
    return best


@pytest.mark.parametrize("seed", SEEDS)
def test_start_is_far_from_the_door_and_faces_an_open_corridor(seed: int) -> None:
    world = generate(seed, GEN)
    (door,) = world.doors
    assert math.hypot(*door.centre) >= GEN.start_door_distance - 2 * GEN.jitter
    # Facing along the corridor: no wall within half a cell ahead (the robot looks at an open side).
    ahead = np.linspace(0.0, 0.5, 26)[:, None] * np.array([1.0, 0.0])
    assert not _hits_walls(world, ahead)


def _hits_walls(world: World, points: np.ndarray) -> bool:
    from sim.geometry import point_segment_distance

    distance = point_segment_distance(points, world.walls[:, :2], world.walls[:, 2:4]) - world.walls[:, 4] / 2
    return bool((distance <= 0.0).any())


@pytest.mark.parametrize("seed", SEEDS)
def test_layout_has_loops_an_open_space_and_keeps_the_door_cell_a_dead_end(seed: int) -> None:
    layout = generate_layout(np.random.default_rng(seed), GEN)
    cells = layout.cols * layout.rows
    # A connected graph with E edges on V cells has E - V + 1 independent loops;
    # the door edge is not in ``open``, and X joins only through it.
    loops = len(layout.open) - (cells - 1) + 1
    assert loops >= GEN.extra_openings
    assert layout.neighbours(layout.dead_end) == [layout.entrance]
    (x,) = layout.door - {layout.dead_end}
    assert layout.neighbours(x) == []
    # P, D and X in a line: the door is opposite D's only opening.
    d = np.subtract(layout.dead_end, layout.entrance)
    assert tuple(np.subtract(x, layout.dead_end)) == tuple(d)
    k = max(2, round(GEN.open_space / layout.cell))
    assert len(layout.open_space) == k * k
    assert _connected(layout)


def _connected(layout: Layout) -> bool:
    seen = {layout.start}
    todo = [layout.start]
    while todo:
        for n in layout.neighbours(todo.pop()):
            if n not in seen:
                seen.add(n)
                todo.append(n)
    return len(seen) == layout.cols * layout.rows - 1  # all but X, behind the door


def test_start_side_is_an_open_side() -> None:
    for seed in SEEDS:
        layout = generate_layout(np.random.default_rng(seed), GEN)
        dc, dr = SIDES[layout.start_side]
        assert (layout.start[0] + dc, layout.start[1] + dr) in layout.neighbours(layout.start)


def test_size_rotation_and_corridor_width_follow_the_config() -> None:
    for seed in SEEDS:
        world = generate(seed, GEN)
        cell = float(world.meta["cell_m"])
        assert GEN.cell_min <= cell <= GEN.cell_max
        assert GEN.rotation_min <= abs(float(world.meta["rotation_deg"])) <= GEN.rotation_max
        xmin, ymin, xmax, ymax = world.bbox()
        side = GEN.cols * cell
        assert side < xmax - xmin < side * 1.1
        assert side < ymax - ymin < side * 1.1


def test_a_bigger_grid_and_no_extras_still_hold_the_guarantees() -> None:
    cfg = dataclasses.replace(GEN, cols=9, rows=5, extra_openings=0, open_space=0.0, jitter=0.0)
    world = generate(3, cfg)
    validate_world(world, CFG)
    assert shortest_path(world, CFG.oracle, doors_open=False) is None
    layout = generate_layout(np.random.default_rng(3), cfg)
    assert len(layout.open) == cfg.cols * cfg.rows - 1 - 1  # a spanning tree over all cells but X
    assert layout.open_space == ()


def test_written_heightmap_keeps_the_door_and_the_way_out(tmp_path: Path) -> None:
    world = generate(5, GEN)
    path = tmp_path / "maze.pgm"
    write_heightmap(world, path, CFG.heightmap.resolution)
    back = load_world(path, CFG)
    assert len(back.doors) == 1
    a, b = shortest_path(world, CFG.oracle), shortest_path(back, CFG.oracle)
    assert a is not None and b is not None
    assert b.length_m == pytest.approx(a.length_m, rel=0.03)
    assert shortest_path(back, CFG.oracle, doors_open=False) is None
    np.testing.assert_allclose(
        door_rows(back.doors)[0, :4].reshape(2, 2).mean(axis=0), world.doors[0].centre, atol=0.05
    )
