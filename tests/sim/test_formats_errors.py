"""Every kind of bad world raises WorldError naming the file and, where it applies, the line, key or pixel."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from pico.errors import UserError, WorldError
from sim.config import default_sim_run_config
from sim.formats import load_world, validate_world
from sim.formats.images import encode_pgm

CFG = default_sim_run_config().sim

MAZE = "o---o---o\n|   |   |\no   o   o\n| S     |\no---o---o\n"
ROOM = "walls = [[-1, -1, 1, -1], [1, -1, 1, 1], [1, 1, -1, 1], [-1, 1, -1, -1]]\n"

# (file name, content, what the message must say besides the file)
LOAD_ERRORS: list[tuple[str, bytes, list[str]]] = [
    ("noise.png", b"this is not an image", ["not a PGM (P2/P5) or PNG image"]),
    ("broken.png", b"\x89PNG\r\n\x1a\n" + b"\0" * 30, ["cannot decode the PNG"]),
    ("short.pgm", b"P5\n4 4\n255\n" + bytes(3), ["truncated", "3 of 16"]),
    ("header.pgm", b"P5\n4 x\n255\n", ["header", "height"]),
    ("over.pgm", b"P2\n2 2\n15\n0 1\n16 0\n", ["pixel (0, 1)", "exceeds maxval 15"]),
    ("word.pgm", b"P2\n2 1\n255\n0 x\n", ["pixel (1, 0)", "not a number"]),
    ("blank.pgm", encode_pgm(np.full((8, 8), 255, dtype=np.uint8)), ["no wall pixels"]),
    ("ragged.txt", MAZE.replace("| S     |", "| S    |").encode(), ["line 4", "ragged"]),
    (
        "char.txt",
        MAZE.replace("o---o---o\n|   |", "o---o-x-o\n|   |", 1).encode(),
        ["line 1, column 6", "'---'"],
    ),
    ("bar.txt", MAZE.replace("| S     |", "| S x   |").encode(), ["line 4, column 5", "'|' or a space"]),
    ("mark.txt", MAZE.replace("| S     |", "| S   X |").encode(), ["line 4, column 7", "S, G or a space"]),
    ("even.txt", MAZE.rsplit("o---o---o", 1)[0].encode(), ["2 x height + 1 lines"]),
    ("width.txt", b"o--o\n|  |\no--o\n", ["line 1", "4 x width + 1"]),
    ("twostarts.txt", MAZE.replace("|   |   |", "| S |   |").encode(), ["2 cells are marked S"]),
    (
        "northstart.txt",
        MAZE.replace("| S     |", "|       |").replace("|   |   |", "| S |   |").encode(),
        ["south edge"],
    ),
    ("binary.maz", bytes(range(200, 256)) * 4, ["binary .maz"]),
    ("syntax.toml", b"walls = [[0, 0, 1, 0]\n[start]\n", ["not valid TOML", "line"]),
    ("nostart.toml", ROOM.encode(), ["no start"]),
    ("nowalls.toml", b"walls = []\n[start]\nx = 0\ny = 0\n", ["walls", "at least one wall"]),
    ("typo.toml", (ROOM + "wals = []\n[start]\nx = 0\ny = 0\n").encode(), ["wals", "unknown key"]),
    ("row.toml", b"walls = [[0, 0, 1, 0], [0, 1, 1]]\n[start]\nx = 0\ny = 0\n", ["walls[1]"]),
    ("thick.toml", b"walls = [[0, 0, 1, 0, -0.1]]\n[start]\nx = 0\ny = 0\n", ["walls[0]", "thickness"]),
    ("kind.toml", (ROOM + "[start]\nx = 0\ny = 0\n[finish]\nkind = 'door'\n").encode(), ["finish.kind"]),
    (
        "line.toml",
        (ROOM + "[start]\nx = 0\ny = 0\n[finish]\nkind = 'line'\nfrom = [0, 0]\n").encode(),
        ["finish.to"],
    ),
    (
        "heading.toml",
        (ROOM + "[start]\nx = 0\ny = 0\nheading_deg = 'north'\n").encode(),
        ["start.heading_deg"],
    ),
    ("startkey.toml", (ROOM + "[start]\nx = 0\ny = 0\na = 1.0\n").encode(), ["start.a", "unknown key"]),
    ("nan.toml", (ROOM + "[start]\nx = nan\ny = 0\n").encode(), ["start.x", "finite"]),
    ("empty", b"", ["empty file"]),
]


@pytest.mark.parametrize(("name", "content", "says"), LOAD_ERRORS, ids=[c[0] for c in LOAD_ERRORS])
def test_bad_file_raises_world_error_naming_the_file(
    tmp_path: Path, name: str, content: bytes, says: list[str]
) -> None:
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(WorldError) as info:
        load_world(path, CFG)
    message = str(info.value)
    assert message.startswith(str(path))
    for words in says:
        assert words in message
    assert isinstance(info.value, UserError)  # the CLI prints these and exits 2


@pytest.mark.parametrize("name", ["missing.toml", "missing.pgm", "missing.png", "missing.txt", "missing"])
def test_missing_file(tmp_path: Path, name: str) -> None:
    with pytest.raises(WorldError, match="cannot read"):
        load_world(tmp_path / name, CFG)


def test_start_inside_a_wall_names_the_start(tmp_path: Path) -> None:
    path = tmp_path / "wall.toml"
    path.write_text(ROOM + "[start]\nx = 0.95\ny = 0\n")
    world = load_world(path, CFG)
    with pytest.raises(WorldError) as info:
        validate_world(world, CFG)
    assert str(info.value).startswith(f"{path}: start (0.950, 0.000)")
    assert "touches wall 1" in str(info.value)


def test_start_on_a_door_is_reported_as_the_door(tmp_path: Path) -> None:
    path = tmp_path / "door.toml"
    path.write_text(ROOM.replace("]]", "]]\ndoors = [[0, -1, 0, 1]]") + "[start]\nx = 0\ny = 0\n")
    with pytest.raises(WorldError, match="touches door 0"):
        validate_world(load_world(path, CFG), CFG)


def test_heightmap_start_in_a_wall_names_the_pixel(tmp_path: Path) -> None:
    img = np.full((40, 60), 255, dtype=np.uint8)
    img[18:23, 28:33] = 0  # a post on the image centre, where the robot starts
    path = tmp_path / "post.pgm"
    path.write_bytes(encode_pgm(img))
    with pytest.raises(WorldError) as info:
        validate_world(load_world(path, CFG), CFG)
    assert str(info.value).startswith(f"{path}: pixel (30, 20)")


def test_no_way_to_the_finish(tmp_path: Path) -> None:
    path = tmp_path / "closed.toml"
    path.write_text(ROOM + "[start]\nx = 0\ny = 0\n")
    with pytest.raises(WorldError, match="no way from the start to the finish"):
        validate_world(load_world(path, CFG), CFG)
    maze = tmp_path / "sealed.txt"  # the start cell's opened south wall leads nowhere: goal walled in
    maze.write_text("o---o---o\n|   |   |\no   o---o\n| S | G |\no---o---o\n")
    with pytest.raises(WorldError, match=f"{maze}: no way"):
        validate_world(load_world(maze, CFG), CFG)


def test_an_unknown_name_is_recognised_by_content(tmp_path: Path) -> None:
    pgm = tmp_path / "map.image"
    img = np.full((20, 20), 255, dtype=np.uint8)
    img[2:4, 2:18] = 0
    pgm.write_bytes(encode_pgm(img))
    assert load_world(pgm, CFG).meta["format"] == "heightmap"
    maze = tmp_path / "maze.mz"
    maze.write_text(MAZE)
    assert load_world(maze, CFG).meta["format"] == "micromouse"
    toml = tmp_path / "world.cfg"
    toml.write_text(ROOM + "[start]\nx = 0\ny = 0\n")
    assert load_world(toml, CFG).meta["format"] == "pico"
