"""pico TOML worlds: the shipped worlds, defaults, and writing a world back out."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from pico.maze import FinishKind, World, door_rows
from sim.config import default_sim_run_config
from sim.describe import NO_WAY_OUT, describe_world, format_description
from sim.formats import load_world, validate_world
from sim.formats.pico_toml import world_to_toml
from sim.geometry import point_segment_distance
from sim.oracle import shortest_path
from tests.sim.data_paths import WORLDS

CFG = default_sim_run_config().sim
SHIPPED = sorted(WORLDS.glob("*.toml"))


def test_the_expected_worlds_are_shipped() -> None:
    names = {p.name for p in SHIPPED}
    assert {
        "default.toml",
        "corridor.toml",
        "tiny_room.toml",
        "tiny_corridor.toml",
        "tiny_door.toml",
    } <= names


@pytest.mark.parametrize("path", SHIPPED, ids=lambda p: p.stem)
def test_shipped_world_is_valid_and_follows_the_rules(path: Path) -> None:
    world = load_world(path, CFG)
    validate_world(world, CFG)
    # Never start in a door area: every part of the robot more than the bell radius from a door.
    half_diagonal = 0.5 * math.hypot(CFG.robot.footprint_x, CFG.robot.footprint_y)
    doors = door_rows(world.doors)
    if len(doors):
        distance = point_segment_distance(
            np.array([[world.start.x, world.start.y]]), doors[:, :2], doors[:, 2:4]
        )
        assert distance.min() - half_diagonal > CFG.door.bell_radius
        assert all(0.5 <= d.length <= 1.5 for d in world.doors)  # end wall of a dead end (rules)
        assert len(world.doors) == 1


def test_door_worlds_have_no_way_out_while_the_door_is_shut() -> None:
    for name in ("default.toml", "tiny_door.toml"):
        world = load_world(WORLDS / name, CFG)
        assert shortest_path(world, CFG.oracle) is not None
        assert shortest_path(world, CFG.oracle, doors_open=False) is None


def test_corridor_challenge_finishes_down_the_side_corridor() -> None:
    world = load_world(WORLDS / "corridor.toml", CFG)
    assert world.finish.kind is FinishKind.LINE
    path = shortest_path(world, CFG.oracle)
    assert path is not None
    x, y = path.polyline[-1]
    assert 4.0 < x < 5.2  # inside the side corridor
    assert y <= -3.0 - CFG.oracle.robot_radius + 1e-9  # the whole disc past the line
    # The robot starts facing along the corridor: nothing ahead for 6 m.
    assert world.start.a == 0.0


def test_default_world_is_about_the_size_of_the_2017_maze() -> None:
    world = load_world(WORLDS / "default.toml", CFG)
    xmin, ymin, xmax, ymax = world.bbox()
    assert 6.0 <= xmax - xmin <= 8.6 and 6.0 <= ymax - ymin <= 8.6
    # Walls a few degrees off axis: turned 2-3 degrees as a whole, each a little off that.
    angles = np.degrees(
        np.arctan2(world.walls[:, 3] - world.walls[:, 1], world.walls[:, 2] - world.walls[:, 0])
    )
    off_axis = (angles + 45.0) % 90.0 - 45.0
    assert CFG.generator.rotation_min - 0.3 < abs(float(np.mean(off_axis))) < CFG.generator.rotation_max + 0.3
    assert np.abs(off_axis).max() < 6.0


def test_defaults_and_per_row_thickness(tmp_path: Path) -> None:
    path = tmp_path / "w.toml"
    path.write_text(
        "thickness = 0.1\nwalls = [[0, 0, 2, 0], [0, 1, 2, 1, 0.02]]\n\n[start]\nx = 1.0\ny = 0.5\nheading_deg = 90\n"
    )
    world = load_world(path, CFG)
    assert world.name == "w"
    assert world.walls[:, 4].tolist() == [0.1, 0.02]
    assert world.doors == ()
    assert world.start.a == pytest.approx(math.pi / 2)
    assert world.finish.kind is FinishKind.OUTSIDE_BBOX and world.finish.margin == 0.0


@pytest.mark.parametrize("name", ["corridor.toml", "tiny_door.toml", "default.toml"])
def test_written_world_reads_back_the_same(tmp_path: Path, name: str) -> None:
    world = load_world(WORLDS / name, CFG)
    path = tmp_path / name
    path.write_text(world_to_toml(world, header="a header\nof two lines"))
    back = load_world(path, CFG)
    assert path.read_text().startswith("# a header\n# of two lines\n")
    _assert_same(world, back)


def _assert_same(a: World, b: World) -> None:
    np.testing.assert_allclose(b.walls, a.walls, atol=1e-4)
    np.testing.assert_allclose(door_rows(b.doors), door_rows(a.doors), atol=1e-4)
    assert (b.start.x, b.start.y, b.start.a) == pytest.approx((a.start.x, a.start.y, a.start.a), abs=1e-4)
    assert b.finish.kind is a.finish.kind
    assert b.finish.a == pytest.approx(a.finish.a) and b.finish.b == pytest.approx(a.finish.b)
    assert b.name == a.name


def test_description_of_a_door_world_and_of_a_sealed_one(tmp_path: Path) -> None:
    d = describe_world(load_world(WORLDS / "tiny_door.toml", CFG), CFG)
    assert d["walls"] == 3
    assert d["doors"][0]["length_m"] == pytest.approx(1.2)
    assert d["doors"][0]["distance_from_start_m"] == pytest.approx(2.5)
    assert d["oracle"]["length_m"] == pytest.approx(4.0 + 0.025 + CFG.oracle.robot_radius, abs=0.1)
    assert d["oracle"]["time_s"] == pytest.approx(d["oracle"]["length_m"] / CFG.oracle.speed, abs=0.01)
    text = format_description(d)
    assert "tiny door" in text and "1.20 m long" in text and "oracle" in text
    sealed = tmp_path / "sealed.toml"
    sealed.write_text(
        "walls = [[-1, -1, 1, -1], [1, -1, 1, 1], [1, 1, -1, 1], [-1, 1, -1, -1]]\n[start]\nx = 0\ny = 0\n"
    )
    d = describe_world(load_world(sealed, CFG), CFG)
    assert d["oracle"] == NO_WAY_OUT
    assert NO_WAY_OUT in format_description(d)
