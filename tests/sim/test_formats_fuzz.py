"""Any bytes in a world file or a config give a one-line user error (exit 2), never another exception.

Hypothesis writes arbitrary and near-valid files for every world loader and
the config loader; a huge image header must be refused before the raster is
allocated. One test runs the CLI as a user would and reads its stderr.
"""

from __future__ import annotations

import struct
import subprocess
import sys
import tempfile
import zlib
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from pico.errors import UserError
from sim.config import load_sim_run_config
from sim.formats import load_world, validate_world
from sim.formats.images import encode_pgm

CFG = load_sim_run_config().sim
ROOT = Path(__file__).resolve().parents[2]
MAZE = b"""\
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
ROOM = (
    b"walls = [[-1, -1, 1, -1], [1, -1, 1, 1], [-1, 1, -1, -1]]\n[start]\nx = 0\ny = 0\n"  # open at the top
)
FUZZ = settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture])


@pytest.fixture(scope="module")
def scratch() -> Iterator[Path]:
    with tempfile.TemporaryDirectory() as d:
        yield Path(d)


def png(width: int, height: int, raster: bytes = b"") -> bytes:
    """A PNG (8-bit grey) with any header size and whatever raster is given."""

    def chunk(kind: bytes, body: bytes) -> bytes:
        return struct.pack(">I", len(body)) + kind + body + struct.pack(">I", zlib.crc32(kind + body))

    ihdr = struct.pack(">IIBBBBB", width, height, 8, 0, 0, 0, 0)
    return (
        b"\x89PNG\r\n\x1a\n"
        + chunk(b"IHDR", ihdr)
        + chunk(b"IDAT", zlib.compress(raster))
        + chunk(b"IEND", b"")
    )


def load_or_refuse(path: Path, data: bytes) -> None:
    """Load and check the world in ``data``: success or a UserError naming the file, in one line."""
    path.write_bytes(data)
    try:
        validate_world(load_world(path, CFG), CFG)
    except UserError as exc:
        message = str(exc)
        assert message.startswith(str(path)) and "\n" not in message, message


WALL = np.full((40, 40), 255, dtype=np.uint8)
WALL[8:10, 5:35] = 0  # one wall, 0.75 m long, 0.25 m ahead of the start at the centre
VALID = {
    ".pgm": encode_pgm(WALL),
    ".png": png(40, 40, b"".join(b"\0" + row.tobytes() for row in WALL)),
    ".txt": MAZE,
    ".maz": MAZE,
    ".toml": ROOM,
    "": ROOM,
}


@st.composite
def mutated(draw: st.DrawFn, original: bytes) -> bytes:
    """A valid file with a few bytes changed, inserted or removed: the loaders' deep paths."""
    data = bytearray(original)
    for _ in range(draw(st.integers(1, 6))):
        i = draw(st.integers(0, max(len(data) - 1, 0)))
        op = draw(st.sampled_from(["set", "insert", "delete"]))
        byte = draw(st.integers(0, 255) | st.sampled_from(list(b"0123456789 \n[]=,.-o|SG#P")))
        if op == "set" and data:
            data[i] = byte
        elif op == "insert":
            data.insert(i, byte)
        elif data:
            del data[i]
    return bytes(data)


@pytest.mark.parametrize("suffix", list(VALID))
@FUZZ
@given(data=st.data())
def test_any_bytes_in_a_world_file_give_a_one_line_error(
    scratch: Path, suffix: str, data: st.DataObject
) -> None:
    content = data.draw(st.binary(max_size=400) | mutated(VALID[suffix]), label="content")
    load_or_refuse(scratch / f"world{suffix}", content)


@FUZZ
@given(
    magic=st.sampled_from([b"P2", b"P5"]),
    size=st.tuples(st.integers(0, 10**12), st.integers(0, 10**12), st.integers(0, 70000)),
    raster=st.binary(max_size=64),
)
def test_a_pgm_header_of_any_size_is_refused_or_read(
    scratch: Path, magic: bytes, size: tuple[int, int, int], raster: bytes
) -> None:
    cols, rows, maxval = size
    load_or_refuse(scratch / "size.pgm", magic + f"\n{cols} {rows}\n{maxval}\n".encode() + raster)


@pytest.mark.parametrize(
    "name, data",
    [
        ("huge.pgm", b"P5\n200000 200000\n255\n" + bytes(16)),
        ("huge.png", png(200000, 200000)),  # 40 Gpx: Pillow's own limit would raise its own error
        ("big.png", png(9000, 9000)),  # 81 Mpx: below Pillow's limit, above ours
        ("wide.png", png(2**31 - 1, 1)),
    ],
)
def test_a_huge_image_header_is_refused_before_decoding(scratch: Path, name: str, data: bytes) -> None:
    path = scratch / name
    path.write_bytes(data)
    with pytest.raises(UserError, match="max_pixels"):
        load_world(path, CFG)


config_text = st.text(alphabet=st.sampled_from(list("[]=.\"'#\n abc_xyz0123456789-+eE,{}")), max_size=120)


@FUZZ
@given(content=st.binary(max_size=200) | config_text.map(str.encode))
def test_any_bytes_in_a_config_file_give_a_config_error(scratch: Path, content: bytes) -> None:
    path = scratch / "extra.toml"
    path.write_bytes(content)
    try:
        load_sim_run_config(files=[path])
    except UserError as exc:
        assert "\n" not in str(exc)


KEYS = ["limits.max_speed", "runtime.perception_hz", "perception.node_method", "sim.heightmap.max_pixels"]


@FUZZ
@given(key=st.sampled_from(KEYS) | st.text(max_size=20), value=st.text(max_size=30) | config_text)
def test_any_set_override_gives_a_config_error_or_a_config(key: str, value: str) -> None:
    try:
        load_sim_run_config(overrides=[f"{key}={value}"])
    except UserError as exc:
        assert "\n" not in str(exc)


def test_deeply_nested_toml_is_an_error_not_a_crash(scratch: Path) -> None:
    path = scratch / "deep.toml"
    path.write_bytes(b"walls = " + b"[" * 100_000)
    load_or_refuse(path, path.read_bytes())
    with pytest.raises(UserError):
        load_sim_run_config(files=[path])


def test_the_cli_refuses_broken_worlds_with_exit_2_and_no_traceback(scratch: Path) -> None:
    broken = {
        "huge.pgm": b"P5\n100000 100000\n255\n",
        "cut.png": png(4, 4)[:40],
        "chunk.png": png(40, 40)[:33] + bytes(4) + b"IDAT" + bytes(8),  # Pillow raised SyntaxError (fuzzing)
        "odd.txt": b"o---o\n| S\n",
        "bad.toml": b"walls = [[0, 0, 1]]\n",
    }
    paths = [scratch / name for name in broken]
    for path, data in zip(paths, broken.values(), strict=True):
        path.write_bytes(data)
    run = subprocess.run(  # one process for all (each file is checked on its own): the suite stays quick
        [sys.executable, "-m", "pico", "world", *map(str, paths)],
        check=False,
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=60,
    )
    assert run.returncode == 2, run.stderr
    assert "Traceback" not in run.stderr
    lines = run.stderr.strip().splitlines()
    assert [line.split(": ")[2] for line in lines] == [str(p) for p in paths], run.stderr  # one line per file
    assert all(line.startswith("pico: error: ") for line in lines)


def test_the_valid_seeds_load(scratch: Path) -> None:
    for suffix, data in VALID.items():  # the mutations start from files that are accepted
        path = scratch / f"ok{suffix}"
        path.write_bytes(data)
        validate_world(load_world(path, CFG), CFG)
