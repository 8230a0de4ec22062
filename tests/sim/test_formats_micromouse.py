"""Micromouse "o---o" mazes: parsing quirks, the escape task's frame, and the shared corpus."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pico.maze import FinishKind
from sim.config import default_sim_run_config
from sim.formats import load_world, validate_world
from sim.oracle import shortest_path
from tests.sim.data_paths import MICROMOUSE, shared

CFG = default_sim_run_config().sim
PITCH = CFG.micromouse.pitch
T = CFG.micromouse.wall_thickness

# 4 x 4, goal the centre 2x2 with one entrance; made up for these tests.
MAZE = """\
o---o---o---o---o
|               |
o   o---o---o   o
|   | G   G |   |
o   o   o   o   o
|   | G   G |   |
o   o---o   o   o
| S |           |
o---o---o---o---o
"""


def write(tmp_path: Path, text: str, name: str = "maze.txt", newline: str = "\n") -> Path:
    path = tmp_path / name
    path.write_bytes(text.replace("\n", newline).encode())
    return path


def test_crlf_and_trailing_blank_lines_are_tolerated(tmp_path: Path) -> None:
    plain = load_world(write(tmp_path, MAZE), CFG)
    quirky = load_world(write(tmp_path, MAZE + "\n\n  \n", name="crlf.txt", newline="\r\n"), CFG)
    np.testing.assert_array_equal(plain.walls, quirky.walls)


def test_escape_frame_start_in_goal_centre_facing_north(tmp_path: Path) -> None:
    world = load_world(write(tmp_path, MAZE), CFG)
    assert (world.start.x, world.start.y, world.start.a) == (0.0, 0.0, 0.0)
    assert world.finish.kind is FinishKind.OUTSIDE_BBOX
    # Goal centre is the post at (2, 2) cells from the south-west corner; north = +x, west = +y.
    xmin, ymin, xmax, ymax = world.bbox()
    assert (xmin, xmax) == pytest.approx((-2 * PITCH - T / 2, 2 * PITCH + T / 2))
    assert (ymin, ymax) == pytest.approx((-2 * PITCH - T / 2, 2 * PITCH + T / 2))
    assert world.meta["goal_cells"] == "1,1..2,2"


def test_collinear_walls_are_merged_and_ends_extended(tmp_path: Path) -> None:
    world = load_world(write(tmp_path, MAZE), CFG)
    # North edge: one wall along y at x = +2 m, from the east corner to the west, ends extended.
    north = [row for row in world.walls if row[0] == pytest.approx(2.0) and row[2] == pytest.approx(2.0)]
    assert len(north) == 1
    assert sorted((north[0][1], north[0][3])) == pytest.approx([-2.0 - T / 2, 2.0 + T / 2])
    # South edge minus the opened start cell (the west-most cell, +y side): one run over 3 cells.
    south = [row for row in world.walls if row[0] == pytest.approx(-2.0) and row[2] == pytest.approx(-2.0)]
    assert len(south) == 1
    assert sorted((south[0][1], south[0][3])) == pytest.approx([-2.0 - T / 2, 1.0 + T / 2])
    assert len(world.walls) == 8  # 4 horizontal runs and 4 vertical runs, one per line


def test_the_way_out_is_through_the_start_cell(tmp_path: Path) -> None:
    world = load_world(write(tmp_path, MAZE), CFG)
    validate_world(world, CFG)
    path = shortest_path(world, CFG.oracle)
    assert path is not None
    end_x, end_y = path.polyline[-1]
    assert end_x < -2.0 - T / 2 - CFG.oracle.robot_radius  # out past the south edge
    assert 1.0 < end_y < 2.0  # below the start cell (the west-most column)
    # The mouse's route is 11 cell moves from the goal; the disc cuts the corners.
    assert 7.0 < path.length_m < 11.0


def test_unmarked_maze_uses_the_centre_and_the_south_west_cell(tmp_path: Path) -> None:
    world = load_world(write(tmp_path, MAZE.replace("G", " ").replace("S", " ")), CFG)
    assert world.meta["goal_cells"] == "1,1..2,2"
    assert world.meta["start_cell"] == "0,0"


def test_classic_corpus_loads_and_the_sealed_mazes_have_no_way_out() -> None:
    classic = shared(MICROMOUSE / "classic")
    files = sorted(classic.glob("*.txt"))
    assert len(files) == 521
    worlds = {p.stem: load_world(p, CFG) for p in files}
    assert all(w.meta["cells"] == "16x16" for w in worlds.values())
    for sealed in ("001", "001-anomaly-test"):
        assert shortest_path(worlds[sealed], CFG.oracle) is None
    for solvable in ("50", "86", "13ye", "empty"):
        assert shortest_path(worlds[solvable], CFG.oracle) is not None


def test_halfsize_goal_rectangles_and_crlf_files_load() -> None:
    japan = load_world(shared(MICROMOUSE / "halfsize" / "japan2016hef.txt"), CFG)  # trailing blank line
    assert japan.meta["cells"] == "32x32"
    crlf = load_world(shared(MICROMOUSE / "classic" / "br2025-robochallenge-day1.txt"), CFG)
    assert crlf.meta["cells"] == "16x16"
    taiwan = load_world(shared(MICROMOUSE / "halfsize" / "taiwan2016hef.txt"), CFG)
    assert taiwan.meta["cells"] == "21x21"


def test_oracle_solves_a_long_16x16_maze() -> None:
    # Its time (0.24-0.48 s measured on the shared 2-core machine, against a 1 s assert that was) is
    # not asserted here: a busy machine would flake;
    # the suite's per-test timeout still catches a search that never ends.
    world = load_world(shared(MICROMOUSE / "classic" / "long.txt"), CFG)
    path = shortest_path(world, CFG.oracle)
    assert path is not None
    assert path.length_m > 100.0  # a deliberately long maze
